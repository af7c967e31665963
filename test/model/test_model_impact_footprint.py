"""The base landing on its footprint in 3D (impact.footprint_impact, spatial.impact_matrices).

The plastic impact (A13) of a base that turned on any edge: the planar impact as its special
case (swing 0, braked), the kinetic energy never growing, the angular momentum about the edge
that lands kept (the contact impulse acts on that line), the swing brake taking the impulse
about the swing axis, and the rest outcome equal to the projection straight onto the resting
base (the constraint spaces are nested, as in the plane).
"""

import math

import numpy as np
import pytest

from loglo_ros.model.impact import base_impact, footprint_impact
from loglo_ros.model.spatial import (
    NO_HINGE,
    chain_geometry,
    chain_terms,
    edge_index,
    impact_matrices,
    opposite_edge,
    pack_spatial,
)


def _arm(rng, machine):
    lo4, hi4 = machine.limits.boom_angle
    lo5, hi5 = machine.limits.stick_angle
    return float(rng.uniform(lo4, hi4)), float(rng.uniform(lo5, hi5))


@pytest.mark.parametrize("edge", ["front", "rear"])
def test_at_swing_zero_braked_it_is_the_planar_impact(machine, edge):
    rng = np.random.default_rng(30)
    load = 3000.0
    rec = pack_spatial(machine, load, 0.0, 0.0)
    tol = machine.impact.rest_rate_tolerance
    sign = -1.0 if edge == "front" else 1.0          # hinge rate = sign * tilt rate
    outcomes = set()
    for _ in range(30):
        q4, q5 = _arm(rng, machine)
        # landing: the tilt goes back to 0 (front: tilt > 0 falling, rear: tilt < 0 rising)
        w = -sign * -float(rng.uniform(0.01, 0.6))
        v4, v5 = rng.uniform(-1.0, 1.0, 2)
        planar = base_impact(machine, edge, (0.0, q4, q5), (-w, v4, v5), load)
        got = footprint_impact(rec, edge_index(edge), 0.0, q4, q5, [sign * w, 0.0, v4, v5],
                               swing_locked=True, rest_rate_tolerance=tol)
        assert got.kinetic_energy_before == pytest.approx(planar.kinetic_energy_before,
                                                          rel=1e-9)
        assert got.kinetic_energy_after == pytest.approx(planar.kinetic_energy_after,
                                                         rel=1e-9, abs=1e-6)
        if planar.rests:
            assert got.pivot is None
            np.testing.assert_allclose(got.qd_after[2:], planar.v, rtol=1e-9, atol=1e-9)
            assert got.qd_after[0] == 0.0
        else:
            assert got.pivot == opposite_edge(edge_index(edge))
            # the planar q3 rate turns about +z; the hinge of the edge that landed about a_e
            other_sign = -1.0 if edge == "front" else 1.0
            assert got.qd_after[0] == pytest.approx(other_sign * planar.v[0], rel=1e-9,
                                                    abs=1e-12)
            np.testing.assert_allclose(got.qd_after[2:], planar.v[1:], rtol=1e-9, atol=1e-9)
        assert got.qd_after[1] == 0.0
        outcomes.add(got.pivot)
    assert len(outcomes) == 2                          # both outcomes were met


def _random_landing(rng, machine):
    edge = int(rng.integers(0, 4))
    psi = float(rng.uniform(-math.pi, math.pi))
    q4, q5 = _arm(rng, machine)
    qd = np.array([float(rng.uniform(0.01, 0.5)), *rng.uniform(-0.8, 0.8, 3)])  # landing
    return edge, psi, q4, q5, qd


def test_the_kinetic_energy_never_grows(machine):
    rng = np.random.default_rng(31)
    rec = pack_spatial(machine, 4000.0, 0.1, -0.1)
    for _ in range(60):
        edge, psi, q4, q5, qd = _random_landing(rng, machine)
        for locked in (True, False):
            r = footprint_impact(rec, edge, psi, q4, q5, qd, swing_locked=locked,
                                 rest_rate_tolerance=machine.impact.rest_rate_tolerance)
            assert r.kinetic_energy_after <= r.kinetic_energy_before * (1 + 1e-12)


def _angular_momentum_about(rec, hinge_geometry_edge, psi, q4, q5, qd, line_edge, h=1e-6):
    """a . sum (r x m v + I w) about the line of ``line_edge``, from finite differences.

    The bodies' velocities come from positions and orientations of chain_geometry at
    q +- h qd / 2 (the chain of ``hinge_geometry_edge``), not from the module's Jacobians.
    """
    q = np.array([0.0, psi, q4, q5])

    def geo(x):
        return chain_geometry(rec, hinge_geometry_edge, x[0], x[1], x[2], x[3])

    lo, hi = geo(q - 0.5 * h * qd), geo(q + 0.5 * h * qd)
    mid = geo(q)
    cen, ten, mas = mid[2], mid[3], mid[4]
    e = rec.edges[line_edge]
    p, a = np.array(e[:3]), np.array(e[3:])
    total = 0.0
    for i in range(4):
        v = (hi[2][i] - lo[2][i]) / h
        total += float(a @ (mas[i] * np.cross(cen[i] - p, v)))
    # rotational part: sum I w, each body's w the sum of the joint axes' rates before it
    axs = mid[1]
    w = np.zeros(3)
    for i in range(4):
        w = w + qd[i] * axs[i]
        total += float(a @ (ten[i] @ w))
    return total


def test_the_angular_momentum_about_the_edge_that_lands_is_kept(machine):
    rng = np.random.default_rng(32)
    rec = pack_spatial(machine, 2500.0, 0.0, 0.05)
    seen = 0
    for _ in range(80):
        edge, psi, q4, q5, qd = _random_landing(rng, machine)
        r = footprint_impact(rec, edge, psi, q4, q5, qd, swing_locked=False,
                             rest_rate_tolerance=0.0)
        if r.pivot is None:
            continue
        seen += 1
        lands = r.lands
        before = _angular_momentum_about(rec, edge, psi, q4, q5, qd, lands)
        after = _angular_momentum_about(rec, lands, psi, q4, q5, r.qd_after, lands)
        assert after == pytest.approx(before, rel=1e-5, abs=1.0)
    assert seen >= 10


def test_the_brake_keeps_the_swing_still_and_a_free_swing_is_thrown(machine):
    rec = pack_spatial(machine, 5000.0, 0.0, 0.0)
    qd = np.array([0.4, 0.0, 0.1, -0.2])
    # tipping over the left edge with the boom swung 60 deg to the left: the landing's
    # impulse has a moment about the swing axis
    left = edge_index("left")
    locked = footprint_impact(rec, left, math.radians(60.0), 0.3, -1.0, qd, swing_locked=True,
                              rest_rate_tolerance=0.0)
    free = footprint_impact(rec, left, math.radians(60.0), 0.3, -1.0, qd, swing_locked=False,
                            rest_rate_tolerance=0.0)
    assert locked.qd_after[1] == 0.0
    assert abs(free.qd_after[1]) > 1e-3
    assert free.kinetic_energy_after >= locked.kinetic_energy_after - 1e-9


def test_coming_to_rest_is_the_projection_straight_onto_the_resting_base(machine):
    rng = np.random.default_rng(33)
    rec = pack_spatial(machine, 3500.0, -0.1, 0.08)
    for _ in range(30):
        edge, psi, q4, q5, qd = _random_landing(rng, machine)
        r = footprint_impact(rec, edge, psi, q4, q5, qd, swing_locked=False,
                             rest_rate_tolerance=10.0)          # always rests
        assert r.pivot is None
        k, d = impact_matrices(rec, edge, NO_HINGE, psi, q4, q5)
        direct = np.linalg.solve(d, k @ qd)
        # via the one-edge result: project the rates after turning on the landed edge
        k1, d1 = impact_matrices(rec, edge, r.lands, psi, q4, q5)
        one = np.linalg.solve(d1, k1 @ qd)
        k2, d2 = impact_matrices(rec, r.lands, NO_HINGE, psi, q4, q5)
        via = np.linalg.solve(d2, k2 @ one)
        np.testing.assert_allclose(r.qd_after[1:], direct, rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(via, direct, rtol=1e-7, atol=1e-9)


def test_the_impact_mass_matrix_is_the_chains(machine):
    rec = pack_spatial(machine, 3000.0, 0.0, 0.0)
    for e in range(4):
        k, d = impact_matrices(rec, e, e, 0.4, 0.3, -1.2)
        full, _ = chain_terms(rec, e, np.array([0.0, 0.4, 0.3, -1.2]), np.zeros(4))
        np.testing.assert_allclose(d, full, rtol=1e-10, atol=1e-6)
        np.testing.assert_allclose(k, d, rtol=1e-12, atol=1e-9)
    _, d_rest = impact_matrices(rec, 0, NO_HINGE, 0.4, 0.3, -1.2)
    rest, _ = chain_terms(rec, NO_HINGE, np.array([0.4, 0.3, -1.2]), np.zeros(3))
    np.testing.assert_allclose(d_rest, rest, rtol=1e-10, atol=1e-6)
