"""guard_core: the tip-over guard's decisions, with a scripted predictor and with the model."""

import math
from types import SimpleNamespace

import pytest

from loglo_ros.nodes.guard.core import (
    RECOVERY_FRONT,
    GuardConfig,
    GuardCore,
    Mode,
)

INF = math.inf


class LinearPredictor:
    """Predicted least margin = base + gain_boom * u_boom + gain_stick * u_stick (N m).

    A margin below zero is reported as a front tip; ``peaks`` maps a command pair to the
    predicted peak tilt (rad) for the recovery choice.
    """

    def __init__(self, base, gain_boom, gain_stick, peaks=None, rear=5e5):
        self.base, self.gb, self.gs, self.rear = base, gain_boom, gain_stick, rear
        self.peaks = peaks or {}
        self.calls = []

    def predict(self, snap, commands, horizon):
        self.calls.append(tuple(commands))
        m = self.base + self.gb * commands[0] + self.gs * commands[1]
        tip = m < 0.0
        return SimpleNamespace(overturn=False, time_to_tip=0.5 if tip else INF,
                               edge="front" if tip else "none",
                               peak_tilt=self.peaks.get(tuple(commands), 0.01 if tip else 0.0),
                               min_front_margin=m, min_rear_margin=self.rear, events=(),
                               horizon=horizon, simulated=horizon)


def snap(tilt=0.0, rate=0.0):
    return SimpleNamespace(base_tilt=tilt, base_tilt_rate=rate)


def test_config_rejects_bad_values_by_name():
    for kw, name in (({"horizon": 0.0}, "horizon"), ({"horizon": math.nan}, "horizon"),
                     ({"margin_slow": 1e4, "margin_stop": 2e4}, "margin_slow"),
                     ({"override_scale": 1.0}, "override_scale"),
                     ({"monitor_timeout": -1.0}, "monitor_timeout"),
                     ({"advisory": "yes"}, "advisory")):
        with pytest.raises(ValueError, match=name):
            GuardConfig(**kw)


def test_fails_closed_without_state_or_with_the_monitor_stale():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0))
    d = core.step(0.0, (0.8, -0.5), None, True)
    assert (d.mode, d.boom, d.stick, d.scaling) == (Mode.FAIL_CLOSED, 0.0, 0.0, 0.0)
    d = core.step(0.1, (0.8, -0.5), snap(), True)
    assert (d.mode, d.boom, d.stick) == (Mode.PASS, 0.8, -0.5)
    d = core.step(0.2, (0.8, -0.5), snap(), False)
    assert (d.mode, d.boom, d.stick) == (Mode.FAIL_CLOSED, 0.0, 0.0)
    assert "monitor stale" in d.reason and d.intervened


def test_clear_margin_passes_the_operator_unchanged_and_counts_nothing():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, -1e5, -1e5))
    for k in range(5):
        d = core.step(0.1 * k, (1.0, 1.0), snap(), True)
        assert (d.mode, d.boom, d.stick, d.scaling, d.intervened) == (
            Mode.PASS, 1.0, 1.0, 1.0, False)
    assert core.interventions == 0


def test_near_the_limit_only_the_motion_that_raises_the_margin_passes():
    # boom up lowers the margin, stick in (negative) raises it: 100 kN m + ...
    cfg = GuardConfig(margin_slow=150e3, margin_stop=40e3)
    pred = LinearPredictor(100e3, -50e3, -20e3)
    core = GuardCore(cfg, pred)
    d = core.step(0.0, (1.0, -1.0), snap(), True)
    # with the operator's commands: 100 - 50 + 20 = 70 kN m -> s = (70 - 40) / 110
    assert d.mode is Mode.LIMIT
    assert d.stick == -1.0                     # raises the margin: untouched
    assert d.boom == pytest.approx((70e3 - 40e3) / 110e3)
    assert d.scaling == pytest.approx(d.boom)
    assert d.intervened and core.interventions == 1
    assert "boom scaled" in d.reason


def test_a_scaled_command_still_below_the_stop_margin_is_stopped():
    pred = LinearPredictor(30e3, -50e3, 0.0)   # even neutral is below margin_stop
    core = GuardCore(GuardConfig(margin_slow=150e3, margin_stop=40e3), pred)
    d = core.step(0.0, (0.6, 0.0), snap(), True)
    assert (d.mode, d.boom, d.stick, d.scaling) == (Mode.LIMIT, 0.0, 0.0, 0.0)


def test_advisory_mode_publishes_advice_but_sends_the_operator_commands():
    core = GuardCore(GuardConfig(advisory=True, margin_slow=150e3, margin_stop=40e3),
                     LinearPredictor(30e3, -50e3, 0.0))
    d = core.step(0.0, (0.6, 0.2), snap(), True)
    assert (d.boom, d.stick) == (0.6, 0.2)
    assert (d.advised_boom, d.advised_stick) == (0.0, 0.0) and d.intervened
    d = core.step(0.1, (0.6, 0.2), snap(), False)
    assert (d.boom, d.stick) == (0.6, 0.2) and d.mode is Mode.FAIL_CLOSED


def test_override_bypasses_the_limiter_only_at_reduced_speed():
    core = GuardCore(GuardConfig(override=True, override_scale=0.25),
                     LinearPredictor(-1e6, 0.0, 0.0))
    d = core.step(0.0, (1.0, -0.8), snap(tilt=0.05), True)
    assert d.mode is Mode.OVERRIDE
    assert (d.boom, d.stick) == pytest.approx((0.25, -0.2))
    assert "override" in d.reason and d.intervened
    # the override does not cover a stale monitor
    assert core.step(0.1, (1.0, -0.8), snap(), False).mode is Mode.FAIL_CLOSED


def test_a_started_tip_drives_the_recovery_the_prediction_prefers_then_hands_back():
    peaks = {c: 0.1 for c in RECOVERY_FRONT}
    peaks[(0.0, -1.0)] = 0.03                 # the least predicted peak tilt
    cfg = GuardConfig(rest_time=0.5)
    core = GuardCore(cfg, LinearPredictor(1e6, 0.0, 0.0, peaks))
    d = core.step(0.0, (0.5, 1.0), snap(tilt=math.radians(1.0), rate=0.1), True)
    assert (d.mode, d.boom, d.stick, d.scaling) == (Mode.RECOVER, 0.0, -1.0, 0.0)
    # still tipping, then back on the ground but not yet at rest long enough
    assert core.step(0.1, (0.5, 1.0), snap(tilt=0.01, rate=-0.1), True).mode is Mode.RECOVER
    assert core.step(0.2, (0.5, 1.0), snap(), True).mode is Mode.RECOVER
    assert core.step(0.6, (0.5, 1.0), snap(), True).mode is Mode.RECOVER
    d = core.step(0.75, (0.5, 1.0), snap(), True)
    assert (d.mode, d.boom, d.stick) == (Mode.PASS, 0.5, 1.0)
    assert "handed back" in d.reason
    assert core.counts["recover"] == 1 and core.interventions == 1


def test_a_tip_under_way_is_recovered_with_the_monitor_stale_then_neutral_at_rest():
    peaks = {c: 0.1 for c in RECOVERY_FRONT}
    peaks[(0.0, -1.0)] = 0.03
    core = GuardCore(GuardConfig(rest_time=0.5), LinearPredictor(1e6, 0.0, 0.0, peaks))
    # the monitor is stale but the guard's own machine state shows a tip: recover
    d = core.step(0.0, (1.0, 0.0), snap(tilt=math.radians(1.0), rate=0.1), False)
    assert (d.mode, d.boom, d.stick) == (Mode.RECOVER, 0.0, -1.0)
    assert d.reason.startswith("monitor stale, tip started")
    d = core.step(0.1, (1.0, 0.0), snap(tilt=0.01, rate=-0.1), False)
    assert (d.mode, d.boom, d.stick) == (Mode.RECOVER, 0.0, -1.0)
    assert core.step(0.2, (1.0, 0.0), snap(), False).mode is Mode.RECOVER
    # at rest with the monitor still stale: neutral, never the operator's lever
    d = core.step(0.75, (1.0, 0.0), snap(), False)
    assert (d.mode, d.boom, d.stick) == (Mode.FAIL_CLOSED, 0.0, 0.0)
    assert core.step(0.8, (1.0, 0.0), snap(), False).mode is Mode.FAIL_CLOSED
    # a tip under way and the machine state late: the recovery goes on for one horizon
    core = GuardCore(GuardConfig(horizon=2.0), LinearPredictor(1e6, 0.0, 0.0, peaks))
    core.step(0.0, (1.0, 0.0), snap(tilt=math.radians(1.0), rate=0.1), True)
    d = core.step(1.9, (1.0, 0.0), None, False)
    assert (d.mode, d.boom, d.stick) == (Mode.RECOVER, 0.0, -1.0)
    assert "no fresh machine state" in d.reason
    d = core.step(2.1, (1.0, 0.0), None, False)
    assert (d.mode, d.boom, d.stick) == (Mode.FAIL_CLOSED, 0.0, 0.0)
    # no tip, the monitor stale: neutral as before; with the override too
    core = GuardCore(GuardConfig(override=True), LinearPredictor(1e6, 0.0, 0.0, peaks))
    d = core.step(0.0, (1.0, 0.0), snap(tilt=math.radians(1.0)), False)
    assert d.mode is Mode.FAIL_CLOSED


def test_a_recovery_whose_prediction_freezes_in_both_lift_is_not_chosen():
    class Freezing(LinearPredictor):
        def predict(self, snap, commands, horizon):
            p = super().predict(snap, commands, horizon)
            p.horizon = horizon
            # the least peak, but the model froze (both edges lifted) half way
            p.simulated = horizon / 2 if tuple(commands) == (-1.0, -1.0) else horizon
            return p

    peaks = {c: 0.1 for c in RECOVERY_FRONT}
    peaks[(-1.0, -1.0)] = 0.001
    peaks[(-0.45, -1.0)] = 0.05
    core = GuardCore(GuardConfig(), Freezing(1e6, 0.0, 0.0, peaks))
    d = core.step(0.0, (1.0, 0.0), snap(tilt=math.radians(1.0), rate=0.1), True)
    assert (d.mode, d.boom, d.stick) == (Mode.RECOVER, -0.45, -1.0)


def test_rear_tip_recovery_moves_the_load_out_and_down():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0))
    d = core.step(0.0, (1.0, -1.0), snap(tilt=-math.radians(0.5)), True)
    assert d.mode is Mode.RECOVER and d.boom <= 0.0 and d.stick >= 0.0


def test_non_finite_operator_commands_are_neutral_never_nan():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0))
    d = core.step(0.0, (math.nan, math.inf), snap(), True)
    assert (d.boom, d.stick) == (0.0, 0.0)
    d = core.step(0.1, (3.0, -3.0), snap(), True)
    assert (d.boom, d.stick) == (1.0, -1.0)


def test_each_edge_is_judged_against_its_own_margins():
    cfg = GuardConfig(margin_slow=80e3, margin_stop=30e3, margin_slow_rear=40e3,
                      margin_stop_rear=10e3)
    # a rear margin of 45 kN m is clear for the rear edge (it would not be for the front)
    core = GuardCore(cfg, LinearPredictor(1e6, 0.0, 0.0, rear=45e3))
    assert core.step(0.0, (0.5, 0.5), snap(), True).mode is Mode.PASS
    # 25 kN m at the rear: level (25 - 10) / 30 = 0.5 -> the lowering motion at half speed
    pred = LinearPredictor(1e6, 0.0, 0.0, rear=25e3)
    core = GuardCore(cfg, pred)
    d = core.step(0.0, (0.5, 0.0), snap(), True)
    assert d.mode is Mode.LIMIT and d.boom == pytest.approx(0.25) and d.scaling == 0.5
    with pytest.raises(ValueError, match="margin_slow_rear"):
        GuardConfig(margin_slow_rear=5e3, margin_stop_rear=10e3)


# -- load utilisation (issue 13): only the motions that reduce it pass ----------------------
def usnap(boom=0.5, stick=-1.5, payload=3000.0):
    return SimpleNamespace(base_tilt=0.0, base_tilt_rate=0.0, boom_angle=boom,
                           stick_angle=stick, payload_mass=payload)


def radius_utilisation(payload, boom, stick):
    """A hand-made chart: utilisation grows with the stick angle (reach), falls with the boom."""
    return payload / 3000.0 * (1.0 + 0.5 * (stick + 1.5) - 0.2 * (boom - 0.5))


def test_at_caution_only_the_motions_that_reduce_the_utilisation_pass():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0),
                     utilisation_of=radius_utilisation)
    # stick out (+) raises it, boom up (+) lowers it: the stick is stopped, the boom passes
    d = core.step(0.0, (0.6, 0.8), usnap(), True, utilisation=0.95)
    assert (d.mode, d.boom, d.stick, d.scaling) == (Mode.LIMIT, 0.6, 0.0, 0.0)
    assert "stick stopped" in d.reason and d.intervened
    # reversed: stick in (-) lowers it and passes, boom down (-) raises it and is stopped
    d = core.step(0.1, (-0.6, -0.8), usnap(), True, utilisation=0.95)
    assert (d.mode, d.boom, d.stick) == (Mode.LIMIT, 0.0, -0.8)
    assert "boom stopped" in d.reason


def test_below_caution_or_without_a_utilisation_the_rule_is_off():
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0),
                     utilisation_of=radius_utilisation)
    for u in (0.89, None, math.nan):
        d = core.step(0.0, (-0.6, 0.8), usnap(), True, utilisation=u)
        assert (d.mode, d.boom, d.stick) == (Mode.PASS, -0.6, 0.8), u
    # the caution level is the parameter's
    core.config = GuardConfig(utilisation_caution=0.8)
    d = core.step(0.1, (-0.6, 0.8), usnap(), True, utilisation=0.85)
    assert (d.boom, d.stick) == (0.0, 0.0)


def test_the_margin_rule_still_applies_to_what_the_utilisation_lets_through():
    # boom up lowers the utilisation, but the predicted margin at a full boom lever is low
    core = GuardCore(GuardConfig(), LinearPredictor(100e3, -40e3, 0.0),
                     utilisation_of=radius_utilisation)
    d = core.step(0.0, (1.0, 0.8), usnap(), True, utilisation=0.95)
    assert d.mode is Mode.LIMIT and d.stick == 0.0
    assert d.boom == pytest.approx(0.6)      # scaled by the predicted level (60e3 N m)


def test_the_real_chart_stops_reaching_out_and_lets_the_load_come_in():
    from loglo_ros.model.params import load_machine
    from loglo_ros.nodes.guard.core import chart_utilisation
    from loglo_ros.paths import default_machine_file

    m = load_machine(default_machine_file())
    of = chart_utilisation(m, 0.0)
    q4, q5 = math.radians(20.0), math.radians(-90.0)
    # the payload that puts this pose at 95 % of its rated load
    payload = 0.95 / of(1.0, q4, q5)
    assert of(payload, q4, q5) == pytest.approx(0.95, rel=1e-6)
    core = GuardCore(GuardConfig(), LinearPredictor(1e6, 0.0, 0.0), utilisation_of=of)
    s = usnap(q4, q5, payload)
    d = core.step(0.0, (0.0, 0.7), s, True, utilisation=0.95)   # stick out: reach grows
    assert (d.boom, d.stick) == (0.0, 0.0)
    d = core.step(0.1, (0.0, -0.7), s, True, utilisation=0.95)  # stick in: it comes in
    assert (d.mode, d.boom, d.stick) == (Mode.PASS, 0.0, -0.7)


class TiltDependent:
    """Predicts each recovery's peak from the present tilt: neutral is best from a small tilt
    (peak 0.01 deg above it) and worst once the base is past 0.3 deg (a second tip after a
    landing, which neutral does not stop)."""

    def predict(self, snap, commands, horizon):
        tilt = snap.base_tilt
        if tuple(commands) == (0.0, 0.0):
            extra = math.radians(0.01 if tilt < math.radians(0.3) else 3.0)
        else:
            extra = math.radians(0.4 if tuple(commands) == (-0.45, -1.0) else 0.5)
        return SimpleNamespace(overturn=False, time_to_tip=0.0, edge="front",
                               peak_tilt=tilt + extra, min_front_margin=-1.0,
                               min_rear_margin=5e5, events=(), horizon=horizon,
                               simulated=horizon)


def test_a_tip_that_outgrows_its_recovery_is_planned_again():
    core = GuardCore(GuardConfig(), TiltDependent())
    d = core.step(0.0, (0.0, 0.0), snap(math.radians(0.15), 0.01), True)
    assert d.mode is Mode.RECOVER and (d.advised_boom, d.advised_stick) == (0.0, 0.0)
    # 0.3 deg: past neither the predicted 0.16 deg peak + replan_tilt (0.41 deg): kept
    d = core.step(0.1, (0.0, 0.0), snap(math.radians(0.3), 0.01), True)
    assert (d.advised_boom, d.advised_stick) == (0.0, 0.0) and "recovering" in d.reason
    # 0.5 deg: the prediction no longer describes the machine: chosen again from here
    d = core.step(0.2, (0.0, 0.0), snap(math.radians(0.5), 0.01), True)
    assert d.mode is Mode.RECOVER and (d.advised_boom, d.advised_stick) == (-0.45, -1.0)
    assert "past the recovery's prediction" in d.reason
    # within the new recovery's 0.9 deg prediction: kept
    d = core.step(0.3, (0.0, 0.0), snap(math.radians(0.6), 0.01), True)
    assert (d.advised_boom, d.advised_stick) == (-0.45, -1.0) and "recovering" in d.reason


def test_replan_tilt_must_be_positive():
    with pytest.raises(ValueError, match="replan_tilt"):
        GuardConfig(replan_tilt=0.0)
