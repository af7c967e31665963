"""The machine's 3D chain (spatial.py, issue 20): one Newton-Euler for rest and every edge.

Each test would catch a sign or an index error: the edge moments against footprint.py's
independent numpy Newton-Euler; the planar phase models as the special case (swing 0, no cross
slope, the swing's row and column left out) for the base at rest and on the front and rear
edges; 180 deg of swing trading front and rear; +-90 deg mirroring left and right; energy
conservation of the free chain (which fails for any wrong centrifugal, Coriolis or gyroscopic
term); D symmetric and positive definite.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loglo_ros.model.footprint import FOOTPRINT_EDGES, footprint_loads
from loglo_ros.model.kinematics import ground_gravity
from loglo_ros.model.planar import phase1_model, phase2_model
from loglo_ros.model.spatial import (
    NO_HINGE,
    chain_geometry,
    chain_terms,
    edge_index,
    mechanical_energy,
    pack_spatial,
    rest_edge_moments,
)

FRONT, REAR, LEFT, RIGHT = (edge_index(e) for e in FOOTPRINT_EDGES)


def _arm(rng, machine):
    lo4, hi4 = machine.limits.boom_angle
    lo5, hi5 = machine.limits.stick_angle
    return float(rng.uniform(lo4, hi4)), float(rng.uniform(lo5, hi5))


def test_rest_edge_moments_equal_footprints_newton_euler(machine):
    rng = np.random.default_rng(20)
    for _ in range(40):
        psi = float(rng.uniform(-math.pi, math.pi))
        q4, q5 = _arm(rng, machine)
        qd = rng.uniform(-0.8, 0.8, 3)
        qdd = rng.uniform(-2.0, 2.0, 3)
        load = float(rng.uniform(0.0, 8000.0))
        slope, cross = float(rng.uniform(-0.35, 0.35)), float(rng.uniform(-0.25, 0.25))
        got = rest_edge_moments(pack_spatial(machine, load, slope, cross), psi, q4, q5, qd, qdd)
        ref = footprint_loads(machine, psi, q4, q5, swing_rate=qd[0], boom_rate=qd[1],
                              stick_rate=qd[2], swing_acc=qdd[0], boom_acc=qdd[1],
                              stick_acc=qdd[2], payload_mass=load, slope=slope,
                              cross_slope=cross).moments
        np.testing.assert_allclose(got, np.array(ref), rtol=1e-9, atol=1e-6)


def test_edge_moment_is_minus_the_hinge_torque_that_holds_the_base(machine):
    """The generalised (17)-(18): M_e = -(torque a hinge at e needs to keep the base still)."""
    rng = np.random.default_rng(21)
    for _ in range(20):
        psi = float(rng.uniform(-math.pi, math.pi))
        q4, q5 = _arm(rng, machine)
        qd = rng.uniform(-0.8, 0.8, 3)
        qdd = rng.uniform(-2.0, 2.0, 3)
        rec = pack_spatial(machine, float(rng.uniform(0, 6000)), 0.1, -0.08)
        moments = rest_edge_moments(rec, psi, q4, q5, qd, qdd)
        for e in range(4):
            d, h = chain_terms(rec, e, np.array([0.0, psi, q4, q5]),
                               np.array([0.0, *qd]))
            hold = d[0, 1:] @ qdd + h[0]
            assert moments[e] == pytest.approx(-hold, rel=1e-9, abs=1e-6)


@pytest.mark.parametrize("edge", ["front", "rear"])
def test_swing_zero_hinge_chain_is_the_planar_phase_2_model(machine, edge):
    rng = np.random.default_rng(22)
    sign = -1.0 if edge == "front" else 1.0    # qh = -tilt on the front edge, +tilt on the rear
    model = phase2_model(machine, edge, 2500.0)
    for slope in (0.0, 0.3, -0.35):
        rec = pack_spatial(machine, 2500.0, slope, 0.0)
        g = ground_gravity(machine.gravity, slope)
        for _ in range(20):
            q4, q5 = _arm(rng, machine)
            tilt = -sign * float(rng.uniform(0.0, 0.4))      # lifted over that edge
            w, v4, v5 = rng.uniform(-0.8, 0.8, 3)
            d, h = chain_terms(rec, edge_index(edge), np.array([sign * tilt, 0.0, q4, q5]),
                               np.array([sign * w, 0.0, v4, v5]))
            # the planar chain's base joint q3 = -tilt turns about +z; the hinge about a_e
            q3 = -tilt
            dp = model.mass_matrix([q3, q4, q5])
            hp = model.bias([q3, q4, q5], [-w, v4, v5], g)
            flip = np.diag([-sign, 1.0, 1.0])        # hinge coordinate -> q3 (+z)
            keep = [0, 2, 3]
            np.testing.assert_allclose(flip @ d[np.ix_(keep, keep)] @ flip, dp, rtol=1e-10,
                                       atol=1e-6)
            np.testing.assert_allclose(flip @ h[keep], hp, rtol=1e-10, atol=1e-6)


def test_swing_zero_rest_chain_is_the_planar_phase_1_model(machine):
    rng = np.random.default_rng(23)
    model = phase1_model(machine, 1800.0)
    rec = pack_spatial(machine, 1800.0, 0.0, 0.0)
    for _ in range(20):
        q4, q5 = _arm(rng, machine)
        v4, v5 = rng.uniform(-0.8, 0.8, 2)
        d, h = chain_terms(rec, NO_HINGE, np.array([0.0, q4, q5]), np.array([0.0, v4, v5]))
        # frame 3 at rest on level ground: gravity -g y3
        np.testing.assert_allclose(d[1:, 1:], model.mass_matrix([q4, q5]), rtol=1e-10,
                                   atol=1e-6)
        np.testing.assert_allclose(h[1:], model.bias([q4, q5], [v4, v5],
                                                     (0.0, -machine.gravity)),
                                   rtol=1e-10, atol=1e-6)


def test_a_half_turn_trades_the_front_and_rear_hinges(machine):
    """Mirrored about the swing axis: the boom over the rear edge as it was over the front.

    The swing axis is midway between the edges (the machine file's assumption), so at 180 deg
    the rear hinge sees the arm as the front hinge sees it at 0 deg; the carriage, which does
    not turn, is the same either way only if mirrored, so the carriage is left out by
    comparing the arm's rows and columns and the hinge column's arm part.
    """
    rng = np.random.default_rng(24)
    rec = pack_spatial(machine, 3000.0, 0.0, 0.0)
    for _ in range(10):
        q4, q5 = _arm(rng, machine)
        qd = np.array([0.0, 0.0, *rng.uniform(-0.5, 0.5, 2)])
        m0 = rest_edge_moments(rec, 0.0, q4, q5, qd[1:], np.zeros(3))
        m180 = rest_edge_moments(rec, math.pi, q4, q5, qd[1:], np.zeros(3))
        # the arm's share of each moment: the moment minus the carriage's and the upper
        # structure's weight at rest (no arm) would need the no-arm machine; use differences
        # between two loads instead: the payload's share swaps exactly
        rec2 = pack_spatial(machine, 0.0, 0.0, 0.0)
        d0 = m0 - rest_edge_moments(rec2, 0.0, q4, q5, qd[1:], np.zeros(3))
        d180 = m180 - rest_edge_moments(rec2, math.pi, q4, q5, qd[1:], np.zeros(3))
        assert d180[REAR] == pytest.approx(d0[FRONT], rel=1e-9)
        assert d180[FRONT] == pytest.approx(d0[REAR], rel=1e-9)
        assert d0[LEFT] == pytest.approx(d0[RIGHT], rel=1e-9)


def test_plus_and_minus_90_deg_mirror_left_and_right(machine):
    rng = np.random.default_rng(25)
    rec = pack_spatial(machine, 4000.0, 0.15, 0.0)
    for _ in range(10):
        q4, q5 = _arm(rng, machine)
        qd = rng.uniform(-0.5, 0.5, 3)
        qdd = rng.uniform(-1.0, 1.0, 3)
        plus = rest_edge_moments(rec, 0.5 * math.pi, q4, q5, qd, qdd)
        minus = rest_edge_moments(rec, -0.5 * math.pi, q4, q5, -qd * np.array([1, -1, -1]),
                                  -qdd * np.array([1, -1, -1]))
        assert plus[LEFT] == pytest.approx(minus[RIGHT], rel=1e-9)
        assert plus[RIGHT] == pytest.approx(minus[LEFT], rel=1e-9)
        d_l, h_l = chain_terms(rec, LEFT, np.array([-0.1, 0.5 * math.pi, q4, q5]),
                               np.array([-0.2, *qd]))
        d_r, h_r = chain_terms(rec, RIGHT, np.array([-0.1, -0.5 * math.pi, q4, q5]),
                               np.array([-0.2, -qd[0], qd[1], qd[2]]))
        flip = np.diag([1.0, -1.0, 1.0, 1.0])
        np.testing.assert_allclose(flip @ d_r @ flip, d_l, rtol=1e-9, atol=1e-6)
        np.testing.assert_allclose(flip @ h_r, h_l, rtol=1e-9, atol=1e-6)


def _free_motion(rec, hinge, q0, qd0, t_end):
    n = q0.shape[0]

    def f(_t, y):
        d, h = chain_terms(rec, hinge, y[:n], y[n:])
        return np.concatenate([y[n:], np.linalg.solve(d, -h)])

    return solve_ivp(f, (0.0, t_end), np.concatenate([q0, qd0]), method="DOP853",
                     rtol=1e-11, atol=1e-12, dense_output=True)


@pytest.mark.parametrize("hinge", [NO_HINGE, 0, 1, 2, 3])
def test_the_free_chain_conserves_its_energy(machine, hinge):
    """No torques: kinetic plus potential energy constant, the swing free and turning.

    Any error in a velocity-dependent term of h (centrifugal, Coriolis, the links'
    gyroscopic moments) or a D that is not the chain's kinetic energy makes the energy drift.
    """
    rec = pack_spatial(machine, 3000.0, 0.12, 0.07)
    if hinge == NO_HINGE:
        q0, qd0 = np.array([0.3, 0.4, -1.5]), np.array([0.9, 0.3, -0.6])
    else:
        q0, qd0 = np.array([-0.05, 0.6, 0.4, -1.5]), np.array([-0.3, 0.9, 0.3, -0.6])
    sol = _free_motion(rec, hinge, q0, qd0, 0.6)
    n = q0.shape[0]
    e = [mechanical_energy(rec, hinge, y[:n], y[n:]) for y in sol.y.T]
    ke0 = 0.5 * qd0 @ chain_terms(rec, hinge, q0, np.zeros(n))[0] @ qd0
    assert max(abs(x - e[0]) for x in e) < 1e-7 * (ke0 + abs(e[0]))
    # the motion is not trivial: the swing turned and the joints exchanged energy
    assert abs(sol.y[1 if hinge != NO_HINGE else 0, -1] - q0[1 if hinge != NO_HINGE else 0]) > 0.1


def test_the_mass_matrix_is_symmetric_positive_definite(machine):
    rng = np.random.default_rng(26)
    rec = pack_spatial(machine, 5000.0, 0.0, 0.0)
    for hinge in (NO_HINGE, 0, 1, 2, 3):
        for _ in range(10):
            q4, q5 = _arm(rng, machine)
            psi = float(rng.uniform(-math.pi, math.pi))
            q = np.array([psi, q4, q5]) if hinge == NO_HINGE else np.array([-0.2, psi, q4, q5])
            d, _ = chain_terms(rec, hinge, q, np.zeros(q.shape[0]))
            np.testing.assert_allclose(d, d.T, rtol=1e-12, atol=1e-9)
            assert np.linalg.eigvalsh(d).min() > 0.0


def test_lifting_over_an_edge_raises_the_carriage_on_the_far_side(machine):
    """qh < 0 lifts the base over the edge: the carriage's centre rises (sign of the hinge)."""
    rec = pack_spatial(machine, 0.0, 0.0, 0.0)
    rest = chain_geometry(rec, 0, 0.0, 0.0, 0.5, -1.0)[2][0]
    for e in range(4):
        lifted = chain_geometry(rec, e, -0.1, 0.0, 0.5, -1.0)[2][0]
        assert lifted[1] > rest[1] + 0.05
