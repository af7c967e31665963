"""Scenario files: schedules, moves, the loader and its errors (file, key, line, rule)."""

import math
from pathlib import Path

import numpy as np
import pytest

from loglo_ros.errors import ConfigError
from loglo_ros.model.runner import build_simulator
from loglo_ros.model.scenario import (
    Condition,
    Schedule,
    Trigger,
    load_scenario,
    quintic_move,
)
from loglo_ros.nodes.player.core import check_playable
from loglo_ros.paths import data_path

SHIPPED = sorted(data_path("scenarios").glob("*.yaml"))

MINIMAL = """\
duration: 5.0
initial:
  boom_angle_deg: 30.0
  stick_angle_deg: -90.0
"""


def _write(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_schedule_derivatives_match_finite_differences(interp):
    s = Schedule((1.0, 2.0, 4.0), (0.0, 1.0, -0.5), interp)
    h = 1e-6
    for t in np.linspace(1.05, 3.95, 23):
        if abs(t - 2.0) < 1e-3:
            continue
        v, d1, d2 = s.derivatives(t)
        assert v == pytest.approx(s.value(t))
        assert d1 == pytest.approx((s.value(t + h) - s.value(t - h)) / (2 * h), rel=1e-5,
                                   abs=1e-6)
        if interp == "smooth":
            fd2 = (s.derivatives(t + h)[1] - s.derivatives(t - h)[1]) / (2 * h)
            assert d2 == pytest.approx(fd2, rel=1e-4, abs=1e-4)


def test_schedule_holds_its_ends_and_steps_are_right_continuous():
    s = Schedule((1.0, 2.0), (0.3, -0.7), "step")
    assert s.value(0.0) == 0.3
    assert s.value(1.999) == 0.3
    assert s.value(2.0) == -0.7
    assert s.value(50.0) == -0.7
    lin = Schedule((1.0, 2.0), (0.0, 1.0), "linear")
    assert lin.value(1.25) == pytest.approx(0.25)
    assert lin.derivatives(1.5)[1] == pytest.approx(1.0)


def test_smooth_schedule_passes_its_points_at_rest():
    s = Schedule((1.0, 10.0), (0.8, 0.0), "smooth")
    for t in (1.0, 10.0):
        v, d1, d2 = s.derivatives(t)
        assert d1 == pytest.approx(0.0, abs=1e-12)
        assert d2 == pytest.approx(0.0, abs=1e-12)
    assert s.value(5.5) == pytest.approx(0.4)


def test_quintic_move_meets_its_boundary_conditions():
    q = quintic_move(2.0, -0.3, 0.4, -1.2, -1.5, 1.5)
    assert q.derivatives(2.0) == pytest.approx((-0.3, 0.4, -1.2))
    end = q.derivatives(3.5 - 1e-12)
    assert end == pytest.approx((-1.5, 0.0, 0.0), abs=1e-9)
    assert q.derivatives(10.0) == (pytest.approx(-1.5), 0.0, 0.0)


def test_trigger_margin_is_the_smallest_condition_margin():
    trig = Trigger("x", (Condition("t", "above", 5.0), Condition("boom_angle", "below", 0.2)),
                   payload_mass=0.0)
    assert trig.margin({"t": 6.0, "boom_angle": 0.1}) == pytest.approx(0.1)
    assert trig.margin({"t": 4.0, "boom_angle": 0.1}) == pytest.approx(-1.0)
    assert trig.margin({"t": 6.0, "boom_angle": 0.5}) < 0.0


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_scenario_loads(path):
    sc = load_scenario(path)
    assert sc.name == path.stem
    assert sc.duration > 0.0
    assert sc.machine_file.is_file()


def test_degrees_are_converted_to_radians(tmp_path):
    sc = load_scenario(_write(tmp_path, MINIMAL + "slope_deg: -20\n"))
    assert sc.boom_angle == pytest.approx(math.radians(30.0))
    assert sc.stick_angle == pytest.approx(math.radians(-90.0))
    assert sc.slope == pytest.approx(math.radians(-20.0))
    assert sc.hydraulics is True and sc.payload_mass == 0.0


def test_trigger_conditions_and_relative_schedules_are_read(tmp_path):
    text = MINIMAL + """\
triggers:
  - name: a
    when: {base_tilt_deg: {above: 6.0}, t: {above: 2.0}}
    commands: {stick: {interp: linear, points: [[0.0, 0.0], [0.5, -1.0]]}}
  - name: b
    after: a
    when: {stick_angle_deg: {below: -90}}
    payload_mass: 0.0
"""
    sc = load_scenario(_write(tmp_path, text))
    a, b = sc.triggers
    assert {c.signal for c in a.conditions} == {"base_tilt", "t"}
    tilt = next(c for c in a.conditions if c.signal == "base_tilt")
    assert tilt.threshold == pytest.approx(math.radians(6.0)) and tilt.op == "above"
    assert a.commands["stick"].values == (0.0, -1.0)
    assert b.after == "a" and b.payload_mass == 0.0


BAD = [
    ("unknown top key", MINIMAL + "durration: 3\n", "durration", 5, "unknown key"),
    ("missing duration", "initial:\n  boom_angle: 0.1\n  stick_angle: -1\n", "duration",
     None, "missing required key"),
    ("wrong type", MINIMAL.replace("5.0", "soon"), "duration", 1, "must be a number"),
    ("both slope forms", MINIMAL + "slope: 0.1\nslope_deg: 5\n", "slope_deg", 6, "not both"),
    ("command out of range", MINIMAL + "commands:\n  boom: {points: [[0, 1.5]]}\n",
     "commands.boom.points[0]", 6, "within [-1, 1]"),
    ("times decrease", MINIMAL + "commands:\n  boom: {interp: linear, points: [[2, 0], "
     "[1, 0.5]]}\n", "commands.boom.points[1]", 6, "must not decrease"),
    ("unknown signal", MINIMAL + "triggers:\n  - when: {tilt: {above: 1}}\n    "
     "payload_mass: 0\n", "triggers[0].when.tilt", 6, "unknown key"),
    ("after names no trigger", MINIMAL + "triggers:\n  - after: nope\n    when: {t: {above: "
     "1}}\n    payload_mass: 0\n", "triggers[0].after", 6, "earlier trigger"),
    ("arm with hydraulics", MINIMAL + "arm:\n  boom: {points: [[0, 0.1]]}\n", "arm", 5,
     "hydraulics: false"),
    ("negative payload", MINIMAL + "payload:\n  - {t: 1.0, mass: -3}\n", "payload[0].mass",
     6, "must be >= 0"),
    ("bad yaml", MINIMAL + "initial: [\n", None, None, "invalid YAML"),
]


@pytest.mark.parametrize("case,text,key,line,rule", BAD, ids=[b[0] for b in BAD])
def test_bad_scenario_is_a_config_error_naming_file_key_line_rule(tmp_path, case, text, key,
                                                                   line, rule):
    p = _write(tmp_path, text)
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    err = ei.value
    assert err.file == str(p)
    if key is not None:
        assert err.key == key
    if line is not None:
        assert err.line == line
    assert rule in err.rule
    assert str(p) in str(err)


def test_machine_path_is_relative_to_the_scenario(tmp_path):
    with pytest.raises(ConfigError) as ei:
        load_scenario(_write(tmp_path, MINIMAL + "machine: other.yaml\n"))
    assert ei.value.key == "machine"
    assert str(tmp_path / "other.yaml") in ei.value.rule


def test_a_file_that_is_not_utf8_is_a_config_error(tmp_path):
    p = tmp_path / "latin1.yaml"
    p.write_bytes(MINIMAL.encode() + b"name: caf\xe9\n")
    with pytest.raises(ConfigError, match="not UTF-8") as ei:
        load_scenario(p)
    assert ei.value.file == str(p)


def test_nesting_too_deep_is_a_config_error(tmp_path):
    p = tmp_path / "deep.yaml"
    p.write_text("a: " + "[" * 3000 + "]" * 3000 + "\n")
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    assert ei.value.file == str(p)


def test_the_initial_angle_keys_are_remembered_as_written(tmp_path):
    sc = load_scenario(_write(tmp_path, MINIMAL.replace("stick_angle_deg: -90.0",
                                                        "stick_angle: -1.5")))
    assert sc.written["initial.boom_angle"] == ("initial.boom_angle_deg", 3)
    assert sc.written["initial.stick_angle"] == ("initial.stick_angle", 4)


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_every_shipped_scenario_builds_a_simulator_at_rest(path):
    from loglo_ros.model.runner import build_simulator

    sc = load_scenario(path)
    sim = build_simulator(sc)
    s = sim.state
    assert s.t == 0.0 and s.base_tilt == 0.0
    assert s.boom_angle == pytest.approx(sc.boom_angle)
    assert s.payload_mass == sc.payload_mass


def test_a_scenario_may_swing_and_stand_on_a_cross_slope(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("duration: 2.0\ncross_slope_deg: 5.0\nhydraulics: true\n"
                 "initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0, swing_deg: 30.0}\n"
                 "commands: {swing: {interp: linear, points: [[0.0, 0.0], [1.0, 0.5]]}}\n"
                 "triggers:\n  - {when: {t: {above: 1.5}}, commands: {swing: 0.0}}\n")
    sc = load_scenario(p)
    assert sc.spatial
    assert sc.swing_angle == pytest.approx(math.radians(30.0))
    assert sc.cross_slope == pytest.approx(math.radians(5.0))
    assert sc.commands["swing"].values == (0.0, 0.5)
    assert "swing" in sc.triggers[0].commands
    planar = p.with_name("planar.yaml")
    planar.write_text("duration: 2.0\ninitial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0}\n")
    assert not load_scenario(planar).spatial


@pytest.mark.parametrize("extra, key", [
    ("cross_slope_deg: 5.0\n", "cross_slope"),
    ("commands: {swing: 0.5}\n", "commands.swing"),
])
def test_the_planar_simulator_and_the_live_player_refuse_a_3d_scenario_naming_the_key(
        tmp_path, extra, key):
    p = tmp_path / "s.yaml"
    p.write_text("duration: 2.0\nhydraulics: true\n"
                 "initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0}\n" + extra)
    sc = load_scenario(p)
    for refuse in (build_simulator, check_playable):
        with pytest.raises(ConfigError, match="3D model") as info:
            refuse(sc)
        assert info.value.key == key and str(p) in str(info.value)
