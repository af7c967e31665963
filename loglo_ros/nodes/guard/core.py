"""Pure logic of the tip-over guard: operator commands in, machine commands out.

The guard sits between the operator (teleop, joystick, scenario player) and the valves, in
the manner of the rated-capacity limiter of a loader crane (EN 12999): near the limit it lets
through only the motions that increase the stability margin and slows or stops the others;
when a tip has started it drives the recovery the paper describes (section 5: "the
end-effector retracts back to regain the stability": curl the stick in, let the boom down)
until the base is at rest, then hands the machine back. Without a live monitor it fails
closed (neutral commands), except in a tip under way, which it goes on recovering (neutral
in the middle of a tip lets it run on: paper case 2, 18 deg).

What is safe is decided by look-ahead: :class:`~loglo_ros.model.predict.Predictor` integrates
the hybrid model from the present state over ``horizon`` seconds with a candidate pair of
commands held. Its least margins (``min_front_margin``, ``min_rear_margin``, N m) are put on
one scale per edge, the *level* ``(margin - margin_stop) / (margin_slow - margin_stop)`` (1 at
the slow-down margin, 0 at the stop margin; the smaller of the two edges counts; -inf when a
tip is predicted): a candidate is acceptable at level >= 0. Motions are classified per circuit
by the prediction with that circuit's command alone against neutral.

Load utilisation (issue 13): at or above ``utilisation_caution`` (the monitor's
``tipover/load_utilisation``, payload over the rated load of the chart at the present load
point) the guard lets through only the motions that reduce it, as the rated-capacity limiters
of loader cranes do: each moving circuit is judged by the sign of the utilisation's change
when its joint moves by ``UTILISATION_STEP`` in the commanded direction (a positive command
raises its joint's angle), evaluated by the core's ``utilisation_of(payload, boom, stick)``
(the capacity chart's :func:`~loglo_ros.capacity.utilisation.load_utilisation`); a circuit
whose motion raises it is stopped. No utilisation known (topic never heard, or stale): the
rule is off (the margin rule still holds; a stale monitor fails closed through its own state).

Everything here is a function of its inputs (no clock, no ROS): :meth:`GuardCore.step` takes
the time, the operator's commands, the machine snapshot, whether the monitor is alive and the
load utilisation, and returns a :class:`Decision`. Units SI, angles rad, commands in [-1, 1].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Any, Protocol

from ...capacity.utilisation import load_utilisation
from ...model.params import Machine

if TYPE_CHECKING:  # the predictor's records, for the types only
    from ...model.predict import Prediction, Snapshot

__all__ = ["Decision", "GuardConfig", "GuardCore", "Mode", "PredictorLike", "UTILISATION_STEP",
           "UtilisationOf", "chart_utilisation"]

#: Joint step (rad) over which the guard judges whether a motion raises the load utilisation:
#: 1 deg moves the load point of the cat215b by 0.05-0.12 m, about one cell of the live chart
#: (0.1 m, capacity/utilisation.py), so the sign is that of the chart's slope, not of its
#: interpolation noise.
UTILISATION_STEP = math.radians(1.0)


class Mode(Enum):
    """What the guard is doing."""

    PASS = "pass"                # operator commands unchanged
    LIMIT = "limit"              # some motions slowed or stopped near the limit
    RECOVER = "recover"          # a tip has started: the guard drives the recovery
    FAIL_CLOSED = "fail_closed"  # the monitor is stale (or no state yet): neutral
    OVERRIDE = "override"        # limiter overridden by the operator: reduced speed only


@dataclass(frozen=True)
class GuardConfig:
    """Guard parameters (validated: a bad value is a ValueError naming it).

    ``horizon`` s of look-ahead; ``margin_slow`` and ``margin_stop`` N m (front edge),
    ``margin_slow_rear`` and ``margin_stop_rear`` (rear edge): a motion that lowers the margin
    passes at full speed while the predicted least margin stays above the slow margin, is
    scaled linearly down to zero at the stop margin, and is stopped when even the scaled
    command predicts a margin below the stop margin or a tip. The rear edge's are lower: in
    this machine a rear tip comes only from the arm's own reaction (a swing-up into the boom's
    end stop: 0.04 deg empty, 0.67 deg in the worst shipped case), never from the load going
    out, and a guard as strict there as at the front slowed a third of ordinary motions
    near the boom's upper stop (the random lever sequences of bench_guard_stable.py before
    it moved to the scoring corpus, commit 765156f);
    ``tip_tilt`` rad: |base tilt| above which a tip has started (recovery); a predicted rear
    tip whose peak stays below ``tolerated_tilt`` rad is not counted as a tip (the end-stop
    kick of a full-speed boom swing-up lifts the empty machine by 0.04 deg, docs/model.md:
    stopping that would stop every swing-up); ``rest_tilt`` rad,
    ``rest_rate`` rad/s, ``rest_time`` s: the base counts as at rest after it has stayed within
    both for that long; ``replan_tilt`` rad: a recovery is chosen again when |tilt| passes
    the peak its prediction gave by this much (the prediction no longer describes the
    machine: measured live on paper case 1, neutral chosen at 0.2 deg with a predicted peak
    of 0.25 deg landed the base, which tipped again 0.25 s later under the same neutral and
    went over at 16 s; 0.25 deg is well above the look-ahead's peak error on the shipped
    stories, docs/model.md); ``monitor_timeout`` s: silence of the monitor that counts as stale;
    ``advisory``: compute and publish, change nothing; ``override``: the limiter is bypassed
    but every command is scaled by ``override_scale`` (crane standards allow an override only
    at reduced speed, logged); ``utilisation_caution``: load utilisation (payload / rated
    load) from which only the motions that reduce it pass (0.9, as loader-crane limiters
    warn at 90 %, SAE J159 at 92 % +/- 5 %).
    """

    horizon: float = 2.0
    margin_slow: float = 80e3
    margin_stop: float = 30e3
    margin_slow_rear: float = 40e3
    margin_stop_rear: float = 10e3
    tip_tilt: float = math.radians(0.1)
    tolerated_tilt: float = math.radians(0.1)
    rest_tilt: float = math.radians(0.05)
    rest_rate: float = 0.01
    rest_time: float = 0.5
    replan_tilt: float = math.radians(0.25)
    monitor_timeout: float = 0.2
    advisory: bool = False
    override: bool = False
    override_scale: float = 0.3
    utilisation_caution: float = 0.9

    def __post_init__(self) -> None:
        for name in ("horizon", "tip_tilt", "tolerated_tilt", "rest_tilt", "rest_rate", "rest_time",
                     "replan_tilt", "monitor_timeout"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    math.isfinite(v) and v > 0.0):
                raise ValueError(f"guard parameter {name}: must be a finite number > 0, "
                                 f"got {v!r}")
        for name in ("margin_slow", "margin_stop", "margin_slow_rear", "margin_stop_rear"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"guard parameter {name}: must be a finite number (N m), "
                                 f"got {v!r}")
        for slow, stop in (("margin_slow", "margin_stop"),
                           ("margin_slow_rear", "margin_stop_rear")):
            if not getattr(self, slow) > getattr(self, stop) >= 0.0:
                raise ValueError(f"guard parameters {slow}, {stop}: need {slow} > {stop} >= 0 "
                                 f"N m, got {getattr(self, slow)!r}, {getattr(self, stop)!r}")
        if self.horizon > 10.0:
            raise ValueError(f"guard parameter horizon: must be <= 10 s, got {self.horizon!r}")
        s = self.override_scale
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not 0.0 < s <= 0.5:
            raise ValueError(f"guard parameter override_scale: must be in (0, 0.5] (reduced "
                             f"speed), got {s!r}")
        u = self.utilisation_caution
        if isinstance(u, bool) or not isinstance(u, (int, float)) or not (
                math.isfinite(u) and u > 0.0):
            raise ValueError(f"guard parameter utilisation_caution: must be a finite fraction "
                             f"> 0 of the rated load, got {u!r}")
        for name in ("advisory", "override"):
            if not isinstance(getattr(self, name), bool):
                raise ValueError(f"guard parameter {name}: must be a bool, got "
                                 f"{getattr(self, name)!r}")


class PredictorLike(Protocol):
    """What the guard needs of :class:`~loglo_ros.model.predict.Predictor`."""

    def predict(self, snap: Snapshot, commands: tuple[float, float], horizon: float
                ) -> Prediction:
        """A Prediction (time_to_tip, edge, peak_tilt, overturn, min margins, events)."""
        ...


class UtilisationOf(Protocol):
    """Load utilisation (payload / rated load) of ``payload`` kg, arm at (boom, stick) rad."""

    def __call__(self, payload: float, boom_angle: float, stick_angle: float) -> float:
        """The utilisation (a fraction of the rated load)."""
        ...


def chart_utilisation(machine: Machine, slope: float) -> UtilisationOf:
    """The capacity chart's utilisation of ``machine`` on ``slope`` (rad), chart built now.

    The chart is computed on the first call (about 0.3 s) and cached; each call after that
    costs about 20 us (capacity/utilisation.py).
    """

    def of(payload: float, boom_angle: float, stick_angle: float) -> float:
        return load_utilisation(machine, payload, boom_angle, stick_angle, slope=slope).value

    (lo4, hi4), (lo5, hi5) = machine.limits.boom_angle, machine.limits.stick_angle
    of(0.0, 0.5 * (lo4 + hi4), 0.5 * (lo5 + hi5))  # build the chart now, not mid-motion
    return of


@dataclass(frozen=True)
class Decision:
    """One guard step: the machine commands and why.

    ``boom``, ``stick``: what goes to the valves (in advisory mode: the operator's commands);
    ``advised_boom``, ``advised_stick``: what the guard would send; ``scaling`` in [0, 1]:
    the factor applied to the motions that lower the margin (1 when nothing is limited, 0
    when stopped, failing closed or recovering); ``intervened``: the advised commands differ
    from the operator's; ``reason``: one line for the log; ``predicted_level``: the level
    (see the module docstring) of the advised commands, NaN when no prediction was made.
    """

    t: float
    mode: Mode
    boom: float
    stick: float
    advised_boom: float
    advised_stick: float
    scaling: float
    intervened: bool
    reason: str
    predicted_level: float = math.inf


def _valve_command(u: float) -> float:
    """``u`` as a spool command: within [-1, 1], a non-finite value as neutral."""
    if not math.isfinite(u):
        return 0.0
    return max(-1.0, min(1.0, float(u)))


def _level(p: Prediction, cfg: GuardConfig) -> float:
    """The prediction's level (module docstring), -inf when a tip is predicted.

    A predicted lift of the front edge (a rear tip) whose peak stays below ``tolerated_tilt``
    (rad) counts as +inf (clear): the kick of the boom's end stop at the top of a full-speed
    swing-up, which the base survives by itself. Front tips are never tolerated: a small
    predicted front lift under a held command grows as the load keeps going out (measured
    on paper case 1: tolerating them let the base tip by 0.2-0.6 deg).
    """
    if p.overturn:
        return -math.inf
    if math.isfinite(p.time_to_tip):
        small = p.edge == "rear" and abs(p.peak_tilt) < cfg.tolerated_tilt
        return math.inf if small else -math.inf
    front = (p.min_front_margin - cfg.margin_stop) / (cfg.margin_slow - cfg.margin_stop)
    rear = ((p.min_rear_margin - cfg.margin_stop_rear)
            / (cfg.margin_slow_rear - cfg.margin_stop_rear))
    return min(front, rear)


#: Recovery candidates (boom, stick) per edge; the one with the smallest predicted peak
#: tilt is driven. Front: curl the stick in, with the boom held or let down (the paper's
#: recovery; -0.45 is the case-1 lowering lever). Rear: move the load out and down.
RECOVERY_FRONT: tuple[tuple[float, float], ...] = ((-0.45, -1.0), (0.0, -1.0), (-1.0, -1.0),
                                                   (-0.45, 0.0), (0.0, 0.0))
RECOVERY_REAR: tuple[tuple[float, float], ...] = ((-0.45, 0.0), (0.0, 1.0), (-0.45, 1.0),
                                                  (0.0, 0.0))


@dataclass
class GuardCore:
    """The guard's state machine; call :meth:`step` at the command rate."""

    config: GuardConfig
    predictor: PredictorLike
    utilisation_of: UtilisationOf | None = None
    interventions: int = 0
    counts: dict[str, int] = field(default_factory=lambda: {m.value: 0 for m in Mode})
    mode: Mode = Mode.FAIL_CLOSED
    _rest_since: float | None = None
    _recovery: tuple[float, float] = (0.0, 0.0)
    _recovery_peak: float = math.inf   # |peak tilt| (rad) the chosen recovery predicted
    _last_intervened: bool = False
    _utilisation: float | None = None
    _state_t: float = -math.inf

    def step(self, t: float, operator: tuple[float, float], snap: Any | None,
             monitor_alive: bool, utilisation: float | None = None) -> Decision:
        """Decide the machine commands at time ``t`` (s) for the operator's ``(boom, stick)``.

        ``snap``: the machine's :class:`~loglo_ros.model.predict.Snapshot` (None before the
        first state); ``monitor_alive``: the monitor has published within
        ``monitor_timeout`` and does not itself report stale inputs; ``utilisation``: the
        monitor's load utilisation (None or NaN: not known, the utilisation rule is off).
        """
        ub, us = _valve_command(operator[0]), _valve_command(operator[1])
        cfg = self.config
        self._utilisation = (float(utilisation) if utilisation is not None
                             and math.isfinite(utilisation) else None)
        mode, (ab, as_), scaling, reason, margin = self._advise(t, ub, us, snap, monitor_alive)
        intervened = (ab, as_) != (ub, us)
        if intervened and not self._last_intervened:
            self.interventions += 1
        if mode is not self.mode:
            self.counts[mode.value] += 1
        self._last_intervened = intervened
        self.mode = mode
        out = (ub, us) if cfg.advisory else (ab, as_)
        return Decision(t, mode, out[0], out[1], ab, as_, scaling, intervened, reason, margin)

    # -- the decision --------------------------------------------------------------------
    def _advise(self, t: float, ub: float, us: float, snap: Any | None, alive: bool
                ) -> tuple[Mode, tuple[float, float], float, str, float]:
        cfg = self.config
        # A tip under way (the guard's own machine state says so) is recovered even with the
        # monitor stale: neutral in the middle of a tip is not the safe state (paper case 2,
        # neutral from a 0.1 deg onset: 18.3 deg; the recovery: 4.1 deg; the monitor is
        # most likely to fall behind exactly then, its look-ahead being busiest in a tip).
        tipping = snap is not None and (self.mode is Mode.RECOVER
                                        or abs(snap.base_tilt) > cfg.tip_tilt)
        if snap is None and self.mode is Mode.RECOVER and not cfg.override and (
                t - self._state_t <= cfg.horizon):
            # the machine state came late (a starved simulator or network): the recovery
            # goes on for at most one horizon after the last state, not cut to neutral
            return (Mode.RECOVER, self._recovery, 0.0, f"no fresh machine state: recovery "
                    f"boom {self._recovery[0]:+.2f} stick {self._recovery[1]:+.2f} goes on",
                    math.nan)
        if snap is not None:
            self._state_t = t
        if snap is None or not (alive or tipping and not cfg.override):
            self._rest_since = None
            what = "no machine state yet" if snap is None else "monitor stale"
            return Mode.FAIL_CLOSED, (0.0, 0.0), 0.0, f"{what}: commands neutral", math.nan
        stale = "" if alive else "monitor stale, "
        if cfg.override:
            k = cfg.override_scale
            return (Mode.OVERRIDE, (ub * k, us * k), k,
                    f"override: limiter bypassed, commands scaled by {k:g}", math.nan)
        tilt, rate = snap.base_tilt, snap.base_tilt_rate
        if self.mode is Mode.RECOVER:
            at_rest = abs(tilt) < cfg.rest_tilt and abs(rate) < cfg.rest_rate
            if at_rest:
                if self._rest_since is None:
                    self._rest_since = t
                if t - self._rest_since >= cfg.rest_time:
                    self._rest_since = None
                    if not alive:
                        return (Mode.FAIL_CLOSED, (0.0, 0.0), 0.0, "base at rest, monitor "
                                "stale: commands neutral", math.nan)
                    return self._limit_all(ub, us, snap, "base at rest: handed back; ")
            else:
                self._rest_since = None
            if abs(tilt) > self._recovery_peak + cfg.replan_tilt:
                was = self._recovery
                best = self._choose_recovery(snap, tilt)
                return (Mode.RECOVER, best, 0.0,
                        f"{stale}tip past the recovery's prediction (tilt "
                        f"{math.degrees(tilt):+.2f} deg): recovery boom {best[0]:+.2f} stick "
                        f"{best[1]:+.2f} (was {was[0]:+.2f}, {was[1]:+.2f})", math.nan)
            return (Mode.RECOVER, self._recovery, 0.0,
                    f"{stale}recovering (tilt {math.degrees(tilt):+.2f} deg): boom "
                    f"{self._recovery[0]:+.2f} stick {self._recovery[1]:+.2f}", math.nan)
        if abs(tilt) > cfg.tip_tilt:
            best = self._choose_recovery(snap, tilt)
            self._rest_since = None
            return (Mode.RECOVER, best, 0.0,
                    f"{stale}tip started (tilt {math.degrees(tilt):+.2f} deg): recovery boom "
                    f"{best[0]:+.2f} stick {best[1]:+.2f}", math.nan)
        return self._limit_all(ub, us, snap, "")

    def _limit_all(self, ub: float, us: float, snap: Any, prefix: str
                   ) -> tuple[Mode, tuple[float, float], float, str, float]:
        """The utilisation rule, then the margin rule on what it lets through."""
        stopped = self._raises_utilisation(ub, us, snap)
        if not any(stopped):
            return self._limit(ub, us, snap, prefix)
        names = " and ".join(n for n, st in zip(("boom", "stick"), stopped, strict=True)
                             if st)
        u = self._utilisation
        note = (f"load utilisation {u:.2f} >= {self.config.utilisation_caution:.2f}: {names} "
                f"stopped (raises it); ")
        fb, fs = (0.0 if stopped[0] else ub), (0.0 if stopped[1] else us)
        _, cmd, _, reason, level = self._limit(fb, fs, snap, prefix + note)
        return Mode.LIMIT, cmd, 0.0, reason, level

    def _raises_utilisation(self, ub: float, us: float, snap: Any) -> tuple[bool, bool]:
        """Per circuit: it moves and its motion raises the load utilisation (module docstring).

        Only at or above ``utilisation_caution``; (False, False) without a utilisation or a
        ``utilisation_of``.
        """
        u, f = self._utilisation, self.utilisation_of
        if u is None or f is None or u < self.config.utilisation_caution:
            return False, False
        q4, q5, m = snap.boom_angle, snap.stick_angle, snap.payload_mass
        h = UTILISATION_STEP
        out = []
        for i, cmd in enumerate((ub, us)):
            if cmd == 0.0:
                out.append(False)
                continue
            d = math.copysign(h, cmd)
            try:
                here = f(m, q4, q5)
                there = f(m, q4 + d, q5) if i == 0 else f(m, q4, q5 + d)
            except ValueError:   # no rated load there: not known to reduce it, stopped
                out.append(True)
                continue
            out.append(not there < here)
        return out[0], out[1]

    def _choose_recovery(self, snap: Any, tilt: float) -> tuple[float, float]:
        """The least-cost recovery for the edge ``tilt`` leans over, kept with its peak.

        The |peak tilt| it predicts is what :meth:`_advise` re-plans against.
        """
        cands = RECOVERY_FRONT if tilt > 0.0 else RECOVERY_REAR
        costs = {c: self._recovery_cost(snap, c) for c in cands}
        best = min(cands, key=costs.__getitem__)
        self._recovery = best
        self._recovery_peak = costs[best] % 1e3
        return best

    def _recovery_cost(self, snap: Any, cmd: tuple[float, float]) -> float:
        """Predicted |peak tilt| (rad), + 1e3 for an overturn or a prediction that froze.

        A prediction freezes (``simulated`` < ``horizon``) when both edges lift (the base
        thrown off the ground, where the model stops): measured on paper case 2, the full
        boom-down-and-stick-in recovery from a 0.1 deg onset had the least peak tilt and
        left the machine frozen in both-lift.
        """
        p = self.predictor.predict(snap, commands=cmd, horizon=self.config.horizon)
        frozen = p.simulated < p.horizon - 1e-9
        return (1e3 if p.overturn or frozen else 0.0) + abs(p.peak_tilt)

    def _predict_level(self, snap: Any, cmd: tuple[float, float]) -> float:
        p = self.predictor.predict(snap, commands=cmd, horizon=self.config.horizon)
        return _level(p, self.config)

    def _limit(self, ub: float, us: float, snap: Any, prefix: str
               ) -> tuple[Mode, tuple[float, float], float, str, float]:
        m_op = self._predict_level(snap, (ub, us))
        if m_op >= 1.0:
            return Mode.PASS, (ub, us), 1.0, prefix + "clear", m_op
        # which motions raise the margin: each circuit alone against neutral
        m0 = self._predict_level(snap, (0.0, 0.0))
        helps = [u == 0.0 or self._predict_level(snap, (u, 0.0) if i == 0 else (0.0, u)) > m0
                 for i, u in enumerate((ub, us))]
        if all(helps):
            return (Mode.PASS, (ub, us), 1.0,
                    prefix + "near the limit, every motion raises the margin", m_op)
        s_lin = max(0.0, min(1.0, m_op))
        best: tuple[float, tuple[float, float], float] | None = None
        for s in (s_lin, 0.5 * s_lin, 0.0):
            cmd = (ub if helps[0] else ub * s, us if helps[1] else us * s)
            m = self._predict_level(snap, cmd)
            if m >= 0.0:
                best = (s, cmd, m)
                break
            if best is None or m > best[2]:
                best = (s, cmd, m)
        assert best is not None
        s, cmd, m = best
        limited = [n for n, h in (("boom", helps[0]), ("stick", helps[1])) if not h]
        return (Mode.LIMIT, cmd, s,
                prefix + f"near the limit (predicted level {m_op:.2f}, 1 = slow-down "
                f"margin): {' and '.join(limited)} scaled by {s:.2f}", m)
