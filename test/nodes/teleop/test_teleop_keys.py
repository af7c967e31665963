"""The teleop's key bindings and deadman state machine (pure, time injected)."""

import os

import pytest

from loglo_ros.nodes.teleop.keys import (
    DROP_KEY,
    MAX_SCALE,
    MIN_SCALE,
    MOVE_BINDINGS,
    PICK_KEY,
    QUIT_KEYS,
    RESET_KEY,
    SCALE_BINDINGS,
    STOP_KEYS,
    Command,
    Event,
    KeyReader,
    Teleop,
    TeleopConfig,
    classify,
    keys_from_text,
)


def make(**kw) -> Teleop:
    return Teleop(TeleopConfig(**kw))


@pytest.mark.parametrize(("key", "boom", "stick"), [
    ("i", 0.5, 0.0),    # boom up
    (",", -0.5, 0.0),   # boom down
    ("l", 0.0, 0.5),    # stick out (stick_angle increases)
    ("j", 0.0, -0.5),   # stick in
    ("u", 0.5, -0.5),
    ("o", 0.5, 0.5),
    ("m", -0.5, -0.5),
    (".", -0.5, 0.5),
])
def test_motion_keys_command_direction_times_scale(key, boom, stick):
    t = make(boom_scale=0.5, stick_scale=0.5)
    t.press(key, 0.0)
    assert t.tick(0.0) == Command(boom, stick)


def test_every_arm_key_is_in_the_3x3_block_around_k_and_the_swing_keys_flank_it():
    assert set(MOVE_BINDINGS) == set("uiojlm,.") | {"h", ";"}
    assert {b for b, _, _ in MOVE_BINDINGS.values()} == {-1, 0, 1}
    assert {s for _, s, _ in MOVE_BINDINGS.values()} == {-1, 0, 1}
    # the swing keys move the swing only, and only they move it
    assert {k: d for k, d in MOVE_BINDINGS.items() if d[2]} == {"h": (0, 0, 1),
                                                                 ";": (0, 0, -1)}


def test_no_key_is_bound_twice():
    tables = [set(MOVE_BINDINGS), set(SCALE_BINDINGS), set(STOP_KEYS), {PICK_KEY},
              {DROP_KEY}, {RESET_KEY}, set(QUIT_KEYS)]
    keys = [k for t in tables for k in t]
    assert len(keys) == len(set(keys))


@pytest.mark.parametrize(("key", "swing"), [("h", 0.5), (";", -0.5)])
def test_swing_keys_command_the_swing_only(key, swing):
    t = make(swing_scale=0.5)
    t.press(key, 0.0)
    assert t.tick(0.0) == Command(0.0, 0.0, swing)
    assert classify(key) is Event.NONE


def test_swing_key_held_then_released_gives_one_zero_then_idle():
    t = make(key_timeout=0.3, swing_scale=0.4)
    for n in range(30):                 # held: repeats every 33 ms for one second
        t.press("h", n * 0.033)
        assert t.tick(n * 0.033) == Command(0.0, 0.0, 0.4)
    last = 29 * 0.033
    assert t.tick(last + 0.29) == Command(0.0, 0.0, 0.4)
    assert t.tick(last + 0.31) == Command(0.0, 0.0, 0.0)
    assert t.tick(last + 0.35) is None


def test_an_arm_key_after_a_swing_key_stops_the_swing():
    t = make(boom_scale=0.5, swing_scale=0.5)
    t.press(";", 0.0)
    assert t.tick(0.0) == Command(0.0, 0.0, -0.5)
    t.press("i", 0.05)
    assert t.tick(0.05) == Command(0.5, 0.0, 0.0)
    t.press("k", 0.1)                   # stop
    assert t.tick(0.1) == Command(0.0, 0.0, 0.0)


def test_swing_scale_keys_and_q_z_scale_the_swing_within_the_range():
    t = make(boom_scale=0.5, stick_scale=0.5, swing_scale=0.5)
    t.press("t", 0.0)                   # swing only up
    assert t.scales == pytest.approx((0.5, 0.5, 0.55))
    t.press("b", 0.0)                   # swing only down
    assert t.scales == pytest.approx((0.5, 0.5, 0.495))
    t.press("q", 0.0)                   # all three
    assert t.scales == pytest.approx((0.55, 0.55, 0.5445))
    for _ in range(100):
        t.press("t", 0.0)
    assert t.swing_scale == MAX_SCALE
    for _ in range(200):
        t.press("b", 0.0)
    assert t.swing_scale == MIN_SCALE and t.boom_scale == pytest.approx(0.55)


def test_held_key_repeats_keep_the_command_then_release_gives_one_zero_then_idle():
    t = make(key_timeout=0.3)
    cmds = []
    # a terminal repeats a held key every 33 ms for one second
    now = 0.0
    while now < 1.0:
        t.press("i", now)
        cmds.append(t.tick(now))
        now += 0.033
    assert all(c == Command(0.5, 0.0) for c in cmds)
    last_key = now - 0.033
    # released: still held within key_timeout, zero once after it, then nothing
    assert t.tick(last_key + 0.29) == Command(0.5, 0.0)
    assert t.tick(last_key + 0.31) == Command(0.0, 0.0)
    assert t.tick(last_key + 0.35) is None
    assert t.tick(last_key + 5.0) is None
    assert not t.active


def test_idle_teleop_publishes_nothing():
    t = make()
    assert t.tick(0.0) is None
    assert t.tick(100.0) is None


@pytest.mark.parametrize("stop", ["k", " "])
def test_stop_key_zeroes_at_once(stop):
    t = make()
    t.press("l", 0.0)
    assert t.tick(0.01) == Command(0.0, 0.5)
    t.press(stop, 0.02)
    assert t.tick(0.03) == Command(0.0, 0.0)
    assert t.tick(0.04) is None


def test_input_ended_zeroes_a_moving_arm_once():
    t = make()
    t.press("o", 0.0)
    t.input_ended()
    assert t.tick(0.0) == Command(0.0, 0.0)
    assert t.tick(0.1) is None


def test_input_ended_while_idle_sends_nothing():
    t = make()
    t.input_ended()
    assert t.tick(0.0) is None


def test_quit_key_zeroes_and_reports_quit():
    t = make()
    t.press("i", 0.0)
    r = t.press("\x03", 0.01)
    assert r.event is Event.QUIT
    assert t.tick(0.01) == Command(0.0, 0.0)


def test_changing_direction_takes_effect_immediately():
    t = make(boom_scale=1.0, stick_scale=1.0)
    t.press("i", 0.0)
    assert t.tick(0.0) == Command(1.0, 0.0)
    t.press(",", 0.05)
    assert t.tick(0.05) == Command(-1.0, 0.0)


def test_scale_keys_multiply_by_ten_percent_per_press():
    t = make(boom_scale=0.5, stick_scale=0.5)
    t.press("q", 0.0)
    assert t.boom_scale == pytest.approx(0.55)
    assert t.stick_scale == pytest.approx(0.55)
    t.press("x", 0.0)   # boom only down
    assert t.boom_scale == pytest.approx(0.495)
    assert t.stick_scale == pytest.approx(0.55)
    t.press("e", 0.0)   # stick only up
    assert t.stick_scale == pytest.approx(0.605)
    t.press("i", 0.0)
    assert t.tick(0.0) == Command(pytest.approx(0.495), 0.0)


def test_scale_stays_within_the_spool_range_and_never_reaches_zero():
    t = make(boom_scale=0.5, stick_scale=0.5)
    for _ in range(100):
        t.press("q", 0.0)
    assert t.boom_scale == MAX_SCALE and t.stick_scale == MAX_SCALE
    for _ in range(200):
        t.press("z", 0.0)
    assert t.boom_scale == MIN_SCALE and t.stick_scale == MIN_SCALE
    t.press("j", 0.0)
    assert t.tick(0.0) == Command(0.0, -MIN_SCALE)


def test_scale_key_while_moving_keeps_the_deadman_alive():
    t = make(key_timeout=0.3, boom_scale=0.5)
    t.press("i", 0.0)
    t.press("q", 0.25)
    assert t.tick(0.5) == Command(pytest.approx(0.55), 0.0)
    assert t.tick(0.56) == Command(0.0, 0.0)


def test_pick_and_drop_give_the_payload_mass_to_publish():
    t = make(payload_mass=4000.0)
    pick = t.press("p", 0.0)
    drop = t.press("d", 0.0)
    assert (pick.event, pick.payload_mass) == (Event.PICK, 4000.0)
    assert (drop.event, drop.payload_mass) == (Event.DROP, 0.0)
    assert t.tick(0.0) is None  # payload keys do not move the arm


def test_reset_and_unknown_keys_are_classified_and_do_not_move():
    t = make()
    assert t.press("r", 0.0).event is Event.RESET
    assert t.press("Z", 0.0).event is Event.UNKNOWN
    assert t.tick(0.0) is None
    assert classify("k") is Event.NONE
    assert classify("\x04") is Event.QUIT


def test_press_all_applies_keys_in_order():
    t = make()
    results = t.press_all(keys_from_text("ip,\n"), 0.0)
    assert [r.key for r in results] == ["i", "p", ","]
    assert t.tick(0.0) == Command(-0.5, 0.0)


def test_keys_from_text_drops_line_ends_only():
    assert keys_from_text("i i\r\n,\n") == ["i", " ", "i", ","]


@pytest.mark.parametrize(("field", "value"), [
    ("key_timeout", 0.0), ("key_timeout", float("nan")), ("boom_scale", 0.0),
    ("stick_scale", 1.5), ("boom_scale", float("inf")), ("payload_mass", -1.0),
    ("swing_scale", 0.0), ("swing_scale", float("nan")),
])
def test_bad_config_is_rejected_naming_the_parameter(field, value):
    with pytest.raises(ValueError, match=field):
        TeleopConfig(**{field: value})


def test_key_reader_reads_a_pipe_and_reports_timeout_and_eof():
    r_fd, w_fd = os.pipe()
    try:
        with KeyReader(r_fd) as reader:
            assert not reader.is_tty
            assert reader.read(0.01) == ""
            os.write(w_fd, b"io\n")
            assert reader.read(1.0) == "io\n"
            os.close(w_fd)
            w_fd = -1
            assert reader.read(1.0) is None
    finally:
        os.close(r_fd)
        if w_fd >= 0:
            os.close(w_fd)


def test_key_reader_restores_the_terminal_settings_on_error():
    import pty
    import termios

    master, slave = pty.openpty()
    try:
        before = termios.tcgetattr(slave)
        with pytest.raises(RuntimeError), KeyReader(slave) as reader:
            assert reader.is_tty
            during = termios.tcgetattr(slave)
            assert during[3] & termios.ICANON == 0   # cbreak: no line buffering
            assert during[3] & termios.ECHO == 0
            os.write(master, b"l")
            assert reader.read(1.0) == "l"
            raise RuntimeError("boom")
        assert termios.tcgetattr(slave) == before
    finally:
        os.close(master)
        os.close(slave)
