"""The seam's executor (``ros.spin``, ``ros.make_executor``, ``LOGLO_ROS_EXECUTOR``) and its
lighter caller lookup for rclpy's logger (docs/runtime.md, "What rclpy costs").

Each run is a child process (its own rclpy or embedded context, its own domain id); no
timing is asserted.
"""

import inspect
import os
import subprocess
import sys

import pytest
from runtime_peers.harness import REPO, unique_domain

try:
    import rclpy  # noqa: F401

    HAVE_RCLPY = True
except ImportError:
    HAVE_RCLPY = False

# a node spun by ros.spin: a timer and a subscription to its own topic both run; the timer
# shuts the context down after five messages came back, and ros.spin returns. The timer
# sends the next number only once the last one came back (or after 1 s without it: one
# sent before the subscription matched). Sending one every tick, as before, sent a number
# twice whenever the round trip took longer than the 20 ms period: [0.0, 0.0, 2.0] in 5 of
# 100 runs of the multi-threaded executor with both cores busy (two busy loops)
SPIN = """
import sys, time
from loglo_ros import ros
ros.init(args=[], domain_id={domain})
node = ros.Node("spin_user")
qos = ros.QoSProfile(depth=10, reliability=ros.ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(ros.std_msgs.msg.Float64, "tick", qos)
got = []
sent = [-1, 0.0]  # (number, monotonic time) of the last one sent
node.create_subscription(ros.std_msgs.msg.Float64, "tick", lambda m: got.append(m.data), qos)

def tick():
    if len(got) >= 5:
        ros.shutdown()
    elif sent[0] < len(got) or time.monotonic() - sent[1] > 1.0:
        sent[:] = [len(got), time.monotonic()]
        pub.publish(ros.std_msgs.msg.Float64(data=float(len(got))))

node.create_timer(0.02, tick)
try:
    ros.spin(node)
except ros.ExternalShutdownException:
    pass
print(ros.RUNTIME, ros.EXECUTOR, len(got) >= 5, got[:3])
"""


# ros.spin_while: the same node, spun until five messages came back; the context stays up
SPIN_WHILE = """
from loglo_ros import ros
ros.init(args=[], domain_id={domain})
node = ros.Node("spin_while_user")
qos = ros.QoSProfile(depth=10, reliability=ros.ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(ros.std_msgs.msg.Float64, "tick", qos)
got = []
node.create_subscription(ros.std_msgs.msg.Float64, "tick", lambda m: got.append(m.data), qos)
node.create_timer(0.02, lambda: pub.publish(ros.std_msgs.msg.Float64(data=float(len(got)))))
ros.spin_while(node, lambda: len(got) < 5)
print(len(got), ros.ok())
ros.spin_while(node, lambda: len(got) < 7, timeout_sec=0.05)
print(len(got), ros.ok())
node.destroy_node()
ros.try_shutdown()
"""


def _run(code: str, **env: str) -> subprocess.CompletedProcess:
    full = dict(os.environ)
    for name in ("LOGLO_ROS_RUNTIME", "LOGLO_ROS_EXECUTOR"):
        full.pop(name, None)
    full.update(env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, env=full, cwd=str(REPO))


@pytest.mark.parametrize("env", [
    {"LOGLO_ROS_RUNTIME": "embedded"},
    pytest.param({"LOGLO_ROS_RUNTIME": "rclpy"}, id="rclpy-default"),
    pytest.param({"LOGLO_ROS_RUNTIME": "rclpy", "LOGLO_ROS_EXECUTOR": "single"},
                 id="rclpy-single"),
    pytest.param({"LOGLO_ROS_RUNTIME": "rclpy", "LOGLO_ROS_EXECUTOR": "multi"},
                 id="rclpy-multi"),
], ids=lambda e: "-".join(e.values()))
def test_spin_runs_timers_and_subscriptions_and_returns_at_shutdown(env: dict) -> None:
    if env["LOGLO_ROS_RUNTIME"] == "rclpy" and not HAVE_RCLPY:
        pytest.skip("rclpy is not installed here")
    out = _run(SPIN.format(domain=unique_domain()), **env)
    assert out.returncode == 0, out.stderr[-2000:]
    runtime, executor, enough, first = out.stdout.split(" ", 3)
    assert runtime == env["LOGLO_ROS_RUNTIME"]
    assert enough == "True"
    assert first.strip() == "[0.0, 1.0, 2.0]"
    if runtime == "embedded":
        assert executor == "single"
    else:
        assert executor == env.get("LOGLO_ROS_EXECUTOR", executor)


@pytest.mark.parametrize("runtime", ["embedded", "rclpy"])
def test_spin_while_returns_when_its_condition_fails_with_the_context_up(runtime: str) -> None:
    if runtime == "rclpy" and not HAVE_RCLPY:
        pytest.skip("rclpy is not installed here")
    out = _run(SPIN_WHILE.format(domain=unique_domain()), LOGLO_ROS_RUNTIME=runtime)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.split() == ["5", "True", "7", "True"]


@pytest.mark.skipif(not HAVE_RCLPY, reason="rclpy is not installed here")
def test_rclpy_default_executor_is_the_events_executor_where_rclpy_has_one() -> None:
    try:
        from rclpy.experimental import EventsExecutor  # noqa: F401

        expected = "events"
    except ImportError:
        expected = "single"
    out = _run("from loglo_ros import ros; print(ros.EXECUTOR, type(ros.make_executor).__name__)",
               LOGLO_ROS_RUNTIME="rclpy")
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[0] == expected


@pytest.mark.skipif(not HAVE_RCLPY, reason="rclpy is not installed here")
def test_a_bad_executor_name_is_refused_naming_the_variable() -> None:
    out = _run("from loglo_ros import ros", LOGLO_ROS_RUNTIME="rclpy",
               LOGLO_ROS_EXECUTOR="static")
    assert out.returncode != 0
    assert "LOGLO_ROS_EXECUTOR='static'" in out.stderr
    assert "events, single, multi" in out.stderr


def test_the_embedded_runtime_ignores_the_executor_variable() -> None:
    out = _run("from loglo_ros import ros; print(ros.RUNTIME, ros.EXECUTOR)",
               LOGLO_ROS_RUNTIME="embedded", LOGLO_ROS_EXECUTOR="events")
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["embedded", "single"]


def test_the_frame_file_names_are_the_ones_inspect_gives() -> None:
    import json
    from types import SimpleNamespace

    from loglo_ros import ros
    from loglo_ros.nodes.common.support import rules_callback

    frames = [inspect.currentframe()]

    def caller_of_this(_value: object) -> None:
        frames.append(inspect.currentframe().f_back)

    # a frame of the standard library (json's decoder calls parse_int) and of the package
    json.loads("1", parse_int=caller_of_this)
    rules_callback({"p": caller_of_this})([SimpleNamespace(name="p", value=1)])
    files = [f.f_code.co_filename for f in frames]
    assert files[1] == json.decoder.__file__ and files[2].endswith("nodes/common/support.py")
    for f in frames:
        assert ros._FrameFiles.getframeinfo(f).filename == inspect.getframeinfo(f).filename
    assert ros._CachedPaths.path.realpath(__file__) == os.path.realpath(__file__)
    assert ros._CachedPaths.path.abspath("x") == os.path.abspath("x")


LOG = """
import inspect, os
from loglo_ros import ros
import rclpy.impl.rcutils_logger as rl
print(rl.inspect is ros._FrameFiles, rl.os is ros._CachedPaths)
ros.init(args=[], domain_id={domain})
node = ros.Node("log_user")

def say(i):
    return node.get_logger().warn(f"slipped {{i}}", throttle_duration_sec=60.0)

def where():
    return rl.CallerId()

print([say(i) for i in range(3)])
light = where()
rl.inspect, rl.os = inspect, os  # rclpy's own lookup, for the comparison
print(light == where(), light.function_name, os.path.basename(light.file_path))
node.destroy_node()
ros.try_shutdown()
"""


@pytest.mark.skipif(not HAVE_RCLPY, reason="rclpy is not installed here")
def test_rclpy_logger_gets_the_light_lookup_and_still_throttles_and_names_the_caller() -> None:
    out = _run(LOG.format(domain=unique_domain()), LOGLO_ROS_RUNTIME="rclpy")
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == "True True"
    assert lines[1] == "[True, False, False]"  # one line, then throttled
    assert "slipped 0" in out.stderr and "slipped 1" not in out.stderr
    # the same caller (function, file, line, instruction) as rclpy's own lookup names
    assert lines[2] == "True where <string>"


# a node whose timer callback keeps the main thread busy most of the time, so that the
# signal lands inside a callback
BUSY = """
import sys, time
from loglo_ros import ros
ros.init(args=[], domain_id={domain})
node = ros.Node("busy_user")
ticks = [0]

def busy():
    ticks[0] += 1
    if ticks[0] == 3:
        print("ready", flush=True)
    end = time.perf_counter() + 0.04
    while time.perf_counter() < end:
        pass

node.create_timer(0.05, busy)
try:
    ros.spin(node)
except KeyboardInterrupt:
    print("KeyboardInterrupt", ros.ok(), flush=True)
except ros.ExternalShutdownException:
    print("ExternalShutdownException", ros.ok(), flush=True)
finally:
    node.destroy_node()
    ros.try_shutdown()
"""


@pytest.mark.skipif(not HAVE_RCLPY, reason="rclpy is not installed here")
@pytest.mark.parametrize("executor", ["events", "single"])
@pytest.mark.parametrize(("sig", "raised"), [("SIGINT", "KeyboardInterrupt"),
                                             ("SIGTERM", "ExternalShutdownException")])
def test_a_signal_during_a_callback_ends_the_spin_between_callbacks(executor: str, sig: str,
                                                                     raised: str) -> None:
    import signal

    env = dict(os.environ, LOGLO_ROS_RUNTIME="rclpy", LOGLO_ROS_EXECUTOR=executor)
    proc = subprocess.Popen([sys.executable, "-c", BUSY.format(domain=unique_domain())],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            cwd=str(REPO))
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "ready"
        proc.send_signal(getattr(signal, sig))
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    # raised out of the spin with the context still up: no callback saw it
    assert out.split() == [raised, "True"]
    for text in ("Traceback", "FATAL", "Error occurred", "context is invalid"):
        assert text not in err
