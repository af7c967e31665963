"""The monitor's look-ahead: scheduled on the stamps, commands held as last seen, pressures
when fresh, caution at once on a predicted tip, stale commands fail closed, never NaN."""

import dataclasses
import math
from types import SimpleNamespace

import pytest

from loglo_ros.nodes.monitor.inputs import Rejection
from loglo_ros.nodes.monitor.lookahead import Forecast, LookAhead, check_pressures
from loglo_ros.nodes.monitor.pipeline import MonitorConfig, MonitorPipeline
from loglo_ros.scoring.monitor_replay import joint_state, replay

Q4, Q5 = math.radians(50.0), math.radians(-130.0)



class FakeLookAhead:
    """Records the estimates; answers a tip in ``ttt`` s (inf: none), or a failure."""

    def __init__(self, ttt=math.inf, fail=None):
        self.ttt, self.fail, self.seen = ttt, fail, []

    def forecast(self, e):
        self.seen.append(e)
        if self.fail:
            return self.fail
        return Forecast(t=e.t, time_to_tip=self.ttt, edge="none" if self.ttt == math.inf
                        else "front", peak_tilt=0.0, overturn=False, min_front_margin=1e6,
                        min_rear_margin=1e6, horizon=2.0,
                        pressures_measured=e.pressures is not None)


def _pipe(machine, la, **kw):
    cfg = MonitorConfig(tilt_source="joint_states", payload_mass=5000.0, **kw)
    return MonitorPipeline(machine, cfg, lookahead=lambda *_: la)


def _step(p, t, mono=None):
    mono = t if mono is None else mono
    out = p.on_joint_state(joint_state(t, 0.0, Q4, Q5, 0.0, 0.0), None, mono)
    assert not isinstance(out, Rejection), out
    return p.predict(mono)


def test_predictions_run_at_the_rate_on_the_stamps(machine):
    la = FakeLookAhead()
    p = _pipe(machine, la, predict_rate_hz=20.0)
    for k in range(101):  # 1 s at 100 Hz
        _step(p, 10.0 + 0.01 * k)
    assert [round(e.t - 10.0, 2) for e in la.seen] == [round(0.05 * i, 2) for i in range(21)]
    assert p.ahead.predictions == 21


def test_commands_are_held_as_last_seen_and_neutral_before_the_first(machine):
    la = FakeLookAhead()
    p = _pipe(machine, la, predict_rate_hz=100.0)
    _step(p, 1.0)
    assert (la.seen[-1].boom_command, la.seen[-1].stick_command) == (0.0, 0.0)
    assert p.on_command("boom", -0.45, 1.005) is None
    assert p.on_command("stick", 1.0, 1.005) is None
    _step(p, 1.01)
    assert (la.seen[-1].boom_command, la.seen[-1].stick_command) == (-0.45, 1.0)
    r = p.on_command("stick", math.nan, 1.015)  # dropped: the last valid one stays
    assert isinstance(r, Rejection) and r.kind == "non_finite"
    r = p.on_command("boom", 1.5, 1.015)
    assert isinstance(r, Rejection) and r.kind == "out_of_range" and "[-1, 1]" in r.detail
    _step(p, 1.02)
    assert (la.seen[-1].boom_command, la.seen[-1].stick_command) == (-0.45, 1.0)


def test_pressures_are_used_while_fresh_else_estimated(machine):
    la = FakeLookAhead()
    p = _pipe(machine, la, predict_rate_hz=100.0, stale_timeout=0.05)
    assert p.on_pressures([1e7, 2e5, 5e6, 3e5], 1.0) is None
    _step(p, 1.0)
    assert la.seen[-1].pressures == (1e7, 2e5, 5e6, 3e5)
    for k in range(1, 5):
        p.inputs.joint_watch.feed(1.0 + 0.01 * k)
        _step(p, 1.0 + 0.01 * k)
    _step(p, 1.06)  # the last pressures arrived 0.06 s ago: older than stale_timeout
    assert la.seen[-1].pressures is None


@pytest.mark.parametrize("data,kind", [([1.0, 2.0, 3.0], "length_mismatch"),
                                       ([1.0, math.inf, 3.0, 4.0], "non_finite")])
def test_bad_pressures_are_rejected_naming_the_problem(machine, data, kind):
    p = _pipe(machine, FakeLookAhead())
    r = p.on_pressures(data, 1.0)
    assert isinstance(r, Rejection) and r.kind == kind
    assert isinstance(check_pressures(data), str)


def test_a_predicted_tip_raises_caution_at_once_and_holds_it(machine):
    la = FakeLookAhead()
    p = _pipe(machine, la, predict_rate_hz=20.0, min_on_time=0.5)
    for k in range(10):
        _step(p, 1.0 + 0.01 * k)
    assert p.state.value == "stable"
    la.ttt = 1.2
    seen = []
    for k in range(10, 16):
        f, changed = _step(p, 1.0 + 0.01 * k)
        if f is not None:
            seen.append(changed)
    assert seen == [True, False] and p.state.value == "caution" and not p.warning
    la.ttt = math.inf  # the danger passes: caution raised at 1.10 s is held to 1.60 s
    t = 1.15
    while t < 1.585:
        t += 0.01
        _step(p, t)
        assert p.state.value == "caution"
    for _ in range(10):
        t += 0.01
        _step(p, t)
    assert p.state.value == "stable"


def test_a_failed_prediction_publishes_nothing_and_is_counted(machine):
    la = FakeLookAhead(fail="no prediction from this state: boom_angle: no pressures hold it")
    p = _pipe(machine, la)
    f, changed = _step(p, 1.0)
    assert f is None and not changed and p.ahead.forecast is None
    assert p.ahead.prediction_failures == 1 and "no pressures" in p.ahead.prediction_error
    assert p.state.value == "stable"


def test_a_failed_prediction_keeps_the_caution_of_the_last_one(machine):
    la = FakeLookAhead(ttt=1.0)
    p = _pipe(machine, la, min_on_time=0.0)
    _step(p, 1.0)
    assert p.state.value == "caution"
    la.fail = "no prediction from this state: the stick circuit cannot hold this pose"
    for k in range(1, 30):
        _step(p, 1.0 + 0.01 * k)
    assert p.ahead.prediction_failures >= 5 and p.ahead.forecast is None
    assert p.state.value == "caution"
    la.fail, la.ttt = None, math.inf
    for k in range(30, 40):
        _step(p, 1.0 + 0.01 * k)
    assert p.state.value == "stable"


def test_commands_that_stop_make_the_inputs_stale_with_the_warning_raised(machine):
    p = _pipe(machine, FakeLookAhead(), command_timeout=0.5, stale_timeout=10.0)
    _step(p, 1.0)
    assert not p.refresh(1.4)  # no command heard yet: the commands are not required
    p.on_command("boom", 0.2, 1.4)
    p.on_command("stick", 0.0, 1.4)
    _step(p, 1.5)
    assert p.state.value == "stable"
    assert p.refresh(1.95) and p.state.value == "stale" and p.warning
    # the stick's last command was neutral: its silence is what the deadman holds anyway
    assert p.stale_inputs(1.95) == ["boom/valve_command"]
    p.on_command("boom", 0.2, 2.0)
    p.on_command("stick", 0.0, 2.0)
    _step(p, 2.0)
    assert p.state.value == "stable"


def test_the_real_look_ahead_from_a_resting_machine_predicts_no_tip(machine):
    la = LookAhead(machine, 0.0, 2.0)
    p = _pipe(machine, la)
    f, _ = _step(p, 1.0)
    assert f.time_to_tip == math.inf and f.edge == "none" and not f.overturn
    assert f.min_front_margin > 150e3 and abs(f.peak_tilt) < 1e-6


def test_an_unholdable_state_is_a_failure_not_a_nan(machine):
    la = LookAhead(machine, 0.0, 2.0)
    e = SimpleNamespace(t=0.0, boom_angle=0.0, stick_angle=0.0, boom_rate=0.0, stick_rate=0.0,
                        base_tilt=0.0, base_tilt_rate=0.0, payload_mass=1e9, boom_command=0.0,
                        stick_command=0.0, pressures=None)
    f = la.forecast(e)
    assert isinstance(f, str) and "payload" in f


@pytest.fixture(scope="module")
def case1():
    from loglo_ros.model.runner import run_scenario
    from loglo_ros.model.scenario import load_scenario
    from loglo_ros.paths import scenario_file

    return run_scenario(load_scenario(scenario_file("paper_case1_horizontal")), rate=100.0)


@pytest.mark.parametrize("pressures", [True, False])
def test_case_1_offline_the_look_ahead_sees_the_tip_coming(machine, case1, pressures):
    from loglo_ros.scoring.monitor_replay import state_changes

    onset = case1.summary["tip_onset_time_s"]
    cfg = MonitorConfig(tilt_source="joint_states", payload_mass=5000.0, accel_window=0.035,
                        caution_band=0.0)  # the look-ahead alone
    fc = []
    outs = replay(machine, case1.columns, cfg=cfg, pressures=pressures, forecasts=fc)
    assert len(fc) >= 395  # 20 Hz over 20 s
    for f in fc:
        assert all(not math.isnan(v) for v in (f.time_to_tip, f.peak_tilt,
                                                f.min_front_margin, f.min_rear_margin))
    first_tip = next(f for f in fc if f.tips())
    # the look-ahead alone: a tip out of the at-rest band predicted 1.42 s ahead (the lift
    # reaches 0.1 deg about 0.5 s after the onset), never a tip before that
    assert first_tip.edge == "front" and onset - 2.0 <= first_tip.t <= onset - 1.0
    # with the default caution band (the judged setting) the caution comes 3.1 s ahead
    outs = replay(machine, case1.columns, pressures=pressures,
                  cfg=dataclasses.replace(cfg, caution_band=MonitorConfig().caution_band))
    changes = state_changes(outs)
    assert changes[1][1] == "caution" and onset - changes[1][0] >= 1.5


def test_the_worker_process_answers_as_the_look_ahead_does_here(machine):
    import time

    from loglo_ros.nodes.monitor.lookahead import Estimate
    from loglo_ros.nodes.monitor.lookahead_worker import LookAheadWorker

    est = Estimate(t=3.0, boom_angle=math.radians(10.0), stick_angle=math.radians(-40.0),
                   boom_rate=-0.1, stick_rate=0.4, base_tilt=0.0, base_tilt_rate=0.0,
                   payload_mass=5000.0, boom_command=-0.45, stick_command=1.0)
    here = LookAhead(machine, 0.0, 2.0).forecast(est)
    w = LookAheadWorker(machine, 0.0, 2.0)
    try:
        deadline = time.monotonic() + 60.0
        while not w.ready and time.monotonic() < deadline:
            w.poll()
            time.sleep(0.01)
        assert w.ready, w.error
        assert w.submit(est) and w.busy
        assert not w.submit(est) and w.skipped == 1  # one at a time
        got = None
        while got is None and time.monotonic() < deadline:
            got = w.poll()
            time.sleep(0.005)
        assert got == here and not w.busy and w.last_seconds > 0.0
    finally:
        w.close()
    assert not w.alive()


def _pred(ttt, peak, overturn=False):
    return SimpleNamespace(time_to_tip=ttt, peak_tilt=peak, events=(), horizon=2.0,
                           overturn=overturn)


def test_a_predicted_lift_inside_the_rest_band_is_not_a_tip():
    from loglo_ros.nodes.monitor.lookahead import _micro_lift

    assert _micro_lift(_pred(1.0, -0.0006))  # an end stop's jolt: 0.036 deg
    assert not _micro_lift(_pred(1.0, -math.radians(0.2)))  # out of the band: a tip
    assert not _micro_lift(_pred(1.0, -0.0006, overturn=True))
    assert not _micro_lift(_pred(math.inf, 0.0))  # no onset at all


def test_commands_that_keep_coming_malformed_end_in_stale(machine):
    p = _pipe(machine, FakeLookAhead(), command_timeout=0.5, stale_timeout=10.0)
    p.on_command("boom", 0.2, 1.0)
    p.on_command("stick", 0.1, 1.0)
    _step(p, 1.0)
    assert p.state.value == "stable"
    t = 1.0
    while t < 1.6:  # NaN and out-of-range commands at 100 Hz: every one rejected
        t += 0.01
        assert p.on_command("boom", math.nan, t).kind == "non_finite"
        assert p.on_command("stick", 3.0, t).kind == "out_of_range"
        _step(p, t)
    assert p.state.value == "stale" and p.warning
    assert p.inputs.commands == {"boom": 0.2, "stick": 0.1}  # the last valid ones, never NaN


def test_silence_after_neutral_commands_is_not_stale(machine):
    # the scenario player sends neutral commands at the end and exits
    p = _pipe(machine, FakeLookAhead(), command_timeout=0.5, stale_timeout=10.0)
    p.on_command("boom", 0.0, 1.0)
    p.on_command("stick", 0.0, 1.0)
    _step(p, 1.0)
    _step(p, 5.0)
    assert not p.refresh(5.0) and p.state.value == "stable" and p.stale_inputs(5.0) == []


def test_the_worker_ends_with_the_node_process_however_it_ends(tmp_path):
    import subprocess
    import sys
    import time
    from pathlib import Path

    script = tmp_path / "node.py"
    script.write_text(
        "import os, time\n"
        "from loglo_ros.model.params import load_machine\n"
        "from loglo_ros.paths import default_machine_file\n"
        "from loglo_ros.nodes.monitor.lookahead_worker import LookAheadWorker\n"
        "if __name__ == '__main__':\n"
        "    w = LookAheadWorker(load_machine(default_machine_file()), 0.0, 2.0)\n"
        "    time.sleep(0.3)\n"
        "    print(w.pid, flush=True)\n"
        "    os._exit(0)  # killed: no close(), no atexit\n")
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                         timeout=60, check=True)
    pid = int(out.stdout.split()[-1])
    deadline = time.monotonic() + 10.0
    while time.monotonic() < deadline:
        status = Path(f"/proc/{pid}/status")
        if not status.exists() or "State:\tZ" in status.read_text():
            return
        time.sleep(0.05)
    raise AssertionError(f"the look-ahead worker {pid} outlived its node")


def test_the_planar_look_ahead_stands_down_while_the_arm_is_swung_out_of_its_plane(machine):
    """LOOKAHEAD_SWING_LIMIT: with a swing joint beyond 2 deg no forecast, and its caution
    dropped; back in the plane it predicts again (issue 20: the look-ahead is planar)."""
    la = FakeLookAhead(ttt=0.5)                     # every forecast: a tip in 0.5 s
    p = _pipe(machine, la, predict_rate_hz=100.0)

    def step(t, swing):
        out = p.on_joint_state(joint_state(t, 0.0, Q4, Q5, 0.0, 0.0, swing=(swing, 0.0)),
                               None, t)
        assert not isinstance(out, Rejection), out
        return p.predict(t)

    f, _ = step(1.00, math.radians(1.0))            # within the limit: it predicts
    assert f is not None and p.ahead.forecast_caution
    f, _ = step(1.01, math.radians(10.0))
    assert f is None and p.ahead.forecast is None and not p.ahead.forecast_caution
    f, _ = step(1.02, math.radians(-350.0))         # 10 deg, once round: still swung
    assert f is None
    n = len(la.seen)
    f, _ = step(1.03, math.radians(360.5))          # back in the plane
    assert f is not None and len(la.seen) == n + 1
