"""JointState round trip and sustained rate between two processes over the embedded runtime.

Run: ``/work/venv/bin/python benchmarks/bench_runtime_latency.py [--rounds 2000]``.

1. Round trip: this process publishes a 6-joint JointState on ``/ping`` (reliable, depth 10),
   a peer process (test/runtime_peers/ros_peer.py echo) republishes it on ``/pong``; the
   time from ``publish`` to our callback is one round trip (two DDS hops, two executors).
2. Rate: for each target rate this process publishes for ``--seconds`` on a reliable
   topic, a counting peer reports how many arrived; ``received/s`` counts from the first
   publish until the peer has counted the last sample; the highest lossless rate is
   reported, and the unpaced maximum. Two profiles: keep-last 10 (rclpy's default; a
   reader that falls 10 samples behind loses the oldest by design) and keep-all (the
   writer is flow-controlled by the reader, so nothing is lost and the rate is what the
   pair sustains).

Prints two tables. Targets (brief): median round trip <= 1 ms, >= 5000 msg/s lossless.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from loglo_ros import runtime as rt

REPO = Path(__file__).resolve().parent.parent
PEER = REPO / "test" / "runtime_peers" / "ros_peer.py"
JOINTS = ["swing", "boom", "stick", "grapple_rotate", "grapple_open", "base_tilt"]


def _spawn(*args: str, domain: int) -> subprocess.Popen:
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain))
    env.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    return subprocess.Popen([sys.executable, str(PEER), *args], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            env=env)


def _read_event(proc: subprocess.Popen, name: str, timeout: float = 30.0) -> dict:
    end = time.monotonic() + timeout
    assert proc.stdout is not None
    while time.monotonic() < end:
        line = proc.stdout.readline()
        if not line:
            raise RuntimeError(f"peer exited before {name!r}")
        if line.startswith("{"):
            ev = json.loads(line)
            if ev.get("event") == name:
                return ev
    raise RuntimeError(f"no {name!r} from peer within {timeout} s")


def _stop(proc: subprocess.Popen) -> None:
    if proc.stdin is not None:
        proc.stdin.close()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def _joint_state(js: type, i: int) -> object:
    return js(name=list(JOINTS), position=[0.1 * i] * 6, velocity=[0.01] * 6, effort=[1e4] * 6)


def _wait(node: object, pred: object, timeout: float, what: str) -> None:
    end = time.monotonic() + timeout
    while not pred():
        if time.monotonic() > end:
            raise RuntimeError(f"timed out waiting for {what}")
        rt.spin_once(node, timeout_sec=0.01)


def round_trip(node: object, js: type, rounds: int, domain: int) -> list[float]:
    peer = _spawn("echo", "--topic", "/ping", "--out", "/pong", "--lifetime", "600",
                  domain=domain)
    try:
        _read_event(peer, "ready")
        pub = node.create_publisher(js, "/ping", 10)
        got: list[int] = []
        node.create_subscription(js, "/pong", lambda m: got.append(1), 10)
        _wait(node, lambda: pub.get_subscription_count() >= 1 and node.count_publishers(
            "/pong") >= 1, 30, "the echo peer")
        # the echo's /pong writer must have matched us before we measure
        _wait(node, lambda: node.subscriptions[-1].get_publisher_count() >= 1, 30, "/pong")
        ex = rt.SingleThreadedExecutor()
        ex.add_node(node)
        samples: list[float] = []
        for i in range(rounds + 200):
            n = len(got)
            t0 = time.perf_counter_ns()
            pub.publish(_joint_state(js, i))
            while len(got) == n:
                ex.spin_once(timeout_sec=1.0)
            if i >= 200:  # warm-up rounds are not counted
                samples.append((time.perf_counter_ns() - t0) * 1e-3)
        ex.remove_node(node)
        ex.shutdown()
        return samples
    finally:
        _stop(peer)


def rates(node: object, js: type, seconds: float, domain: int, targets: list[int],
          keep_all: bool) -> list[tuple[str, int, int, float, float]]:
    topic = "/flood_all" if keep_all else "/flood"
    extra = ["--keep-all"] if keep_all else []
    peer = _spawn("count", "--topic", topic, "--lifetime", "600", *extra, domain=domain)
    rows = []
    try:
        _read_event(peer, "ready")
        qos = rt.QoSProfile(history=rt.HistoryPolicy.KEEP_ALL) if keep_all else 10
        pub = node.create_publisher(js, topic, qos)
        _wait(node, lambda: pub.get_subscription_count() >= 1, 30, "the counting peer")
        _read_event(peer, "matched")  # both ends matched: nothing written is dropped
        report = js(name=["__report__"])
        for target in [*targets, 0]:
            n = int(seconds * target) if target else int(seconds * 50_000)
            msg = _joint_state(js, 1)
            t0 = time.perf_counter()
            for k in range(n):
                if target:  # sleep to the due time (no busy wait: the peer needs the CPU)
                    ahead = t0 + k / target - time.perf_counter()
                    if ahead > 0.0:
                        time.sleep(ahead)
                pub.publish(msg)
            sent_in = time.perf_counter() - t0
            pub.publish(report)  # reliable and in order: it arrives after the data
            got = _read_event(peer, "count")["n"]
            end_to_end = time.perf_counter() - t0  # until the peer has counted them all
            rows.append((str(target) if target else "unpaced", n, got, n / sent_in,
                         got / end_to_end))
        return rows
    finally:
        _stop(peer)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2000)
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--domain", type=int, default=200 + os.getpid() % 30)
    args = parser.parse_args()
    rt.init(args=["bench"], domain_id=args.domain)
    try:
        node = rt.Node("bench")
        js = rt.get_message("sensor_msgs/msg/JointState")
        rtt = sorted(round_trip(node, js, args.rounds, args.domain))
        p99 = rtt[min(len(rtt) - 1, int(0.99 * len(rtt)))]
        print("\nJointState (6 joints) round trip, 2 processes, reliable depth 10, loopback")
        print(f"{'rounds':>8} {'median us':>10} {'p99 us':>10} {'min us':>10} {'max us':>10}")
        print(f"{len(rtt):>8} {statistics.median(rtt):>10.1f} {p99:>10.1f} {rtt[0]:>10.1f} "
              f"{rtt[-1]:>10.1f}")
        for keep_all in (False, True):
            rows = rates(node, js, args.seconds, args.domain,
                         [1000, 2000, 5000, 10000, 20000], keep_all)
            name = "keep-all (writer blocks when the reader is full)" if keep_all else \
                "keep-last 10 (the rclpy default profile)"
            print(f"\nSustained rate, reliable {name}, {args.seconds:g} s per step")
            print(f"{'target/s':>9} {'sent':>8} {'received':>9} {'lost':>6} {'sent/s':>9} "
                  f"{'received/s':>11}")
            best = 0.0
            for target, sent, got, sent_rate, got_rate in rows:
                print(f"{target:>9} {sent:>8} {got:>9} {sent - got:>6} {sent_rate:>9.0f} "
                      f"{got_rate:>11.0f}")
                if got == sent:
                    best = max(best, got_rate)
            print(f"highest lossless rate (received end to end): {best:.0f} msg/s")
        node.destroy_node()
    finally:
        rt.try_shutdown()


if __name__ == "__main__":
    main()
