"""The base striking the ground: plastic impact (A13) and the reset map of algorithm step 5.

(A13), with the inverse that eqs. (6) and (9) lose in print (NOTES.md):

    dq = D^-1 J^T (J D^-1 J^T)^-1 dx_b,   dx_b = -J v_before   (plastic: J v_after = 0),

the D-orthogonal projection of v_before onto the constraint's null space, so kinetic energy
never increases. :func:`base_impact` applies it to a base that turned on edge A (phase 2) and
comes back to tilt 0 so that edge B strikes the ground: the phase-2 state is mapped to the
five-link state (edge A at the ground origin, at rest), J is eq. (8) for point B, and step 5
decides what follows:

- the base rate after the impact is negligible (``machine.impact.rest_rate_tolerance``) or edge
  A would move into the ground: the machine rests on both edges (phase 1). The two-edge plastic
  impact (q1, q2, q3 rates all zero) gives the arm rates; since its constraint space lies inside
  the one-edge space, projecting v_before directly equals projecting the one-edge result.
- otherwise it turns on edge B (rocking), with the phase-2 state of the other edge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .dynamics import edge_b_offset
from .kinematics import FRONT, check_edge, other_edge
from .modes import ImpactOutcome, Phase
from .params import Machine
from .planar import PlanarModel, five_link_model
from .spatial import NO_HINGE, SpatialRec, impact_matrices, opposite_edge

__all__ = [
    "ImpactResult",
    "arm_locked_impact",
    "base_impact",
    "constrained_impact",
    "FootprintImpact",
    "edge_b_jacobian",
    "five_link_state",
    "footprint_impact",
    "impact_outcome",
    "plastic_impact",
    "plastic_impulse",
]


#: the rows of J that fix edge A (q1 and q2 rates), for the two-edge impact
_EDGE_A_ROWS = np.eye(5)[:2]
_EDGE_A_ROWS.flags.writeable = False


def plastic_impulse(d: np.ndarray, j: np.ndarray,
                    v_before: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(v_after, lambda): (A13) for a plastic impact, and the contact impulse (N s).

    d: (n, n) mass matrix, j: (m, n) contact Jacobian of full row rank, v_before: (n,).
    The generalized impulse is J^T lambda = D (v_after - v_before).
    """
    d = np.asarray(d, dtype=float)
    j = np.atleast_2d(np.asarray(j, dtype=float))
    v = np.asarray(v_before, dtype=float)
    dinv_jt = np.linalg.solve(d, j.T)
    lam = np.linalg.solve(j @ dinv_jt, -(j @ v))
    return v + dinv_jt @ lam, lam


def plastic_impact(d: np.ndarray, j: np.ndarray, v_before: np.ndarray) -> np.ndarray:
    """v_after = v_before + D^-1 J^T (J D^-1 J^T)^-1 (-J v_before), eq. (A13)."""
    return plastic_impulse(d, j, v_before)[0]


def edge_b_jacobian(machine: Machine, edge_a: str, q3: float) -> np.ndarray:
    """J (2 x 5) of edge B in the five-link model, eq. (8) in signed form for either edge A.

    With B - A = (lx, ly) in frame 3: x_b = q1 + lx cos q3 - ly sin q3,
    y_b = q2 + lx sin q3 + ly cos q3 (eq. (7) with l1 = lx, ly = 0 for A the rear edge).
    """
    lx, ly = edge_b_offset(machine, edge_a)
    c, s = math.cos(q3), math.sin(q3)
    return np.array([[1.0, 0.0, -lx * s - ly * c, 0.0, 0.0],
                     [0.0, 1.0, lx * c - ly * s, 0.0, 0.0]])


@dataclass(frozen=True, eq=False)
class ImpactResult:
    """What an impact of edge B did.

    Five-link velocities (q1..q5 rates) before and after, the generalized impulse D dq (N s,
    N m s), the ground's contact impulse (N s, ground frame): (x, y) at edge B when the base
    goes on turning on B; (x, y at A, y at B) when it comes to rest on both edges (the
    horizontal share between the edges is indeterminate, all of it is reported at A), the
    kinetic energies (J), and what follows: ``phase`` with its model's state ``q``, ``v``
    (phase 1: (q4, q5); phase 2: (q3, q4, q5) about ``pivot_edge``).
    """

    edge_a: str
    edge_b: str
    v_before: np.ndarray
    v_after: np.ndarray
    impulse: np.ndarray
    contact_impulse: np.ndarray
    kinetic_energy_before: float
    kinetic_energy_after: float
    phase: Phase
    pivot_edge: str | None
    q: tuple[float, ...]
    v: tuple[float, ...]
    rests: bool


def five_link_state(q: Sequence[float],
                    v: Sequence[float]) -> tuple[list[float], list[float]]:
    """Map a phase-2 state (q3, q4, q5), rates, about edge A to the five-link state.

    Edge A is pinned at the ground-frame origin before the impact: q1 = q2 = 0 and their rates
    are zero; q3 (= -base_tilt) and the arm carry over unchanged.
    """
    return ([0.0, 0.0, float(q[0]), float(q[1]), float(q[2])],
            [0.0, 0.0, float(v[0]), float(v[1]), float(v[2])])


def base_impact(machine: Machine, edge_a: str, q: Sequence[float], v: Sequence[float],
                payload_mass: float, *, rest_rate_tolerance: float | None = None,
                model: PlanarModel | None = None) -> ImpactResult:
    """Reset map of a phase-2 base (turning on ``edge_a``) whose edge B hits the ground.

    q = (q3, q4, q5) (rad), v = their rates (rad/s) of the phase-2 model about ``edge_a``, at
    the impact (q3 about 0). Returns the post-impact phase and state (algorithm step 5).
    ``model``: :func:`~.planar.five_link_model` of ``edge_a`` and ``payload_mass`` if the
    caller keeps one (building it is most of the cost of an impact), else built here.
    """
    check_edge(edge_a)
    edge_b = other_edge(edge_a)
    tol = machine.impact.rest_rate_tolerance if rest_rate_tolerance is None \
        else float(rest_rate_tolerance)
    q3, q4, q5 = (float(x) for x in q)
    qf, vl = five_link_state(q, v)
    vf = np.array(vl)
    if model is None:
        model = five_link_model(machine, edge_a, payload_mass)
    d = model.mass_matrix(qf)
    jb = edge_b_jacobian(machine, edge_a, q3)
    v_one, lam_one = plastic_impulse(d, jb, vf)
    ke_before = 0.5 * float(vf @ d @ vf)

    w3 = float(v_one[2])
    # edge A's normal velocity after turning on B: up (> 0) means the base lifts edge A
    a_normal = float(v_one[1])
    rests = abs(w3) < tol or a_normal < 0.0
    if rests:
        # edge A fixed (x and y) and edge B's normal velocity zero: the base cannot move.
        # lambda = (horizontal impulse, all assigned to A; normal at A; normal at B)
        jab = np.vstack([_EDGE_A_ROWS, jb[1:2]])
        v_after, lam = plastic_impulse(d, jab, vf)
        v_after[:3] = 0.0  # exactly zero (they are to rounding)
        phase = Phase.STABLE
        pivot: str | None = None
        state_q: tuple[float, ...] = (q4, q5)
        state_v: tuple[float, ...] = (float(v_after[3]), float(v_after[4]))
    else:
        v_after, lam = v_one, lam_one
        phase = Phase.TIP_FRONT if edge_b == FRONT else Phase.TIP_REAR
        pivot = edge_b
        state_q = (q3, q4, q5)
        state_v = (w3, float(v_after[3]), float(v_after[4]))
    ke_after = 0.5 * float(v_after @ d @ v_after)
    return ImpactResult(edge_a=edge_a, edge_b=edge_b, v_before=vf, v_after=v_after,
                        impulse=d @ (v_after - vf), contact_impulse=lam,
                        kinetic_energy_before=ke_before, kinetic_energy_after=ke_after,
                        phase=phase, pivot_edge=pivot, q=state_q, v=state_v, rests=rests)


def arm_locked_impact(machine: Machine, edge: Phase, model: PlanarModel, q4: float, q5: float,
                      w: float, v4: float, v5: float) -> ImpactOutcome:
    """(A13) with the arm rates held (kinematic mode): the base turning on ``edge`` lands.

    ``model``: the five-link model of ``edge`` (:func:`~.planar.five_link_model`) at tilt 0,
    q = (0, 0, 0, q4, q5), v = (0, 0, -w, v4, v5). The contact of the free edge and the arm's
    prescribed rates are the constraints; step 5 as :func:`base_impact`.
    """
    q = (0.0, 0.0, 0.0, q4, q5)
    vb = np.array([0.0, 0.0, -w, v4, v5])
    D: np.ndarray = np.array(model.terms(q, vb.tolist(), (0.0, 0.0))[0])
    ea = machine.edges.front if edge is Phase.TIP_FRONT else machine.edges.rear
    eb = machine.edges.rear if edge is Phase.TIP_FRONT else machine.edges.front
    lx, ly = eb[0] - ea[0], eb[1] - ea[1]
    J = np.array([[1.0, 0.0, -ly, 0.0, 0.0], [0.0, 1.0, lx, 0.0, 0.0],
                  [0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 1.0]])
    target = np.array([0.0, 0.0, v4, v5])
    va, impulse = constrained_impact(D, J, vb, target)
    ke0 = 0.5 * float(vb @ D @ vb)
    a_normal = va[1]
    w_after = -va[2]
    tol = machine.impact.rest_rate_tolerance
    if a_normal < 0.0 or abs(w_after) < tol:
        Jr = np.eye(5)
        vr, imp_r = constrained_impact(D, Jr, vb, np.array([0.0, 0.0, 0.0, v4, v5]))
        ke1 = 0.5 * float(vr @ D @ vr)
        return ImpactOutcome(Phase.STABLE, 0.0, v4, v5, ke0, ke1,
                             (float(imp_r[0]), float(imp_r[1])))
    ke1 = 0.5 * float(va @ D @ va)
    after = Phase.TIP_REAR if edge is Phase.TIP_FRONT else Phase.TIP_FRONT
    return ImpactOutcome(after, float(w_after), float(va[3]), float(va[4]), ke0, ke1,
                         (float(impulse[0]), float(impulse[1])))


def impact_outcome(r: ImpactResult) -> ImpactOutcome:
    """The phase machine's :class:`~.modes.ImpactOutcome` of a :func:`base_impact` result.

    Velocities in the coordinates (tilt, q4, q5) (the tilt rate is minus the chain's q3 rate).
    """
    lam = r.contact_impulse
    if r.rests:
        return ImpactOutcome(Phase.STABLE, 0.0, float(r.v[0]), float(r.v[1]),
                             r.kinetic_energy_before, r.kinetic_energy_after,
                             (float(lam[0]), float(lam[1])))
    return ImpactOutcome(r.phase, -float(r.v[0]), float(r.v[1]), float(r.v[2]),
                         r.kinetic_energy_before, r.kinetic_energy_after,
                         (float(lam[0]), float(lam[1])))


def constrained_impact(D: np.ndarray, J: np.ndarray, v: np.ndarray, target: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """Impulsive velocity change making J v_after = target: eq.

    (A13) generalised, dv = D^-1 J^T (J D^-1 J^T)^-1 (target - J v). Returns (v_after, impulse
    lambda).
    """
    Dinv_Jt = np.linalg.solve(D, J.T)
    lam = np.linalg.solve(J @ Dinv_Jt, target - J @ v)
    return v + Dinv_Jt @ lam, lam


@dataclass(frozen=True, eq=False)
class FootprintImpact:
    """What the landing of a base that turned on an edge of the footprint did (3D, step 5).

    edge: the edge index it turned on; lands: the edge that struck the ground (the opposite
    one); pivot: the edge index it turns on after the impact (rocking: ``lands``) or None
    (at rest on the footprint); qd_before: (hinge, psi, q4, q5) rates before (rad/s);
    qd_after: the rates after, in the same order (hinge rate about ``pivot``'s axis, 0 at
    rest; the swing's 0 when it is braked); kinetic energies before and after (J).
    """

    edge: int
    lands: int
    pivot: int | None
    qd_before: np.ndarray
    qd_after: np.ndarray
    kinetic_energy_before: float
    kinetic_energy_after: float


def footprint_impact(rec: SpatialRec, edge: int, psi: float, q4: float, q5: float,
                     qd: Sequence[float], *, swing_locked: bool, rest_rate_tolerance: float
                     ) -> FootprintImpact:
    """Reset map of a base turning on ``edge`` whose opposite edge strikes the ground (3D).

    The planar :func:`base_impact` on any edge of the footprint: (A13) as the D-orthogonal
    projection of the rates before onto the motions the ground leaves open
    (:func:`~.spatial.impact_matrices`). First the base may go on turning on the edge that
    landed; if its rate about that edge is below ``rest_rate_tolerance`` (rad/s) or would
    press the far side (the edge it turned on) into the ground, the base comes to rest on the
    footprint and the arm keeps the rates of the plastic impact on the whole footprint (the
    planar step 5). ``qd``: (hinge, psi, q4, q5) rates before (rad/s); ``swing_locked``: the
    swing brake holds (the swing's rate stays 0: its column is left out of both sides, the
    brake takes the impulse about the swing axis).
    """
    v = np.array([float(x) for x in qd])
    keep = np.array([0, 2, 3]) if swing_locked else np.arange(4)
    if swing_locked:
        v[1] = 0.0
    lands = opposite_edge(edge)
    k, d = impact_matrices(rec, edge, lands, psi, q4, q5)
    _, d_before = impact_matrices(rec, edge, edge, psi, q4, q5)
    ke_before = 0.5 * float(v @ d_before @ v)
    ks, ds = k[np.ix_(keep, keep)], d[np.ix_(keep, keep)]
    after = np.zeros(4)
    after[keep] = np.linalg.solve(ds, ks @ v[keep])
    # the hinge angle about an edge is < 0 when lifted: a negative rate lifts the base
    rests = abs(after[0]) < rest_rate_tolerance or after[0] > 0.0
    pivot: int | None = lands
    if rests:
        kr, dr = impact_matrices(rec, edge, NO_HINGE, psi, q4, q5)
        keep_r = keep[1:] - 1                  # (psi, q4, q5) rows of the rest chain
        after = np.zeros(4)
        after[keep_r + 1] = np.linalg.solve(dr[np.ix_(keep_r, keep_r)], kr[np.ix_(keep_r, keep)]
                                            @ v[keep])
        ke_after = 0.5 * float(after[1:] @ dr @ after[1:])
        pivot = None
    else:
        ke_after = 0.5 * float(after @ d @ after)
    return FootprintImpact(edge, lands, pivot, v, after, ke_before, ke_after)
