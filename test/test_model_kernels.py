"""The numba kernels equal the Python reference they were written from.

Reference: ``Simulator(machine, ...)._ctx`` with :class:`~loglo_ros.model.hybrid.Inputs`
(rhs_stable, rhs_tipping), ``Simulator._make_guards`` (guards), ``Simulator._state_at``
(outputs) and the functions of planar.py, hydraulics.py, monitor.py, measures.py,
stability.py (the pieces). Tolerance: 1e-12 relative everywhere; on top of it an absolute
1e-9 only where named: the spool rates (the command polynomial rounds differently from
``Schedule.value``, ~1e-16 in the command, over tau_spool = 0.05 s) and the energy-stability
and Force-Angle measures (numba's ``math.hypot`` is libm's, CPython's its own; they differ by
an ulp now and then, and both measures pass through zero where the relative error of any
rounding is unbounded). Random states from seeded generators: >= 200 per phase over payload
0 and 5000 kg and slope 0 and -20 deg, joints inside the limits and past the cylinder end
stops, pressures 0..P_relief and below P_tank / above P_relief, spools in [-1, 1] with the
overlap band, commands beyond [-1, 1].
"""

import copy
import math

import numpy as np
import pytest

from loglo_ros.model import hydraulics as hy
from loglo_ros.model import kernels as kn
from loglo_ros.model import measures as me
from loglo_ros.model.hybrid import Inputs, Simulator, Tolerances, _Piece, rhs_stable, rhs_tipping
from loglo_ros.model.params import load_machine
from loglo_ros.model.scenario import Condition, Schedule, Trigger, load_scenario
from loglo_ros.model.stability import Phase
from loglo_ros.paths import data_path, default_machine_file

RTOL = 1e-12
ATOL_SMALL = 1e-9
CASES = [(0.0, 0.0), (5000.0, 0.0), (0.0, math.radians(-20.0)), (5000.0, math.radians(-20.0))]
PHASES = [Phase.STABLE, Phase.TIP_FRONT, Phase.TIP_REAR]
N_PER_CASE = 60  # x 4 cases = 240 states per phase


def _close(kern, ref, *, atol=0.0, what=""):
    k = np.asarray(kern, dtype=float)
    r = np.asarray(ref, dtype=float)
    assert np.all(np.isfinite(r)), f"{what}: the reference is not finite: {r}"
    err = np.abs(k - r)
    tol = atol + RTOL * np.abs(r)
    bad = err > tol
    assert not bad.any(), (f"{what}: kernel {k[bad]} vs reference {r[bad]} "
                           f"(index {np.flatnonzero(bad)})")


@pytest.fixture(scope="module")
def machine():
    return load_machine(default_machine_file())


@pytest.fixture(scope="module")
def cases(machine):
    """(payload, slope) -> (simulator used as the reference evaluator, packed P).

    A scipy method, so that ``_make_guards`` and ``_state_at`` take the Python path (with
    RODAS they call these kernels, and the comparison would be with themselves).
    """
    out = {}
    for m_p, slope in CASES:
        sim = Simulator(machine, slope=slope, boom_angle=0.7, stick_angle=-1.9,
                        payload_mass=m_p, tolerances=Tolerances(method="LSODA"))
        assert not getattr(sim, "compiled", False)
        ctx = sim._ctx
        out[(m_p, slope)] = (sim, kn.pack_params(ctx.plant, ctx.hyd, m_p))
    return out


# -- random draws -------------------------------------------------------------------------
def _joint(rng, lo, hi, stop_lo, stop_hi):
    """Inside the limits mostly; 15 % past a cylinder end stop (up to 0.04 rad)."""
    r = rng.random()
    if r < 0.075:
        return stop_lo - rng.uniform(0.0, 0.04)
    if r < 0.15:
        return stop_hi + rng.uniform(0.0, 0.04)
    return rng.uniform(lo, hi)


def _stop_angles(circuit, lo, hi):
    """Joint angles (rad) where the cylinder's X reaches 0 and the stroke (bisection)."""
    c = circuit.cylinder

    def root(target, a, b):
        fa = hy.cylinder_kinematics(c, a)[0] - target
        for _ in range(80):
            mid = 0.5 * (a + b)
            fm = hy.cylinder_kinematics(c, mid)[0] - target
            if (fm > 0.0) == (fa > 0.0):
                a, fa = mid, fm
            else:
                b = mid
        return 0.5 * (a + b)

    return root(0.0, lo - 0.2, lo + 0.2), root(c.stroke, hi - 0.2, hi + 0.2)


def _pressure(rng, h):
    r = rng.random()
    if r < 0.12:
        return rng.uniform(h.P_vapour - 5.0e4, h.P_tank)   # below tank, some below vapour
    if r < 0.24:
        return rng.uniform(h.P_relief, h.P_relief + 3.0e6)  # port relief open
    return rng.uniform(0.0, h.P_relief)


def _spool(rng, overlap):
    r = rng.random()
    if r < 0.35:
        return rng.uniform(-overlap, overlap)
    if r < 0.45:
        return float(rng.choice([-1.0, 0.0, 1.0]))
    return rng.uniform(-1.0, 1.0)


def _schedule(rng):
    interp = str(rng.choice(["step", "linear", "smooth"]))
    n = int(rng.integers(1, 4))
    times = np.sort(rng.uniform(0.0, 3.0, n))
    values = rng.uniform(-1.6, 1.6, n)  # beyond [-1, 1] too: the kernels clamp
    return Schedule(tuple(times.tolist()), tuple(values.tolist()), interp)


def _state(rng, machine, phase):
    h = machine.hydraulics
    lim = machine.limits
    b_stops = _stop_angles(h.boom, *lim.boom_angle)
    s_stops = _stop_angles(h.stick, *lim.stick_angle)
    y = np.zeros(12)
    if phase is Phase.TIP_FRONT:
        y[0] = 0.0 if rng.random() < 0.05 else rng.uniform(0.0, 0.35)
        y[3] = rng.uniform(-0.6, 0.6)
    elif phase is Phase.TIP_REAR:
        y[0] = 0.0 if rng.random() < 0.05 else rng.uniform(-0.35, 0.0)
        y[3] = rng.uniform(-0.6, 0.6)
    y[1] = _joint(rng, *lim.boom_angle, *b_stops)
    y[2] = _joint(rng, *lim.stick_angle, *s_stops)
    y[4], y[5] = rng.uniform(-1.0, 1.0, 2)
    y[6], y[7] = _pressure(rng, h), _pressure(rng, h)
    y[8] = _spool(rng, h.boom.valve.overlap)
    y[9], y[10] = _pressure(rng, h), _pressure(rng, h)
    y[11] = _spool(rng, h.stick.valve.overlap)
    return y


def _draws(machine, cases, phase, seed):
    """(sim, P, inputs, t, y) over every case, N_PER_CASE each, seeded."""
    rng = np.random.default_rng(seed)
    out = []
    for key in CASES:
        sim, P = cases[key]
        for _ in range(N_PER_CASE):
            inp = Inputs(_schedule(rng), _schedule(rng), None, None, key[0])
            t = float(rng.uniform(-0.5, 3.5))
            out.append((sim, P, inp, t, _state(rng, machine, phase)))
    return out


def test_the_draws_reach_every_branch_the_brief_names(machine, cases):
    """Past the end stops, cavitation, port relief, overlap band, clamped commands."""
    h = machine.hydraulics
    stops = cav = relief = band = clamped = 0
    draws = [d for ph in PHASES for d in _draws(machine, cases, ph, 1)]
    assert len(draws) >= 3 * 200
    for _, _, inp, t, y in draws:
        for circ, q, pi, po, s in ((h.boom, y[1], y[6], y[7], y[8]),
                                   (h.stick, y[2], y[9], y[10], y[11])):
            X = hy.cylinder_kinematics(circ.cylinder, q)[0]
            stops += X < 0.0 or X > circ.cylinder.stroke
            cav += min(pi, po) < h.P_vapour + 20.0 * h.cavitation_band
            relief += max(pi, po) > h.P_relief
            band += abs(s) <= circ.valve.overlap
        clamped += any(abs(x.value(t)) > 1.0 for x in (inp.boom_command, inp.stick_command))
    assert min(stops, cav, relief, band, clamped) >= 20, (stops, cav, relief, band, clamped)


# -- packing ------------------------------------------------------------------------------
def test_pack_params_lays_out_the_plant_and_the_hydraulics_at_the_named_offsets(cases,
                                                                                machine):
    sim, P = cases[(5000.0, math.radians(-20.0))]
    plant, h = sim._ctx.plant, machine.hydraulics
    assert P.shape == (kn.P_LEN,) and P.dtype == np.float64
    m1, mf, mr = plant.models(5000.0)
    for off, model in ((kn.P_CHAIN1, m1), (kn.P_CHAIN_FRONT, mf), (kn.P_CHAIN_REAR, mr)):
        for i in range(len(model.masses)):
            o = off + i * kn.BODY
            assert P[o + kn.B_M] == model.masses[i] and P[o + kn.B_I] == model.inertias[i]
            assert tuple(P[o + kn.B_SX:o + kn.B_SY + 1]) == model.coms[i]
            assert tuple(P[o + kn.B_LX:o + kn.B_LY + 1]) == model.links[i]
    assert tuple(P[kn.P_G:kn.P_G + 2]) == plant.g
    assert tuple(P[kn.P_EDGE_FRONT:kn.P_EDGE_FRONT + 2]) == machine.edges.front
    assert tuple(P[kn.P_EDGE_REAR:kn.P_EDGE_REAR + 2]) == machine.edges.rear
    assert P[kn.P_SLOPE] == plant.slope and P[kn.P_PAYLOAD] == 5000.0
    assert P[kn.P_TIP_FRONT] == plant._tip[("front", 5000.0)]
    assert P[kn.P_TIP_REAR] == plant._tip[("rear", 5000.0)]
    assert P[kn.P_HYD + kn.H_BETA] == h.beta and P[kn.P_HYD + kn.H_CAV_BAND] == h.cavitation_band
    for off, circ in ((kn.P_BOOM, h.boom), (kn.P_STICK, h.stick)):
        assert P[off + kn.C_A_I] == circ.cylinder.A_i and P[off + kn.C_A_O] == circ.cylinder.A_o
        assert P[off + kn.C_LEAKAGE] == circ.cylinder.leakage
        assert P[off + kn.C_MAKEUP] == circ.valve.a_makeup
    assert P[kn.P_COG + kn.G_M5] == machine.stick.mass + 5000.0


def test_pack_params_rejects_a_bad_payload_and_missing_hydraulics(cases):
    sim, _ = cases[(0.0, 0.0)]
    with pytest.raises(ValueError, match="payload_mass"):
        kn.pack_params(sim._ctx.plant, sim._ctx.hyd, -1.0)
    with pytest.raises(ValueError, match="hyd"):
        kn.pack_params(sim._ctx.plant, None, 0.0)


def test_pack_segment_lays_out_phase_commands_and_triggers():
    trig = Trigger("a", (Condition("moment_rear", "below", -2.0e4),
                         Condition("t", "above", 1.5)), payload_mass=0.0)
    S = kn.pack_segment(kn.TIP_REAR, 2.0, [1, 2, 3, 4, 5, 6], [0.5] * 6, [trig, trig])
    assert S[kn.S_PHASE] == kn.TIP_REAR and S[kn.S_T_REF] == 2.0
    assert list(S[kn.S_BOOM:kn.S_BOOM + 6]) == [1, 2, 3, 4, 5, 6]
    assert list(S[kn.S_STICK:kn.S_STICK + 6]) == [0.5] * 6
    assert S[kn.S_N_TRIG] == 2
    one = [2.0, kn.SIG_M_R, -1.0, -2.0e4, kn.SIG_T, 1.0, 1.5]
    assert list(S[kn.S_TRIG:]) == one + one
    assert kn.n_guards(S) == 5
    assert kn.n_guards(kn.pack_segment(kn.STABLE, 0.0, [0] * 6, [0] * 6, [trig])) == 3


def test_pack_segment_names_what_is_wrong():
    ok = [0.0] * 6
    with pytest.raises(ValueError, match="phase_code"):
        kn.pack_segment(4, 0.0, ok, ok, [])
    with pytest.raises(ValueError, match="boom_poly"):
        kn.pack_segment(kn.STABLE, 0.0, [0.0] * 5, ok, [])
    with pytest.raises(ValueError, match="stick_poly"):
        kn.pack_segment(kn.STABLE, 0.0, ok, [0.0, math.nan, 0, 0, 0, 0], [])
    bad = Trigger("odd", (Condition("boom_torque", "above", 0.0),), payload_mass=0.0)
    with pytest.raises(ValueError, match="odd.*boom_torque"):
        kn.pack_segment(kn.STABLE, 0.0, ok, ok, [bad])
    with pytest.raises(ValueError, match="overturned"):
        kn.phase_code(Phase.OVERTURNED)


# -- schedules and commands ----------------------------------------------------------------
def _poly_value(t_ref, c, t):
    tau = t - t_ref
    return sum(cj * tau ** j for j, cj in enumerate(c))


@pytest.mark.parametrize("interp", ["step", "linear", "smooth"])
def test_schedule_poly_equals_schedule_value_on_each_piece(interp):
    rng = np.random.default_rng(7)
    sched = Schedule((0.5, 1.0, 1.3, 4.0), (0.0, -0.45, 0.8, 0.2), interp)
    # inside each piece, before the first point, after the last point, on the points
    probes = [0.0, 0.49, 4.0, 9.0, *sched.times]
    for k in range(3):
        a, b = sched.times[k], sched.times[k + 1]
        probes += list(rng.uniform(a, b, 20))
    for t in probes:
        t_ref, c = kn.schedule_poly(sched, t)
        k = sum(1 for x in sched.times if x <= t) - 1
        # the end of the piece holding t (before the first point: the first point)
        nxt = sched.times[k + 1] if k < 3 else t + 1.0
        for tt in (t, 0.5 * (t + nxt), np.nextafter(nxt, -np.inf)):
            assert _poly_value(t_ref, c, tt) == pytest.approx(sched.value(tt), abs=1e-13), \
                (interp, t, tt)
        # about another t_ref (both circuits share one): the same polynomial
        t_ref2, c2 = kn.schedule_poly(sched, t, t_ref=t + 0.01)
        assert t_ref2 == t + 0.01
        for tt in (t, 0.5 * (t + nxt)):
            assert _poly_value(t_ref2, c2, tt) == pytest.approx(sched.value(tt), abs=1e-12)


def test_schedule_poly_is_right_continuous_at_a_step():
    sched = Schedule((1.0, 2.0), (0.3, -0.7), "step")
    assert kn.schedule_poly(sched, 2.0)[1][0] == -0.7
    assert kn.schedule_poly(sched, np.nextafter(2.0, 0.0))[1][0] == 0.3
    assert kn.schedule_poly(sched, 0.0)[1] == (0.3, 0.0, 0.0, 0.0, 0.0, 0.0)


def test_schedule_poly_rejects_a_quintic():
    from loglo_ros.model.scenario import quintic_move

    with pytest.raises(TypeError, match="Schedule"):
        kn.schedule_poly(quintic_move(0.0, 0.0, 0.0, 0.0, 1.0, 1.0), 0.5)


def test_compiled_commands_equal_inputs_commands_and_clamp():
    rng = np.random.default_rng(11)
    n_out = 0
    for _ in range(300):
        inp = Inputs(_schedule(rng), _schedule(rng), None, None, 0.0)
        t = float(rng.uniform(-0.5, 3.5))
        S = kn.segment_from_inputs(Phase.STABLE, t, inp, [])
        ref = inp.commands(t)
        n_out += any(abs(x.value(t)) > 1.0 for x in (inp.boom_command, inp.stick_command))
        kern = kn.commands(S, t)
        assert all(-1.0 <= u <= 1.0 for u in kern)
        _close(kern, ref, atol=1e-14, what=f"commands at t={t}")
    assert n_out > 30


# -- the pieces -----------------------------------------------------------------------------
def test_chain2_terms_equal_planar_terms(cases):
    rng = np.random.default_rng(21)
    for (m_p, _), (sim, P) in cases.items():
        model = sim._ctx.plant.models(m_p)[0]
        for _ in range(60):
            q = rng.uniform(-2.5, 2.5, 2)
            v = rng.uniform(-2.0, 2.0, 2)
            g = rng.uniform(-10.0, 10.0, 2)
            d, b = model.terms(q.tolist(), v.tolist(), g.tolist())
            kern = kn.chain2_terms(P, kn.P_CHAIN1, q[0], q[1], v[0], v[1], g[0], g[1])
            _close(kern, [d[0][0], d[0][1], d[1][1], b[0], b[1]], what="chain2")
            assert d[1][0] == d[0][1]


@pytest.mark.parametrize("edge", [Phase.TIP_FRONT, Phase.TIP_REAR])
def test_chain3_terms_equal_planar_terms(cases, edge):
    rng = np.random.default_rng(22)
    off = kn.P_CHAIN_FRONT if edge is Phase.TIP_FRONT else kn.P_CHAIN_REAR
    for (m_p, _), (sim, P) in cases.items():
        model = sim._ctx.plant._edge_model(edge, m_p)
        for _ in range(60):
            q = rng.uniform(-2.5, 2.5, 3)
            v = rng.uniform(-2.0, 2.0, 3)
            g = rng.uniform(-10.0, 10.0, 2)
            d, b = model.terms(q.tolist(), v.tolist(), g.tolist())
            kern = kn.chain3_terms(P, off, *q, *v, *g)
            ref = [d[0][0], d[0][1], d[0][2], d[1][1], d[1][2], d[2][2], *b]
            _close(kern, ref, what="chain3")
            pts, cs, acc = model._pose(q.tolist(), v.tolist())
            ref_pose = [x for pt in pts for x in pt] + [x for c in cs for x in c] \
                + [x for a in acc for x in a]
            _close(kn.chain3_pose(P, off, *q, *v), ref_pose, what="chain3_pose")


def test_solvers_equal_the_python_ones():
    from loglo_ros.model.hybrid import _solve2
    from loglo_ros.model.planar import solve3

    rng = np.random.default_rng(23)
    for _ in range(200):
        a = rng.normal(size=(3, 3))
        d = a @ a.T + 3.0 * np.eye(3)
        r = rng.normal(size=3)
        _close(kn.solve2(d[0, 0], d[0, 1], d[1, 1], r[0], r[1]),
               _solve2(d[0, 0], d[0, 1], d[1, 1], r[0], r[1]), what="solve2")
        _close(kn.solve3(*d.ravel(), *r), solve3(d.tolist(), r.tolist()), what="solve3")


def test_supply_pressure_equals_the_reference_iteration(cases, machine):
    h = machine.hydraulics
    _, P = cases[(0.0, 0.0)]
    rng = np.random.default_rng(31)
    for i in range(400):
        a_pa, a_pb = (rng.uniform(0.0, 2.5e-4), 0.0) if i % 2 else (0.0,
                                                                       rng.uniform(0.0, 2.5e-4))
        a_e = 0.0 if i % 7 == 0 else rng.uniform(0.0, 4e-4)
        if i % 11 == 0:
            a_pa = a_pb = a_e = 0.0   # dead-headed: the whole pump flow over the relief
        p_i, p_o = _pressure(rng, h), _pressure(rng, h)
        ref = hy.supply_pressure(h, a_pa, a_pb, a_e, p_i, p_o)
        _close(kn.supply_pressure(P, a_pa, a_pb, a_e, p_i, p_o), ref, what="P_s")


@pytest.mark.parametrize("circuit", ["boom", "stick"])
def test_circuit_rates_equal_circuit_derivatives(cases, machine, circuit):
    h = machine.hydraulics
    p = getattr(h, circuit)
    off = kn.P_BOOM if circuit == "boom" else kn.P_STICK
    lim = getattr(machine.limits, f"{circuit}_angle")
    stops = _stop_angles(p, *lim)
    _, P = cases[(0.0, 0.0)]
    rng = np.random.default_rng(32)
    for _ in range(400):
        q = _joint(rng, *lim, *stops)
        qd = rng.uniform(-1.0, 1.0)
        s = _spool(rng, p.valve.overlap)
        p_i, p_o = _pressure(rng, h), _pressure(rng, h)
        u = rng.uniform(-1.5, 1.5)
        ref = hy.circuit_derivatives(p, h, q, qd, s, p_i, p_o, u)
        _close(kn.circuit_rates(P, off, q, qd, s, p_i, p_o, u), ref, what=circuit)
        _close(kn.actuator_torque(P, off, q, qd, p_i, p_o),
               hy.circuit_flows(p, h, q, qd, s, p_i, p_o).F
               * hy.cylinder_kinematics(p.cylinder, q)[1], what="torque")
        X, dXdq = hy.cylinder_kinematics(p.cylinder, q)
        _close(kn.cylinder_kinematics(P, off, q), (X, dXdq), what="kinematics")
        _close(kn.end_stop_force(P, off, X, dXdq * qd),
               hy.end_stop_force(p.cylinder, X, dXdq * qd), what="end stop")


def test_torques_equal_actuator_torques(cases, machine):
    rng = np.random.default_rng(33)
    _, P = cases[(0.0, 0.0)]
    for y in (_state(rng, machine, Phase.STABLE) for _ in range(200)):
        ref = hy.actuator_torques(machine.hydraulics, y[1], y[2], y[4], y[5], y[6:12])
        _close(kn.torques(y, P), ref, what="torques")


def _ref_draws(machine, cases, seed, n=50):
    rng = np.random.default_rng(seed)
    for key, (sim, P) in cases.items():
        for _ in range(n):
            ph = PHASES[int(rng.integers(0, 3))]
            yield key[0], sim._ctx.plant, P, _state(rng, machine, ph), rng.uniform(-3, 3, 2)


def test_edge_moments_equal_plant_moments(machine, cases):
    for m_p, plant, P, y, (a4, a5) in _ref_draws(machine, cases, 41):
        ref = plant.moments(y[0], y[1], y[2], y[4], y[5], a4, a5, m_p)
        _close(kn.edge_moments(P, y[0], y[1], y[2], y[4], y[5], a4, a5), ref, what="moments")


def test_tipping_angle_equals_plant_tipping_angle(machine, cases):
    for m_p, plant, P, y, _ in _ref_draws(machine, cases, 42):
        for edge, code in ((Phase.TIP_FRONT, kn.TIP_FRONT), (Phase.TIP_REAR, kn.TIP_REAR)):
            ref = plant.tipping_angle(edge, y[1], y[2], m_p)
            _close(kn.tipping_angle(P, code, y[1], y[2]), ref, what="tipping angle")


def test_tipping_angle_of_the_pose_equals_stability_tipping_angle(machine, cases):
    """The pose part alone (best set to -inf), so the grid cannot hide an error in it."""
    from loglo_ros.model.stability import tipping_angle

    for m_p, plant, P, y, _ in _ref_draws(machine, cases, 43):
        Q = P.copy()
        Q[kn.P_TIP_FRONT] = Q[kn.P_TIP_REAR] = -math.inf
        ref_f = tipping_angle(machine, y[1], y[2], m_p, "front", slope=plant.slope)
        ref_r = tipping_angle(machine, y[1], y[2], m_p, "rear", slope=plant.slope)
        _close(kn.tipping_angle(Q, kn.TIP_FRONT, y[1], y[2]), ref_f, what="front")
        _close(kn.tipping_angle(Q, kn.TIP_REAR, y[1], y[2]), -ref_r, what="rear")


def test_pivot_reaction_equals_plant_pivot_reaction(machine, cases):
    rng = np.random.default_rng(44)
    for m_p, plant, P, y, (a4, a5) in _ref_draws(machine, cases, 45):
        wd = rng.uniform(-2.0, 2.0)
        for edge, code in ((Phase.TIP_FRONT, kn.TIP_FRONT), (Phase.TIP_REAR, kn.TIP_REAR)):
            ref = plant.pivot_reaction(edge, y[0], y[1], y[2], y[3], y[4], y[5], wd, a4, a5,
                                       m_p)
            kern = kn.pivot_reaction(P, code, y[0], y[1], y[2], y[3], y[4], y[5], wd, a4, a5)
            _close(kern, ref, what="pivot reaction")


def test_mass_points_and_edges_equal_the_plant(machine, cases):
    for m_p, plant, P, y, (a4, a5) in _ref_draws(machine, cases, 46):
        mt, c, ma = plant.mass_points(y[0], y[1], y[2], y[4], y[5], a4, a5, m_p)
        _close(kn.mass_points(P, y[0], y[1], y[2], y[4], y[5], a4, a5), (mt, *c, *ma),
               what="mass points")
        f, r = plant.edges_ground(y[0])
        _close(kn.edges_ground(P, y[0]), (*f, *r), what="edges")


def test_energy_stability_and_force_angle_equal_measures(machine):
    rng = np.random.default_rng(47)
    edges = (machine.edges.front, machine.edges.rear)
    for i in range(400):
        c = rng.uniform(-4.0, 4.0, 2)
        f = rng.uniform(-3e5, 3e5, 2) if i % 50 else np.zeros(2)
        ef, er = edges
        _close(kn.energy_stability(*c, *f, *ef, *er), me.energy_stability(c, f, edges),
               atol=ATOL_SMALL, what="energy stability")
        _close(kn.force_angle(*c, *f, *ef, *er), me.force_angle(c, f, edges),
               atol=ATOL_SMALL, what="force angle")


def test_stable_and_tipping_accelerations_equal_hybrid(machine, cases):
    from loglo_ros.model.hybrid import stable_accelerations, tipping_accelerations

    for m_p, plant, P, y, _ in _ref_draws(machine, cases, 48):
        sim = cases[(m_p, plant.slope)][0]
        inp = Inputs(Schedule.constant(0.0), Schedule.constant(0.0), None, None, m_p)
        _close(kn.stable_accelerations(y, P), stable_accelerations(sim._ctx, inp, 0.0, y),
               what="stable accelerations")
        for edge, code in ((Phase.TIP_FRONT, kn.TIP_FRONT), (Phase.TIP_REAR, kn.TIP_REAR)):
            _close(kn.tipping_accelerations(y, P, code),
                   tipping_accelerations(edge, sim._ctx, inp, 0.0, y),
                   what="tipping accelerations")


# -- the entry points -------------------------------------------------------------------------
def _rhs_atol():
    atol = np.zeros(12)
    atol[[8, 11]] = ATOL_SMALL  # spool rates (u - s) / tau_spool: the command's rounding
    return atol


@pytest.mark.parametrize("phase", PHASES, ids=lambda p: p.value)
def test_rhs_equals_rhs_stable_and_rhs_tipping(machine, cases, phase):
    dy = np.empty(12)
    n = 0
    for sim, P, inp, t, y in _draws(machine, cases, phase, 100 + PHASES.index(phase)):
        S = kn.segment_from_inputs(phase, t, inp, [])
        dy.fill(np.nan)
        kn.rhs(t, y, P, S, dy)
        if phase is Phase.STABLE:
            ref = rhs_stable(sim._ctx, inp, t, y)
        else:
            ref = rhs_tipping(phase, sim._ctx, inp, t, y)
        _close(dy, ref, atol=_rhs_atol(), what=f"rhs {phase.value} at y={y.tolist()}")
        n += 1
    assert n >= 200


def test_rhs_of_the_front_and_rear_phases_differ(machine, cases):
    """The phase code in S selects the edge chain (a swapped offset would be caught here)."""
    sim, P = cases[(5000.0, 0.0)]
    y = np.array([0.05, 0.3, -1.2, 0.1, 0.2, -0.3, 1.5e7, 1e6, 0.0, 8e6, 1e6, 0.0])
    out = {}
    for code in (kn.STABLE, kn.TIP_FRONT, kn.TIP_REAR):
        dy = np.zeros(12)
        kn.rhs(0.0, y, P, kn.pack_segment(code, 0.0, [0.0] * 6, [0.0] * 6, []), dy)
        out[code] = dy
    assert out[kn.STABLE][3] == 0.0 and out[kn.STABLE][0] == 0.0
    assert out[kn.TIP_FRONT][3] != out[kn.TIP_REAR][3]
    assert out[kn.TIP_FRONT][4] != out[kn.STABLE][4]


def _shipped_triggers():
    out = []
    for f in sorted(data_path("scenarios").glob("*.yaml")):
        out += list(load_scenario(f).triggers)
    return out


def _synthetic_triggers(rng):
    """Moment signals with both ops, mixed with the other signals, 1-3 conditions."""
    sigs = ["t", "base_tilt", "boom_angle", "stick_angle", "base_tilt_rate", "boom_rate",
            "stick_rate", "moment_front", "moment_rear"]
    scale = {"t": 2.0, "moment_front": 2e5, "moment_rear": 2e5}
    trigs = [Trigger("mf_above", (Condition("moment_front", "above", 1.0e4),), payload_mass=0),
             Trigger("mr_below", (Condition("moment_rear", "below", -3.0e4),),
                     payload_mass=0.0)]
    for i in range(4):
        conds = []
        for _ in range(int(rng.integers(1, 4))):
            s = str(rng.choice(sigs))
            conds.append(Condition(s, str(rng.choice(["above", "below"])),
                                   float(rng.normal() * scale.get(s, 0.5))))
        trigs.append(Trigger(f"syn{i}", tuple(conds), payload_mass=0.0))
    return trigs


def _reference_guards(sim, inp, phase, triggers, t, y):
    ref = copy.copy(sim)
    ref._inp = inp
    ref._triggers = list(triggers)
    ref._fired = {tr.name for tr in triggers}  # every trigger armed ("after" satisfied)
    gs = ref._make_guards(phase)
    return np.array([g.fn(t, y) for g in gs])


@pytest.mark.parametrize("phase", PHASES, ids=lambda p: p.value)
def test_guards_equal_simulator_make_guards(machine, cases, phase):
    rng = np.random.default_rng(200 + PHASES.index(phase))
    shipped = _shipped_triggers()
    assert len(shipped) >= 5
    n = 0
    for sim, P, inp, t, y in _draws(machine, cases, phase, 300 + PHASES.index(phase)):
        trigs = shipped if n % 2 == 0 else _synthetic_triggers(rng)
        S = kn.segment_from_inputs(phase, t, inp, trigs)
        g = np.full(kn.n_guards(S), np.nan)
        kn.guards(t, y, P, S, g)
        ref = _reference_guards(sim, inp, phase, trigs, t, y)
        assert g.shape == ref.shape
        _close(g, ref, what=f"guards {phase.value}")
        n += 1
    assert n >= 200


def test_guards_without_triggers_are_the_phase_guards_only(machine, cases):
    sim, P = cases[(0.0, 0.0)]
    y = _state(np.random.default_rng(5), machine, Phase.TIP_REAR)
    S = kn.pack_segment(kn.TIP_REAR, 0.0, [0.0] * 6, [0.0] * 6, [])
    g = np.zeros(3)
    kn.guards(0.0, y, P, S, g)
    assert g[0] == y[0]
    inp = Inputs(Schedule.constant(0.0), Schedule.constant(0.0), None, None, 0.0)
    _close(g, _reference_guards(sim, inp, Phase.TIP_REAR, [], 0.0, y), what="guards")


def _output_atol():
    atol = np.zeros(kn.N_OUTPUTS)
    atol[7:11] = ATOL_SMALL  # energy stability (J), Force-Angle (N m rad): hypot, zeros
    return atol


@pytest.mark.parametrize("phase", PHASES, ids=lambda p: p.value)
def test_outputs_equal_simulator_state_at(machine, cases, phase):
    out = np.empty(kn.N_OUTPUTS)
    n = 0
    for sim, P, inp, t, y in _draws(machine, cases, phase, 400 + PHASES.index(phase)):
        S = kn.segment_from_inputs(phase, t, inp, [])
        out.fill(np.nan)
        kn.outputs(t, y, P, S, out)
        st = sim._state_at(t, _Piece(t, t, phase, inp, None, y), ())
        ref = [getattr(st, f) for f in kn.OUTPUT_FIELDS]
        _close(out, ref, atol=_output_atol(), what=f"outputs {phase.value}")
        n += 1
    assert n >= 200
