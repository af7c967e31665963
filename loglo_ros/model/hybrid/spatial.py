"""The 3D phase machine: the swing, and tip-over about any edge of the footprint (issue 20).

:class:`SpatialSimulator` runs the machine of :mod:`..spatial_model` offline, segment by
segment as :class:`~.segments.PhaseMachine` runs the planar one, with the same inputs
(:class:`~.timeline.InputTimeline`: command schedules, timed payloads, state triggers) plus the
swing's command schedule, and the phases the paper's generalise to:

- at rest on the footprint; entering it, the four edge moments decide (the generalised
  eq. (19)): one negative, the base tips over that edge; two adjacent ones negative, over
  their corner (:data:`CORNER`); two opposite ones, both sides lift (``both_lift``);
- turning on one edge, the paper's phase 2 about that edge line, until the far side lands (the
  plastic impact of :func:`~..impact.footprint_impact`, then rest or rocking onto the edge
  that landed), the base overturns, the ground's reaction at the edge vanishes
  (``both_lift``) or its line contact shrinks to a corner (:data:`CORNER`);
- the swing brake: it holds the swing once the spool is closed and the swing has stopped, and
  lets go when the spool opens; a brake that would have to hold more than its capacity ends
  the run (:data:`BRAKE_SLIP`).

Tipping toward a corner (rotation about a point) and a slipping brake are outside this model:
the run ends there with a named event and holds its last state, as the planar model holds an
overturned machine. It never goes on with a law that does not hold.

Integration: scipy's LSODA step by step, the guards of :func:`..spatial_model.guards3` and the
armed triggers evaluated at each step's end and their crossings located with ``brentq`` on the
step's dense output (:func:`.guards.earliest_crossing`), the planar scipy path's way.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import ConfigError
from ..footprint import FOOTPRINT_EDGES
from ..hydraulics import steady_state_pressures
from ..impact import footprint_impact
from ..jit import python_entry
from ..kernels import schedule_poly
from ..modes import GuardKind, Inputs
from ..params import Machine
from ..scenario import Scenario, Schedule, Trigger
from ..spatial import NO_HINGE, chain_terms, opposite_edge
from ..spatial_model import (
    BOOM,
    BOOM_PI,
    BOOM_PO,
    BRAKE_HOLDS,
    BRAKE_SPOOL_CLOSES,
    BRAKE_STOPS,
    HINGE,
    N_STATE3,
    R_BOOM,
    R_HINGE,
    R_STICK,
    R_SWING,
    STICK,
    STICK_PI,
    STICK_PO,
    SWING,
    SWING_PA,
    SWING_PB,
    SWING_S,
    SpatialModel,
    guards3,
    n_guards3,
    pack_segment3,
    pack_spatial_model,
    rhs3,
    tipping_angle3,
)
from .guards import Guard, earliest_crossing, just_past
from .integrators import Tolerances
from .timeline import InputTimeline

__all__ = ["BRAKE_SLIP", "CORNER", "SpatialEvent", "SpatialSimulator", "SpatialTrajectory",
           "spatial_simulator"]

#: the event kinds of the 3D model beyond the planar ones
CORNER = "corner"
BRAKE_SLIP = "swing_brake_slip"
SWING_BRAKED = "swing_braked"
SWING_RELEASED = "swing_released"
#: the kinds after which nothing is integrated: the machine holds its last state
TERMINAL = ("overturn", "both_lift", CORNER, BRAKE_SLIP)

_rhs = python_entry(rhs3)
_guards = python_entry(guards3)
_tipping = python_entry(tipping_angle3)


@dataclass(frozen=True)
class SpatialEvent:
    """One event of a 3D run.

    t: s; kind: ``tip_onset``, ``impact``, ``overturn``, ``both_lift``, ``trigger``,
    ``payload`` (the planar kinds) or :data:`CORNER`, :data:`BRAKE_SLIP`,
    :data:`SWING_BRAKED`, :data:`SWING_RELEASED`; edge: the edge it concerns (its name) or
    None; mode_before, mode_after: ``"rest"`` or ``"on <edge>"``; lift: the base's lift over
    its edge at the event (rad, >= 0); detail: what happened, in words.
    """

    t: float
    kind: str
    edge: str | None
    mode_before: str
    mode_after: str
    lift: float
    detail: str = ""


@dataclass
class SpatialTrajectory:
    """A 3D run sampled: times (s), the state rows (n, 17), the mode per sample, the events.

    The mode: the edge index the base turns on, or -1 at rest; the swing braked or not; the
    payload (kg) in force.
    """

    t: np.ndarray
    y: np.ndarray
    edge: list[int]
    locked: list[bool]
    payload: list[float]
    events: list[SpatialEvent] = field(default_factory=list)

    @property
    def pitch(self) -> np.ndarray:
        """The base's tilt over the front (> 0) or rear (< 0) edge, rad (the planar tilt)."""
        out = np.zeros(len(self.t))
        for i, e in enumerate(self.edge):
            if e == 0:
                out[i] = -self.y[i, HINGE]
            elif e == 1:
                out[i] = self.y[i, HINGE]
        return out

    @property
    def roll(self) -> np.ndarray:
        """The base's tilt over the left (> 0) or right (< 0) edge, rad."""
        out = np.zeros(len(self.t))
        for i, e in enumerate(self.edge):
            if e == 2:
                out[i] = -self.y[i, HINGE]
            elif e == 3:
                out[i] = self.y[i, HINGE]
        return out


def _mode(edge: int) -> str:
    return "rest" if edge == NO_HINGE else f"on {FOOTPRINT_EDGES[edge]}"


@dataclass
class _Piece:
    t0: float
    t1: float
    edge: int
    locked: bool
    payload: float
    sol: Callable[[float], np.ndarray] | None
    y0: np.ndarray

    def y(self, t: float) -> np.ndarray:
        if self.sol is None:
            return self.y0
        return np.asarray(self.sol(min(max(t, self.t0), self.t1)))


class SpatialSimulator:
    """The 3D hybrid model, run offline from an initial pose at rest on the footprint.

    machine: with hydraulics, footprint and swing sections; slope, cross_slope: rad
    (:func:`~..footprint.carriage_gravity`); swing, boom_angle, stick_angle: the initial pose
    (rad), the swing braked, the chamber pressures holding the arm at neutral spools (the
    planar simulator's start); payload_mass: kg; tolerances: as the planar simulator's (its
    ``rtol``, absolute tolerances, ``max_step``, event tolerances).
    """

    def __init__(self, machine: Machine, *, slope: float = 0.0, cross_slope: float = 0.0,
                 swing: float = 0.0, boom_angle: float, stick_angle: float,
                 payload_mass: float = 0.0, tolerances: Tolerances | None = None) -> None:
        if machine.hydraulics is None or machine.swing is None:
            raise ConfigError("the 3D model needs the machine file's hydraulics, footprint "
                              "and swing sections", file=machine.source, key="swing")
        self.machine = machine
        self.slope, self.cross_slope = float(slope), float(cross_slope)
        self.tol = tolerances or Tolerances()
        self._records: dict[float, SpatialModel] = {}
        self._theta: dict[tuple[int, float, float], float] = {}
        inp = Inputs(Schedule.constant(0.0), Schedule.constant(0.0), None, None,
                     float(payload_mass))
        self.timeline = InputTimeline(inp, 0.0)
        self.swing_command = Schedule.constant(0.0)
        y = np.zeros(N_STATE3)
        y[SWING], y[BOOM], y[STICK] = float(swing), float(boom_angle), float(stick_angle)
        hyd = machine.hydraulics
        _, h = chain_terms(self.model(payload_mass).chain, NO_HINGE,
                           np.array([y[SWING], y[BOOM], y[STICK]]), np.zeros(3))
        pb = steady_state_pressures(hyd.boom, hyd, y[BOOM], float(h[1]))
        ps = steady_state_pressures(hyd.stick, hyd, y[STICK], float(h[2]))
        y[BOOM_PI], y[BOOM_PO] = pb
        y[STICK_PI], y[STICK_PO] = ps
        y[SWING_PA] = y[SWING_PB] = hyd.P_tank
        self.y0 = y
        self.events: list[SpatialEvent] = []
        self.pieces: list[_Piece] = []

    # -- inputs ---------------------------------------------------------------------------
    def set_command_schedule(self, circuit: str, schedule: Schedule) -> None:
        """``circuit`` ("boom", "stick" or "swing") driven by ``schedule`` (absolute s)."""
        if circuit == "swing":
            self.swing_command = schedule
            self.timeline.add_breaks(schedule.breakpoints())
            return
        self.timeline.inputs = self.timeline.command_schedule(self.timeline.inputs, circuit,
                                                              schedule)

    def add_payload_event(self, t: float, mass: float) -> None:
        """The payload set to ``mass`` (kg) at ``t`` (s)."""
        self.timeline.add_payload_event(t, mass)

    def add_trigger(self, trigger: Trigger) -> None:
        """Arm a once-only state trigger (its commands: boom, stick and swing).

        A trigger on an edge moment is a ConfigError: the 3D model's triggers read none yet.
        """
        if trigger.signals() & {"moment_front", "moment_rear"}:
            raise ConfigError(f"trigger {trigger.name!r}: the 3D model's triggers read no edge "
                              "moment yet", key="triggers")
        self.timeline.add_trigger(trigger)

    # -- the run --------------------------------------------------------------------------
    def run(self, t_end: float) -> None:
        """Integrate from the start to ``t_end`` (s): the pieces and events of the run."""
        t, y, edge, locked = 0.0, self.y0.copy(), NO_HINGE, True
        edge, y, stop = self._enter(t, y, edge)
        while t < t_end:
            if stop:
                self.pieces.append(_Piece(t, t_end, edge, locked, self.timeline.inputs.payload_mass,
                                          None, y.copy()))
                return
            t, y, edge, locked, stop = self._segment(t, y, edge, locked, t_end)

    def sample(self, times: np.ndarray) -> SpatialTrajectory:
        """The run at ``times`` (s): states and modes (the last piece holding each time)."""
        ys = np.empty((len(times), N_STATE3))
        edges = []
        locked = []
        payload = []
        j = 0
        for i, t in enumerate(times):
            while j + 1 < len(self.pieces) and self.pieces[j + 1].t0 <= t:
                j += 1
            p = self.pieces[j]
            ys[i] = p.y(float(t))
            edges.append(p.edge)
            locked.append(p.locked)
            payload.append(p.payload)
        return SpatialTrajectory(np.asarray(times, dtype=float), ys, edges, locked, payload,
                                 list(self.events))

    # -- pieces of the machine ------------------------------------------------------------
    def model(self, m_p: float) -> SpatialModel:
        """The :class:`~..spatial_model.SpatialModel` for payload ``m_p`` (kg), cached."""
        rec = self._records.get(m_p)
        if rec is None:
            rec = self._records[m_p] = pack_spatial_model(self.machine, m_p, self.slope,
                                                          self.cross_slope)
        return rec

    def _grid_theta(self, edge: int, psi: float, m_p: float) -> float:
        """The largest lift over ``edge`` any arm pose of the 9 x 9 grid can recover, at psi.

        The planar overturn's pose-independent part (:meth:`.plant.ModelPlant.grid_tipping_angle`
        over the same grid), at the swing angle of the segment's start.
        """
        key = (edge, round(psi, 9), m_p)
        hit = self._theta.get(key)
        if hit is None:
            lim = self.machine.limits
            rec = self.model(m_p).chain
            b0, b1 = lim.boom_angle
            s0, s1 = lim.stick_angle
            hit = max(_tipping(rec, edge, psi, b0 + (b1 - b0) * i / 8, s0 + (s1 - s0) * j / 8)
                      for i in range(9) for j in range(9))
            self._theta[key] = hit
        return hit

    def _segment_array(self, t: float, y: np.ndarray, edge: int, locked: bool) -> np.ndarray:
        inp = self.timeline.inputs
        m = self.model(inp.payload_mass)
        boom = schedule_poly(inp.boom_command, t, t_ref=t)[1]   # type: ignore[arg-type]
        stick = schedule_poly(inp.stick_command, t, t_ref=t)[1]  # type: ignore[arg-type]
        swing = schedule_poly(self.swing_command, t, t_ref=t)[1]
        if locked:
            code, sign = BRAKE_HOLDS, 0.0
        elif abs(y[SWING_S]) <= m.overlap:
            code, sign = BRAKE_STOPS, math.copysign(1.0, y[R_SWING])
        else:
            code, sign = BRAKE_SPOOL_CLOSES, 0.0
        theta = self._grid_theta(edge, y[SWING], inp.payload_mass) if edge != NO_HINGE else 0.0
        return pack_segment3(edge, t, boom, stick, swing, locked=locked, brake=code, sign=sign,
                             theta=theta)

    def _guard_values(self, t: float, y: np.ndarray, m: SpatialModel, S: np.ndarray,
                      triggers: list[Trigger]) -> list[float]:
        g = np.empty(n_guards3(S))
        _guards(t, y, m, S, g)
        out = [float(x) for x in g]
        for trig in triggers:
            out.append(self._trigger_margin(trig, t, y, int(S[0])))
        return out

    def _trigger_margin(self, trig: Trigger, t: float, y: np.ndarray, edge: int) -> float:
        sign = -1.0 if edge == 0 else 1.0 if edge == 1 else 0.0
        sig = {"t": t, "base_tilt": sign * y[HINGE], "boom_angle": y[BOOM],
               "stick_angle": y[STICK], "base_tilt_rate": sign * y[R_HINGE],
               "boom_rate": y[R_BOOM], "stick_rate": y[R_STICK]}
        return float(trig.margin(sig))

    def _guards_of(self, S: np.ndarray, m: SpatialModel, triggers: list[Trigger]
                   ) -> list[Guard]:
        edge = int(S[0])
        n = n_guards3(S)

        def value(i: int) -> Callable[[float, np.ndarray], float]:
            def fn(t: float, y: np.ndarray) -> float:
                g = np.empty(n)
                _guards(t, np.ascontiguousarray(y), m, S, g)
                return float(g[i])
            return fn

        specs: list[tuple[str, int, GuardKind]]
        if edge == NO_HINGE:
            specs = [(f"tip_{e}", -1, GuardKind.TIP) for e in FOOTPRINT_EDGES]
        else:
            specs = [("touchdown", +1, GuardKind.TOUCHDOWN), ("overturn", +1, GuardKind.OVERTURN),
                     ("pivot_lift", -1, GuardKind.LIFT), ("corner", -1, GuardKind.LIFT)]
        code = int(S[21])
        if code == BRAKE_SPOOL_CLOSES:
            specs.append(("swing_spool_closes", +1, GuardKind.TRIGGER))
        elif code == BRAKE_STOPS:
            specs.append(("swing_stops", -1, GuardKind.TRIGGER))
        elif code == BRAKE_HOLDS:
            specs += [("swing_spool_opens", +1, GuardKind.TRIGGER),
                      ("swing_brake_slips", +1, GuardKind.TRIGGER)]
        gs = [Guard(name, value(i), d, kind) for i, (name, d, kind) in enumerate(specs)]
        for trig in triggers:
            gs.append(Guard(f"trigger:{trig.name}", self._margin_of(trig, edge), +1,
                            GuardKind.TRIGGER, trig))
        return gs

    def _margin_of(self, trig: Trigger, edge: int) -> Callable[[float, np.ndarray], float]:
        def fn(t: float, y: np.ndarray) -> float:
            return self._trigger_margin(trig, t, y, edge)
        return fn

    def _record(self, t: float, kind: str, edge: int | None, before: int, after: int,
                y: np.ndarray, detail: str = "") -> None:
        lift = -float(y[HINGE]) if before != NO_HINGE else 0.0
        self.events.append(SpatialEvent(float(t), kind,
                                        None if edge is None else FOOTPRINT_EDGES[edge],
                                        _mode(before), _mode(after), lift, detail))

    def _rest_moments(self, t: float, y: np.ndarray, locked: bool) -> np.ndarray:
        m = self.model(self.timeline.inputs.payload_mass)
        S = self._segment_array(t, y, NO_HINGE, locked)
        g = np.empty(n_guards3(S))
        _guards(t, y, m, S, g)
        return g[:4]

    def _enter(self, t: float, y: np.ndarray, edge: int, locked: bool = True
               ) -> tuple[int, np.ndarray, bool]:
        """Entering rest: the generalised (19). Returns (edge, y, the run ends)."""
        if edge != NO_HINGE:
            return edge, y, False
        moments = self._rest_moments(t, y, locked)
        return self._tip(t, y, moments)

    def _tip(self, t: float, y: np.ndarray, moments: np.ndarray
             ) -> tuple[int, np.ndarray, bool]:
        neg = [k for k in range(4) if moments[k] < 0.0]
        if not neg:
            return NO_HINGE, y, False
        detail = ", ".join(f"M_{FOOTPRINT_EDGES[k]}={moments[k]:.6g}" for k in range(4))
        if len(neg) == 1:
            z = y.copy()
            z[HINGE] = 0.0
            z[R_HINGE] = 0.0
            self._record(t, "tip_onset", neg[0], NO_HINGE, neg[0], y, detail)
            return neg[0], z, False
        if len(neg) == 2 and opposite_edge(neg[0]) == neg[1]:
            self._record(t, "both_lift", None, NO_HINGE, NO_HINGE, y, detail)
            return NO_HINGE, y, True
        self._record(t, CORNER, neg[0], NO_HINGE, NO_HINGE, y,
                     f"{detail}: tipping toward a corner of the footprint, outside the model")
        return NO_HINGE, y, True

    def _segment(self, t: float, y: np.ndarray, edge: int, locked: bool, t_end: float
                 ) -> tuple[float, np.ndarray, int, bool, bool]:
        # imported here: scipy.integrate takes a while to import, and the planar compiled
        # path needs none of it
        from scipy.integrate import LSODA

        tl = self.timeline
        if not locked and abs(y[SWING_S]) <= self.model(tl.inputs.payload_mass).overlap \
                and y[R_SWING] == 0.0:
            locked = True
        t_bound = min(tl.segment_end(t), t_end)
        inp = tl.inputs
        m = self.model(inp.payload_mass)
        S = self._segment_array(t, y, edge, locked)
        triggers = tl.armed()
        guards = self._guards_of(S, m, triggers)
        g_old = self._guard_values(t, y, m, S, triggers)
        for i, g in enumerate(guards):             # a trigger that already holds fires now
            if g.kind is GuardKind.TRIGGER and g.trigger is not None and g_old[i] > 0.0:
                return self._fire(g.trigger, t, y, edge, locked)
        dy = np.empty(N_STATE3)

        def f(tt: float, yy: np.ndarray) -> np.ndarray:
            _rhs(tt, np.ascontiguousarray(yy), m, S, dy)
            return dy.copy()

        tol = self.tol
        atol = np.array([tol.atol_angle] * 4 + [tol.atol_rate] * 4
                        + [tol.atol_pressure, tol.atol_pressure, tol.atol_spool] * 3)
        solver = LSODA(f, t, y, t_bound, rtol=tol.rtol, atol=atol, max_step=tol.max_step,
                       first_step=min(tol.restart_step, t_bound - t) if t_bound > t else None)
        while True:
            t_old = solver.t
            if solver.status != "running":
                break
            msg = solver.step()
            if solver.status == "failed":
                raise RuntimeError(f"3D model: integration failed at t = {solver.t:.6g} s: "
                                   f"{msg}")
            t_new = solver.t
            sol = solver.dense_output()
            g_new = self._guard_values(t_new, solver.y, m, S, triggers)
            hit = earliest_crossing(guards, g_old, g_new, t_old, t_new, sol, tol.event_xtol)
            if hit is not None:
                te, i = hit
                self.pieces.append(_Piece(t_old, te, edge, locked, inp.payload_mass, sol,
                                          np.zeros(0)))
                return self._handle(guards[i], i, te, np.asarray(sol(te)), sol, t_new, edge,
                                    locked, S)
            self.pieces.append(_Piece(t_old, t_new, edge, locked, inp.payload_mass, sol,
                                      np.zeros(0)))
            g_old = g_new
        y1 = solver.y.copy()
        return self._at_break(t_bound, y1, edge, locked)

    def _handle(self, g: Guard, i: int, te: float, ye: np.ndarray,
                sol: Callable[[float], np.ndarray], t_step: float, edge: int, locked: bool,
                S: np.ndarray) -> tuple[float, np.ndarray, int, bool, bool]:
        if g.kind is GuardKind.TRIGGER and g.trigger is not None:
            return self._fire(g.trigger, te, ye, edge, locked)
        if g.name in ("swing_spool_closes", "swing_spool_opens", "swing_stops"):
            # the mode changes just past the crossing, where the guard has left zero, so the
            # next segment sees the spool (or the rate) on the far side
            tp, yp = just_past(g, te, sol, t_step, self.tol.past_event)
            self.pieces[-1].t1 = tp
            if g.name == "swing_spool_closes":
                return tp, yp, edge, locked, False
            if g.name == "swing_spool_opens":
                self._record(tp, SWING_RELEASED, None, edge, edge, yp, "the swing spool opened")
                return tp, yp, edge, False, False
            z = yp.copy()
            z[R_SWING] = 0.0
            self._record(tp, SWING_BRAKED, None, edge, edge, yp, "the swing stopped, spool "
                         "closed: the brake holds")
            return tp, z, edge, True, False
        if g.name == "swing_brake_slips":
            self._record(te, BRAKE_SLIP, None, edge, edge, ye, "the swing brake would have "
                         "to hold more than its capacity: outside the model")
            return te, ye, edge, locked, True
        if g.kind is GuardKind.TIP:
            tp, yp = just_past(g, te, sol, t_step, self.tol.past_event)
            self.pieces[-1].t1 = tp
            new, z, stop = self._tip(tp, yp, self._rest_moments(tp, yp, locked))
            return tp, z, new, locked, stop
        name = FOOTPRINT_EDGES[edge]
        if g.kind is GuardKind.OVERTURN:
            self._record(te, "overturn", edge, edge, edge, ye, f"over the {name} edge")
            return te, ye, edge, locked, True
        if g.name == "pivot_lift":
            self._record(te, "both_lift", edge, edge, edge, ye,
                         f"the {name} edge leaves the ground too")
            return te, ye, edge, locked, True
        if g.name == "corner":
            self._record(te, CORNER, edge, edge, edge, ye,
                         f"the line contact on the {name} edge shrinks to a corner: tipping "
                         "toward a corner, outside the model")
            return te, ye, edge, locked, True
        # touchdown: the far side lands
        m_p = self.timeline.inputs.payload_mass
        r = footprint_impact(self.model(m_p).chain, edge, ye[SWING], ye[BOOM], ye[STICK],
                             [ye[R_HINGE], ye[R_SWING], ye[R_BOOM], ye[R_STICK]],
                             swing_locked=locked,
                             rest_rate_tolerance=self.machine.impact.rest_rate_tolerance)
        z = ye.copy()
        z[HINGE] = 0.0
        z[R_HINGE], z[R_SWING], z[R_BOOM], z[R_STICK] = r.qd_after
        after = NO_HINGE if r.pivot is None else r.pivot
        self._record(te, "impact", r.lands, edge, after, ye,
                     f"{FOOTPRINT_EDGES[r.lands]} edge strikes; kinetic energy "
                     f"{r.kinetic_energy_before:.6g} -> {r.kinetic_energy_after:.6g} J")
        new, z, stop = self._enter(te, z, after, locked)
        return te, z, new, locked, stop

    def _at_break(self, t: float, y: np.ndarray, edge: int, locked: bool
                  ) -> tuple[float, np.ndarray, int, bool, bool]:
        tl = self.timeline
        inp = tl.inputs
        for _tp, mass in tl.due_payloads(t):
            if mass != inp.payload_mass:
                self._record(t, "payload", None, edge, edge, y,
                             f"{inp.payload_mass:g} kg -> {mass:g} kg")
                inp = replace(inp, payload_mass=mass)
        tl.inputs = inp
        new, z, stop = self._enter(t, y, edge, locked)
        return t, z, new, locked, stop

    def _fire(self, trig: Trigger, t: float, y: np.ndarray, edge: int, locked: bool
              ) -> tuple[float, np.ndarray, int, bool, bool]:
        tl = self.timeline
        tl.fire(trig, t)
        swing = trig.commands.get("swing")
        if swing is not None:
            self.swing_command = swing.shifted(t)
            tl.add_breaks(self.swing_command.breakpoints())
            arm = {c: s for c, s in trig.commands.items() if c != "swing"}
            trig = replace(trig, commands=arm)
        inp, detail = tl.trigger_inputs(trig, t, y)
        if swing is not None:
            detail += "; swing command"
        self._record(t, "trigger", None, edge, edge, y, detail)
        tl.inputs = inp
        new, z, stop = self._enter(t, y, edge, locked)
        return t, z, new, locked, stop


def spatial_simulator(scenario: Scenario, machine: Machine, *,
                      tolerances: Tolerances | None = None) -> SpatialSimulator:
    """A :class:`SpatialSimulator` with a scenario's initial state, schedules and events.

    The slope, pose, payload, command schedules, timed payloads and triggers, as
    :func:`~..runner.build_simulator` sets them on the planar simulator, and the 3D model's
    own: the initial swing, the cross slope and the swing's command (a planar scenario is the
    3D one at swing 0, braked, on no cross slope).
    """
    if not scenario.hydraulics:
        raise ConfigError("the 3D model runs the hydraulic model only (hydraulics: true)",
                          file=scenario.file, key="hydraulics")
    for trig in scenario.triggers:
        if trig.arm:
            raise ConfigError(f"trigger {trig.name!r}: joint moves are the kinematic mode's",
                              file=scenario.file, key="triggers")
    sim = SpatialSimulator(machine, slope=scenario.slope, cross_slope=scenario.cross_slope,
                           swing=scenario.swing_angle, boom_angle=scenario.boom_angle,
                           stick_angle=scenario.stick_angle, payload_mass=scenario.payload_mass,
                           tolerances=tolerances)
    for circuit, sched in scenario.commands.items():
        sim.set_command_schedule(circuit, sched)
    for ev in scenario.payload_events:
        sim.add_payload_event(ev.t, ev.mass)
    for trig in scenario.triggers:
        sim.add_trigger(trig)
    return sim
