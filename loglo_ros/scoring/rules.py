"""The scoring rules: a run's simulated phases and the monitor's states in, the score out.

Pure functions on timelines (no files, no model), so each rule is tested on hand-built
cases. A timeline is a list of ``(t, value)`` changes, sorted by time: the value holds from
its ``t`` to the next change (or the end of the run).

Definitions (issue 11, item 3; times in s):

- **Tip event**: from a change of the simulated phase away from ``stable`` (the tip onset)
  until the base is back in ``stable`` for good: a return to ``stable`` that lasts less than
  ``rest_gap`` (an impact and a bounce, a short lift before the real tip) belongs to the same
  event. An event that has not ended by the end of the run ends there.
- **Alarm episode**: a maximal interval in which the monitor's state is one of
  :data:`ALARM_STATES` (caution, warning, tipping, overturned). ``stale`` is the monitor
  failing closed on missing input (the warning raised), not a judgement of the machine; the
  core keeps its latch underneath (``tip_state``), so a stale stretch neither starts nor ends
  an episode: it counts as the state before it (``stable`` at the very start). Stale time is
  reported on its own.
- **Lead time** of an event: its onset minus the start of the alarm episode that is active at
  the onset (started before it and not yet over). For the second of two events inside one
  episode it is counted from the end of the previous event, not from the episode start.
- **Miss**: an event with no alarm episode active at its onset. An event whose onset is at the
  first sample (a tip already under way when the run starts) cannot be announced: it is
  counted as ``at_start``, neither a miss nor a lead time.
- **False alarm**: an episode ``[s, e]`` that meets no tip event within ``[s, e + horizon +
  1 s]`` (no onset during it or within the horizon plus one second after it, and no tip under
  way while it lasts). An episode that starts within ``rest_gap`` of the end of a tip event
  belongs to that event (the monitor holds its alarm until the base has been at rest for
  ``clear_after``; its filters lag the touchdown): not a false alarm, but its state
  changes count for that event.
- **False alarms per hour**: per hour of operation (the run's duration) and per hour of
  stable operation (the time outside tip events).
- **State changes per event**: the changes of the monitor's state from the start of the
  episode that announced the event (or its onset) until the end of the episode that covers
  the event's end (or the event's end), both ends included: stable -> caution -> warning ->
  tipping_front -> stable is 4.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Iterable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = ["ALARM_STATES", "Episode", "EventScore", "RunScore", "TipEvent", "Totals",
           "alarm_episodes", "announcing", "lead_time", "score_run", "tip_events", "totals",
           "without_stale"]

#: Monitor states that are an alarm (a tip announced or under way).
ALARM_STATES = frozenset({"caution", "warning", "tipping_front", "tipping_rear",
                          "overturned"})
#: Phases of the simulator in which the base is on both edges.
REST_PHASES = frozenset({"stable"})
#: Default: a return to rest shorter than this (s) belongs to the same tip event (the
#: monitor's ``clear_after``).
REST_GAP = 1.0
#: Default look-ahead horizon (s) of the monitor; false alarms look this far + 1 s ahead.
HORIZON = 2.0

Timeline = Sequence[tuple[float, str]]


@dataclass(frozen=True)
class TipEvent:
    """A tip event: onset (s), end (s, back at rest or the end of the run), the first edge.

    ``onsets``: every tip onset (s) the event took in, the first being ``onset``.
    """

    onset: float
    end: float
    edge: str
    ended: bool = True
    onsets: tuple[float, ...] = ()


@dataclass(frozen=True)
class Episode:
    """An alarm episode ``[start, end]`` (s) and the highest state in it."""

    start: float
    end: float
    peak: str


@dataclass(frozen=True)
class EventScore:
    """The score of one tip event.

    ``lead_time``: s (None for a miss or an event at the start); ``reaction``: for a miss,
    s from the onset to the first alarm after it (None if none came); ``state_changes``:
    count over the event (see the module docstring).
    """

    onset: float
    end: float
    edge: str
    detected: bool
    at_start: bool
    lead_time: float | None
    reaction: float | None
    state_changes: int


@dataclass
class RunScore:
    """The score of one run (a scenario, a run directory or a recording)."""

    name: str
    source: str
    duration: float
    stable_time: float
    events: list[EventScore] = field(default_factory=list)
    false_alarms: list[Episode] = field(default_factory=list)
    episodes: int = 0
    stale_time: float = 0.0
    expected: str | None = None

    @property
    def misses(self) -> int:
        """Events with no alarm before their onset."""
        return sum(1 for e in self.events if not e.detected and not e.at_start)

    @property
    def lead_times(self) -> list[float]:
        """Lead times (s) of the announced events."""
        return [e.lead_time for e in self.events if e.lead_time is not None]

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready: the fields, counts and lead times."""
        d = asdict(self)
        d["misses"] = self.misses
        d["lead_times"] = self.lead_times
        d["false_alarm_count"] = len(self.false_alarms)
        return d


def _check_sorted(timeline: Timeline, what: str) -> None:
    for (a, _), (b, _) in zip(timeline, timeline[1:], strict=False):
        if b < a:
            raise ValueError(f"{what}: times must not decrease ({b} after {a})")
    for t, _ in timeline:
        if not math.isfinite(t):
            raise ValueError(f"{what}: time {t} is not finite")


def _intervals(timeline: Timeline, member: Iterable[str], t_end: float
               ) -> list[tuple[float, float, list[str]]]:
    """Maximal intervals in which the value is in ``member``: (start, end, values seen)."""
    members = frozenset(member)
    out: list[tuple[float, float, list[str]]] = []
    cur: tuple[float, list[str]] | None = None
    for t, v in timeline:
        if v in members:
            if cur is None:
                cur = (t, [v])
            else:
                cur[1].append(v)
        elif cur is not None:
            out.append((cur[0], t, cur[1]))
            cur = None
    if cur is not None:
        out.append((cur[0], max(t_end, cur[0]), cur[1]))
    return out


def _edge(phase: str) -> str:
    """The edge of a tip phase: ``tip_front`` and the 3D model's ``tip_left`` alike."""
    if phase == "both_lift":
        return "both"
    return phase[4:] if phase.startswith("tip_") else phase


def tip_events(phases: Timeline, t_end: float, *, rest_gap: float = REST_GAP,
               settled: Sequence[tuple[float, bool]] | None = None) -> list[TipEvent]:
    """The tip events of a phase timeline (values: the simulator's phase strings).

    ``settled``: optionally, the changes of "the base is still" ((t, bool): |tilt| and
    |tilt rate| inside the monitor's at-rest band, issue 11's 0.1 deg and 0.5 deg/s). With
    it the base is back at rest only where the phase is ``stable`` and the base is still:
    an event ends (``end``) where such a rest begins that lasts ``rest_gap`` or to the end
    of the run. Events start at tip onsets (the phase leaving ``stable``) only; a stretch
    where the base moves on both edges is not an event, but it belongs to an event it
    touches within ``rest_gap``.
    """
    _check_sorted(phases, "phase timeline")
    timeline: list[tuple[float, str]] = list(phases)
    if settled is not None:
        _check_sorted([(t, str(v)) for t, v in settled], "settled timeline")
        times = sorted({t for t, _ in phases} | {t for t, _ in settled})
        timeline = []
        ip = iset = -1
        for t in times:
            while ip + 1 < len(phases) and phases[ip + 1][0] <= t:
                ip += 1
            while iset + 1 < len(settled) and settled[iset + 1][0] <= t:
                iset += 1
            ph = phases[ip][1] if ip >= 0 else "stable"
            still = settled[iset][1] if iset >= 0 else True
            timeline.append((t, "unsettled" if ph in REST_PHASES and not still else ph))
    non_rest = {v for _, v in timeline if v not in REST_PHASES}
    groups: list[list[tuple[float, float, list[str], list[float]]]] = []
    prev_v = "stable"
    on_times: list[float] = []
    for t, v in timeline:  # the onsets: the phase leaving stable
        if v not in REST_PHASES and v != "unsettled" and prev_v in REST_PHASES | {
                "unsettled"}:
            on_times.append(t)
        prev_v = v
    for start, end, vals in _intervals(timeline, non_rest, t_end):
        ons = [t for t in on_times if start <= t < max(end, start + 1e-12)]
        item = (start, end, vals, ons)
        if groups and start - groups[-1][-1][1] < rest_gap:
            groups[-1].append(item)
        else:
            groups.append([item])
    events: list[TipEvent] = []
    for g in groups:
        ons = [t for item in g for t in item[3]]
        if not ons:
            continue  # the base moving on both edges, no tip
        first = next(v for item in g for v in item[2] if v != "unsettled")
        end = g[-1][1]
        events.append(TipEvent(ons[0], end, _edge(first), end < t_end, tuple(ons)))
    return events


_RANK = {"caution": 1, "warning": 2, "tipping_front": 3, "tipping_rear": 3, "overturned": 4}


def without_stale(states: Timeline) -> list[tuple[float, str]]:
    """``states`` with each ``stale`` stretch taken as the state before it (stable first)."""
    out: list[tuple[float, str]] = []
    for t, v in states:
        if v == "stale":
            v = out[-1][1] if out else "stable"
        if not out or out[-1][1] != v:
            out.append((t, v))
    return out


def alarm_episodes(states: Timeline, t_end: float) -> list[Episode]:
    """The alarm episodes of a monitor-state timeline (stale stretches see through)."""
    _check_sorted(states, "state timeline")
    return [Episode(s, e, max(vals, key=lambda v: _RANK[v]))
            for s, e, vals in _intervals(without_stale(states), ALARM_STATES, t_end)]


def announcing(episodes: Sequence[Episode], onset: float) -> Episode | None:
    """The episode active at a tip ``onset`` (started before it, not over): None, a miss."""
    return next((ep for ep in episodes if ep.start < onset <= ep.end), None)


def lead_time(onset: float, episode: Episode, prev_end: float = -math.inf) -> float:
    """The lead time (s) of a tip announced by ``episode``.

    ``onset`` minus the episode's start, or minus ``prev_end`` (the end of the previous tip
    event) when that event was inside the same episode.
    """
    return onset - max(episode.start, prev_end)


def _changes_between(states: Timeline, a: float, b: float) -> int:
    n = 0
    prev = None
    for t, v in states:
        if prev is not None and v != prev and a <= t <= b:
            n += 1
        prev = v
    return n


def score_run(name: str, phases: Timeline, states: Timeline, *, t_start: float,
              t_end: float, horizon: float = HORIZON, rest_gap: float = REST_GAP,
              source: str = "", expected: str | None = None) -> RunScore:
    """Score one run: simulated ``phases`` against the monitor's ``states`` (timelines).

    ``t_start``/``t_end``: the first and last sample (s). ``horizon``: the monitor's
    look-ahead (s), for the false-alarm window.
    """
    if not t_end >= t_start:
        raise ValueError(f"t_end {t_end} must be >= t_start {t_start}")
    events = tip_events(phases, t_end, rest_gap=rest_gap)
    episodes = alarm_episodes(states, t_end)
    stale = sum(e - s for s, e, _ in _intervals(states, ("stale",), t_end))
    in_events = sum(ev.end - ev.onset for ev in events)
    score = RunScore(name=name, source=source, duration=t_end - t_start,
                     stable_time=max(0.0, (t_end - t_start) - in_events),
                     episodes=len(episodes), stale_time=stale, expected=expected)
    prev_end = -math.inf
    for ev in events:
        active = announcing(episodes, ev.onset)
        at_start = ev.onset <= t_start
        first_after = next((ep.start for ep in episodes if ep.start >= ev.onset), None)
        lead = None
        if active is not None and not at_start:
            lead = lead_time(ev.onset, active, prev_end)
        reaction = None
        if active is None and first_after is not None:
            reaction = first_after - ev.onset
        a = active.start if active is not None else ev.onset
        closing = next((ep for ep in episodes if ep.start <= ev.end <= ep.end), None)
        b = closing.end if closing is not None else ev.end
        if at_start and active is None:
            # an event under way at the first sample: its changes start at the start
            a = t_start
        score.events.append(EventScore(
            onset=ev.onset, end=ev.end, edge=ev.edge, detected=active is not None,
            at_start=at_start, lead_time=lead, reaction=reaction,
            state_changes=_changes_between(states, max(a, prev_end), b)))
        prev_end = ev.end
    window = horizon + 1.0
    for ep in episodes:
        justified = any(ev.onset <= ep.end + window and ev.end + rest_gap >= ep.start
                        for ev in events)
        if not justified:
            score.false_alarms.append(ep)
    return score


@dataclass(frozen=True)
class Totals:
    """The corpus-level numbers of issue 11's judgement."""

    runs: int
    events: int
    misses: int
    at_start: int
    false_alarms: int
    hours: float
    stable_hours: float
    false_alarms_per_hour: float
    false_alarms_per_stable_hour: float
    median_lead_time: float | None
    min_lead_time: float | None
    max_state_changes: int | None
    median_state_changes: float | None

    def passes(self, *, max_fa_per_stable_hour: float = 1.0, min_median_lead: float = 1.0
               ) -> bool:
        """0 misses, <= 1 false alarm per hour of stable operation, median lead >= 1 s."""
        return (self.misses == 0
                and self.false_alarms_per_stable_hour <= max_fa_per_stable_hour
                and self.median_lead_time is not None
                and self.median_lead_time >= min_median_lead)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return asdict(self)


def totals(runs: Sequence[RunScore]) -> Totals:
    """Add the runs up: counts, hours, rates, median and least lead time."""
    leads = [x for r in runs for x in r.lead_times]
    changes = [e.state_changes for r in runs for e in r.events]
    hours = sum(r.duration for r in runs) / 3600.0
    stable_hours = sum(r.stable_time for r in runs) / 3600.0
    fa = sum(len(r.false_alarms) for r in runs)
    return Totals(
        runs=len(runs), events=sum(len(r.events) for r in runs),
        misses=sum(r.misses for r in runs),
        at_start=sum(1 for r in runs for e in r.events if e.at_start),
        false_alarms=fa, hours=hours, stable_hours=stable_hours,
        false_alarms_per_hour=fa / hours if hours > 0 else math.inf if fa else 0.0,
        false_alarms_per_stable_hour=(fa / stable_hours if stable_hours > 0
                                      else math.inf if fa else 0.0),
        median_lead_time=statistics.median(leads) if leads else None,
        min_lead_time=min(leads) if leads else None,
        max_state_changes=max(changes) if changes else None,
        median_state_changes=statistics.median(changes) if changes else None)
