"""The scenario player's sequencing: schedules, once-only triggers, payload events."""

import math
import textwrap

import pytest

from loglo_ros.errors import ConfigError
from loglo_ros.model.scenario import load_scenario
from loglo_ros.nodes.player.core import PlayerCore, check_playable
from loglo_ros.paths import scenario_file

SCENARIO = """
duration: 10.0
initial: {boom_angle_deg: 50.0, stick_angle_deg: -130.0, payload_mass: 5000.0}
commands:
  boom: {interp: linear, points: [[1.0, 0.0], [2.0, -0.5]]}
  stick: {interp: step, points: [[0.0, 0.0], [1.0, 0.8]]}
payload:
  - {t: 8.0, mass: 0.0}
triggers:
  - name: retract
    when: {base_tilt_deg: {above: 6.0}, t: {above: 3.0}}
    commands: {stick: {interp: step, points: [[0.0, -1.0], [1.5, 0.0]]}}
  - name: drop
    when: {moment_front: {below: -1000.0}}
    payload_mass: 100.0
  - name: stop
    after: retract
    when: {stick_angle_deg: {below: -90.0}}
    commands: {boom: 0.25}
"""


@pytest.fixture
def core(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(SCENARIO)
    return PlayerCore(load_scenario(p))


def test_commands_follow_the_schedules(core):
    assert core.step(0.5).commands == {"boom": 0.0, "stick": 0.0, "swing": 0.0}
    assert core.step(1.5).commands == {"boom": pytest.approx(-0.25), "stick": 0.8,
                                       "swing": 0.0}  # no swing schedule: neutral


def test_trigger_fires_once_when_all_conditions_hold_and_shifts_its_schedule(core):
    tilt = {"base_tilt": math.radians(7.0)}
    assert core.step(2.9, tilt).fired == ()  # t condition not yet true
    s = core.step(3.2, tilt)
    assert s.fired == ("retract",) and s.commands["stick"] == -1.0
    assert core.step(4.6, tilt).commands["stick"] == -1.0
    assert core.step(4.8, tilt).commands["stick"] == 0.0  # 3.2 + 1.5
    assert [n for _, n in core.fired_triggers] == ["retract"]


def test_trigger_waits_for_its_signals(core):
    core.step(1.0, {"base_tilt": 0.0})
    assert "moment_front" in core.missing and "drop" in core.pending_triggers
    s = core.step(1.1, {"base_tilt": 0.0, "moment_front": -2000.0})
    assert s.fired == ("drop",) and s.payload_mass == 100.0
    assert core.step(1.2, {"moment_front": -2000.0}).payload_mass is None


def test_payload_events_fire_at_their_time_and_done_is_neutral(core):
    assert core.step(7.9).payload_mass is None
    s = core.step(8.0)
    assert s.payload_mass == 0.0 and s.fired == ("payload[0]",)
    end = core.step(10.0)
    assert end.done and end.commands == {"boom": 0.0, "stick": 0.0, "swing": 0.0}


def test_kinematic_scenarios_are_refused(tmp_path):
    p = tmp_path / "k.yaml"
    p.write_text(textwrap.dedent("""
        duration: 5.0
        hydraulics: false
        initial: {boom_angle: 0.5, stick_angle: -1.0}
        arm:
          boom: {points: [[0.0, 0.5], [2.0, 0.2]]}
    """))
    with pytest.raises(ConfigError, match="joint trajectories") as e:
        PlayerCore(load_scenario(p))
    assert "k.yaml" in str(e.value)


def test_a_trigger_with_after_waits_for_the_named_trigger(core):
    curled = {"base_tilt": 0.0, "stick_angle": math.radians(-100.0)}
    assert core.step(3.5, curled).fired == ()  # retract has not fired
    both = {"base_tilt": math.radians(7.0), "stick_angle": math.radians(-100.0)}
    assert core.step(3.6, both).fired == ("retract",)
    s = core.step(3.7, both)
    assert s.fired == ("stop",) and s.commands["boom"] == 0.25


SWING = """
duration: 6.0
initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0, swing_deg: 5.0, payload_mass: 0.0}
commands:
  swing: {interp: linear, points: [[0.0, 0.0], [1.0, 0.0], [2.0, 0.5], [3.0, 1.0]]}
triggers:
  - name: brake
    when: {t: {above: 4.0}}
    commands: {swing: {interp: step, points: [[0.0, -0.3], [0.5, 0.0]]}, boom: 0.2}
"""


@pytest.fixture
def swing_scenario(tmp_path):
    p = tmp_path / "swing.yaml"
    p.write_text(SWING)
    return load_scenario(p)


def test_a_scenario_that_swings_is_refused_by_default_naming_the_key(swing_scenario):
    with pytest.raises(ConfigError, match="3D model") as e:
        PlayerCore(swing_scenario)
    assert e.value.key == "initial.swing" and "swing.yaml" in str(e.value)
    assert "allow_swing:=true" in str(e.value)
    with pytest.raises(ConfigError, match="3D model"):
        check_playable(swing_scenario)


def test_allow_swing_plays_the_swing_schedule_and_the_triggers_swing(swing_scenario):
    core = PlayerCore(swing_scenario, allow_swing=True)
    check_playable(swing_scenario, allow_swing=True)  # no error
    assert core.step(0.5).commands == {"boom": 0.0, "stick": 0.0, "swing": 0.0}
    assert core.step(1.5).commands["swing"] == pytest.approx(0.25)
    assert core.step(2.5).commands["swing"] == pytest.approx(0.75)
    s = core.step(4.2, {})
    assert s.fired == ("brake",)
    assert s.commands == {"boom": 0.2, "stick": 0.0, "swing": -0.3}
    assert core.step(4.8).commands["swing"] == 0.0          # 4.2 + 0.5: the step to 0
    end = core.step(6.0)
    assert end.done and end.commands == {"boom": 0.0, "stick": 0.0, "swing": 0.0}


def test_allow_swing_does_not_admit_kinematic_scenarios(tmp_path):
    p = tmp_path / "k.yaml"
    p.write_text(textwrap.dedent("""
        duration: 5.0
        hydraulics: false
        initial: {boom_angle: 0.5, stick_angle: -1.0}
        arm:
          boom: {points: [[0.0, 0.5], [2.0, 0.2]]}
    """))
    with pytest.raises(ConfigError, match="joint trajectories"):
        PlayerCore(load_scenario(p), allow_swing=True)


def test_the_shipped_side_tip_story_plays_its_swing_schedule():
    sc = load_scenario(scenario_file("side_tip_swing"))
    core = PlayerCore(sc, allow_swing=True)
    assert core.step(2.0).commands["swing"] == pytest.approx(0.5)
    assert core.step(4.3).commands["swing"] == pytest.approx(0.0)
