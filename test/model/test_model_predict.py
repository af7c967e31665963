"""The prediction API: snapshots, held-command predictions, what they must never do."""

import dataclasses
import math

import numpy as np
import pytest

from loglo_ros.model.hybrid.integrators import Tolerances
from loglo_ros.model.hybrid.records import HybridEvent
from loglo_ros.model.hybrid.simulator import Simulator
from loglo_ros.model.modes import Phase
from loglo_ros.model.predict import (
    Prediction,
    Predictor,
    Snapshot,
    snapshot,
    snapshot_from_measurements,
    tip_times,
)
from loglo_ros.model.runner import build_simulator
from loglo_ros.model.scenario import load_scenario
from loglo_ros.paths import data_path

D = math.radians
CASE1 = "paper_case1_horizontal"
CASE2 = "paper_case2_slope"



def _scenario(name, *, triggers=True):
    sc = load_scenario(data_path("scenarios", name + ".yaml"))
    return sc if triggers else dataclasses.replace(sc, triggers=())


@pytest.fixture(scope="module")
def predictors(machine):
    return {0.0: Predictor(machine, 0.0), D(-20): Predictor(machine, D(-20)),
            D(30): Predictor(machine, D(30))}


def _held(sim):
    s = sim.state
    return s.boom_command, s.stick_command


# -- not disturbing the running simulation -------------------------------------------------
@pytest.mark.parametrize("name", [CASE1, CASE2])
def test_predictions_leave_a_running_simulation_bit_identical(machine, predictors, name):
    sc = _scenario(name)
    plain = build_simulator(sc, machine)
    watched = build_simulator(sc, machine)
    pred = predictors[sc.slope]
    for k in range(1, 301):          # 15 s at 20 Hz, a prediction at every sample
        t = k * 0.05
        a = plain.advance_to(t)
        b = watched.advance_to(t)
        pred.predict(snapshot(watched), _held(watched), 2.0)
        assert a == b, f"state differs at t = {t} s"
    assert plain.events == watched.events
    assert np.array_equal(plain.state_vector()[2], watched.state_vector()[2])


def test_snapshot_copies_the_simulators_state(machine):
    sim = build_simulator(_scenario(CASE1), machine)
    s = sim.advance_to(9.5)
    snap = snapshot(sim)
    assert snap.t == s.t and snap.phase is s.phase is Phase.TIP_FRONT
    assert (snap.base_tilt, snap.boom_angle, snap.stick_angle) == (
        s.base_tilt, s.boom_angle, s.stick_angle)
    assert (snap.base_tilt_rate, snap.boom_rate, snap.stick_rate) == (
        s.base_tilt_rate, s.boom_rate, s.stick_rate)
    assert (snap.boom_p_in, snap.boom_p_out, snap.stick_p_in, snap.stick_p_out) == (
        s.boom_p_in, s.boom_p_out, s.stick_p_in, s.stick_p_out)
    assert (snap.payload_mass, snap.boom_command, snap.stick_command) == (
        s.payload_mass, s.boom_command, s.stick_command)
    assert -1.0 <= snap.boom_spool <= 1.0 and -1.0 <= snap.stick_spool <= 1.0
    assert snap.slope == 0.0


# -- agreement with the simulator under the same held commands -----------------------------
def _sim_story(sim, t0, horizon, dt):
    """What the simulator does from t0 over horizon: (tip onset time, edge, peak tilt)."""
    peak = sim.state.base_tilt
    n = math.ceil(horizon / dt - 1e-9)
    for k in range(1, n + 1):
        s = sim.advance_to(min(t0 + k * dt, t0 + horizon))
        for e in s.events:
            if abs(e.base_tilt) > abs(peak):
                peak = e.base_tilt
        if abs(s.base_tilt) > abs(peak):
            peak = s.base_tilt
    onsets = [e for e in sim.events if e.kind == "tip_onset" and t0 <= e.t <= t0 + horizon]
    return onsets, peak


@pytest.mark.parametrize("name,t_snap", [(CASE1, 7.5), (CASE1, 8.5), (CASE2, 5.5),
                                         (CASE2, 6.5), (CASE2, 8.0)])
def test_prediction_agrees_with_the_simulator_holding_the_same_commands(
        machine, name, t_snap):
    # the scenario's schedules without its triggers: after t_snap the commands are held.
    # The prediction restarts the integration at the snapshot, the simulator goes on with
    # its own steps: at the default rtol 1e-6 each is within ~1e-6 s of the exact onset, not
    # of each other (case 1 at 7.5 s: 1.3e-6 s apart). Both run tight here, so 1e-6 s
    # tests the prediction, not the step history.
    tight = Tolerances(rtol=1e-9, atol_angle=1e-11, atol_rate=1e-10, atol_pressure=0.01,
                       atol_spool=1e-9)
    sc = _scenario(name, triggers=False)
    sim = build_simulator(sc, machine, tolerances=tight)
    sim.advance_to(t_snap)
    snap = snapshot(sim)
    held = _held(sim)
    pred = Predictor(machine, sc.slope, tolerances=tight)
    p = pred.predict(snap, held, 2.0)
    sim.set_command(boom=held[0], stick=held[1])   # already constant: no change
    onsets, peak = _sim_story(sim, t_snap, 2.0, pred.sample_dt)
    if snap.phase is Phase.STABLE:
        assert onsets, "the case tips within the horizon"
        assert p.time_to_tip == pytest.approx(onsets[0].t - t_snap, abs=1e-6)
        edge = "front" if onsets[0].phase_after is Phase.TIP_FRONT else "rear"
    else:
        assert p.time_to_tip == 0.0
        edge = "front" if snap.phase is Phase.TIP_FRONT else "rear"
    assert p.edge == edge == "front"
    assert p.time_to_tip_front == p.time_to_tip and p.time_to_tip_rear == math.inf
    assert p.peak_tilt == pytest.approx(peak, abs=1e-6)
    assert p.overturn == any(e.kind == "overturn" for e in sim.events
                             if e.t <= t_snap + 2.0)


def test_a_prediction_over_a_whole_overturn_matches_the_simulator_and_stops_there(
        machine, predictors):
    sc = _scenario(CASE2, triggers=False)   # no drop at 15 deg: the base goes over
    sim = build_simulator(sc, machine)
    sim.advance_to(10.0)
    p = predictors[sc.slope].predict(snapshot(sim), _held(sim), 2.0)
    sim.advance_to(12.0)
    over = [e for e in sim.events if e.kind == "overturn"]
    assert p.overturn and over
    assert [e.kind for e in p.events if e.kind == "overturn"] == ["overturn"]
    ev = next(e for e in p.events if e.kind == "overturn")
    assert ev.t == pytest.approx(over[0].t, abs=1e-6)
    assert p.peak_tilt == pytest.approx(over[0].base_tilt, abs=1e-6)
    assert p.simulated < p.horizon == 2.0   # frozen after the overturn: not integrated on
    assert p.simulated >= ev.t - 10.0


def test_the_compiled_and_the_scipy_integrator_predict_the_same(machine, predictors):
    from loglo_ros.model.hybrid.integrators import Tolerances

    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(7.0)
    snap = snapshot(sim)
    rodas = predictors[0.0].predict(snap, None, 2.0)
    lsoda = Predictor(machine, 0.0, tolerances=Tolerances(method="LSODA")).predict(
        snap, None, 2.0)
    assert rodas.edge == lsoda.edge == "front"
    assert rodas.time_to_tip == pytest.approx(lsoda.time_to_tip, abs=1e-5)
    assert rodas.peak_tilt == pytest.approx(lsoda.peak_tilt, abs=1e-6)
    assert rodas.min_front_margin == pytest.approx(lsoda.min_front_margin, rel=1e-3)


def test_a_rear_tip_is_predicted_over_the_rear_edge(machine, predictors):
    sc = _scenario("rear_tip_swing_up", triggers=False)
    sim = build_simulator(sc, machine)
    sim.advance_to(1.0)
    p = predictors[sc.slope].predict(snapshot(sim), _held(sim), 5.0)
    sim.advance_to(6.0)
    onset = next(e for e in sim.events if e.kind == "tip_onset")
    assert onset.phase_after is Phase.TIP_REAR
    assert p.edge == "rear" and p.time_to_tip_front == math.inf
    assert p.time_to_tip == p.time_to_tip_rear == pytest.approx(onset.t - 1.0, abs=1e-6)
    assert p.peak_tilt < 0.0
    assert p.min_rear_margin <= 0.0 < p.min_front_margin


# -- the figures a prediction reports --------------------------------------------------------
def test_a_resting_pose_with_neutral_valves_predicts_no_tip_and_its_present_margins(
        machine, predictors):
    sim = Simulator(machine, boom_angle=D(40), stick_angle=D(-110), payload_mass=2000.0)
    s = sim.state
    p = predictors[0.0].predict(snapshot(sim), (0.0, 0.0), 2.0)
    assert isinstance(p, Prediction)
    assert p.time_to_tip == p.time_to_tip_front == p.time_to_tip_rear == math.inf
    assert p.edge == "none" and not p.overturn and p.peak_tilt == 0.0
    assert p.events == () and p.horizon == p.simulated == 2.0
    # at rest the margins hardly move: their minimum is the present margins
    assert p.min_front_margin == pytest.approx(s.moment_front, rel=1e-3)
    assert p.min_rear_margin == pytest.approx(-s.moment_rear, rel=1e-3)
    assert p.min_front_margin <= s.moment_front and p.min_rear_margin <= -s.moment_rear


def test_a_predicted_front_tip_has_a_front_margin_at_or_below_zero(machine, predictors):
    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(7.5)
    p = predictors[0.0].predict(snapshot(sim), _held(sim), 2.0)
    assert p.edge == "front" and 0.0 < p.time_to_tip < 2.0
    assert p.min_front_margin <= 0.0 < p.min_rear_margin
    assert p.peak_tilt > 0.0


def test_a_snapshot_already_tipping_has_zero_time_to_tip(machine, predictors):
    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(11.0)
    snap = snapshot(sim)
    assert snap.phase is Phase.TIP_FRONT
    p = predictors[0.0].predict(snap, _held(sim), 1.0)
    assert p.time_to_tip == p.time_to_tip_front == 0.0 and p.edge == "front"
    assert p.peak_tilt >= snap.base_tilt > 0.0


def test_commands_none_holds_the_snapshots_commands(machine, predictors):
    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(7.0)
    snap = snapshot(sim)
    a = predictors[0.0].predict(snap, None, 2.0)
    b = predictors[0.0].predict(snap, (snap.boom_command, snap.stick_command), 2.0)
    assert a == b


def test_the_held_commands_change_the_answer(machine, predictors):
    # case 1 at 6 s: the loaded arm swinging out at full reach. Held, it stays on its edges
    # for 2 s more; both levers let go at once, stopping the arm's outward swing throws the
    # base forward (the inertial term of M_f): a small tip over the front edge at once
    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(6.0)
    snap = snapshot(sim)
    held = predictors[0.0].predict(snap, _held(sim), 2.0)
    stop = predictors[0.0].predict(snap, (0.0, 0.0), 2.0)
    assert held.edge == "none" and held.time_to_tip == math.inf
    assert stop.edge == "front" and stop.time_to_tip < 0.1
    assert stop.min_front_margin < 0.0 < held.min_front_margin


def test_predictions_repeat_bit_for_bit(machine, predictors):
    sim = build_simulator(_scenario(CASE2), machine)
    sim.advance_to(6.0)
    snap = snapshot(sim)
    first = predictors[D(-20)].predict(snap, (1.0, 0.0), 2.0)
    # another prediction in between (tipping, overturning) leaves nothing behind
    other = build_simulator(_scenario(CASE2, triggers=False), machine)
    other.advance_to(10.0)
    assert predictors[D(-20)].predict(snapshot(other), (1.0, 0.0), 2.0).overturn
    assert predictors[D(-20)].predict(snap, (1.0, 0.0), 2.0) == first


def _event(t, kind, before, after):
    z = (0.0, 0.0, 0.0)
    return HybridEvent(t, kind, before, after, z, z, 0.0, 0.0)


def test_tip_times_count_only_onsets_out_of_phase_1():
    ev = [_event(1.5, "tip_onset", Phase.STABLE, Phase.TIP_FRONT),
          _event(2.0, "impact", Phase.TIP_FRONT, Phase.TIP_REAR),    # rocking: no onset
          _event(2.5, "impact", Phase.TIP_REAR, Phase.STABLE),
          _event(3.25, "tip_onset", Phase.STABLE, Phase.TIP_REAR),
          _event(3.5, "tip_onset", Phase.STABLE, Phase.TIP_FRONT)]
    assert tip_times(ev, 1.0, Phase.STABLE) == (0.5, 2.25)
    assert tip_times(ev[1:3], 1.0, Phase.STABLE) == (math.inf, math.inf)
    assert tip_times(ev[1:3], 1.0, Phase.TIP_FRONT) == (0.0, math.inf)
    assert tip_times([], 1.0, Phase.TIP_REAR) == (math.inf, 0.0)


def test_tip_times_of_an_overturned_snapshot_are_zero_over_its_edge():
    assert tip_times([], 1.0, Phase.OVERTURNED, 1.2) == (0.0, math.inf)
    assert tip_times([], 1.0, Phase.OVERTURNED, -1.2) == (math.inf, 0.0)


def test_an_overturned_snapshot_predicts_the_overturn_without_integrating(
        machine, predictors):
    sim = build_simulator(_scenario(CASE2, triggers=False), machine)
    sim.advance_to(12.5)
    snap = snapshot(sim)
    assert snap.phase is Phase.OVERTURNED
    p = predictors[D(-20)].predict(snap, (0.0, 0.0), 2.0)
    assert p.overturn and p.edge == "front" and p.time_to_tip == 0.0
    assert p.peak_tilt == snap.base_tilt and p.events == ()
    assert p.simulated == 0.0


def test_tip_times_count_both_edges_lifting_for_both_edges():
    ev = [_event(2.0, "both_lift", Phase.STABLE, Phase.BOTH_LIFT)]
    assert tip_times(ev, 1.0, Phase.STABLE) == (1.0, 1.0)
    assert tip_times([], 1.0, Phase.BOTH_LIFT) == (0.0, 0.0)
    # both edges lifting while tipping over one is not a new onset
    lift = [_event(2.0, "both_lift", Phase.TIP_FRONT, Phase.BOTH_LIFT)]
    assert tip_times(lift, 1.0, Phase.TIP_FRONT) == (0.0, math.inf)


def test_a_prediction_does_not_depend_on_the_clock(machine, predictors):
    # the same state at t = 7 s and at an epoch time: the same answer, events on each clock
    sim = build_simulator(_scenario(CASE1), machine)
    sim.advance_to(7.0)
    snap = snapshot(sim)
    late = dataclasses.replace(snap, t=1.7e9)
    a = predictors[0.0].predict(snap, None, 2.0)
    b = predictors[0.0].predict(late, None, 2.0)
    assert dataclasses.replace(a, events=()) == dataclasses.replace(b, events=())
    assert [e.t - 7.0 for e in a.events] == pytest.approx([e.t - 1.7e9 for e in b.events],
                                                          abs=1e-6)
    assert [e.kind for e in a.events] == [e.kind for e in b.events] != []


# -- snapshots from measurements ------------------------------------------------------------
def test_measured_snapshot_without_pressures_holds_the_load_like_a_fresh_simulator(
        machine, predictors):
    sim = Simulator(machine, boom_angle=D(30), stick_angle=D(-100), payload_mass=3000.0)
    exact = snapshot(sim)
    est = snapshot_from_measurements(machine, boom_angle=D(30), stick_angle=D(-100),
                                     payload_mass=3000.0)
    assert np.array_equal(est.vector(), exact.vector())
    assert est.phase is Phase.STABLE
    assert predictors[0.0].predict(est, (0.5, -0.5), 1.0) == \
        predictors[0.0].predict(exact, (0.5, -0.5), 1.0)


def test_measured_snapshot_takes_given_pressures_and_spools_at_the_command(machine):
    snap = snapshot_from_measurements(machine, boom_angle=0.1, stick_angle=-1.0,
                                      boom_rate=0.2, stick_rate=-0.1, payload_mass=100.0,
                                      boom_command=0.4, stick_command=-0.7,
                                      pressures=(1e7, 2e6, 3e6, 4e6), t=3.0)
    assert (snap.boom_p_in, snap.boom_p_out, snap.stick_p_in, snap.stick_p_out) == (
        1e7, 2e6, 3e6, 4e6)
    assert (snap.boom_spool, snap.stick_spool) == (0.4, -0.7)
    assert (snap.boom_rate, snap.stick_rate, snap.t) == (0.2, -0.1, 3.0)


def test_measured_holding_pressures_carry_the_load(machine):
    # more load, more head-side boom pressure (the boom cylinder holds the arm up)
    light = snapshot_from_measurements(machine, boom_angle=D(20), stick_angle=D(-90),
                                       payload_mass=0.0)
    heavy = snapshot_from_measurements(machine, boom_angle=D(20), stick_angle=D(-90),
                                       payload_mass=4000.0)
    assert heavy.boom_p_in > light.boom_p_in > 0.0


def test_measured_holding_at_rest_and_moving_agree_when_the_arm_is_still(machine):
    kw = {"boom_angle": D(20), "stick_angle": D(-90), "payload_mass": 2000.0}
    rest = snapshot_from_measurements(machine, holding="rest", **kw)
    moving = snapshot_from_measurements(machine, holding="moving", **kw)
    assert np.array_equal(rest.vector(), moving.vector())


@pytest.mark.parametrize("v4,v5", [(0.1, 0.0), (-0.1, 0.0), (0.0, 0.4), (0.0, -0.4),
                                   (-0.08, 0.3)])
def test_pressures_holding_a_moving_arm_leave_it_unaccelerated(machine, v4, v5):
    # the estimate holds gravity, the velocity terms of (1) and the cylinder friction at the
    # measured rates: restarted there, the arm neither speeds up nor slows down
    snap = snapshot_from_measurements(machine, boom_angle=D(25), stick_angle=D(-80),
                                      boom_rate=v4, stick_rate=v5, payload_mass=3000.0)
    rest = snapshot_from_measurements(machine, boom_angle=D(25), stick_angle=D(-80),
                                      boom_rate=v4, stick_rate=v5, payload_mass=3000.0,
                                      holding="rest")
    sim = Simulator(machine, boom_angle=D(25), stick_angle=D(-80), payload_mass=3000.0)
    sim.restart_at(0.0, snap.vector(), Phase.STABLE, payload_mass=3000.0,
                   commands=(0.0, 0.0))
    s = sim.state
    assert abs(s.boom_acc) < 1e-6 and abs(s.stick_acc) < 1e-6
    sim.restart_at(0.0, rest.vector(), Phase.STABLE, payload_mass=3000.0,
                   commands=(0.0, 0.0))
    s = sim.state   # at-rest pressures: friction is not held, the arm is braked
    assert s.boom_acc * v4 < 0.0 or s.stick_acc * v5 < 0.0


def test_a_pose_no_pressure_can_hold_is_refused_by_name(machine):
    # 100 t at full reach: the boom cylinder would need more than the relief pressure
    with pytest.raises(ValueError, match="payload_mass"):
        snapshot_from_measurements(machine, boom_angle=0.0, stick_angle=0.0,
                                   payload_mass=1e5)


@pytest.mark.parametrize("tilt,rate,phase", [
    (0.0, 0.0, Phase.STABLE), (D(2), 0.0, Phase.TIP_FRONT), (D(-2), 0.1, Phase.TIP_REAR),
    (1e-6, 0.2, Phase.TIP_FRONT), (-1e-6, -0.2, Phase.TIP_REAR), (1e-6, -0.2, Phase.STABLE)])
def test_measured_tilt_sets_the_phase(machine, tilt, rate, phase):
    snap = snapshot_from_measurements(machine, boom_angle=0.0, stick_angle=-1.0,
                                      base_tilt=tilt, base_tilt_rate=rate)
    assert snap.phase is phase
    if phase is Phase.STABLE:
        assert snap.base_tilt == snap.base_tilt_rate == 0.0


def test_a_measured_tipping_base_predicts_zero_time_to_tip_over_its_edge(machine, predictors):
    snap = snapshot_from_measurements(machine, boom_angle=0.0, stick_angle=-0.1,
                                      base_tilt=D(3), base_tilt_rate=0.05,
                                      payload_mass=5000.0)
    p = predictors[0.0].predict(snap, (0.0, 0.0), 1.0)
    assert p.time_to_tip == 0.0 and p.edge == "front" and p.peak_tilt >= D(3)


# -- bad input --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def good_snap(machine):
    return snapshot(Simulator(machine, boom_angle=D(30), stick_angle=D(-100),
                              payload_mass=1000.0))


@pytest.mark.parametrize("field", [f.name for f in dataclasses.fields(Snapshot)
                                   if f.name != "phase"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_snapshot_with_a_non_finite_field_is_refused_by_name(good_snap, field, bad):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(good_snap, **{field: bad})


@pytest.mark.parametrize("field,bad", [
    ("boom_command", 1.5), ("stick_command", -1.01), ("boom_spool", 2.0),
    ("payload_mass", -1.0), ("base_tilt", 2.0), ("boom_p_in", -2e5), ("slope", 1.6)])
def test_a_snapshot_out_of_range_is_refused_by_name(good_snap, field, bad):
    with pytest.raises(ValueError, match=field):
        dataclasses.replace(good_snap, **{field: bad})


def test_a_snapshot_with_a_bad_phase_is_refused(good_snap):
    with pytest.raises(ValueError, match="phase"):
        dataclasses.replace(good_snap, phase="stable")


@pytest.mark.parametrize("commands,match", [
    ((1.2, 0.0), "boom"), ((0.0, -3.0), "stick"), ((math.nan, 0.0), "boom"),
    ((0.0, math.inf), "stick"), ((0.0,), "commands"), (("x", 0.0), "boom"),
    (0.5, "commands")])
def test_bad_commands_are_refused_by_name(predictors, good_snap, commands, match):
    with pytest.raises(ValueError, match=match):
        predictors[0.0].predict(good_snap, commands, 1.0)


@pytest.mark.parametrize("horizon", [-1.0, 0.0, math.nan, math.inf, 61.0, "2"])
def test_a_bad_horizon_is_refused(predictors, good_snap, horizon):
    with pytest.raises(ValueError, match="horizon"):
        predictors[0.0].predict(good_snap, (0.0, 0.0), horizon)


def test_a_snapshot_for_another_slope_is_refused(predictors, good_snap):
    with pytest.raises(ValueError, match="slope"):
        predictors[D(-20)].predict(good_snap, (0.0, 0.0), 1.0)


@pytest.mark.parametrize("kw,match", [
    ({"boom_angle": math.nan}, "boom_angle"), ({"stick_rate": math.inf}, "stick_rate"),
    ({"base_tilt": math.nan}, "base_tilt"), ({"payload_mass": -5.0}, "payload_mass"),
    ({"boom_command": 1.1}, "boom_command"), ({"slope": math.nan}, "slope"),
    ({"pressures": (1e6, 1e6, 1e6)}, "pressures"),
    ({"pressures": (1e6, math.nan, 1e6, 1e6)}, "boom_p_out"), ({"t": math.inf}, "t"),
    ({"holding": "static"}, "holding")])
def test_bad_measurements_are_refused_by_name(machine, kw, match):
    args = {"boom_angle": 0.3, "stick_angle": -1.0} | kw
    with pytest.raises(ValueError, match=match):
        snapshot_from_measurements(machine, **args)


def test_a_kinematic_simulator_cannot_be_snapshot(machine):
    sim = Simulator(machine, boom_angle=0.3, stick_angle=-1.0, hydraulics=False)
    with pytest.raises(ValueError, match="hydraulic"):
        snapshot(sim)


@pytest.mark.parametrize("name", [CASE1, CASE2])
def test_predictions_along_a_case_are_never_nan(machine, predictors, name):
    sc = _scenario(name)
    sim = build_simulator(sc, machine)
    for k in range(1, 40):
        sim.advance_to(k * 0.5)
        p = predictors[sc.slope].predict(snapshot(sim), _held(sim), 2.0)
        for f in ("time_to_tip", "time_to_tip_front", "time_to_tip_rear", "peak_tilt",
                  "min_front_margin", "min_rear_margin", "horizon", "simulated"):
            v = getattr(p, f)
            assert not math.isnan(v), f
        assert p.edge in ("front", "rear", "none")
        assert (p.edge == "none") == (p.time_to_tip == math.inf)
        # a tip onset is the margin crossing zero
        assert (p.time_to_tip_front == math.inf) or p.min_front_margin <= 0.0
        assert (p.time_to_tip_rear == math.inf) or p.min_rear_margin <= 0.0
