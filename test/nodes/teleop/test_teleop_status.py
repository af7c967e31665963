"""teleop_status: the status line and the joystick deadman, without ROS or a clock."""

import math

import pytest

from loglo_ros.nodes.teleop.status import JoyConfig, JoyMapper, StatusBoard, in_place


def _line(board, now, **kw):
    args = dict(boom_scale=0.5, stick_scale=0.6, swing_scale=0.7, boom=0.5, stick=0.0,
                swing=-0.35)
    args.update(kw)
    return board.line(now, **args)


def test_status_line_shows_scales_commands_and_what_the_topics_said():
    b = StatusBoard(stale_after=1.0)
    b.update("tilt", math.radians(1.5), 10.0)
    b.update("front_margin", 123_456.0, 10.0)
    b.update("rear_margin", 870_000.0, 10.0)
    b.update("monitor", "warning", 10.0)
    b.update("time_to_tip", 1.25, 10.0)
    b.update("guard", "limit", 10.0)
    b.update("guard_scaling", 0.4, 10.0)
    line = _line(b, 10.5)
    for part in ("scale b0.50 s0.60 w0.70", "sent b+0.50 s+0.00 w-0.35", "tilt +1.50deg",
                 "Mf 123kNm", "-Mr 870kNm", "monitor warning", "tip in 1.2s", "guard limit x0.40"):
        assert part in line, (part, line)


def test_missing_and_stale_values_are_marked_not_shown_as_numbers():
    b = StatusBoard(stale_after=1.0)
    line = _line(b, 0.0)
    assert "tilt -" in line and "Mf -" in line and "monitor -" in line and "tip in -" in line
    assert "guard" not in line          # no guard in the loop: nothing about it
    b.update("front_margin", 5e4, 0.0)
    b.update("time_to_tip", math.inf, 0.0)
    assert "Mf 50kNm" in _line(b, 0.5) and "tip in none" in _line(b, 0.5)
    assert "Mf ?" in _line(b, 1.6) and "tip in ?" in _line(b, 1.6)
    with pytest.raises(KeyError, match="tilt"):
        b.update("tlit", 0.0, 0.0)


def test_a_quiet_monitor_reads_its_latched_state_and_a_silent_one_reads_unknown():
    b = StatusBoard(stale_after=1.0)
    b.update("monitor", "stable", 10.0)       # latched: sent once, long ago
    for k in range(50):                       # margins at 10 Hz for 5 s: the monitor is alive
        b.update("front_margin", 1e5, 10.0 + 0.1 * k)
        b.heartbeat("monitor", 10.0 + 0.1 * k)
    assert "monitor stable" in _line(b, 14.95)
    assert "monitor ?" in _line(b, 15.0 + 1.01)   # then nothing for more than stale_after


def test_the_diagnostics_heartbeat_keeps_the_state_fresh_for_its_own_window():
    b = StatusBoard(stale_after=1.0)
    b.update("monitor", "stale", 0.0)         # no joint states: no margins, state latched
    for k in range(10):                       # /diagnostics at 1 Hz, window 3 s
        b.heartbeat("monitor", float(k), window=3.0)
        assert "monitor stale" in _line(b, k + 0.99)
    assert "monitor stale" in _line(b, 9.0 + 2.99)
    assert "monitor ?" in _line(b, 9.0 + 3.01)


def test_a_heartbeat_never_shortens_a_longer_window_and_names_must_be_fields():
    b = StatusBoard(stale_after=1.0)
    b.update("monitor", "caution", 0.0)
    b.heartbeat("monitor", 0.0, window=3.0)
    b.heartbeat("monitor", 0.5)               # a margin: fresh until 1.5, not only until then
    assert "monitor caution" in _line(b, 2.9)
    with pytest.raises(KeyError, match="monitr"):
        b.heartbeat("monitr", 0.0)


def test_in_place_returns_to_column_zero_erases_and_cuts_to_the_width():
    assert in_place("abc") == "\rabc\x1b[K"
    assert in_place("x" * 50, width=20) == "\r" + "x" * 19 + "\x1b[K"


def _joy(buttons=(), axes=()):
    b = [0] * 8
    for i in buttons:
        b[i] = 1
    a = [0.0] * 6
    for i, v in axes:
        a[i] = v
    return a, b


def test_joystick_moves_only_while_the_deadman_is_held_and_sends_one_zero_on_release():
    j = JoyMapper(JoyConfig(), timeout=0.3)
    j.joy(*_joy(axes=[(1, 1.0), (4, -0.5)]), now=0.0)       # no deadman: nothing
    assert j.tick(0.0) is None
    j.joy(*_joy(buttons=[4], axes=[(1, 1.0), (4, -0.5)]), now=0.1)
    assert j.tick(0.1) == pytest.approx((0.5, -0.25, 0.0))
    j.joy(*_joy(buttons=[4, 5], axes=[(1, 1.0), (4, -0.5)]), now=0.2)   # turbo
    assert j.tick(0.2) == pytest.approx((1.0, -0.5, 0.0))
    j.joy(*_joy(axes=[(1, 1.0)]), now=0.3)                    # deadman released
    assert j.tick(0.3) == (0.0, 0.0, 0.0)
    assert j.tick(0.35) is None


def test_joystick_swing_axis_swings_with_the_deadman_and_zeroes_on_release():
    # the left stick's horizontal axis (0, pushed left > 0) swings the boom to the left
    j = JoyMapper(JoyConfig(scale_swing=0.4, scale_turbo_swing=0.9), timeout=0.3)
    j.joy(*_joy(axes=[(0, 1.0)]), now=0.0)                    # no deadman: nothing
    assert j.tick(0.0) is None
    j.joy(*_joy(buttons=[4], axes=[(0, 1.0)]), now=0.1)
    assert j.tick(0.1) == pytest.approx((0.0, 0.0, 0.4))
    j.joy(*_joy(buttons=[4], axes=[(0, -2.0)]), now=0.15)      # clamped to the unit axis
    assert j.tick(0.15) == pytest.approx((0.0, 0.0, -0.4))
    j.joy(*_joy(buttons=[4, 5], axes=[(0, -0.5), (1, 0.5)]), now=0.2)   # turbo, with boom
    assert j.tick(0.2) == pytest.approx((0.5, 0.0, -0.45))
    j.joy(*_joy(axes=[(0, -0.5)]), now=0.3)                    # released: one zero
    assert j.tick(0.3) == (0.0, 0.0, 0.0)
    assert j.tick(0.35) is None
    j.joy(*_joy(buttons=[4], axes=[(0, 0.04)]), now=0.4)       # within the deadzone
    assert j.tick(0.4) == (0.0, 0.0, 0.0)


def test_joystick_silence_with_the_deadman_held_returns_to_zero():
    j = JoyMapper(JoyConfig(), timeout=0.3)
    j.joy(*_joy(buttons=[4], axes=[(1, -0.8)]), now=0.0)
    assert j.tick(0.2) == pytest.approx((-0.4, 0.0, 0.0))
    assert j.tick(0.31) == (0.0, 0.0, 0.0)
    assert j.tick(0.4) is None


def test_joystick_deadzone_short_messages_and_nan_are_neutral():
    j = JoyMapper(JoyConfig(deadzone=0.1), timeout=0.3)
    j.joy([0.0, 0.05, 0.0, 0.0, math.nan], [0, 0, 0, 0, 1], now=0.0)
    assert j.tick(0.0) == (0.0, 0.0, 0.0)
    j.joy([0.3], [0, 0, 0, 0, 1], now=0.1)        # axes 1 and 4 missing: boom, stick 0
    assert j.tick(0.1) == pytest.approx((0.0, 0.0, 0.15))   # axis 0, the swing, 0.5 x 0.3
    j.joy([], [], now=0.2)                                    # no buttons: released
    assert j.tick(0.2) == (0.0, 0.0, 0.0) and j.tick(0.25) is None


@pytest.mark.parametrize("kw,name", [({"enable_button": -1}, "enable_button"),
                                     ({"enable_turbo_button": 4}, "enable_turbo_button"),
                                     ({"scale_boom": 1.5}, "scale_boom"),
                                     ({"deadzone": 1.0}, "deadzone"),
                                     ({"axis_stick": 1.0}, "axis_stick"),
                                     ({"axis_swing": -1}, "axis_swing"),
                                     ({"scale_swing": 0.0}, "scale_swing"),
                                     ({"scale_turbo_swing": 2.0}, "scale_turbo_swing"),
                                     ({"axis_swing": 1}, "axis_boom, axis_swing"),
                                     ({"axis_swing": 4}, "axis_stick, axis_swing"),
                                     ({"axis_stick": 1}, "axis_boom, axis_stick")])
def test_joy_config_names_the_bad_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        JoyConfig(**kw)


def test_teleop_node_declares_the_joy_defaults_of_joy_config():
    from dataclasses import fields

    from loglo_ros.nodes.teleop.params import TELEOP_NODE

    # teleop_node declares its parameters from the schema (teleop/params.py's TELEOP_NODE)
    declared = {p.field or p.name: p.default for p in TELEOP_NODE.params}
    cfg = JoyConfig()
    for f in fields(JoyConfig):
        assert declared[f.name] == getattr(cfg, f.name), f.name
