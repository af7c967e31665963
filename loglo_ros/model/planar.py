"""Fast closed-form evaluation of the planar phase models for the integrator.

The same models as :mod:`loglo_ros.model.dynamics` (tested equal to ~1e-9), without DH matrices:
a planar chain of revolute joints, optionally after two world-fixed prismatic joints (the
virtual links of the five-link model, along the ground x and y). Body i (revolute) turns by
phi_i = q_1 + ... + q_i (revolute q's only) about its proximal joint P_i; its centre of mass is
c_i = P_i + Rot(phi_i) s_i and the next joint P_{i+1} = P_i + Rot(phi_i) l_i, with s_i, l_i
constant vectors (m) in the body frame.

For a revolute joint j and body p >= j the centre-of-mass Jacobian column is z x (c_p - P_j),
so (with r_pj = c_p - P_j)

- D_jk = sum_{p >= max(j, k)} m_p r_pj . r_pk + I_p,
- (C v + H)_j = sum_{p >= j} m_p r_pj x (a_p - g), where a_p is the acceleration of c_p at zero
  joint accelerations (centripetal terms only: -sum omega_k^2 Rot(phi_k) l_k - omega_p^2 ...),

and for the prismatic joints the columns are the unit vectors. Plain Python floats throughout:
one evaluation of D, C v + H and the accelerations for n = 3 costs a few microseconds
(``benchmarks/bench_planar.py``).

Phase-model constructors mirror :mod:`loglo_ros.model.dynamics`: :func:`phase1_model`
(q4, q5; world frame = frame 3), :func:`phase2_model` (q3, q4, q5; world = ground frame at the
edge), :func:`five_link_model` (q1..q5; world = ground frame at edge A's resting point).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .dynamics import folded_stick
from .kinematics import FRONT, check_edge
from .params import Machine

__all__ = [
    "PlanarModel",
    "five_link_model",
    "phase1_model",
    "phase2_model",
    "solve2",
    "solve3",
]


@dataclass(frozen=True)
class PlanarModel:
    """A planar chain: ``n_prismatic`` (0 or 2) leading translations, then revolute bodies.

    masses (kg), inertias (kg m^2 about the centre of mass), coms = s_i and links = l_i (m, body
    frame, from the body's proximal joint), origin (m): the first revolute joint's world
    position when there are no prismatic joints (the prismatic q's add to it otherwise).
    """

    masses: tuple[float, ...]
    inertias: tuple[float, ...]
    coms: tuple[tuple[float, float], ...]
    links: tuple[tuple[float, float], ...]
    n_prismatic: int = 0
    origin: tuple[float, float] = (0.0, 0.0)

    @property
    def n(self) -> int:
        """Degrees of freedom."""
        return self.n_prismatic + len(self.masses)

    @property
    def total_mass(self) -> float:
        """Sum of the body masses (kg)."""
        return sum(self.masses)

    # -- geometry ---------------------------------------------------------------------------
    def _pose(self, q: Sequence[float], v: Sequence[float]):
        """Joint points P, centres c and centripetal accelerations a of each revolute body."""
        npr = self.n_prismatic
        if npr:
            x, y = self.origin[0] + q[0], self.origin[1] + q[1]
        else:
            x, y = self.origin
        jax = jay = 0.0
        phi = w = 0.0
        pts = []
        cs = []
        acc = []
        for i in range(len(self.masses)):
            phi += q[npr + i]
            w += v[npr + i]
            c, s = math.cos(phi), math.sin(phi)
            sx, sy = self.coms[i]
            lx, ly = self.links[i]
            rx, ry = c * sx - s * sy, s * sx + c * sy
            w2 = w * w
            pts.append((x, y))
            cs.append((x + rx, y + ry))
            acc.append((jax - w2 * rx, jay - w2 * ry))
            bx, by = c * lx - s * ly, s * lx + c * ly
            x += bx
            y += by
            jax -= w2 * bx
            jay -= w2 * by
        return pts, cs, acc

    def com_positions(self, q: Sequence[float]) -> list[tuple[float, float]]:
        """World centres of mass of the revolute bodies (m)."""
        return self._pose(q, [0.0] * self.n)[1]

    def joint_positions(self, q: Sequence[float]) -> list[tuple[float, float]]:
        """World positions (m) of the revolute joints and, last, of the chain's tip."""
        pts, _, _ = self._pose(q, [0.0] * self.n)
        npr = self.n_prismatic
        x, y = pts[-1]
        phi = sum(q[npr:])
        lx, ly = self.links[-1]
        c, s = math.cos(phi), math.sin(phi)
        return pts + [(x + c * lx - s * ly, y + s * lx + c * ly)]

    # -- dynamics -----------------------------------------------------------------------------
    def terms(self, q: Sequence[float], v: Sequence[float],
              g: Sequence[float]) -> tuple[list[list[float]], list[float]]:
        """(D, C v + H) as nested lists of floats; g = (gx, gy) in the world frame (m/s^2)."""
        pts, cs, acc = self._pose(q, v)
        gx, gy = g[0], g[1]
        ms = self.masses
        ins = self.inertias
        nr = len(ms)
        npr = self.n_prismatic
        n = npr + nr
        d = [[0.0] * n for _ in range(n)]
        b = [0.0] * n
        # r[j][p] = c_p - P_j for p >= j
        for j in range(nr):
            pjx, pjy = pts[j]
            bj = 0.0
            for p in range(j, nr):
                m = ms[p]
                rx, ry = cs[p][0] - pjx, cs[p][1] - pjy
                fx, fy = acc[p][0] - gx, acc[p][1] - gy
                bj += m * (rx * fy - ry * fx)
            b[npr + j] = bj
            for k in range(j, nr):
                pkx, pky = pts[k]
                djk = 0.0
                for p in range(k, nr):
                    cx, cy = cs[p]
                    djk += ms[p] * ((cx - pjx) * (cx - pkx) + (cy - pjy) * (cy - pky)) + ins[p]
                d[npr + j][npr + k] = djk
                d[npr + k][npr + j] = djk
        if npr:
            mt = sum(ms)
            d[0][0] = mt
            d[1][1] = mt
            bx = by = 0.0
            for p in range(nr):
                bx += ms[p] * (acc[p][0] - gx)
                by += ms[p] * (acc[p][1] - gy)
            b[0], b[1] = bx, by
            for k in range(nr):
                pkx, pky = pts[k]
                sx = sy = 0.0
                for p in range(k, nr):
                    sx -= ms[p] * (cs[p][1] - pky)
                    sy += ms[p] * (cs[p][0] - pkx)
                d[0][npr + k] = d[npr + k][0] = sx
                d[1][npr + k] = d[npr + k][1] = sy
        return d, b

    def mass_matrix(self, q: Sequence[float]) -> np.ndarray:
        """D(q) as an (n, n) array."""
        return np.array(self.terms(q, [0.0] * self.n, (0.0, 0.0))[0])

    def bias(self, q: Sequence[float], v: Sequence[float], g: Sequence[float]) -> np.ndarray:
        """C(q, v) v + H(q) as an (n,) array."""
        return np.array(self.terms(q, v, g)[1])

    def accelerations(self, q: Sequence[float], v: Sequence[float], tau: Sequence[float],
                      g: Sequence[float]) -> list[float]:
        """Forward dynamics a = D^-1 (tau - C v - H): a list of n floats."""
        d, b = self.terms(q, v, g)
        rhs = [tau[i] - b[i] for i in range(len(b))]
        n = len(b)
        if n == 2:
            return list(solve2(d, rhs))
        if n == 3:
            return list(solve3(d, rhs))
        return list(np.linalg.solve(np.array(d), np.array(rhs)))

    def kinetic_energy(self, q: Sequence[float], v: Sequence[float]) -> float:
        """v^T D v / 2 (J)."""
        d = self.terms(q, v, (0.0, 0.0))[0]
        n = self.n
        return 0.5 * sum(v[i] * d[i][j] * v[j] for i in range(n) for j in range(n))

    def potential_energy(self, q: Sequence[float], g: Sequence[float]) -> float:
        """-sum m_p g . c_p (J), zero at the world origin (same datum as dynamics.py)."""
        cs = self.com_positions(q)
        return -sum(m * (g[0] * c[0] + g[1] * c[1]) for m, c in zip(self.masses, cs, strict=True))

    def energy(self, q: Sequence[float], v: Sequence[float], g: Sequence[float]) -> float:
        """Total mechanical energy (J)."""
        return self.kinetic_energy(q, v) + self.potential_energy(q, g)


def solve2(d: Sequence[Sequence[float]], r: Sequence[float]) -> tuple[float, float]:
    """Solve a 2x2 system by Cramer's rule (D is symmetric positive definite here)."""
    a, b, c, e = d[0][0], d[0][1], d[1][0], d[1][1]
    det = a * e - b * c
    return ((e * r[0] - b * r[1]) / det, (a * r[1] - c * r[0]) / det)


def solve3(d: Sequence[Sequence[float]], r: Sequence[float]) -> tuple[float, float, float]:
    """Solve a 3x3 system by the adjugate (D symmetric positive definite here)."""
    (a, b, c), (e, f, h), (k, m, p) = d
    c00 = f * p - h * m
    c01 = h * k - e * p
    c02 = e * m - f * k
    det = a * c00 + b * c01 + c * c02
    c10 = c * m - b * p
    c11 = a * p - c * k
    c12 = b * k - a * m
    c20 = b * h - c * f
    c21 = c * e - a * h
    c22 = a * f - b * e
    r0, r1, r2 = r
    return ((c00 * r0 + c10 * r1 + c20 * r2) / det,
            (c01 * r0 + c11 * r1 + c21 * r2) / det,
            (c02 * r0 + c12 * r1 + c22 * r2) / det)


# -- phase models ------------------------------------------------------------------------------

def _arm(machine: Machine, payload_mass: float):
    boom = machine.boom
    stick = folded_stick(machine, payload_mass)
    a4, a5 = machine.a4, machine.a5
    masses = (boom.mass, stick.mass)
    inertias = (boom.inertia, stick.inertia)
    # DH frames 4 and 5 sit at the distal ends: from the proximal joint, s = (a + x, y).
    coms = ((a4 + boom.cg[0], boom.cg[1]), (a5 + stick.cg[0], stick.cg[1]))
    links = ((a4, 0.0), (a5, 0.0))
    return masses, inertias, coms, links


def _base(machine: Machine, edge: str):
    e = machine.edges.front if check_edge(edge) == FRONT else machine.edges.rear
    b = machine.base
    com = (b.cg[0] - e[0], b.cg[1] - e[1])
    link = (-e[0], -e[1])
    return b.mass, b.inertia, com, link


def phase1_model(machine: Machine, payload_mass: float = 0.0) -> PlanarModel:
    """Phase 1 (n = 2): q = (q4, q5), world frame = frame 3; use g in frame 3."""
    masses, inertias, coms, links = _arm(machine, payload_mass)
    return PlanarModel(masses, inertias, coms, links)


def phase2_model(machine: Machine, edge: str, payload_mass: float = 0.0) -> PlanarModel:
    """Phase 2a ("rear") / 2b ("front"), n = 3: q = (q3, q4, q5), world = ground frame at edge."""
    masses, inertias, coms, links = _arm(machine, payload_mass)
    bm, bi, bc, bl = _base(machine, edge)
    return PlanarModel((bm,) + masses, (bi,) + inertias, (bc,) + coms, (bl,) + links)


def five_link_model(machine: Machine, edge_a: str, payload_mass: float = 0.0) -> PlanarModel:
    """Five-link PPRRR model (n = 5): q1, q2 edge A's ground position, then q3, q4, q5."""
    masses, inertias, coms, links = _arm(machine, payload_mass)
    bm, bi, bc, bl = _base(machine, edge_a)
    return PlanarModel((bm,) + masses, (bi,) + inertias, (bc,) + coms, (bl,) + links,
                       n_prismatic=2)
