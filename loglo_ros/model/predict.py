"""Look-ahead: what the machine does over the next seconds if the valve commands are held.

The prediction API of the look-ahead monitor (issue 11), built on the
:class:`~loglo_ros.model.hybrid.simulator.Simulator`:

- :func:`snapshot` copies the state of a running simulator (time, phase, the whole continuous
  state with the chamber pressures and spool positions, payload, commands) without touching
  it;
- :func:`snapshot_from_measurements` builds the same from what a machine measures (joint
  states, base tilt, and chamber pressures where it has pressure sensors; without them the
  chambers are taken at the pressures that hold the present load, the simulator's
  holding pressures, and the spools at the commanded position);
- :class:`Predictor` holds one simulator (its compiled model and work arrays) and restarts it
  at each snapshot: :meth:`Predictor.predict` integrates the hybrid model forward with the
  commands held over ``horizon`` seconds and returns a :class:`Prediction`: time to tip onset
  per edge, peak tilt, overturn, the least margins, the events.

Times are absolute simulation times in the snapshot and seconds after ``snap.t`` in the
prediction; SI units and radians; ``base_tilt`` > 0 tips forward over the front edge.
Nothing here returns NaN: a snapshot or an argument that is not finite or out of range is a
``ValueError`` naming the field.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from ..errors import IntegrationError, ModelValidityError
from .hybrid.records import HybridEvent
from .hybrid.simulator import Simulator
from .modes import Phase
from .params import Machine

__all__ = ["Prediction", "Predictor", "Snapshot", "snapshot", "snapshot_from_measurements",
           "tip_times"]

#: Largest |base_tilt| (rad) a snapshot may hold: past it the base has gone over.
MAX_TILT = 0.5 * math.pi
#: Lowest gauge pressure (Pa) a chamber may hold: vacuum.
MIN_PRESSURE = -101_325.0
#: Longest prediction horizon (s): far beyond any look-ahead, short enough that a mistaken
#: parameter cannot stall the caller for minutes.
MAX_HORIZON = 60.0


@dataclass(frozen=True)
class Snapshot:
    """The machine at time ``t``: everything a prediction starts from.

    Angles rad, rates rad/s, pressures Pa (gauge), spool positions in [-1, 1], payload kg,
    commands in [-1, 1], ``slope`` rad (the ground the machine stands on; a
    :class:`Predictor` predicts only for its own slope). ``phase`` is the hybrid mode at ``t``.
    """

    t: float
    phase: Phase
    slope: float
    base_tilt: float
    boom_angle: float
    stick_angle: float
    base_tilt_rate: float
    boom_rate: float
    stick_rate: float
    boom_p_in: float
    boom_p_out: float
    boom_spool: float
    stick_p_in: float
    stick_p_out: float
    stick_spool: float
    payload_mass: float
    boom_command: float
    stick_command: float

    def __post_init__(self) -> None:
        _check_snapshot(self)

    def vector(self) -> np.ndarray:
        """The continuous state in the :mod:`~loglo_ros.model.modes` layout (12 entries)."""
        return np.array([self.base_tilt, self.boom_angle, self.stick_angle,
                         self.base_tilt_rate, self.boom_rate, self.stick_rate,
                         self.boom_p_in, self.boom_p_out, self.boom_spool,
                         self.stick_p_in, self.stick_p_out, self.stick_spool])


@dataclass(frozen=True)
class Prediction:
    """What the held commands lead to within ``horizon`` seconds of the snapshot.

    ``time_to_tip``: s after ``snap.t`` of the first tip onset (phase 1 -> tipping), the
    least over the edges; ``math.inf`` if none within the horizon, 0.0 if the snapshot is
    already tipping (or tips at once). ``edge``: ``"front"``, ``"rear"`` or ``"none"``
    (both edges lifting at once counts as a tip over both: then the edge with the least
    margin).
    ``time_to_tip_front`` / ``time_to_tip_rear``: the same per edge (s or inf).
    ``peak_tilt``: rad, signed as base_tilt, the largest |tilt| reached. ``overturn``: the
    base goes over within the horizon. ``min_front_margin`` / ``min_rear_margin``: N m, the
    least M_f and -M_r over the horizon (> 0 stable, as the monitor publishes margins).
    ``events``: the hybrid events of the predicted run (absolute times). ``horizon``: s, as
    asked; ``simulated``: s actually integrated (less once the answer cannot change: an
    overturn, both edges lifting).
    """

    time_to_tip: float
    edge: str
    time_to_tip_front: float
    time_to_tip_rear: float
    peak_tilt: float
    overturn: bool
    min_front_margin: float
    min_rear_margin: float
    events: tuple[HybridEvent, ...]
    horizon: float
    simulated: float


# -- validation ---------------------------------------------------------------------------
def _finite(name: str, value: Any) -> float:
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{name}: must be a number, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {v!r}")
    return v


def _command(name: str, value: Any) -> float:
    v = _finite(name, value)
    if not -1.0 <= v <= 1.0:
        raise ValueError(f"{name}: a spool command must be in [-1, 1], got {v!r}")
    return v


def _check_snapshot(s: Snapshot) -> None:
    if not isinstance(s.phase, Phase):
        raise ValueError(f"phase: must be a Phase, got {s.phase!r}")
    for f in fields(s):
        if f.name == "phase":
            continue
        v = _finite(f.name, getattr(s, f.name))
        object.__setattr__(s, f.name, v)
    if abs(s.base_tilt) >= MAX_TILT:
        raise ValueError(f"base_tilt: must be within +-pi/2 rad, got {s.base_tilt!r}")
    if abs(s.slope) >= MAX_TILT:
        raise ValueError(f"slope: must be within +-pi/2 rad, got {s.slope!r}")
    for name in ("boom_p_in", "boom_p_out", "stick_p_in", "stick_p_out"):
        if getattr(s, name) < MIN_PRESSURE:
            raise ValueError(f"{name}: a gauge pressure must be >= {MIN_PRESSURE} Pa, got "
                             f"{getattr(s, name)!r}")
    for name in ("boom_spool", "stick_spool", "boom_command", "stick_command"):
        _command(name, getattr(s, name))
    if s.payload_mass < 0.0:
        raise ValueError(f"payload_mass: must be >= 0 kg, got {s.payload_mass!r}")


# -- snapshots ----------------------------------------------------------------------------
def snapshot(sim: Simulator) -> Snapshot:
    """A copy of ``sim``'s state at its current time (``sim`` is not disturbed).

    Needs the hydraulic model (``hydraulics=True``): the prediction is driven by the valve
    commands.
    """
    if not sim.hydraulics:
        raise ValueError("sim: a prediction needs the hydraulic model (hydraulics=True)")
    t, phase, y, m_p, (ub, us) = sim.state_vector()
    x = [float(v) for v in y]
    return Snapshot(t=t, phase=phase, slope=sim.slope, base_tilt=x[0], boom_angle=x[1],
                    stick_angle=x[2], base_tilt_rate=x[3], boom_rate=x[4], stick_rate=x[5],
                    boom_p_in=x[6], boom_p_out=x[7], boom_spool=x[8], stick_p_in=x[9],
                    stick_p_out=x[10], stick_spool=x[11], payload_mass=m_p, boom_command=ub,
                    stick_command=us)


_HOLDERS: dict[tuple[int, float], tuple[Any, Simulator]] = {}


def _holder(machine: Machine, slope: float) -> Simulator:
    """A simulator of ``machine`` on ``slope`` to ask for holding pressures (kept, reused)."""
    key = (id(machine), slope)
    hit = _HOLDERS.get(key)
    if hit is not None and hit[0] is machine:
        return hit[1]
    if len(_HOLDERS) > 8:
        _HOLDERS.clear()
    lo, hi = machine.limits.boom_angle
    lo5, hi5 = machine.limits.stick_angle
    sim = Simulator(machine, slope=slope, boom_angle=0.5 * (lo + hi),
                    stick_angle=0.5 * (lo5 + hi5), payload_mass=0.0)
    _HOLDERS[key] = (machine, sim)
    return sim


def snapshot_from_measurements(machine: Machine, slope: float = 0.0, *, boom_angle: float,
                               stick_angle: float, boom_rate: float = 0.0,
                               stick_rate: float = 0.0, base_tilt: float = 0.0,
                               base_tilt_rate: float = 0.0, payload_mass: float = 0.0,
                               boom_command: float = 0.0, stick_command: float = 0.0,
                               pressures: Sequence[float] | None = None,
                               t: float = 0.0, holding: str = "moving") -> Snapshot:
    """The state estimate from measurements: joint states, base tilt, pressures if any.

    ``pressures``: ``(boom_p_in, boom_p_out, stick_p_in, stick_p_out)`` in Pa (gauge), or
    None: then the chambers are taken at the pressures holding the present load
    (:meth:`Simulator.holding_pressures`): with ``holding="moving"`` (the default) the load
    moving at the measured joint rates without acceleration (gravity, the velocity terms
    and the cylinder friction), with ``holding="rest"`` the load at rest. What either loses
    against measured pressures is measured in ``benchmarks/bench_predict.py`` (docs/model.md,
    "Prediction"): at rest, the arm starts the prediction with a jolt wherever the measured
    motion needs other pressures than the static load, and the jolt tips the base in the
    prediction. The spools are taken at the commanded positions. The phase is the one the
    tilt says: tipping over the edge the tilt leans to when |tilt| > REST_TILT, or when the
    tilt rate moves it further off the ground, else stable (and the tilt and its rate are then
    taken as 0).
    """
    if machine.hydraulics is None:
        raise ValueError("machine: a prediction needs a machine with a hydraulics section")
    slope = _finite("slope", slope)
    q4 = _finite("boom_angle", boom_angle)
    q5 = _finite("stick_angle", stick_angle)
    tilt = _finite("base_tilt", base_tilt)
    w = _finite("base_tilt_rate", base_tilt_rate)
    m_p = _finite("payload_mass", payload_mass)
    ub = _command("boom_command", boom_command)
    us = _command("stick_command", stick_command)
    if abs(slope) >= MAX_TILT:
        raise ValueError(f"slope: must be within +-pi/2 rad, got {slope!r}")
    if m_p < 0.0:
        raise ValueError(f"payload_mass: must be >= 0 kg, got {m_p!r}")
    if holding not in ("moving", "rest"):
        raise ValueError(f"holding: must be 'moving' or 'rest', got {holding!r}")
    p: tuple[float, ...]
    if pressures is None:
        try:
            rates = ((0.0, 0.0) if holding == "rest" else
                     (_finite("boom_rate", boom_rate), _finite("stick_rate", stick_rate)))
            p = _holder(machine, slope).holding_pressures(q4, q5, m_p, *rates)
        except ModelValidityError as exc:
            raise ValueError(f"boom_angle, stick_angle, payload_mass: no chamber pressures "
                             f"hold this pose ({exc})") from exc
    else:
        if len(pressures) != 4:
            raise ValueError("pressures: must be (boom_p_in, boom_p_out, stick_p_in, "
                             f"stick_p_out) in Pa, got {len(pressures)} values")
        names = ("pressures.boom_p_in", "pressures.boom_p_out", "pressures.stick_p_in",
                 "pressures.stick_p_out")
        p = tuple(_finite(n, v) for n, v in zip(names, pressures, strict=True))
    phase = _phase_of_tilt(tilt, w)
    if phase is Phase.STABLE:
        tilt = w = 0.0
    return Snapshot(t=_finite("t", t), phase=phase, slope=slope, base_tilt=tilt,
                    boom_angle=q4, stick_angle=q5, base_tilt_rate=w,
                    boom_rate=_finite("boom_rate", boom_rate),
                    stick_rate=_finite("stick_rate", stick_rate), boom_p_in=p[0],
                    boom_p_out=p[1], boom_spool=ub, stick_p_in=p[2], stick_p_out=p[3],
                    stick_spool=us, payload_mass=m_p, boom_command=ub, stick_command=us)


#: |tilt| (rad) below which a measured base counts as resting on both edges
REST_TILT = 1e-4


def _phase_of_tilt(tilt: float, w: float) -> Phase:
    if tilt > REST_TILT or (tilt > 0.0 and w > 0.0):
        return Phase.TIP_FRONT
    if tilt < -REST_TILT or (tilt < 0.0 and w < 0.0):
        return Phase.TIP_REAR
    return Phase.STABLE


# -- the predictor ------------------------------------------------------------------------
def tip_times(events: Sequence[HybridEvent], t0: float, phase0: Phase, tilt0: float = 0.0
              ) -> tuple[float, float]:
    """Time (s after ``t0``) to the first tip onset over the front and over the rear edge.

    ``events``: a run's events from ``t0`` on; ``phase0``, ``tilt0``: the phase and the base
    tilt (rad) at ``t0`` (tipping already, or overturned over the edge the tilt leans to: 0
    for that edge). A tip onset is a phase-1 event whose phase after is TIP_FRONT or
    TIP_REAR; both edges lifting at once (``both_lift`` out of phase 1, or a snapshot in
    BOTH_LIFT) counts for both edges. ``math.inf`` where there is none.
    """
    front = rear = math.inf
    over = phase0 is Phase.OVERTURNED
    if phase0 in (Phase.TIP_FRONT, Phase.BOTH_LIFT) or (over and tilt0 >= 0.0):
        front = 0.0
    if phase0 in (Phase.TIP_REAR, Phase.BOTH_LIFT) or (over and tilt0 < 0.0):
        rear = 0.0
    for e in events:
        if e.phase_before is not Phase.STABLE:
            continue
        dt = max(0.0, e.t - t0)
        if e.phase_after in (Phase.TIP_FRONT, Phase.BOTH_LIFT):
            front = min(front, dt)
        if e.phase_after in (Phase.TIP_REAR, Phase.BOTH_LIFT):
            rear = min(rear, dt)
    return front, rear


#: phases in which the model holds the base still (nothing can change in them)
_FROZEN = (Phase.OVERTURNED, Phase.BOTH_LIFT)


class Predictor:
    """Predictions for ``machine`` on ``slope`` (rad); cheap to call repeatedly.

    Holds one :class:`Simulator` (the plant, the compiled model, the solver's work arrays),
    restarted at each snapshot with :meth:`Simulator.restart_at`. Not thread-safe: one
    predictor per thread. ``sample_dt`` (s): the margins and the tilt are read from the
    dense output every ``sample_dt`` (and at every event) for the minima and the peak.
    """

    def __init__(self, machine: Machine, slope: float = 0.0, *, sample_dt: float = 0.05,
                 tolerances: Any = None) -> None:
        if machine.hydraulics is None:
            raise ValueError("machine: a prediction needs a machine with a hydraulics section")
        self.machine = machine
        self.slope = _finite("slope", slope)
        self.sample_dt = _finite("sample_dt", sample_dt)
        if self.sample_dt <= 0.0:
            raise ValueError(f"sample_dt: must be > 0 s, got {self.sample_dt!r}")
        lo, hi = machine.limits.boom_angle
        lo5, hi5 = machine.limits.stick_angle
        self._sim = Simulator(machine, slope=self.slope, boom_angle=0.5 * (lo + hi),
                              stick_angle=0.5 * (lo5 + hi5), payload_mass=0.0,
                              tolerances=tolerances)

    def predict(self, snap: Snapshot, commands: tuple[float, float] | None = None,
                horizon: float = 2.0) -> Prediction:
        """Integrate from ``snap`` with ``commands`` (boom, stick) held for ``horizon`` s.

        ``commands`` None holds the snapshot's commands. Raises ValueError on a bad snapshot,
        command or horizon (> 0 and <= MAX_HORIZON s);
        :class:`~loglo_ros.errors.IntegrationError` if the integrator fails (never a
        NaN in the answer).
        """
        if not isinstance(snap, Snapshot):
            raise ValueError(f"snap: must be a Snapshot, got {type(snap).__name__}")
        if snap.slope != self.slope:
            raise ValueError(f"snap.slope: {snap.slope!r} rad, but this predictor is for slope "
                             f"{self.slope!r} rad")
        if commands is None:
            commands = (snap.boom_command, snap.stick_command)
        try:
            if len(commands) != 2:
                raise TypeError
        except TypeError:
            raise ValueError(f"commands: must be (boom, stick), got {commands!r}") from None
        ub = _command("commands[0] (boom)", commands[0])
        us = _command("commands[1] (stick)", commands[1])
        h = _finite("horizon", horizon)
        if h <= 0.0:
            raise ValueError(f"horizon: must be > 0 s, got {h!r}")
        if h > MAX_HORIZON:
            raise ValueError(f"horizon: must be <= {MAX_HORIZON:g} s, got {h!r}")
        sim = self._sim
        # the model is autonomous with the commands held: integrate from t = 0 (full
        # resolution of the time steps whatever the clock reads, e.g. an epoch time) and
        # put the events back on the snapshot's clock
        sim.restart_at(0.0, snap.vector(), snap.phase, payload_mass=snap.payload_mass,
                       commands=(ub, us))
        sim.run_ahead_to(h)   # nothing changes the inputs from outside: batch the steps
        n = max(1, math.ceil(h / self.sample_dt - 1e-9))
        s = sim.state
        peak = s.base_tilt
        min_f, min_r = s.moment_front, -s.moment_rear
        t_sim = h
        if s.phase in _FROZEN:   # overturned or both edges lifted: nothing moves any more
            n, t_sim = 0, 0.0
        for k in range(1, n + 1):
            tk = min(k * self.sample_dt, h)
            s = sim.advance_to(tk)
            for e in s.events:
                if abs(e.base_tilt) > abs(peak):
                    peak = e.base_tilt
            if abs(s.base_tilt) > abs(peak):
                peak = s.base_tilt
            if s.phase in _FROZEN:
                t_sim = tk   # frozen from here on: nothing can change
                break
            min_f = min(min_f, s.moment_front)
            min_r = min(min_r, -s.moment_rear)
        run = [e for e in sim.events if e.t <= h]
        ttf, ttr = tip_times(run, 0.0, snap.phase, snap.base_tilt)
        # a tip onset is M_f (M_r) crossing zero: the margin has reached 0 there, even when
        # the tip is over between two samples
        if ttf < math.inf:
            min_f = min(min_f, 0.0)
        if ttr < math.inf:
            min_r = min(min_r, 0.0)
        ttt = min(ttf, ttr)
        if ttt == math.inf:
            edge = "none"
        elif ttf != ttr:
            edge = "front" if ttf < ttr else "rear"
        else:   # both edges at once (both lift): the edge with the least margin
            edge = "front" if min_f <= min_r else "rear"
        if not all(math.isfinite(v) for v in (peak, min_f, min_r)):
            raise IntegrationError(f"the prediction from t = {snap.t!r} s is not finite "
                                   f"(peak tilt {peak!r}, margins {min_f!r}, {min_r!r})")
        events = tuple(replace(e, t=e.t + snap.t) for e in run)
        return Prediction(time_to_tip=ttt, edge=edge, time_to_tip_front=ttf,
                          time_to_tip_rear=ttr, peak_tilt=float(peak),
                          overturn=snap.phase is Phase.OVERTURNED
                          or any(e.kind == "overturn" for e in run),
                          min_front_margin=float(min_f), min_rear_margin=float(min_r),
                          events=events, horizon=h, simulated=t_sim)
