"""The 3D hybrid model over one parameter record: the right-hand side and the guards (issue 20).

What :mod:`.kernels` is for the planar model, for the machine with its swing on the track
footprint: the state rates of each mode and the values its guards watch, compiled
(:func:`~loglo_ros.model.jit.jit`) over a :class:`SpatialModel` record (one per machine,
payload and pair of slopes, :func:`pack_spatial_model`) and a segment array ``S``. The
mechanics are :mod:`.spatial`'s one Newton-Euler, the boom and stick circuits
:func:`~.hydraulics.circuit_rates`, the swing circuit :func:`~.hydraulics.motor_rates`: every
equation has its one source there; this module only puts them together.

State ``y`` (17, float64)::

    [hinge, psi, q4, q5,  hinge rate, psi rate, q4 rate, q5 rate,
     boom P_i, P_o, spool,  stick P_i, P_o, spool,  swing P_a, P_b, spool]

``hinge`` is the base's angle about the edge it turns on (< 0 lifted, 0 at rest, :mod:`.spatial`).

Modes: the base at rest on the footprint, or turning on one edge (``S[S_EDGE]``: -1 or the
edge index); the swing braked (its angle held, its rate 0) or free (``S[S_LOCKED]``).

Segment array ``S`` (:func:`pack_segment3`)::

    S_EDGE      0   -1 at rest, else the edge index (0..3: front, rear, left, right)
    S_T_REF     1   t_ref (s) of the command polynomials
    S_BOOM      2   boom spool command c0..c5 (kernels.command's layout, so it is reused)
    S_STICK     8   stick spool command c0..c5
    S_LOCKED   14   1.0 when the swing brake holds
    S_SWING    15   swing spool command c0..c5
    S_BRAKE    21   the swing guard of the segment: 0 none, 1 the spool closes,
                    2 the swing stops (S_SIGN: the sign of its rate), 3 braked (release, slip)
    S_SIGN     22
    S_THETA    23   the overturn angle's pose-independent part (rad, on an edge)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from .hydraulics import CircuitRec, MotorCircuitRec, SupplyRec, circuit_rates, motor_rates
from .jit import flush_stale, jit
from .kernels import command
from .params import Machine
from .spatial import (
    NO_HINGE,
    SpatialRec,
    chain_geometry,
    chain_terms,
    pack_spatial,
    rest_edge_moments,
    rnea,
)

__all__ = [
    "N_STATE3",
    "SpatialModel",
    "accelerations3",
    "guards3",
    "joint_torques3",
    "n_guards3",
    "pack_segment3",
    "pack_spatial_model",
    "rhs3",
    "tipping_angle3",
]

HINGE, SWING, BOOM, STICK = 0, 1, 2, 3
R_HINGE, R_SWING, R_BOOM, R_STICK = 4, 5, 6, 7
BOOM_PI, BOOM_PO, BOOM_S = 8, 9, 10
STICK_PI, STICK_PO, STICK_S = 11, 12, 13
SWING_PA, SWING_PB, SWING_S = 14, 15, 16
N_STATE3 = 17

S_EDGE, S_T_REF, S_BOOM, S_STICK, S_LOCKED, S_SWING, S_BRAKE, S_SIGN, S_THETA = (
    0, 1, 2, 8, 14, 15, 21, 22, 23)
N_SEGMENT3 = 24

#: the swing guard codes of ``S[S_BRAKE]``
BRAKE_NONE, BRAKE_SPOOL_CLOSES, BRAKE_STOPS, BRAKE_HOLDS = 0, 1, 2, 3


class SpatialModel(NamedTuple):
    """Every number the 3D model reads (SI, rad).

    chain: the rigid bodies (:class:`~.spatial.SpatialRec`); supply, boom, stick: the
    hydraulics of the planar model; swing: the swing's motor circuit; brake: N m, the swing
    brake's holding torque about the swing axis; overlap: the swing spool's overlap (-), the
    band where its metering edges are closed.
    """

    chain: SpatialRec
    supply: SupplyRec
    boom: CircuitRec
    stick: CircuitRec
    swing: MotorCircuitRec
    brake: float
    overlap: float


def pack_spatial_model(machine: Machine, payload_mass: float = 0.0, slope: float = 0.0,
                       cross_slope: float = 0.0) -> SpatialModel:
    """The :class:`SpatialModel` of a machine with hydraulics, footprint and swing sections."""
    chain = pack_spatial(machine, payload_mass, slope, cross_slope)
    hyd = machine.hydraulics
    if hyd is None:
        raise ValueError("the 3D model needs the machine file's hydraulics section")
    sw = machine.swing
    assert sw is not None                     # pack_spatial checked it
    return SpatialModel(chain, hyd.supply(), hyd.boom.record(), hyd.stick.record(),
                        sw.circuit(), float(sw.drive.brake_torque_at_axis),
                        float(sw.valve.overlap))


def pack_segment3(edge: int, t_ref: float, boom: Sequence[float], stick: Sequence[float],
                  swing: Sequence[float], *, locked: bool, brake: int = BRAKE_NONE,
                  sign: float = 0.0, theta: float = 0.0) -> np.ndarray:
    """The segment array ``S`` of the module docstring (float64).

    edge: -1 or 0..3; boom, stick, swing: each command's c0..c5 in powers of ``t - t_ref``.
    """
    if edge not in (NO_HINGE, 0, 1, 2, 3):
        raise ValueError(f"edge must be -1 (at rest) or 0..3, got {edge!r}")
    vals = [float(edge), float(t_ref)]
    for name, poly in (("boom", boom), ("stick", stick)):
        c = [float(x) for x in poly]
        if len(c) != 6 or not all(math.isfinite(x) for x in c):
            raise ValueError(f"{name}: need 6 finite coefficients, got {poly!r}")
        vals += c
    vals.append(1.0 if locked else 0.0)
    c = [float(x) for x in swing]
    if len(c) != 6 or not all(math.isfinite(x) for x in c):
        raise ValueError(f"swing: need 6 finite coefficients, got {swing!r}")
    vals += c
    vals += [float(brake), float(sign), float(theta)]
    return np.array(vals, dtype=np.float64)


def n_guards3(S: np.ndarray) -> int:
    """How many values :func:`guards3` writes for the segment ``S``."""
    base = 4
    brake = int(S[S_BRAKE])
    return base + (0 if brake == BRAKE_NONE else 2 if brake == BRAKE_HOLDS else 1)


# =========================================================================================
# Compiled
# =========================================================================================
@jit
def _solve_free(d: np.ndarray, r: np.ndarray, skip: int) -> np.ndarray:
    """Solve ``d x = r`` with the coordinate ``skip`` held (x[skip] = 0; -1: none held)."""
    n = r.shape[0]
    if skip < 0:
        return np.linalg.solve(d, r)
    m = n - 1
    dd = np.empty((m, m))
    rr = np.empty(m)
    a = 0
    for i in range(n):
        if i == skip:
            continue
        rr[a] = r[i]
        b = 0
        for j in range(n):
            if j == skip:
                continue
            dd[a, b] = d[i, j]
            b += 1
        a += 1
    xs = np.linalg.solve(dd, rr)
    out = np.zeros(n)
    a = 0
    for i in range(n):
        if i != skip:
            out[i] = xs[a]
            a += 1
    return out


@jit
def accelerations3(y: np.ndarray, M: SpatialModel, S: np.ndarray, tau_w: float, tau4: float,
                   tau5: float) -> tuple[float, float, float, float, float]:
    """(hinge acc, swing acc, a4, a5, brake torque) of the mode in ``S`` under joint torques.

    rad/s^2 and N m: ``tau_w`` the swing motor's torque, ``tau4``, ``tau5`` the cylinders';
    the hinge is free (no torque). With the brake holding, the swing's acceleration is 0 and
    the brake's torque is what it takes (positive turns the swing to +psi). At rest the hinge
    acceleration is 0.
    """
    edge = int(S[S_EDGE])
    locked = S[S_LOCKED] > 0.5
    if edge == NO_HINGE:
        q = np.array([y[SWING], y[BOOM], y[STICK]])
        qd = np.array([y[R_SWING], y[R_BOOM], y[R_STICK]])
        d, h = chain_terms(M.chain, NO_HINGE, q, qd)
        r = np.array([tau_w, tau4, tau5]) - h
        x = _solve_free(d, r, 0 if locked else -1)
        brake = 0.0
        if locked:
            brake = d[0, 1] * x[1] + d[0, 2] * x[2] + h[0] - tau_w
        return 0.0, x[0], x[1], x[2], brake
    q = np.array([y[HINGE], y[SWING], y[BOOM], y[STICK]])
    qd = np.array([y[R_HINGE], y[R_SWING], y[R_BOOM], y[R_STICK]])
    d, h = chain_terms(M.chain, edge, q, qd)
    r = np.array([0.0, tau_w, tau4, tau5]) - h
    x = _solve_free(d, r, 1 if locked else -1)
    brake = 0.0
    if locked:
        brake = d[1, 0] * x[0] + d[1, 2] * x[2] + d[1, 3] * x[3] + h[1] - tau_w
    return x[0], x[1], x[2], x[3], brake


@jit
def _torques(t: float, y: np.ndarray, M: SpatialModel, S: np.ndarray
             ) -> tuple[float, float, float, float, float, float, float, float, float, float,
                        float, float]:
    """The three circuits at (t, y): pressure and spool rates, torques (Pa/s, 1/s, N m)."""
    ub = command(S, S_BOOM, t)
    us = command(S, S_STICK, t)
    uw = command(S, S_SWING, t)
    dbi, dbo, dsb, tau4, _ = circuit_rates(M.supply, M.boom, y[BOOM], y[R_BOOM], y[BOOM_S],
                                           y[BOOM_PI], y[BOOM_PO], ub)
    dsi, dso, dss, tau5, _ = circuit_rates(M.supply, M.stick, y[STICK], y[R_STICK], y[STICK_S],
                                           y[STICK_PI], y[STICK_PO], us)
    dwa, dwb, dsw, tau_w, _ = motor_rates(M.supply, M.swing, y[R_SWING], y[SWING_S],
                                          y[SWING_PA], y[SWING_PB], uw)
    return dbi, dbo, dsb, tau4, dsi, dso, dss, tau5, dwa, dwb, dsw, tau_w


@jit
def joint_torques3(t: float, y: np.ndarray, M: SpatialModel, S: np.ndarray
                   ) -> tuple[float, float, float]:
    """(swing, boom, stick) joint torques (N m) of the three circuits at (t, y)."""
    r = _torques(t, y, M, S)
    return r[11], r[3], r[7]


@jit
def rhs3(t: float, y: np.ndarray, M: SpatialModel, S: np.ndarray, dy: np.ndarray) -> None:
    """The 17 state rates of the mode in ``S``, written to ``dy``."""
    dbi, dbo, dsb, tau4, dsi, dso, dss, tau5, dwa, dwb, dsw, tau_w = _torques(t, y, M, S)
    ah, aw, a4, a5, _ = accelerations3(y, M, S, tau_w, tau4, tau5)
    dy[HINGE] = y[R_HINGE]
    dy[SWING] = y[R_SWING]
    dy[BOOM] = y[R_BOOM]
    dy[STICK] = y[R_STICK]
    dy[R_HINGE] = ah
    dy[R_SWING] = aw
    dy[R_BOOM] = a4
    dy[R_STICK] = a5
    dy[BOOM_PI] = dbi
    dy[BOOM_PO] = dbo
    dy[BOOM_S] = dsb
    dy[STICK_PI] = dsi
    dy[STICK_PO] = dso
    dy[STICK_S] = dss
    dy[SWING_PA] = dwa
    dy[SWING_PB] = dwb
    dy[SWING_S] = dsw


@jit
def tipping_angle3(P: SpatialRec, edge: int, psi: float, q4: float, q5: float) -> float:
    """The lift (rad, > 0) over ``edge`` at which the whole centre of mass is over its line.

    The base at rest in the pose (psi, q4, q5): with r the centre of mass from the edge line
    and g_n gravity, both normal to the edge's axis a, the hinge angle that turns r to point
    straight against g_n is ``atan2(a . (r x -g_n), r . -g_n)`` (< 0 for a stable pose);
    its negative is returned. At swing 0 over the front or rear edge this is the planar
    :func:`~.mass.tipping_angle_of_pose` (in tilt magnitude).
    """
    _, _, cen, _, mas, _ = chain_geometry(P, edge, 0.0, psi, q4, q5)
    total = 0.0
    c = np.zeros(3)
    for i in range(mas.shape[0]):
        total += mas[i]
        c += mas[i] * cen[i]
    c = c / total
    e = P.edges[edge]
    a = np.array([e[3], e[4], e[5]])
    r = c - np.array([e[0], e[1], e[2]])
    r = r - (r @ a) * a
    up = -np.array([P.gx, P.gy, P.gz])
    up = up - (up @ a) * a
    return -math.atan2(a @ np.cross(r, up), r @ up)


@jit
def _hinge_reaction(y: np.ndarray, M: SpatialModel, edge: int, ah: float, aw: float,
                    a4: float, a5: float) -> tuple[np.ndarray, np.ndarray]:
    """The ground's force (3,) N and moment (3,) N m about the edge's midpoint on the base."""
    pts, axs, cen, ten, mas, _ = chain_geometry(M.chain, edge, y[HINGE], y[SWING], y[BOOM],
                                                y[STICK])
    qd = np.array([y[R_HINGE], y[R_SWING], y[R_BOOM], y[R_STICK]])
    qdd = np.array([ah, aw, a4, a5])
    g = np.array([M.chain.gx, M.chain.gy, M.chain.gz])
    _, f0, n0 = rnea(pts, axs, cen, ten, mas, qd, qdd, g)
    return f0, n0


@jit
def guards3(t: float, y: np.ndarray, M: SpatialModel, S: np.ndarray, g: np.ndarray) -> None:
    """The guard values of the segment (:func:`n_guards3` of them), each crossing zero.

    At rest: the four edge moments (> 0 stable; down through 0: the base tips over that
    edge). On an edge: the hinge angle (up through 0: the far side lands), the overturn
    margin ``lift - theta`` (up through 0), the ground's normal reaction at the edge (down
    through 0: the whole base leaves the ground) and ``min`` over the edge's two ends of the
    reaction's moment about that end, ``half_length * F_n -+ n0 . (a x up)`` (down through 0:
    the line contact shrinks to a corner). Then the swing guard of ``S[S_BRAKE]``: the
    spool closing (``overlap - |s|``, up), the swing stopping (its rate times the sign it
    had, down), or for a braked swing the spool opening (``|s| - overlap``, up) and the
    brake slipping (``|brake torque| - capacity``, up).
    """
    dbi, dbo, dsb, tau4, dsi, dso, dss, tau5, dwa, dwb, dsw, tau_w = _torques(t, y, M, S)
    ah, aw, a4, a5, brake = accelerations3(y, M, S, tau_w, tau4, tau5)
    edge = int(S[S_EDGE])
    P = M.chain
    if edge == NO_HINGE:
        moments = rest_edge_moments(P, y[SWING], y[BOOM], y[STICK],
                                    np.array([y[R_SWING], y[R_BOOM], y[R_STICK]]),
                                    np.array([aw, a4, a5]))
        for k in range(4):
            g[k] = moments[k]
        i = 4
    else:
        g[0] = y[HINGE]
        lift = -y[HINGE]
        theta = tipping_angle3(P, edge, y[SWING], y[BOOM], y[STICK])
        if S[S_THETA] > theta:
            theta = S[S_THETA]
        g[1] = lift - theta
        f0, n0 = _hinge_reaction(y, M, edge, ah, aw, a4, a5)
        e = P.edges[edge]
        a = np.array([e[3], e[4], e[5]])
        up = np.array([0.0, 1.0, 0.0])
        fn = f0 @ up
        g[2] = fn
        m_t = n0 @ np.cross(a, up)
        half = P.half_lengths[edge]
        c1 = half * fn - m_t
        c2 = half * fn + m_t
        g[3] = c1 if c1 < c2 else c2
        i = 4
    code = int(S[S_BRAKE])
    s = abs(y[SWING_S])
    if code == BRAKE_SPOOL_CLOSES:
        g[i] = M.overlap - s
    elif code == BRAKE_STOPS:
        g[i] = y[R_SWING] * S[S_SIGN]
    elif code == BRAKE_HOLDS:
        g[i] = s - M.overlap
        g[i + 1] = abs(brake) - M.brake


flush_stale()
