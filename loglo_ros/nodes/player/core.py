"""Pure logic of the scenario player: what to command at scenario time ``t``.

The scenario file is read by :func:`loglo_ros.model.scenario.load_scenario` and its
trigger conditions are evaluated by :meth:`loglo_ros.model.scenario.Trigger.margin`, the
same code the offline runner uses; this module only sequences them against live samples:

- valve commands follow the scenario's schedules, one per valve of
  :data:`~loglo_ros.model.scenario.VALVES` (boom, stick and the 3D model's swing; a valve
  without one stays neutral);
- a trigger fires once, at the first observed sample where all its conditions hold (and,
  with ``after``, once the trigger it names has fired, at an earlier sample); its
  command schedules (times relative to firing) replace the circuit's schedule from then on,
  and its payload mass becomes the new payload;
- payload events fire once each when their time has come.

Offline, the simulator locates a trigger's crossing exactly; live, the player sees the
state only at the samples it receives, so a trigger fires up to one sample period (plus
transport latency) later than offline.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ...errors import ConfigError
from ...model.scenario import VALVES, Scenario, Schedule, Trigger, planar_only


@dataclass(frozen=True)
class Step:
    """What the player does at one instant.

    ``commands``: spool command per valve of ``VALVES`` (boom, stick, swing) in [-1, 1];
    ``payload_mass``: a new payload (kg)
    to publish now, or None; ``fired``: names of triggers and payload events that fired at
    this instant; ``done``: the scenario's duration has elapsed.
    """

    t: float
    commands: Mapping[str, float]
    payload_mass: float | None
    fired: tuple[str, ...]
    done: bool


def check_playable(scenario: Scenario, *, allow_swing: bool = False) -> None:
    """Raise ConfigError unless the scenario drives the arm by valve commands.

    The live simulator takes valve commands; kinematic scenarios (``hydraulics: false`` with
    ``arm:`` trajectories) only run offline. A scenario of the 3D model (it swings or stands
    on a cross slope, :func:`~loglo_ros.model.scenario.planar_only`) is refused too unless
    ``allow_swing``: the player itself plays the swing schedule, but a planar sim_node would
    ignore it (the player's ``allow_swing`` parameter: sim_node must run the 3D model).
    """
    if not scenario.hydraulics or scenario.arm or any(tr.arm for tr in scenario.triggers):
        raise ConfigError("the scenario player plays valve commands; this scenario uses joint "
                          "trajectories (hydraulics: false), which only the offline runner "
                          "(loglo-ros scenario run) can play", file=scenario.file,
                          key="hydraulics")
    if allow_swing:
        return
    try:
        planar_only(scenario, "the live simulator (sim_node)")
    except ConfigError as e:
        raise ConfigError(f"{e.rule}; when sim_node runs the 3D model, set the player's "
                          f"allow_swing:=true", file=e.file, key=e.key, line=e.line) from None


@dataclass
class PlayerCore:
    """Sequencer of one scenario run; times are scenario seconds since the start.

    ``allow_swing``: accept a scenario of the 3D model (see :func:`check_playable`).
    """

    scenario: Scenario
    allow_swing: bool = False
    schedules: dict[str, Schedule] = field(init=False)
    fired_triggers: list[tuple[float, str]] = field(init=False, default_factory=list)
    fired_payloads: int = field(init=False, default=0)
    missing: set[str] = field(init=False, default_factory=set)

    def __post_init__(self) -> None:
        check_playable(self.scenario, allow_swing=self.allow_swing)
        self.schedules = {c: self.scenario.commands.get(c, Schedule.constant(0.0))
                          for c in VALVES}
        self._pending: list[Trigger] = list(self.scenario.triggers)
        self._payload: float | None = None

    @property
    def duration(self) -> float:
        """Scenario duration (s)."""
        return self.scenario.duration

    def commands_at(self, t: float) -> dict[str, float]:
        """Spool commands at scenario time ``t`` (s), clamped to [-1, 1]."""
        return {c: max(-1.0, min(1.0, s.value(t))) for c, s in self.schedules.items()}

    def observe(self, t: float, signals: Mapping[str, float]) -> list[str]:
        """Evaluate the pending triggers on a sample taken at scenario time ``t``.

        ``signals`` maps signal names (``base_tilt``, ``boom_angle``, ... SI units, see
        ``loglo_ros.model.scenario.SIGNALS``) to values; ``t`` is added. A trigger whose
        signals are not all available waits (its missing names are kept in
        :attr:`missing`). Returns the names of the triggers fired.
        """
        values = dict(signals)
        values["t"] = t
        fired = []
        still = []
        done = {n for _, n in self.fired_triggers}
        for tr in self._pending:
            after = getattr(tr, "after", None)
            if after is not None and after not in done:
                still.append(tr)
                continue
            need = tr.signals() - values.keys()
            if need:
                self.missing |= need
                still.append(tr)
                continue
            if not all(math.isfinite(values[s]) for s in tr.signals()):
                still.append(tr)
                continue
            if tr.margin(values) > 0.0:
                self._fire(tr, t)
                fired.append(tr.name)
            else:
                still.append(tr)
        self._pending = still
        return fired

    def _fire(self, tr: Trigger, t: float) -> None:
        for c, sched in tr.commands.items():
            self.schedules[c] = sched.shifted(t)
        if tr.payload_mass is not None:
            self._payload = tr.payload_mass
        self.fired_triggers.append((t, tr.name))

    def step(self, t: float, signals: Mapping[str, float] | None = None) -> Step:
        """Advance to scenario time ``t`` (s): payload events, triggers, then commands."""
        fired: list[str] = []
        events = self.scenario.payload_events
        while self.fired_payloads < len(events) and events[self.fired_payloads].t <= t:
            ev = events[self.fired_payloads]
            self._payload = ev.mass
            fired.append(f"payload[{self.fired_payloads}]")
            self.fired_payloads += 1
        if signals is not None:
            fired += self.observe(t, signals)
        payload, self._payload = self._payload, None
        done = t >= self.scenario.duration
        cmds = {c: 0.0 for c in VALVES} if done else self.commands_at(t)
        return Step(t, cmds, payload, tuple(fired), done)

    @property
    def pending_triggers(self) -> tuple[str, ...]:
        """Names of the triggers that have not fired yet."""
        return tuple(tr.name for tr in self._pending)
