"""The machine in 3D: the rigid-body dynamics with the swing, base resting or tipping on an edge.

Issue 20's mechanics, compiled (:func:`~loglo_ros.model.jit.jit`) over one parameter record
(:class:`SpatialRec`, built by :func:`pack_spatial`). The machine is a serial chain of
revolute joints on the ground:

    hinge (the base turning about one edge line of the footprint; absent at rest)
      -> carriage  -> swing psi (the carriage's y axis)  -> upper structure
      -> boom q4 (about z3)  -> boom  -> stick q5 (about z3)  -> stick with the payload

Frames and signs are :mod:`.footprint`'s: the carriage frame C at rest is the world frame
(origin on the swing axis at ground level, x forward along the tracks, y up, z to the right);
gravity is :func:`~.footprint.carriage_gravity` of both slopes. The hinge of edge ``e`` is the
edge line (its midpoint ``p_e``) with the axis ``a_e`` of :class:`~.footprint.EdgeLine`, the
direction of a stabilising moment: the hinge angle ``qh`` about ``a_e`` is < 0 while the base
is lifted off the footprint over that edge (at swing 0: ``qh = -tilt`` over the front edge,
``qh = +tilt`` over the rear one, where the planar tilt is negative).

One recursive Newton-Euler (:func:`rnea`, outward velocities and accelerations, inward forces
and moments, each body with its inertia tensor) is the source of every quantity here:

- the generalised forces ``tau = D(q) qdd + h(q, qd)`` of the chain;
- ``D`` by columns (``rnea`` with one unit acceleration, no rates, no gravity) and ``h`` (the
  rates and gravity, no acceleration): :func:`chain_terms`, the paper's eq. (1) for n = 3
  (base at rest: psi, q4, q5) or n = 4 (base on an edge: qh, psi, q4, q5);
- the wrench the upper structure with the arm exerts on the resting carriage, and from it the
  moment about each edge line (:func:`rest_edge_moments`, the generalised (17)-(18): > 0
  stable), which is minus the torque a hinge at that edge would need to hold the base still.

With the swing at 0 and no cross slope the chain is the paper's planar one: ``D`` and ``h``
of the hinge chain with the swing's row and column left out equal the planar phase-2 models
of :mod:`.planar` (tested to 1e-9), and with the swing at 180 deg the front and rear edges
trade roles. :mod:`.footprint` is the independent Newton-Euler written with numpy the edge
moments are tested against.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .dynamics import folded_stick
from .footprint import FOOTPRINT_EDGES, carriage_gravity, require_swing, support_polygon
from .jit import jit
from .params import Machine

__all__ = [
    "NO_HINGE",
    "SpatialBody",
    "SpatialRec",
    "chain_terms",
    "chain_geometry",
    "edge_index",
    "impact_matrices",
    "mechanical_energy",
    "opposite_edge",
    "pack_spatial",
    "rest_edge_moments",
    "rnea",
]

#: the hinge index of the base at rest (no hinge joint in the chain)
NO_HINGE = -1


class SpatialBody(NamedTuple):
    """One rigid body: mass (kg), centre of mass (m) and inertia tensor about it (kg m^2).

    The centre (cx, cy, cz) is measured from the body's proximal joint point, and the centre
    and the tensor's components are in the body's own axes (the carriage: C; the upper
    structure: frame 3; boom and stick: DH frames 4 and 5).
    """

    m: float
    cx: float
    cy: float
    cz: float
    ixx: float
    ixy: float
    ixz: float
    iyy: float
    iyz: float
    izz: float


class SpatialRec(NamedTuple):
    """Every number the 3D chain reads, for one machine, payload and pair of slopes (SI, rad).

    carriage, upper, boom, stick: the bodies (the stick with the payload at its tip);
    pivot: (x, y, z) of the boom pivot from the swing axis point, frame-3 axes (m); a4, a5:
    boom and stick lengths (m); gx, gy, gz: gravity in C (m/s^2); edges: per edge of
    :data:`~.footprint.FOOTPRINT_EDGES` its midpoint (px, py, pz) and axis (ax, ay, az) in C,
    six floats each, in that order; half_lengths: half of each edge's length (m), the
    reach of a line contact along it; payload: kg (information).
    """

    carriage: SpatialBody
    upper: SpatialBody
    boom: SpatialBody
    stick: SpatialBody
    pivot: tuple[float, float, float]
    a4: float
    a5: float
    gx: float
    gy: float
    gz: float
    edges: tuple[tuple[float, float, float, float, float, float], ...]
    half_lengths: tuple[float, float, float, float]
    payload: float


def _body(m: float, c: tuple[float, float, float], t: np.ndarray) -> SpatialBody:
    return SpatialBody(float(m), float(c[0]), float(c[1]), float(c[2]), float(t[0, 0]),
                       float(t[0, 1]), float(t[0, 2]), float(t[1, 1]), float(t[1, 2]),
                       float(t[2, 2]))


def _with_point_mass(m: float, c: np.ndarray, t: np.ndarray, mp: float, p: np.ndarray
                     ) -> tuple[float, np.ndarray, np.ndarray]:
    """A body and a point mass fixed to it, as one body: mass, centre, tensor about it."""
    if mp == 0.0:
        return m, c, t
    mt = m + mp
    ct = (m * c + mp * p) / mt

    def shift(mass: float, r: np.ndarray) -> np.ndarray:
        out: np.ndarray = mass * (float(r @ r) * np.eye(3) - np.outer(r, r))
        return out

    return mt, ct, t + shift(m, c - ct) + shift(mp, p - ct)


def pack_spatial(machine: Machine, payload_mass: float = 0.0, slope: float = 0.0,
                 cross_slope: float = 0.0) -> SpatialRec:
    """The :class:`SpatialRec` of a machine with its footprint and swing sections.

    payload_mass: kg at the stick tip; slope, cross_slope: rad
    (:func:`~.footprint.carriage_gravity`). The stick and the payload are one body, as
    :func:`~.dynamics.folded_stick` folds them in the plane (the same mass and centre). Raises
    ConfigError (:func:`~.footprint.require_swing`) for a machine without those sections.
    """
    sw = require_swing(machine)
    if payload_mass < 0.0 or not math.isfinite(payload_mass):
        raise ValueError(f"payload_mass must be finite and >= 0 kg, got {payload_mass!r}")
    ax, az = sw.axis
    a3 = np.array([ax, -machine.d3, az])       # the swing axis point in frame 3
    cc = np.array(sw.carriage_cg) - a3
    ci = np.array(sw.carriage_inertia, dtype=float)
    cu = np.array(sw.upper.cg) - a3
    boom, a4, a5 = machine.boom, machine.a4, machine.a5
    cb = np.array([a4 + boom.cg[0], boom.cg[1], 0.0])
    stick = machine.stick
    cs0 = np.array([a5 + stick.cg[0], stick.cg[1], 0.0])
    ms, cs, ts = _with_point_mass(stick.mass, cs0, np.array(sw.stick_inertia, dtype=float),
                                  payload_mass, np.array([a5, 0.0, 0.0]))
    folded = folded_stick(machine, payload_mass)
    assert abs(ms - folded.mass) <= 1e-9 * ms     # one payload law: the planar fold's
    g = carriage_gravity(machine.gravity, slope, cross_slope)
    polygon = support_polygon(machine)
    edges = tuple((float(e.point[0]), float(e.point[1]), float(e.point[2]), float(e.axis[0]),
                   float(e.axis[1]), float(e.axis[2])) for e in polygon)
    halves = tuple(0.5 * float(e.length) for e in polygon)
    p3 = -a3
    return SpatialRec(
        carriage=_body(sw.carriage_mass, (cc[0], cc[1], cc[2]), ci),
        upper=_body(sw.upper.mass, (cu[0], cu[1], cu[2]),
                    np.array(sw.upper.inertia, dtype=float)),
        boom=_body(boom.mass, (cb[0], cb[1], cb[2]), np.array(sw.boom_inertia, dtype=float)),
        stick=_body(ms, (cs[0], cs[1], cs[2]), ts),
        pivot=(float(p3[0]), float(p3[1]), float(p3[2])),
        a4=float(a4), a5=float(a5), gx=float(g[0]), gy=float(g[1]), gz=float(g[2]),
        edges=edges, half_lengths=(halves[0], halves[1], halves[2], halves[3]),
        payload=float(payload_mass))


def edge_index(name: str) -> int:
    """The index of an edge of :data:`~.footprint.FOOTPRINT_EDGES` by name."""
    if name not in FOOTPRINT_EDGES:
        raise ValueError(f"edge must be one of {', '.join(FOOTPRINT_EDGES)}, got {name!r}")
    return FOOTPRINT_EDGES.index(name)


def opposite_edge(edge: int) -> int:
    """The edge index across the footprint from ``edge``: the one that lands.

    Front and rear, left and right.
    """
    if edge not in (0, 1, 2, 3):
        raise ValueError(f"edge must be an index 0..3, got {edge!r}")
    return (1, 0, 3, 2)[edge]


# =========================================================================================
# Compiled: geometry of the chain, one Newton-Euler, eq. (1)
# =========================================================================================
@jit
def _axis_rotation(ax: float, ay: float, az: float, angle: float) -> np.ndarray:
    """Rotation matrix (3, 3) by ``angle`` (rad) about the unit axis (ax, ay, az)."""
    c = math.cos(angle)
    s = math.sin(angle)
    k = 1.0 - c
    r = np.empty((3, 3))
    r[0, 0] = c + ax * ax * k
    r[0, 1] = ax * ay * k - az * s
    r[0, 2] = ax * az * k + ay * s
    r[1, 0] = ay * ax * k + az * s
    r[1, 1] = c + ay * ay * k
    r[1, 2] = ay * az * k - ax * s
    r[2, 0] = az * ax * k - ay * s
    r[2, 1] = az * ay * k + ax * s
    r[2, 2] = c + az * az * k
    return r


@jit
def _body_tensor(b: SpatialBody) -> np.ndarray:
    t = np.empty((3, 3))
    t[0, 0] = b.ixx
    t[0, 1] = b.ixy
    t[0, 2] = b.ixz
    t[1, 0] = b.ixy
    t[1, 1] = b.iyy
    t[1, 2] = b.iyz
    t[2, 0] = b.ixz
    t[2, 1] = b.iyz
    t[2, 2] = b.izz
    return t


@jit
def _place(out_c: np.ndarray, out_i: np.ndarray, out_m: np.ndarray, k: int, b: SpatialBody,
           rot: np.ndarray, joint: np.ndarray) -> None:
    """Body ``k``: its centre (world) and tensor (world axes) from its frame and joint point."""
    local = np.array([b.cx, b.cy, b.cz])
    out_c[k] = joint + rot @ local
    out_i[k] = rot @ _body_tensor(b) @ rot.T
    out_m[k] = b.m


@jit
def chain_geometry(P: SpatialRec, hinge: int, qh: float, psi: float, q4: float, q5: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                              np.ndarray]:
    """The chain at (qh, psi, q4, q5) in C: (points, axes, centres, tensors, masses, tip).

    ``hinge``: the edge index (0..3, :data:`~.footprint.FOOTPRINT_EDGES`) the base turns on by
    ``qh`` (rad), or :data:`NO_HINGE` (the base at rest; ``qh`` is not read). Arrays over the
    n moving bodies (n = 4 with a hinge: carriage, upper structure, boom, stick; n = 3
    without): joint points (n, 3) m, joint axes (n, 3) unit, centres of mass (n, 3) m,
    inertia tensors about them (n, 3, 3) kg m^2 in C axes, masses (n,) kg; and the stick tip
    (3,) m.
    """
    n = 3 if hinge == NO_HINGE else 4
    pts = np.empty((n, 3))
    axs = np.empty((n, 3))
    cen = np.empty((n, 3))
    ten = np.empty((n, 3, 3))
    mas = np.empty(n)
    if hinge == NO_HINGE:
        rh = np.eye(3)
        org = np.zeros(3)
        k = 0
    else:
        e = P.edges[hinge]
        pe = np.array([e[0], e[1], e[2]])
        rh = _axis_rotation(e[3], e[4], e[5], qh)
        org = pe - rh @ pe                     # where the swing axis point O has moved
        pts[0] = pe
        axs[0] = np.array([e[3], e[4], e[5]])
        _place(cen, ten, mas, 0, P.carriage, rh, org)
        k = 1
    r3 = rh @ _axis_rotation(0.0, 1.0, 0.0, psi)
    pts[k] = org
    axs[k] = rh[:, 1]
    _place(cen, ten, mas, k, P.upper, r3, org)
    z3 = r3[:, 2]
    p3 = org + r3 @ np.array([P.pivot[0], P.pivot[1], P.pivot[2]])
    r4 = r3 @ _axis_rotation(0.0, 0.0, 1.0, q4)
    pts[k + 1] = p3
    axs[k + 1] = z3
    _place(cen, ten, mas, k + 1, P.boom, r4, p3)
    p5 = p3 + P.a4 * r4[:, 0]
    r5 = r3 @ _axis_rotation(0.0, 0.0, 1.0, q4 + q5)
    pts[k + 2] = p5
    axs[k + 2] = z3
    _place(cen, ten, mas, k + 2, P.stick, r5, p5)
    tip = p5 + P.a5 * r5[:, 0]
    return pts, axs, cen, ten, mas, tip


@jit
def rnea(pts: np.ndarray, axs: np.ndarray, cen: np.ndarray, ten: np.ndarray, mas: np.ndarray,
         qd: np.ndarray, qdd: np.ndarray, g: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Recursive Newton-Euler of a chain of revolute joints on a fixed base (world frame C).

    Arguments as :func:`chain_geometry` returns them, the joint rates ``qd`` (n,) rad/s and
    accelerations ``qdd`` (n,) rad/s^2, gravity ``g`` (3,) m/s^2. Returns (tau, f0, n0): the
    joint torques (n,) N m that give the chain these accelerations, and the force (3,) N and
    moment (3,) N m about the first joint point that the base exerts on the chain (the chain
    exerts minus that on the base).

    Outward, per body i with ``omega_i = omega_{i-1} + qd_i z_i``,
    ``alpha_i = alpha_{i-1} + qdd_i z_i + omega_{i-1} x qd_i z_i``, the joint point's
    acceleration carried along the parent body and the centre's
    ``a_c = a_P + alpha x r + omega x (omega x r)``; inward, the force
    ``f_i = m_i (a_c - g) + f_{i+1}`` and the moment about the joint point
    ``n_i = I alpha + omega x I omega + r_c x m_i (a_c - g) + n_{i+1} + (P_{i+1} - P_i) x f_{i+1}``;
    ``tau_i = z_i . n_i``.
    """
    n = mas.shape[0]
    w = np.zeros(3)
    al = np.zeros(3)
    ap = np.zeros(3)
    ws = np.empty((n, 3))
    als = np.empty((n, 3))
    acs = np.empty((n, 3))
    for i in range(n):
        if i > 0:
            d = pts[i] - pts[i - 1]
            ap = ap + np.cross(al, d) + np.cross(w, np.cross(w, d))
        z = axs[i]
        al = al + qdd[i] * z + np.cross(w, qd[i] * z)
        w = w + qd[i] * z
        r = cen[i] - pts[i]
        acs[i] = ap + np.cross(al, r) + np.cross(w, np.cross(w, r))
        ws[i] = w
        als[i] = al
    tau = np.empty(n)
    f = np.zeros(3)
    mom = np.zeros(3)
    for i in range(n - 1, -1, -1):
        fi = mas[i] * (acs[i] - g)
        ii = ten[i]
        mom_next = mom
        if i < n - 1:
            mom_next = mom + np.cross(pts[i + 1] - pts[i], f)
        mom = (ii @ als[i] + np.cross(ws[i], ii @ ws[i]) + np.cross(cen[i] - pts[i], fi)
               + mom_next)
        f = f + fi
        tau[i] = axs[i] @ mom
    return tau, f, mom


@jit
def chain_terms(P: SpatialRec, hinge: int, q: np.ndarray, qd: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """(D, h) of eq. (1) for the chain: ``D(q) qdd + h(q, qd) = tau``.

    ``hinge``: an edge index (q = (qh, psi, q4, q5), n = 4) or :data:`NO_HINGE` (the base at
    rest, q = (psi, q4, q5), n = 3); qd: the rates (n,) rad/s. D (n, n) kg m^2 by columns of
    :func:`rnea` with a unit acceleration, no rates and no gravity; h (n,) N m, the
    centrifugal, Coriolis and gravity torques (:func:`rnea` with no acceleration).
    """
    if hinge == NO_HINGE:
        pts, axs, cen, ten, mas, _ = chain_geometry(P, hinge, 0.0, q[0], q[1], q[2])
    else:
        pts, axs, cen, ten, mas, _ = chain_geometry(P, hinge, q[0], q[1], q[2], q[3])
    n = mas.shape[0]
    g = np.array([P.gx, P.gy, P.gz])
    zero = np.zeros(n)
    h = rnea(pts, axs, cen, ten, mas, qd, zero, g)[0]
    d = np.empty((n, n))
    unit = np.zeros(n)
    for j in range(n):
        unit[j] = 1.0
        d[:, j] = rnea(pts, axs, cen, ten, mas, zero, unit, np.zeros(3))[0]
        unit[j] = 0.0
    return d, h


@jit
def rest_edge_moments(P: SpatialRec, psi: float, q4: float, q5: float, qd: np.ndarray,
                      qdd: np.ndarray) -> np.ndarray:
    """The moment (4,) N m about each edge line of the resting base (> 0: stable).

    psi, q4, q5: rad; qd, qdd: (3,) their rates and accelerations. The wrench the upper
    structure with the arm exerts on the carriage at the swing axis point, with the
    carriage's weight, resolved about each edge line (:mod:`.footprint`'s edge moment).
    """
    pts, axs, cen, ten, mas, _ = chain_geometry(P, NO_HINGE, 0.0, psi, q4, q5)
    g = np.array([P.gx, P.gy, P.gz])
    _, f0, n0 = rnea(pts, axs, cen, ten, mas, qd, qdd, g)
    b = P.carriage
    cc = np.array([b.cx, b.cy, b.cz])
    wc = b.m * g
    out = np.empty(4)
    for k in range(4):
        e = P.edges[k]
        pe = np.array([e[0], e[1], e[2]])
        a = np.array([e[3], e[4], e[5]])
        m = -n0 + np.cross(pe, f0) + np.cross(cc - pe, wc)   # n0 is about O, the origin
        out[k] = a @ m
    return out


@jit
def mechanical_energy(P: SpatialRec, hinge: int, q: np.ndarray, qd: np.ndarray) -> float:
    """Kinetic plus potential energy (J) of the chain, potential zero at the origin."""
    d, _ = chain_terms(P, hinge, q, np.zeros(q.shape[0]))
    if hinge == NO_HINGE:
        geo = chain_geometry(P, hinge, 0.0, q[0], q[1], q[2])
    else:
        geo = chain_geometry(P, hinge, q[0], q[1], q[2], q[3])
    cen, mas = geo[2], geo[4]
    g = np.array([P.gx, P.gy, P.gz])
    pot = 0.0
    for i in range(mas.shape[0]):
        pot -= mas[i] * (g @ cen[i])
    return float(0.5 * (qd @ (d @ qd)) + pot)


@jit
def _jacobians(pts: np.ndarray, axs: np.ndarray, cen: np.ndarray, first: int
               ) -> tuple[np.ndarray, np.ndarray]:
    """The velocity Jacobians of the four bodies for the joints ``first``..3 of a hinge chain.

    Returns (Jv, Jw), each (4, 4 - first, 3): the centre's velocity and the angular velocity
    of body i per unit rate of joint j (zero for a joint after the body, and the carriage's
    rows zero when the hinge is not among the joints: the base at rest).
    """
    nj = 4 - first
    jv = np.zeros((4, nj, 3))
    jw = np.zeros((4, nj, 3))
    for j in range(nj):
        k = first + j
        for i in range(k, 4):
            jv[i, j] = np.cross(axs[k], cen[i] - pts[k])
            jw[i, j] = axs[k]
    return jv, jw


@jit
def impact_matrices(P: SpatialRec, before: int, after: int, psi: float, q4: float, q5: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """(K, D) of the plastic impact (A13) of a base that turned on edge ``before`` and lands.

    At the landing the base is back on the footprint (hinge angle 0). The motions open after
    it are those of the chain on edge ``after`` (an edge index: the base may turn on that edge)
    or, for :data:`NO_HINGE`, of the arm on the resting base. The contact impulse acts where
    those motions leave the ground still, so it does no work on them and the momentum along
    each of them is kept: ``D qd_after = K qd_before``, with D (n, n) the mass matrix of the
    chain after and K (n, 4) the cross inertia ``sum_i m_i Jv_a^T Jv_b + Jw_a^T I_i Jw_b``
    between its motions and the chain's before (n = 4 on an edge, 3 at rest: psi, q4, q5).
    This is (A13)'s D-orthogonal projection of the velocity before onto the motions after.
    """
    pts_b, axs_b, cen, ten, mas, _ = chain_geometry(P, before, 0.0, psi, q4, q5)
    jv_b, jw_b = _jacobians(pts_b, axs_b, cen, 0)
    if after == NO_HINGE:
        jv_a, jw_a = _jacobians(pts_b, axs_b, cen, 1)
    else:
        pts_a, axs_a, _, _, _, _ = chain_geometry(P, after, 0.0, psi, q4, q5)
        jv_a, jw_a = _jacobians(pts_a, axs_a, cen, 0)
    na = jv_a.shape[1]
    k = np.zeros((na, 4))
    d = np.zeros((na, na))
    for i in range(4):
        for a in range(na):
            iwa = ten[i] @ jw_a[i, a]
            for b in range(4):
                k[a, b] += mas[i] * (jv_a[i, a] @ jv_b[i, b]) + jw_b[i, b] @ iwa
            for b in range(na):
                d[a, b] += mas[i] * (jv_a[i, a] @ jv_a[i, b]) + jw_a[i, b] @ iwa
    return k, d
