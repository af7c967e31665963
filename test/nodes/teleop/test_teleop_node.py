"""teleop_node end to end: keys on a pipe in, valve commands on the topics out.

The node runs in its own process on the embedded runtime (as ``ros2 run`` would start it),
with its stdin a pipe; this process subscribes on the same private domain.
"""

import os
import signal
import subprocess
import sys
import time

import pytest
from domains import held_domain

from loglo_ros import ros
from loglo_ros.nodes.common import topics
from loglo_ros.ros import std_msgs

TIMEOUT = 20.0



def _start_teleop(domain, *params):
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain), "LOGLO_ROS_RUNTIME": "embedded"}
    args = [sys.executable, "-m", "loglo_ros.nodes.teleop.node", "--ros-args"]
    for p in params:
        args += ["-p", p]
    return subprocess.Popen(args, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env)


class Probe:
    """Subscribes to the teleop's topics and records (arrival time, value)."""

    def __init__(self, domain):
        ros.init(args=[], domain_id=domain)
        self.node = ros.Node("teleop_probe")
        self.got = {name: [] for name in (topics.BOOM_COMMAND, topics.STICK_COMMAND,
                                          topics.SWING_COMMAND, topics.PAYLOAD_MASS,
                                          topics.SIM_RESET)}
        for name in (topics.BOOM_COMMAND, topics.STICK_COMMAND, topics.SWING_COMMAND,
                     topics.PAYLOAD_MASS):
            self.node.create_subscription(
                std_msgs.msg.Float64, name,
                lambda m, name=name: self.got[name].append((time.monotonic(), m.data)),
                topics.qos_for(ros, name))
        self.node.create_subscription(
            std_msgs.msg.Empty, topics.SIM_RESET,
            lambda m: self.got[topics.SIM_RESET].append((time.monotonic(), None)),
            topics.qos_for(ros, topics.SIM_RESET))

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            ros.spin_once(self.node, timeout_sec=0.01)

    def spin_until(self, cond, what, timeout=TIMEOUT):
        end = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < end, f"timed out waiting for {what}"
            ros.spin_once(self.node, timeout_sec=0.02)

    def close(self):
        self.node.destroy_node()
        ros.try_shutdown()


@pytest.fixture
def probe(request):
    domain = held_domain(request.node.name)
    p = Probe(domain)
    p.domain = domain
    yield p
    p.close()


@pytest.fixture
def teleop(probe):
    proc = _start_teleop(probe.domain, "boom_scale:=0.8", "stick_scale:=0.6",
                         "swing_scale:=0.7", "key_timeout:=0.3", "rate_hz:=20.0",
                         "payload_mass:=4200.0")
    yield proc
    if proc.poll() is None:
        proc.kill()
    proc.wait(timeout=10)
    for stream in (proc.stdin, proc.stdout, proc.stderr):
        stream.close()


def _send(proc, text):
    proc.stdin.write(text.encode())
    proc.stdin.flush()


def _wait_matched(probe, teleop):
    """Wait until the teleop's writers deliver to us, then forget the warm-up messages.

    Discovery is not symmetric in time: this side may see the teleop's writers before they
    see our readers, and a volatile sample published in between is lost. So a motion key
    and a stop are sent until both circuits' messages arrive here.
    """
    probe.spin_until(lambda: all(probe.node.count_publishers(t) >= 1 for t in (
        topics.BOOM_COMMAND, topics.STICK_COMMAND, topics.SWING_COMMAND, topics.PAYLOAD_MASS,
        topics.SIM_RESET)), "the teleop's publishers")
    boom, stick = probe.got[topics.BOOM_COMMAND], probe.got[topics.STICK_COMMAND]
    swing = probe.got[topics.SWING_COMMAND]
    end = time.monotonic() + TIMEOUT
    while not (boom and stick and swing):
        assert time.monotonic() < end, "no command arrived from the teleop"
        _send(teleop, "j\n")
        probe.spin_for(0.05)
    _send(teleop, "k\n")
    probe.spin_until(lambda: boom[-1][1] == 0.0 and stick[-1][1] == 0.0
                     and swing[-1][1] == 0.0, "the warm-up stop")
    probe.spin_for(0.2)
    for got in probe.got.values():
        got.clear()


def test_held_key_streams_the_command_and_release_returns_it_to_zero(probe, teleop):
    _wait_matched(probe, teleop)
    boom = probe.got[topics.BOOM_COMMAND]
    # hold "i" (boom up): a key every 50 ms for 0.6 s, like a terminal's auto-repeat
    end = time.monotonic() + 0.6
    while time.monotonic() < end:
        last_send = time.monotonic()  # the teleop reads the key at this time or later
        _send(teleop, "i\n")
        probe.spin_for(0.05)
    probe.spin_until(lambda: boom and boom[-1][1] == 0.0, "the zero command after release")
    probe.spin_for(0.5)  # nothing more may come while idle
    values = [v for _, v in boom]
    assert values[-1] == 0.0 and values.count(0.0) == 1, values
    assert all(v == pytest.approx(0.8) for v in values[:-1])
    assert len(values) >= 5  # re-published while held
    zero_at = boom[-1][0]
    assert zero_at - last_send >= 0.29  # not before the deadman time (0.3 s)
    stick = [v for _, v in probe.got[topics.STICK_COMMAND]]
    assert len(stick) == len(values) and set(stick) == {0.0}
    swing = [v for _, v in probe.got[topics.SWING_COMMAND]]
    assert len(swing) == len(values) and set(swing) == {0.0}


def test_swing_keys_stream_the_swing_command_and_release_returns_it_to_zero(probe, teleop):
    _wait_matched(probe, teleop)
    swing = probe.got[topics.SWING_COMMAND]
    # hold "h" (swing left, > 0) for 0.6 s, then ";" (right) for 0.3 s, then release
    for key, seconds in (("h", 0.6), (";", 0.3)):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            last_send = time.monotonic()
            _send(teleop, key + "\n")
            probe.spin_for(0.05)
    probe.spin_until(lambda: swing and swing[-1][1] == 0.0, "the zero swing after release")
    probe.spin_for(0.5)  # idle: nothing more
    values = [v for _, v in swing]
    assert values[-1] == 0.0 and values.count(0.0) == 1, values
    left = [v for v in values if v > 0]
    right = [v for v in values if v < 0]
    assert len(left) >= 5 and all(v == pytest.approx(0.7) for v in left)
    assert right and all(v == pytest.approx(-0.7) for v in right)
    assert values.index(right[0]) > values.index(left[-1])  # left, then right
    assert swing[-1][0] - last_send >= 0.29  # not before the deadman time
    for circuit in (topics.BOOM_COMMAND, topics.STICK_COMMAND):
        arm = [v for _, v in probe.got[circuit]]
        assert len(arm) == len(values) and set(arm) == {0.0}, circuit


def test_stick_and_diagonal_keys_command_both_circuits(probe, teleop):
    _wait_matched(probe, teleop)
    _send(teleop, "l\n")
    probe.spin_until(lambda: probe.got[topics.STICK_COMMAND], "a stick command")
    assert probe.got[topics.STICK_COMMAND][0][1] == pytest.approx(0.6)
    _send(teleop, "m\n")  # boom down + stick in
    probe.spin_until(lambda: any(v < 0 for _, v in probe.got[topics.BOOM_COMMAND]),
                     "the diagonal command")
    i = next(k for k, (_, v) in enumerate(probe.got[topics.BOOM_COMMAND]) if v < 0)
    # boom and stick go out together each tick; the stick's may arrive a moment later
    probe.spin_until(lambda: len(probe.got[topics.STICK_COMMAND]) > i, "the stick half")
    assert probe.got[topics.BOOM_COMMAND][i][1] == pytest.approx(-0.8)
    assert probe.got[topics.STICK_COMMAND][i][1] == pytest.approx(-0.6)


def test_payload_and_reset_keys_publish_once(probe, teleop):
    _wait_matched(probe, teleop)
    _send(teleop, "p\n")
    probe.spin_until(lambda: len(probe.got[topics.PAYLOAD_MASS]) >= 1, "the pick")
    _send(teleop, "d\n")
    probe.spin_until(lambda: len(probe.got[topics.PAYLOAD_MASS]) >= 2, "the drop")
    _send(teleop, "r\n")
    probe.spin_until(lambda: probe.got[topics.SIM_RESET], "the reset")
    probe.spin_for(0.3)
    assert [v for _, v in probe.got[topics.PAYLOAD_MASS]] == [4200.0, 0.0]
    assert len(probe.got[topics.SIM_RESET]) == 1
    assert probe.got[topics.BOOM_COMMAND] == []  # payload keys do not move the arm


def test_end_of_input_zeroes_a_moving_arm_and_exits_cleanly(probe, teleop):
    _wait_matched(probe, teleop)
    boom, stick = probe.got[topics.BOOM_COMMAND], probe.got[topics.STICK_COMMAND]
    _send(teleop, "o\n")
    probe.spin_until(lambda: boom and stick, "the command on both circuits")
    teleop.stdin.close()
    probe.spin_until(lambda: boom[-1][1] == 0.0 and stick[-1][1] == 0.0, "the zeros at EOF")
    assert teleop.wait(timeout=TIMEOUT) == 0


@pytest.mark.parametrize("param", ["key_timeout:=-1.0", "key_timeout:=1", "rate_hz:=0.0"],
                         ids=["negative", "integer-for-double", "zero-rate"])
def test_bad_parameter_exits_with_a_clear_error(param):
    proc = _start_teleop(held_domain("bad_parameter" + param), param)
    try:
        out, err = proc.communicate(timeout=TIMEOUT)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 2
    assert param.split(":=")[0].encode() in err and b"Traceback" not in err


def test_runtime_parameter_changes_are_validated(probe):
    from loglo_ros.nodes.teleop.node import TeleopNode

    node = TeleopNode()
    try:
        ok, bad, fixed = node.set_parameters([ros.Parameter("boom_scale", value=0.9),
                                              ros.Parameter("stick_scale", value=3.0),
                                              ros.Parameter("rate_hz", value=50.0)])
        assert ok.successful and node.teleop.boom_scale == pytest.approx(0.9)
        assert not bad.successful and "stick_scale" in bad.reason
        assert node.teleop.stick_scale == pytest.approx(0.5)
        assert not fixed.successful and "rate_hz" in fixed.reason
        assert node.rate_hz == 20.0
    finally:
        node.destroy_node()


def test_ctrl_c_exits_cleanly(probe, teleop):
    _wait_matched(probe, teleop)
    teleop.send_signal(signal.SIGINT)
    assert teleop.wait(timeout=TIMEOUT) == 0
    assert b"Traceback" not in teleop.stderr.read()
