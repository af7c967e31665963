"""Hydraulic actuation, eqs. (10)-(16): the open-centre valve of Fig. 5 driving a cylinder.

Two independent circuits, boom (paper's q4) and stick (q5), each fed by its own pump section
of constant flow ``Q_pump`` (a tandem pump, one section per circuit). State per circuit, all SI:

- ``P_i`` (Pa): pressure of the *head* (cap) chamber, area ``A_i`` (the paper's inlet side);
- ``P_o`` (Pa): pressure of the *rod* (annulus) chamber, area ``A_o`` (the paper's outlet side);
- ``s`` (-): spool position in [-1, 1], first order: ``s_dot = (u - s) / tau_spool`` with the
  command ``u`` clamped to [-1, 1].

Signs. The cylinder extension ``X`` grows with the joint angle (``dX/dq > 0`` over the range, by
the choice of the mounting geometry): a positive spool feeds the head side, extends the cylinder
and *raises the boom* (q4 increases) or *opens the stick outward* (q5 increases, towards 0 from
-130 deg). A negative spool feeds the rod side: boom down, stick curls in.

Both signs with one set of equations. The valve has four metering edges, supply to head (PA),
rod to tank (BT), supply to rod (PB) and head to tank (AT); PA and BT open for ``s > 0``, PB and
AT for ``s < 0``, each area a function of ``max(+-s, 0)``. Eq. (10) is the PA (s > 0) or PB
(s < 0) edge, eq. (11) the BT or AT edge, so for ``s < 0`` the paper's "inlet" is the rod side
and its "outlet" the head side: the same expressions with the edge areas exchanged, no
separate model per sign. ``P_i``/``P_o`` therefore always name the head/rod chambers (the
simulator's ``*_p_in``/``*_p_out``), whatever the sign of the spool. The net flow into each
chamber is the sum over the edges that touch it, and eqs. (13)-(14) are written for the head
and rod chambers (``V_i = V_dead + A_i X``, ``V_o = V_dead + A_o (stroke - X)``).

Supply pressure. ``P_s`` is *algebraic*: each evaluation solves the flow balance of eq. (12),
``Q_pump = Q_e + Q_PA + Q_PB + Q_relief`` for ``P_s`` (safeguarded Newton on a monotone scalar
function, bracketed in [min(P_tank, P_i, P_o), P_relief], its steps stopping on the kinks where
a load check or the relief opens; one open path alone in closed form), to rounding: the
Jacobian's finite differences read ``P_s`` at increments of ~1e-8 relative. No extra stiff
state is added.

Bounds by physical means, no clipping of the state:

- main relief valve on the supply line, opening linearly from ``relief_crack`` to pass the whole
  pump flow at ``P_relief``: since every other supply outflow is >= 0, ``P_s <= P_relief``;
- load-check valves in the PA and PB paths (no flow from a chamber back to the supply), so the
  pump can never push a chamber above ``P_s``;
- port relief valves from each chamber to tank, opening at ``P_relief`` with gain
  ``port_relief_gain`` (m^3/s per Pa): an external or inertial load can push a chamber above
  ``P_relief`` only by the override ``Q / port_relief_gain``;
- anti-cavitation make-up check valves from tank into each chamber (orifice ``a_makeup``),
  which hold the chamber pressure near ``P_tank`` when a running load empties it;
- cavitation: while a chamber is being emptied its effective bulk modulus fades as
  ``beta (1 - exp(-(P - P_vapour) / cavitation_band))`` (released air and vapour make the oil
  compliant), so a chamber emptied faster than the make-up valve can refill it settles at
  ``P_vapour`` (about absolute zero) instead of going below it. Working pressures (above
  ``P_vapour + 20 cavitation_band``) see the constant ``beta``.

Square roots are regularised, ``root(dp) = dp / (dp^2 + dp_lam^2)^(1/4)``: odd, smooth, equal
to ``sign(dp) sqrt(|dp|)`` for ``|dp| >> dp_lam`` and linear (laminar) near zero, with bounded
slope ``dp_lam^(-1/2)``, so the right-hand side is Lipschitz and never NaN.

Damping (the paper models none; without it the loaded arm rings on its closed oil columns):

- viscous friction in each cylinder, ``F_f = -friction * X_dot`` (N, ``friction`` in N s/m, a
  total over the ``count`` cylinders): it always opposes the piston's motion, so its power
  ``F_f X_dot = -friction X_dot^2 <= 0`` (it does no positive work). The value is an
  *equivalent* viscous coefficient that lumps seal friction, hose-wall losses and the
  structure's damping; the machine file states it and the damping ratio it gives;
- laminar leakage across the piston, ``Q_leak = leakage * (P_i - P_o)`` (m^3/s, head -> rod),
  which lets a held load creep slowly (:func:`leak_drift_speed`).

The hydraulic stiffness of a cylinder with closed ports is
``k_h = beta (A_i^2 / V_i + A_o^2 / V_o)`` (N/m, :func:`hydraulic_stiffness`); with the
effective mass ``m_eff`` the joint's inertia carries at the piston, ``w_h = sqrt(k_h / m_eff)``.

Cylinder end stops at ``X < 0`` and ``X > stroke``: a Hunt-Crossley spring-damper force
``F = max(0, delta (k + c delta_dot))`` on the penetration ``delta`` (continuous at contact).

Mounting geometry, eq. (16): ``L(q) = sqrt(a^2 + b^2 - 2 a b cos(q + phi))`` is the pin-to-pin
length, ``X = L - L_min`` the extension and ``dX/dq = a b sin(q + phi) / L`` the moment arm (m).
``tau = F dX/dq`` with ``F = P_i A_i - P_o A_o + F_stop`` (eq. (15)).

Each equation is written once, as a compiled function (:func:`~loglo_ros.model.jit.jit`) of
typed parameter records (:class:`CylinderRec`, :class:`ValveRec`, :class:`SupplyRec`,
:class:`CircuitRec`, built by the dataclasses' ``record()`` / ``supply()`` at load time) and
floats; the simulator's right-hand side calls the same functions. :func:`circuit_flows` spells
the flows out term by term for the tests and for logging.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple, cast

from ..errors import ModelValidityError
from .jit import direct, jit, jit_inline
from .yamlio import Source

# -- parameter records (what the compiled equations read) ---------------------------------


class CylinderRec(NamedTuple):
    """The numbers of :class:`CylinderParams` the equations read (SI; totals over ``count``)."""

    A_i: float
    A_o: float
    stroke: float
    dead_volume: float
    a: float
    b: float
    phi: float
    retracted_length: float
    stop_stiffness: float
    stop_damping: float
    friction: float
    leakage: float


class ValveRec(NamedTuple):
    """The numbers of :class:`ValveParams` (same field names, m^2, s, -)."""

    a_i_max: float
    a_o_max: float
    a_e_neutral: float
    overlap: float
    tau_spool: float
    a_makeup: float
    bypass_closed: float
    bypass_exponent: float


class SupplyRec(NamedTuple):
    """What both circuits share (:class:`HydraulicParams` without the circuits; SI)."""

    beta: float
    P_tank: float
    P_relief: float
    relief_crack: float
    port_relief_gain: float
    Q_pump: float
    k: float
    dp_lam: float
    P_vapour: float
    cavitation_band: float


class MotorRec(NamedTuple):
    """A hydraulic motor driving a joint through a gear train (the swing drive; SI).

    displacement: m^3 per radian of the joint (the motor's per revolution times the gear
    ratio over 2 pi); efficiency: the mechanical efficiency of motor and gears (-), which
    scales the torque; volume: m^3 of oil on each side (motor and lines); leakage:
    m^3/(s Pa) across the motor, side A to side B.
    """

    displacement: float
    efficiency: float
    volume: float
    leakage: float


class MotorCircuitRec(NamedTuple):
    """A valve and the motor it drives (the swing's third circuit)."""

    motor: MotorRec
    valve: ValveRec


class CircuitRec(NamedTuple):
    """One circuit's records: the cylinder and its valve."""

    cyl: CylinderRec
    valve: ValveRec


@functools.lru_cache(maxsize=64)
def _record(obj: Any, rec: Any) -> Any:
    """``rec`` of ``obj``'s fields as floats.

    Cached: the parameters are frozen (equal parameters, equal record), and the monitor asks
    for the same records at every sample.
    """
    return rec(*(float(getattr(obj, f)) for f in rec._fields))


# -- parameters ---------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class CylinderParams:
    """One actuator (``count`` equal cylinders in parallel) and its mounting geometry.

    Lengths m, areas m^2, volumes m^3, angle rad, stiffness N/m, Hunt-Crossley damping
    N s/m^2. ``A_i`` (head) and ``A_o`` (annulus) are totals over the ``count`` cylinders.
    ``friction``: viscous friction coefficient, N s/m (total); ``leakage``: laminar leakage
    across the piston, m^3/(s Pa) (total).
    """

    count: int
    bore: float
    rod: float
    stroke: float
    dead_volume: float
    a: float
    b: float
    phi: float
    retracted_length: float
    stop_stiffness: float
    stop_damping: float
    friction: float = 0.0
    leakage: float = 0.0
    A_i: float = field(init=False)
    A_o: float = field(init=False)

    def __post_init__(self) -> None:
        head = self.count * math.pi / 4.0 * self.bore ** 2
        object.__setattr__(self, "A_i", head)
        object.__setattr__(self, "A_o", head - self.count * math.pi / 4.0 * self.rod ** 2)

    def record(self) -> CylinderRec:
        """The :class:`CylinderRec` of this cylinder (for the compiled equations)."""
        return cast(CylinderRec, _record(self, CylinderRec))


@dataclass(frozen=True, slots=True)
class ValveParams:
    """Open-centre spool valve (Fig. 5). Areas m^2, time s, ``overlap`` a fraction of stroke.

    Metering areas are zero for ``|s| <= overlap`` then linear to ``a_i_max`` (supply to
    port) and ``a_o_max`` (port to tank) at ``|s| = 1``. The centre bypass of a notched
    mobile spool closes progressively over the working range:
    ``a_e = a_e_neutral (1 - |s| / bypass_closed) ** bypass_exponent`` for
    ``|s| < bypass_closed`` and zero beyond, so that the supply pressure (set by the bypass,
    (12)) builds with the lever instead of only in the last tenth of the stroke
    (:func:`valve_areas`).
    """

    a_i_max: float
    a_o_max: float
    a_e_neutral: float
    overlap: float
    tau_spool: float
    a_makeup: float
    bypass_closed: float
    bypass_exponent: float

    def record(self) -> ValveRec:
        """The :class:`ValveRec` of this valve (for the compiled equations)."""
        return cast(ValveRec, _record(self, ValveRec))


@dataclass(frozen=True, slots=True)
class CircuitParams:
    """One circuit: a valve and the cylinder it drives."""

    name: str
    cylinder: CylinderParams
    valve: ValveParams

    def record(self) -> CircuitRec:
        """The :class:`CircuitRec` of this circuit (for the compiled equations)."""
        return CircuitRec(self.cylinder.record(), self.valve.record())


@dataclass(frozen=True, slots=True)
class HydraulicParams:
    """Both circuits and what they share.

    ``beta`` Pa, pressures Pa (gauge), ``Q_pump`` m^3/s per pump section (one section per
    circuit), ``k`` the orifice coefficient Cd sqrt(2/rho) (m^1.5 kg^-0.5), ``dp_lam`` Pa,
    ``port_relief_gain`` m^3/(s Pa), ``P_vapour`` Pa (gauge, the floor of chamber pressures),
    ``cavitation_band`` Pa (width over which the bulk modulus of an emptying chamber fades).
    """

    boom: CircuitParams
    stick: CircuitParams
    beta: float
    P_tank: float
    P_relief: float
    relief_crack: float
    port_relief_gain: float
    Q_pump: float
    k: float
    dp_lam: float
    P_vapour: float
    cavitation_band: float

    def supply(self) -> SupplyRec:
        """The :class:`SupplyRec` of the shared values (for the compiled equations)."""
        return cast(SupplyRec, _record(self, SupplyRec))


# -- the equations (compiled; each written once) ----------------------------------------


@jit
def reg_root(dp: float, dp_lam: float) -> float:
    """Regularised signed square root ``dp / (dp^2 + dp_lam^2)^(1/4)`` (Pa^0.5)."""
    return dp / math.sqrt(math.sqrt(dp * dp + dp_lam * dp_lam))


@jit
def reg_root_slope(dp: float, dp_lam: float) -> float:
    """Return d(reg_root)/d(dp) (Pa^-0.5), always > 0."""
    w = dp * dp + dp_lam * dp_lam
    return (0.5 * dp * dp + dp_lam * dp_lam) / (w * math.sqrt(math.sqrt(w)))


@jit_inline
def cylinder_kinematics(c: CylinderRec, q: float) -> tuple[float, float]:
    """Extension ``X`` (m) and moment arm ``dX/dq`` (m/rad) at joint angle ``q`` (rad), (16)."""
    th = q + c.phi
    ab = c.a * c.b
    L = math.sqrt(c.a * c.a + c.b * c.b - 2.0 * ab * math.cos(th))
    return L - c.retracted_length, ab * math.sin(th) / L


@jit_inline
def end_stop_force(c: CylinderRec, X: float, Xdot: float) -> float:
    """Force (N, + extends) of the end stops at ``X < 0`` and ``X > stroke`` (Hunt-Crossley)."""
    if X < 0.0:
        d = -X
        f = d * (c.stop_stiffness - c.stop_damping * Xdot)
        return f if f > 0.0 else 0.0
    if X > c.stroke:
        d = X - c.stroke
        f = d * (c.stop_stiffness + c.stop_damping * Xdot)
        return -f if f > 0.0 else 0.0
    return 0.0


def hydraulic_stiffness(c: CylinderParams, h: HydraulicParams, X: float) -> float:
    """Oil-column stiffness ``beta (A_i^2 / V_i + A_o^2 / V_o)`` (N/m) at extension ``X`` (m)."""
    V_i = c.dead_volume + c.A_i * X
    V_o = c.dead_volume + c.A_o * (c.stroke - X)
    return h.beta * (c.A_i * c.A_i / V_i + c.A_o * c.A_o / V_o)


def leak_drift_speed(c: CylinderParams, X: float, P_i: float, P_o: float) -> float:
    """Piston speed (m/s) at which a load held by closed ports creeps through the leakage.

    Quasi-static: the force ``P_i A_i - P_o A_o`` stays equal to the load, so
    ``A_i dP_i = A_o dP_o`` with eqs. (13)-(14) and the leak ``Q = leakage (P_i - P_o)``
    from head to rod give ``X_dot = -Q (A_i / V_i + A_o / V_o) / (A_i^2 / V_i + A_o^2 / V_o)``
    (negative: the head side loses oil and the piston retracts when ``P_i > P_o``).
    """
    V_i = c.dead_volume + c.A_i * X
    V_o = c.dead_volume + c.A_o * (c.stroke - X)
    Q = c.leakage * (P_i - P_o)
    return -Q * (c.A_i / V_i + c.A_o / V_o) / (c.A_i * c.A_i / V_i + c.A_o * c.A_o / V_o)


@jit_inline
def valve_areas(v: ValveRec, s: float) -> tuple[float, float, float, float, float]:
    """Orifice areas (m^2) ``(a_PA, a_BT, a_PB, a_AT, a_e)`` at spool position ``s`` (-).

    The valve's whole area law, in this one function of (valve record, s): PA and BT open
    for ``s > 0``, PB and AT for ``s < 0``, the bypass ``a_e`` closes with ``|s|``.
    """
    m = abs(s)
    if m > 1.0:
        m = 1.0
    g = (m - v.overlap) / (1.0 - v.overlap)
    if g < 0.0:
        g = 0.0
    ai = v.a_i_max * g
    ao = v.a_o_max * g
    x = 1.0 - m / v.bypass_closed
    ae = v.a_e_neutral * x ** v.bypass_exponent if x > 0.0 else 0.0
    if s >= 0.0:
        return ai, ao, 0.0, 0.0, ae
    return 0.0, 0.0, ai, ao, ae


@jit_inline
def supply_bracket_low(P_t: float, P_i: float, P_o: float) -> float:
    """The lower end (Pa) of :func:`supply_pressure`'s bracket: ``min(P_t, P_i, P_o)``.

    A chamber pressure whose path from the supply is closed (``a_PA`` or ``a_PB`` 0) enters
    eq. (12)'s solve through this bracket only: where a change of it leaves this value, the
    solve gives the same ``P_s`` (:mod:`.jacobian` reuses it).
    """
    lo = P_t
    if P_i < lo:
        lo = P_i
    if P_o < lo:
        lo = P_o
    return lo


@jit_inline
def drop_for_flow(c: float, dp_lam: float) -> float:
    """The pressure drop ``d >= 0`` (Pa) with ``reg_root(d, dp_lam) = c`` for ``c >= 0`` (Pa^0.5).

    ``d / (d^2 + lam^2)^(1/4) = c`` is ``d^4 = c^4 (d^2 + lam^2)``, a quadratic in ``d^2``:
    ``d^2 = C^2 (1 + sqrt(1 + (2 lam / C)^2)) / 2`` with ``C = c^2`` (written so that no power
    above the second is formed). The flow ``k a reg_root(d)`` of one orifice alone therefore
    gives its drop in closed form (``c = Q / (k a)``).
    """
    C = c * c
    if C == 0.0:
        return 0.0
    r = 2.0 * dp_lam / C
    return C * math.sqrt(0.5 * (1.0 + math.sqrt(1.0 + r * r)))


@jit_inline
def _supply_guess(k: float, Q: float, a1: float, p1: float, a2: float, p2: float, a3: float,
                  p3: float) -> float:
    """A first ``P_s`` (Pa) for eq. (12)'s Newton iteration: the paths that are open at it.

    ``(a_j, p_j)``: the open paths' areas (m^2) and the pressures behind them (Pa), in
    increasing order of ``p_j`` (a closed path: ``a_j = 0``, ``p_j = inf``). With the ``m``
    lowest open, the unregularised balance ``sum k a_j sqrt(x - p_j) = Q`` is approximated by
    one drop over their area-weighted pressure; the first ``m`` whose ``x`` stays below the
    next path's pressure is the guess, and where ``x`` falls below its own highest ``p_m``
    (that path barely open: the others carry nearly all the flow at ``p_m``), the drop of
    ``p_m``'s path alone for what the others leave at ``p_m``.
    """
    asum = a1
    apsum = a1 * p1
    x = p1 + (Q / (k * a1)) ** 2
    if x <= p2 or a2 == 0.0:
        return x
    asum += a2
    apsum += a2 * p2
    x = apsum / asum + (Q / (k * asum)) ** 2
    if x < p2:
        rest = Q - k * a1 * math.sqrt(p2 - p1)
        return p2 + (rest / (k * a2)) ** 2 if rest > 0.0 else p2
    if x <= p3 or a3 == 0.0:
        return x
    asum += a3
    apsum += a3 * p3
    x = apsum / asum + (Q / (k * asum)) ** 2
    if x < p3:
        rest = Q - k * (a1 * math.sqrt(p3 - p1) + a2 * math.sqrt(p3 - p2))
        return p3 + (rest / (k * a3)) ** 2 if rest > 0.0 else p3
    return x


@jit
def supply_pressure(h: SupplyRec, a_PA: float, a_PB: float, a_e: float,
                    P_i: float, P_o: float) -> float:
    """Solve the supply-line flow balance (12) for ``P_s`` (Pa).

    ``Q_pump = k a_e root(P_s - P_t) + k a_PA root+(P_s - P_i) + k a_PB root+(P_s - P_o)
    + Q_relief(P_s)``, with ``root+`` the load-check valve (zero for negative drop). The
    function is increasing in ``P_s``, negative at ``min(P_t, P_i, P_o)`` and >= 0 at
    ``P_relief``, so a bracketed Newton iteration always converges. It is concave between its
    kinks (a load-check valve opening at ``P_i`` or ``P_o``, the relief cracking), where its
    slope jumps up: a Newton step that would cross a kink stops on it, so the iteration works
    on the one smooth piece that holds the root and converges there without bisecting.

    Where one path alone carries the pump flow below the relief's cracking pressure (the
    bypass with the edges to the cylinder closed or their load checks shut, or one edge with
    the bypass closed), :func:`drop_for_flow` gives the root in closed form.
    """
    k = h.k
    lam = h.dp_lam
    Pt = h.P_tank
    Q = h.Q_pump
    crack = h.relief_crack
    g_rv = Q / (h.P_relief - crack)
    if a_e + a_PA + a_PB <= 0.0:
        return crack + Q / g_rv  # dead-headed: all flow over the relief (= P_relief)
    # the open paths in increasing order of the pressure behind them (closed: area 0, p inf)
    a1, p1 = (a_e, Pt) if a_e > 0.0 else (0.0, math.inf)
    a2, p2 = (a_PA, P_i) if a_PA > 0.0 else (0.0, math.inf)
    a3, p3 = (a_PB, P_o) if a_PB > 0.0 else (0.0, math.inf)
    if p2 < p1:
        a1, p1, a2, p2 = a2, p2, a1, p1
    if p3 < p2:
        a2, p2, a3, p3 = a3, p3, a2, p2
        if p2 < p1:
            a1, p1, a2, p2 = a2, p2, a1, p1
    # one path alone: exact where the others are shut at its root. A load check above the
    # root passes nothing; the bypass (no check valve) would pass back-flow below P_tank, so
    # it must be the lowest path or closed.
    x = p1 + drop_for_flow(Q / (k * a1), lam)
    if x <= p2 and x <= crack and (a_e == 0.0 or p1 == Pt):
        return x
    lo = supply_bracket_low(Pt, P_i, P_o)
    hi = h.P_relief
    x = _supply_guess(k, Q, a1, p1, a2, p2, a3, p3)
    if x >= hi:
        x = hi  # on the relief: f >= 0 there and the slope is at least g_rv
    elif x <= lo:
        x = 0.5 * (lo + hi)
    for _ in range(60):
        # f and its right-hand slope (a load check or the relief exactly at x counts as open)
        d = x - Pt
        w = d * d + lam * lam
        w4 = math.sqrt(math.sqrt(w))
        f = a_e * d / w4
        df = a_e * (0.5 * d * d + lam * lam) / (w * w4)
        if a_PA > 0.0:
            d = x - P_i
            if d >= 0.0:
                w = d * d + lam * lam
                w4 = math.sqrt(math.sqrt(w))
                f += a_PA * d / w4
                df += a_PA * (0.5 * d * d + lam * lam) / (w * w4)
        if a_PB > 0.0:
            d = x - P_o
            if d >= 0.0:
                w = d * d + lam * lam
                w4 = math.sqrt(math.sqrt(w))
                f += a_PB * d / w4
                df += a_PB * (0.5 * d * d + lam * lam) / (w * w4)
        f = k * f - Q
        df = k * df
        if x >= crack:
            f += g_rv * (x - crack)
            df += g_rv
        if f > 0.0:
            hi = x
        elif f < 0.0:
            lo = x
        else:
            return x
        xn = x - f / df if df > 0.0 else 0.5 * (lo + hi)
        # never step over a kink: stop on it (its sign then says which side the root is on)
        if xn > x:
            if a_PA > 0.0 and x < P_i < xn:
                xn = P_i
            if a_PB > 0.0 and x < P_o < xn:
                xn = P_o
            if x < crack < xn:
                xn = crack
        else:
            if a_PA > 0.0 and xn < P_i < x:
                xn = P_i
            if a_PB > 0.0 and xn < P_o < x:
                xn = P_o
            if xn < crack < x:
                xn = crack
        if abs(xn - x) <= 1e-9 * (abs(x) + 1.0):
            return xn
        if not lo < xn < hi:
            xn = 0.5 * (lo + hi)
        x = xn
    return x


@jit
def circuit_rates(h: SupplyRec, p: CircuitRec, q: float, qdot: float, s: float, P_i: float,
                  P_o: float, u: float) -> tuple[float, float, float, float, float]:
    """Right-hand side of one circuit, eqs. (10)-(16).

    Inputs: joint angle ``q`` (rad) and rate ``qdot`` (rad/s), spool ``s`` (-), head and rod
    pressures ``P_i``, ``P_o`` (Pa), command ``u`` (clamped to [-1, 1]).
    Returns ``(dP_i, dP_o, ds, tau, P_s)``: pressure rates (Pa/s), spool rate (1/s), joint
    torque (N m, + increases q) and the supply pressure (Pa, a diagnostic).
    """
    a_PA, a_BT, a_PB, a_AT, a_e = valve_areas(p.valve, s)
    P_s = supply_pressure(h, a_PA, a_PB, a_e, P_i, P_o)
    return circuit_rates_at(h, p, q, qdot, s, P_i, P_o, u, a_PA, a_BT, a_PB, a_AT, P_s)


@jit
def circuit_rates_at(h: SupplyRec, p: CircuitRec, q: float, qdot: float, s: float, P_i: float,
                  P_o: float, u: float, a_PA: float, a_BT: float, a_PB: float, a_AT: float,
                  P_s: float) -> tuple[float, float, float, float, float]:
    """:func:`circuit_rates` given the valve's areas (m^2) and the supply pressure ``P_s`` (Pa).

    The areas and ``P_s`` depend on the spool and the two pressures only (eqs. (10)-(12)), so
    a caller that varies the joint's angle or rate alone (the Jacobian's columns of ``q`` and
    ``qdot``, :mod:`.jacobian`) reuses them instead of solving eq. (12) again: the same numbers.
    """
    c = p.cyl
    qi, qo = port_flows(h, p.valve, P_i, P_o, a_PA, a_BT, a_PB, a_AT, P_s)
    X, dXdq = cylinder_kinematics(c, q)
    Xdot = dXdq * qdot
    V_i = c.dead_volume + c.A_i * X
    V_o = c.dead_volume + c.A_o * (c.stroke - X)
    # within the end stops the volumes shrink by at most a few mm of penetration
    if V_i < 0.5 * c.dead_volume:
        V_i = 0.5 * c.dead_volume
    if V_o < 0.5 * c.dead_volume:
        V_o = 0.5 * c.dead_volume
    q_leak = c.leakage * (P_i - P_o)                                # across the piston
    ni = qi - q_leak - c.A_i * Xdot
    no = c.A_o * Xdot + qo + q_leak
    dP_i, dP_o = chamber_rates(h, ni, no, V_i, V_o, P_i, P_o)     # (13), (14)
    F = P_i * c.A_i - P_o * c.A_o - c.friction * Xdot              # (15) + friction
    if X < 0.0 or X > c.stroke:
        F += end_stop_force(c, X, Xdot)
    if u > 1.0:
        u = 1.0
    elif u < -1.0:
        u = -1.0
    return dP_i, dP_o, (u - s) / p.valve.tau_spool, F * dXdq, P_s  # (16)


@jit_inline
def port_flows(h: SupplyRec, v: ValveRec, P_i: float, P_o: float, a_PA: float, a_BT: float,
               a_PB: float, a_AT: float, P_s: float) -> tuple[float, float]:
    """Net flows (m^3/s) into the two ports of an actuator through its valve, (10)-(11).

    The metering edges at areas (m^2) ``a_PA``.. ``a_AT`` from the supply at ``P_s`` and to
    the tank, the port reliefs and the make-up checks of the ports at ``P_i`` and ``P_o``
    (Pa): what a cylinder's head and rod side and a motor's two sides receive alike.
    """
    k = h.k
    lam = h.dp_lam
    lam2 = lam * lam
    Pt = h.P_tank
    qi = 0.0  # net flow into the head chamber
    qo = 0.0  # net flow into the rod chamber
    if a_PA > 0.0:                                                  # (10), PA edge
        d = P_s - P_i
        if d > 0.0:
            qi += k * a_PA * d / math.sqrt(math.sqrt(d * d + lam2))
    if a_AT > 0.0:                                                  # (11), AT edge
        d = P_i - Pt
        qi -= k * a_AT * d / math.sqrt(math.sqrt(d * d + lam2))
    if a_PB > 0.0:                                                  # (10), PB edge
        d = P_s - P_o
        if d > 0.0:
            qo += k * a_PB * d / math.sqrt(math.sqrt(d * d + lam2))
    if a_BT > 0.0:                                                  # (11), BT edge
        d = P_o - Pt
        qo -= k * a_BT * d / math.sqrt(math.sqrt(d * d + lam2))
    if P_i > h.P_relief:
        qi -= h.port_relief_gain * (P_i - h.P_relief)
    elif P_i < Pt:
        d = Pt - P_i
        qi += k * v.a_makeup * d / math.sqrt(math.sqrt(d * d + lam2))
    if P_o > h.P_relief:
        qo -= h.port_relief_gain * (P_o - h.P_relief)
    elif P_o < Pt:
        d = Pt - P_o
        qo += k * v.a_makeup * d / math.sqrt(math.sqrt(d * d + lam2))
    return qi, qo


@jit_inline
def chamber_rates(h: SupplyRec, ni: float, no: float, V_i: float, V_o: float, P_i: float,
                  P_o: float) -> tuple[float, float]:
    """Pressure rates (Pa/s) of two chambers of volumes ``V_i``, ``V_o`` (m^3), (13)-(14).

    ``ni``, ``no``: the net flows into them (m^3/s); an emptying chamber near the vapour
    pressure loses its stiffness over ``cavitation_band``.
    """
    dP_i = h.beta / V_i * ni                                       # (13)
    dP_o = h.beta / V_o * no                                       # (14), qo = -Q_o
    # cavitation: an emptying chamber near the vapour pressure loses its stiffness
    band = h.cavitation_band
    if ni < 0.0:
        x = P_i - h.P_vapour
        if x < 20.0 * band:
            dP_i *= -math.expm1(-x / band) if x > 0.0 else 0.0
    if no < 0.0:
        x = P_o - h.P_vapour
        if x < 20.0 * band:
            dP_o *= -math.expm1(-x / band) if x > 0.0 else 0.0
    return dP_i, dP_o


@jit
def motor_rates(h: SupplyRec, p: MotorCircuitRec, qdot: float, s: float, P_a: float,
                P_b: float, u: float) -> tuple[float, float, float, float, float]:
    """Right-hand side of a motor circuit: the valve of eqs. (10)-(12), a motor for a cylinder.

    ``qdot``: the driven joint's rate (rad/s); ``s``: the spool; ``P_a``, ``P_b``: the
    pressures (Pa) of the side a positive spool feeds (the joint turns to +q) and of the other;
    ``u``: the command. Returns ``(dP_a, dP_b, ds, tau, P_s)`` as :func:`circuit_rates`: the
    swept flow ``displacement * qdot`` leaves side A and enters side B, the leakage crosses
    from A to B, and the torque on the joint is ``efficiency * displacement * (P_a - P_b)``.
    The port reliefs are the motor's crossover reliefs: with the spool closed, a turning load
    is braked at the relief pressure (the make-up check feeds the other side from the tank).
    """
    a_PA, a_BT, a_PB, a_AT, a_e = valve_areas(p.valve, s)
    P_s = supply_pressure(h, a_PA, a_PB, a_e, P_a, P_b)
    qa, qb = port_flows(h, p.valve, P_a, P_b, a_PA, a_BT, a_PB, a_AT, P_s)
    m = p.motor
    swept = m.displacement * qdot
    q_leak = m.leakage * (P_a - P_b)
    dP_a, dP_b = chamber_rates(h, qa - q_leak - swept, qb + q_leak + swept, m.volume,
                               m.volume, P_a, P_b)
    if u > 1.0:
        u = 1.0
    elif u < -1.0:
        u = -1.0
    return dP_a, dP_b, (u - s) / p.valve.tau_spool, motor_torque(m, P_a, P_b), P_s


@jit
def motor_torque(m: MotorRec, P_a: float, P_b: float) -> float:
    """Joint torque (N m) of a motor circuit from its two pressures (Pa)."""
    return m.efficiency * m.displacement * (P_a - P_b)


@jit
def actuator_torque(c: CylinderRec, q: float, qdot: float, P_i: float, P_o: float) -> float:
    """Joint torque (N m) of eqs. (15)-(16) from the chamber pressures alone (Pa)."""
    X, dXdq = cylinder_kinematics(c, q)
    Xd = dXdq * qdot
    F = P_i * c.A_i - P_o * c.A_o - c.friction * Xd + end_stop_force(c, X, Xd)
    return F * dXdq


_py_circuit_rates = direct(circuit_rates)
_py_motor_rates = direct(motor_rates)
_py_actuator_torque = direct(actuator_torque)
_py_cylinder_kinematics = direct(cylinder_kinematics)
_py_end_stop_force = direct(end_stop_force)
_py_supply_pressure = direct(supply_pressure)
_py_valve_areas = direct(valve_areas)


# -- the same equations for the parameter dataclasses (tests, logging, tools) -------------


class CircuitFlows(NamedTuple):
    """Diagnostics of one circuit evaluation (SI). Flows m^3/s, positive in the named sense."""

    P_s: float          # supply pressure, Pa
    Q_e: float          # bypass flow supply -> tank (12)
    Q_PA: float         # supply -> head
    Q_PB: float         # supply -> rod
    Q_AT: float         # head -> tank
    Q_BT: float         # rod -> tank
    Q_relief: float     # main relief supply -> tank
    Q_port_i: float     # head port relief -> tank
    Q_port_o: float     # rod port relief -> tank
    Q_makeup_i: float   # tank -> head (anti-cavitation)
    Q_makeup_o: float   # tank -> rod (anti-cavitation)
    Q_leak: float       # head -> rod across the piston (laminar leakage)
    Q_net_i: float      # net flow into the head chamber
    Q_net_o: float      # net flow into the rod chamber
    X: float            # cylinder extension, m
    Xdot: float         # cylinder speed, m/s
    moment_arm: float   # dX/dq, m/rad
    F: float            # cylinder force incl. end stops, N (15)
    F_stop: float       # end-stop part of F, N
    F_friction: float   # viscous friction part of F, N (opposes X_dot)


def circuit_flows(p: CircuitParams, h: HydraulicParams, q: float, qdot: float, s: float,
                  P_i: float, P_o: float) -> CircuitFlows:
    """Every flow and force of one circuit, one by one (for tests and logging, not the RHS).

    Joint ``q`` (rad), ``qdot`` (rad/s), spool ``s``, chamber pressures ``P_i`` (head) and
    ``P_o`` (rod) in Pa. Written term by term from the paper's edges (10)-(12) so that the
    tests can check :func:`circuit_rates` against it (flow balance, continuity).
    """
    c = p.cylinder
    cr = c.record()
    k = h.k
    lam = h.dp_lam
    Pt = h.P_tank
    a_PA, a_BT, a_PB, a_AT, a_e = _py_valve_areas(p.valve.record(), s)
    P_s = _py_supply_pressure(h.supply(), a_PA, a_PB, a_e, P_i, P_o)
    Q_e = k * a_e * reg_root(P_s - Pt, lam)
    Q_PA = k * a_PA * reg_root(P_s - P_i, lam) if P_s > P_i else 0.0
    Q_PB = k * a_PB * reg_root(P_s - P_o, lam) if P_s > P_o else 0.0
    Q_AT = k * a_AT * reg_root(P_i - Pt, lam)
    Q_BT = k * a_BT * reg_root(P_o - Pt, lam)
    Q_rv = h.Q_pump * (P_s - h.relief_crack) / (h.P_relief - h.relief_crack) \
        if P_s > h.relief_crack else 0.0
    Q_pi = h.port_relief_gain * (P_i - h.P_relief) if P_i > h.P_relief else 0.0
    Q_po = h.port_relief_gain * (P_o - h.P_relief) if P_o > h.P_relief else 0.0
    a_mk = p.valve.a_makeup
    Q_mi = k * a_mk * reg_root(Pt - P_i, lam) if P_i < Pt else 0.0
    Q_mo = k * a_mk * reg_root(Pt - P_o, lam) if P_o < Pt else 0.0
    X, dXdq = _py_cylinder_kinematics(cr, q)
    Xdot = dXdq * qdot
    F_stop = _py_end_stop_force(cr, X, Xdot)
    F_fr = -c.friction * Xdot
    F = P_i * c.A_i - P_o * c.A_o + F_stop + F_fr
    Q_lk = c.leakage * (P_i - P_o)
    return CircuitFlows(P_s, Q_e, Q_PA, Q_PB, Q_AT, Q_BT, Q_rv, Q_pi, Q_po, Q_mi, Q_mo, Q_lk,
                        Q_PA - Q_AT - Q_pi + Q_mi - Q_lk, Q_PB - Q_BT - Q_po + Q_mo + Q_lk,
                        X, Xdot, dXdq, F, F_stop, F_fr)


def circuit_derivatives(p: CircuitParams, h: HydraulicParams, q: float, qdot: float, s: float,
                        P_i: float, P_o: float, u: float
                        ) -> tuple[float, float, float, float, float]:
    """:func:`circuit_rates` for the parameter dataclasses: ``(dP_i, dP_o, ds, tau, P_s)``."""
    return _py_circuit_rates(h.supply(), p.record(), float(q), float(qdot), float(s), float(P_i),
                         float(P_o), float(u))


def derivatives(h: HydraulicParams, q4: float, q5: float, q4dot: float, q5dot: float,
                y: Sequence[float], u_boom: float, u_stick: float
                ) -> tuple[float, float, float, float, float, float, float, float]:
    """Both circuits. ``y = (P_i_boom, P_o_boom, s_boom, P_i_stick, P_o_stick, s_stick)``.

    Returns the six state rates in the same order followed by the torques ``tau4``, ``tau5``
    (N m) on the boom and stick joints.
    """
    x = [float(v) for v in y]
    b = circuit_derivatives(h.boom, h, q4, q4dot, x[2], x[0], x[1], u_boom)
    t = circuit_derivatives(h.stick, h, q5, q5dot, x[5], x[3], x[4], u_stick)
    return b[0], b[1], b[2], t[0], t[1], t[2], b[3], t[3]


def actuator_torques(h: HydraulicParams, q4: float, q5: float, q4dot: float, q5dot: float,
                     y: Sequence[float]) -> tuple[float, float]:
    """Joint torques (N m) from the pressures in ``y`` (layout of :func:`derivatives`)."""
    return (_py_actuator_torque(h.boom.cylinder.record(), float(q4), float(q4dot), float(y[0]),
                            float(y[1])),
            _py_actuator_torque(h.stick.cylinder.record(), float(q5), float(q5dot), float(y[3]),
                            float(y[4])))


def steady_state_pressures(p: CircuitParams, h: HydraulicParams, q: float,
                           tau: float) -> tuple[float, float]:
    """Return chamber pressures ``(P_i, P_o)`` (Pa) holding ``tau`` (N m) at rest, spool neutral.

    With the spool in its overlap the chambers are closed, so any pair with the right force
    holds; the unloaded chamber is put at ``P_tank`` (where it would settle through valve
    leakage). Raises :class:`ModelValidityError` if the loaded chamber would need more than
    ``P_relief`` (the port relief would open and the load would sink).
    """
    c = p.cylinder
    X, dXdq = _py_cylinder_kinematics(c.record(), q)
    F = tau / dXdq - _py_end_stop_force(c.record(), X, 0.0)
    Pt = h.P_tank
    if F >= Pt * (c.A_i - c.A_o):
        P_o = Pt
        P_i = (F + Pt * c.A_o) / c.A_i
    else:
        P_i = Pt
        P_o = (Pt * c.A_i - F) / c.A_o
    if max(P_i, P_o) > h.P_relief:
        raise ModelValidityError(
            f"{p.name} circuit cannot hold {tau:.4g} N m at q = {q:.4g} rad: needs "
            f"{max(P_i, P_o) / 1e6:.4g} MPa > relief {h.P_relief / 1e6:.4g} MPa")
    return P_i, P_o


def stall_torque(p: CircuitParams, h: HydraulicParams, q: float, sign: int = 1) -> float:
    """Return the largest static torque (N m) the relief pressure allows at ``q`` (rad).

    ``sign`` +1 pushes the extending way (head at ``P_relief``), -1 the retracting way (rod
    at ``P_relief``); the other chamber at ``P_tank``.
    """
    c = p.cylinder
    _, dXdq = _py_cylinder_kinematics(c.record(), q)
    if sign >= 0:
        return (h.P_relief * c.A_i - h.P_tank * c.A_o) * dXdq
    return -(h.P_relief * c.A_o - h.P_tank * c.A_i) * dXdq


def check_stroke_covers(p: CircuitParams, q_min: float, q_max: float, *,
                        src: Source | None = None, key: str = "hydraulics") -> None:
    """Raise :class:`ConfigError` unless the stroke covers the joint range [q_min, q_max].

    Angles in rad. Requires ``dX/dq > 0`` throughout, ``0 <= X(q_min)`` and
    ``X(q_max) <= stroke``; the error names ``<key>.<circuit>.cylinder.<field>``.
    """
    src = src or Source()
    full = f"{key}.{p.name}.cylinder"
    c = p.cylinder
    n = 64
    for j in range(n + 1):
        q = q_min + (q_max - q_min) * j / n
        _, dXdq = _py_cylinder_kinematics(c.record(), q)
        if dXdq <= 0.0:
            raise src.error(f"{full}.phi", f"moment arm dX/dq must be > 0 over the joint range "
                            f"[{q_min:g}, {q_max:g}] rad, got {dXdq:.4g} m at q = {q:.4g}")
    X_lo, _ = _py_cylinder_kinematics(c.record(), q_min)
    X_hi, _ = _py_cylinder_kinematics(c.record(), q_max)
    if X_lo < 0.0:
        raise src.error(f"{full}.retracted_length",
                        f"joint lower limit {q_min:g} rad needs X = {X_lo:.4g} m < 0 "
                        "(cylinder shorter than retracted)")
    if X_hi > c.stroke:
        raise src.error(f"{full}.stroke",
                        f"joint upper limit {q_max:g} rad needs X = {X_hi:.4g} m > stroke "
                        f"{c.stroke:g} m")


# -- loading ------------------------------------------------------------------------------

_TOP = ("beta", "P_tank", "P_relief", "relief_crack", "port_relief_gain", "Q_pump",
        "orifice_coefficient", "dp_laminar", "P_vapour", "cavitation_band", "boom", "stick")
_CYL = ("count", "bore", "rod", "stroke", "dead_volume", "a", "b", "phi", "retracted_length",
        "stop_stiffness", "stop_damping", "friction", "leakage")
_VALVE = ("a_i_max", "a_o_max", "a_e_neutral", "overlap", "tau_spool", "a_makeup",
          "bypass_closed", "bypass_exponent")


def _circuit(data: Any, src: Source, key: str, name: str) -> CircuitParams:
    ckey = f"{key}.{name}"
    d = src.mapping(data, ckey)
    src.keys(d, ckey, required=("cylinder", "valve"))
    ykey = f"{ckey}.cylinder"
    cy = src.mapping(d["cylinder"], ykey)
    src.keys(cy, ykey, required=_CYL)
    count = cy["count"]
    if isinstance(count, bool) or not isinstance(count, int) or count < 1:
        raise src.error(f"{ykey}.count", f"must be an integer >= 1, got {count!r}")
    num = {n: src.number(cy, ykey, n, positive=True)
           for n in _CYL if n not in ("count", "phi", "stop_damping", "friction", "leakage")}
    phi = src.number(cy, ykey, "phi", minimum=-2.0 * math.pi, maximum=2.0 * math.pi)
    damping = src.number(cy, ykey, "stop_damping", minimum=0.0)
    friction = src.number(cy, ykey, "friction", minimum=0.0)
    leakage = src.number(cy, ykey, "leakage", minimum=0.0)
    if num["rod"] >= num["bore"]:
        raise src.error(f"{ykey}.rod", f"must be < bore {num['bore']:g}, got {num['rod']:g}")
    a, b, Lr, stroke = num["a"], num["b"], num["retracted_length"], num["stroke"]
    if Lr <= abs(a - b) or Lr + stroke >= a + b:
        raise src.error(f"{ykey}.retracted_length",
                        f"pin-to-pin length must stay inside (|a - b|, a + b) = "
                        f"({abs(a - b):g}, {a + b:g}) m over the stroke, got "
                        f"[{Lr:g}, {Lr + stroke:g}]")
    if Lr <= stroke:
        raise src.error(f"{ykey}.retracted_length",
                        f"a cylinder's retracted length must exceed its stroke {stroke:g} m, "
                        f"got {Lr:g}")
    cyl = CylinderParams(count=count, bore=num["bore"], rod=num["rod"], stroke=stroke,
                         dead_volume=num["dead_volume"], a=a, b=b, phi=phi,
                         retracted_length=Lr, stop_stiffness=num["stop_stiffness"],
                         stop_damping=damping, friction=friction, leakage=leakage)
    return CircuitParams(name=name, cylinder=cyl, valve=valve_from_mapping(d["valve"], src,
                                                                       f"{ckey}.valve"))


def valve_from_mapping(data: Any, src: Source, vkey: str) -> ValveParams:
    """Validate one spool valve's mapping (``<circuit>.valve``) into :class:`ValveParams`.

    The rules of :func:`hydraulics_from_mapping` for a valve; the error names ``vkey.<field>``.
    """
    va = src.mapping(data, vkey)
    src.keys(va, vkey, required=_VALVE)
    overlap = src.number(va, vkey, "overlap", minimum=0.0, maximum=0.95)
    closed = src.number(va, vkey, "bypass_closed", maximum=1.0)
    if not closed > overlap:
        raise src.error(f"{vkey}.bypass_closed",
                        f"the bypass must close after the metering edges open: must be > "
                        f"overlap {overlap:g} and <= 1, got {closed:g}")
    return ValveParams(
        a_i_max=src.number(va, vkey, "a_i_max", positive=True),
        a_o_max=src.number(va, vkey, "a_o_max", positive=True),
        a_e_neutral=src.number(va, vkey, "a_e_neutral", positive=True),
        overlap=overlap,
        tau_spool=src.number(va, vkey, "tau_spool", positive=True),
        a_makeup=src.number(va, vkey, "a_makeup", positive=True),
        bypass_closed=closed,
        bypass_exponent=src.number(va, vkey, "bypass_exponent", minimum=1.0, maximum=6.0),
    )


def hydraulics_from_mapping(mapping: Any, src: Source | None = None, key: str = "hydraulics"
                            ) -> HydraulicParams:
    """Validate the ``hydraulics:`` mapping of a machine file into :class:`HydraulicParams`.

    Raises :class:`ConfigError` naming file, key, line and rule for unknown or missing keys,
    wrong types, non-positive values, ``overlap`` outside [0, 0.95], ``bypass_closed`` not in
    (overlap, 1], ``bypass_exponent`` outside [1, 6], ``rod >= bore``, an
    impossible mounting triangle, or pressures out of order
    (``P_vapour < P_tank < relief_crack < P_relief``, ``P_tank >= 0``).
    """
    src = src or Source()
    d = src.mapping(mapping, key)
    src.keys(d, key, required=_TOP)
    P_tank = src.number(d, key, "P_tank", minimum=0.0)
    P_relief = src.number(d, key, "P_relief", positive=True)
    crack = src.number(d, key, "relief_crack", positive=True)
    if not P_tank < crack:
        raise src.error(f"{key}.relief_crack", f"must be > P_tank {P_tank:g}, got {crack:g}")
    if not crack < P_relief:
        raise src.error(f"{key}.relief_crack", f"must be < P_relief {P_relief:g}, got {crack:g}")
    P_vap = src.number(d, key, "P_vapour", minimum=-1.01325e5)
    if not P_vap < P_tank:
        raise src.error(f"{key}.P_vapour", f"must be < P_tank {P_tank:g}, got {P_vap:g}")
    return HydraulicParams(
        boom=_circuit(d["boom"], src, key, "boom"),
        stick=_circuit(d["stick"], src, key, "stick"),
        beta=src.number(d, key, "beta", positive=True),
        P_tank=P_tank,
        P_relief=P_relief,
        relief_crack=crack,
        port_relief_gain=src.number(d, key, "port_relief_gain", positive=True),
        Q_pump=src.number(d, key, "Q_pump", positive=True),
        k=src.number(d, key, "orifice_coefficient", positive=True),
        dp_lam=src.number(d, key, "dp_laminar", positive=True),
        P_vapour=P_vap,
        cavitation_band=src.number(d, key, "cavitation_band", positive=True),
    )
