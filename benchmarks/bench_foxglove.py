"""What foxglove_node costs: its CPU with 100 Hz joint states and Foxglove clients connected.

This process publishes ``sensor_msgs/JointState`` on ``joint_states`` at ``--rate`` Hz (100)
on a DDS domain of its own, starts foxglove_node as a child (``python -m
loglo_ros.nodes.foxglove.node``, a free port) and measures the node's CPU (utime + stime of
its process tree, ``/proc/<pid>/stat``, as bench_runtime_cost.py does) over ``--seconds``
windows:

1. no client connected (every message is still taken off DDS: the idle cost);
2. ``--clients`` (2) WebSocket clients connected, each subscribed to ``/joint_states``;
3. the same clients subscribed to every channel (only joint_states flows, plus the latched
   ones once).

Each client runs in a thread of this process (``websockets``, subprotocol
``foxglove.sdk.v1``) and counts the messages it receives, so a row also says that the
stream arrived (``recv/s`` per client). ``others``: the CPU the rest of the machine used in
the window (``/proc/stat`` minus the node): compare rows with ``others`` near 0. Issue 22's
target: at most 10 % of a core with 100 Hz joint states and two clients.

    PYTHONPATH=. python benchmarks/bench_foxglove.py [--seconds 10] [--rate 100] [--clients 2]
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import threading
import time
from pathlib import Path

from bench_runtime_cost import CpuMeter, MachineMeter, loadavg
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from loglo_ros import ros
from loglo_ros.demo.launcher import launch_node, stop_all
from loglo_ros.nodes.common import topics as tp


class Reader(threading.Thread):
    """One WebSocket client: subscribes ``topics`` (None: all) and counts message data."""

    def __init__(self, url: str, topics: list[str] | None) -> None:
        super().__init__(daemon=True)
        self.url, self.topics = url, topics
        self.count = 0
        self.ready = threading.Event()
        self.stop_flag = threading.Event()

    def run(self) -> None:
        with connect(self.url, subprotocols=["foxglove.sdk.v1"], max_size=None) as ws:
            channels: dict[str, int] = {}
            end = time.monotonic() + 10.0
            while time.monotonic() < end and len(channels) < 30:
                try:
                    frame = ws.recv(timeout=0.5)
                except TimeoutError:
                    continue
                if isinstance(frame, str) and json.loads(frame).get("op") == "advertise":
                    channels.update({c["topic"]: c["id"] for c in json.loads(frame)["channels"]})
            wanted = list(channels) if self.topics is None else self.topics
            ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                {"id": i + 1, "channelId": channels[t]} for i, t in enumerate(wanted)]}))
            self.ready.set()
            while not self.stop_flag.is_set():
                try:
                    frame = ws.recv(timeout=0.2)
                except TimeoutError:
                    continue
                except ConnectionClosed:  # the server stopped
                    return
                if isinstance(frame, bytes) and frame[:1] == b"\x01":
                    self.count += 1


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_listening(port: int, alive, timeout: float = 60.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not alive():
            raise RuntimeError("foxglove_node exited")
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return
        except OSError:
            time.sleep(0.1)
    raise TimeoutError(f"foxglove_node did not listen on {port}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="window per row (s)")
    ap.add_argument("--rate", type=float, default=100.0, help="joint states per second")
    ap.add_argument("--clients", type=int, default=2)
    ap.add_argument("--domain-id", type=int, default=1 + os.getpid() % 49)
    ns = ap.parse_args(argv)
    port = free_port()
    ros.init(args=[], domain_id=ns.domain_id)
    node = ros.Node("bench_foxglove_source")
    pub = node.create_publisher(ros.sensor_msgs.msg.JointState, tp.JOINT_STATES,
                                tp.qos_for(ros, tp.JOINT_STATES))
    sent = [0]

    def tick() -> None:
        msg = ros.sensor_msgs.msg.JointState()
        t = time.time()
        msg.header.stamp.sec, msg.header.stamp.nanosec = int(t), int((t % 1) * 1e9)
        msg.name = list(tp.JOINT_NAMES)
        msg.position, msg.velocity, msg.effort = [0.0, 0.87, -2.27], [0.0] * 3, [0.0] * 3
        pub.publish(msg)
        sent[0] += 1

    node.create_timer(1.0 / ns.rate, tick)
    log_dir = Path(os.environ.get("TMPDIR", "/tmp")) / f"bench_foxglove_{os.getpid()}"
    proc = launch_node("foxglove_node", params={"port": port}, domain_id=ns.domain_id,
                       log_dir=log_dir)
    url = f"ws://127.0.0.1:{port}"
    rows = []
    readers: list[Reader] = []
    try:
        wait_listening(port, proc.alive)
        print(f"# {ros.describe()}; foxglove_node pid {proc.popen.pid} on {url}; "
              f"{ns.rate:g} Hz joint states; {ns.seconds:g} s windows", flush=True)

        def spin_for(seconds: float) -> None:
            end = time.monotonic() + seconds
            ros.spin_while(node, lambda: time.monotonic() < end, timeout_sec=0.005)

        def window(label: str, clients: int, subscribed: str) -> None:
            spin_for(2.0)  # settle
            counts0 = [r.count for r in readers]
            n0 = sent[0]
            meter, machine = CpuMeter([proc.popen.pid]), MachineMeter()
            meter.start()
            machine.start()
            t0 = time.perf_counter()
            spin_for(ns.seconds)
            wall = time.perf_counter() - t0
            cpu = meter.stop()[proc.popen.pid]
            total = machine.stop()
            recv = [(r.count - c) / wall for r, c in zip(readers, counts0, strict=True)]
            rows.append((label, clients, subscribed, (sent[0] - n0) / wall,
                         " ".join(f"{x:.0f}" for x in recv) or "-", cpu, total - cpu,
                         loadavg()))

        window("idle", 0, "-")
        readers.extend(Reader(url, ["/joint_states"]) for _ in range(ns.clients))
        for r in readers:
            r.start()
        for r in readers:
            r.ready.wait(15.0)
        window("joint_states", ns.clients, "/joint_states")
        for r in readers:
            r.stop_flag.set()
        for r in readers:
            r.join(5.0)
        readers.clear()
        readers.extend(Reader(url, None) for _ in range(ns.clients))
        for r in readers:
            r.start()
        for r in readers:
            r.ready.wait(15.0)
        window("all channels", ns.clients, "every channel")
    finally:
        for r in readers:
            r.stop_flag.set()
        stop_all([proc])
        node.destroy_node()
        ros.try_shutdown()
    head = ("row", "clients", "subscribed", "sent/s", "recv/s per client",
            "foxglove_node % core", "others % core", "load 1 min")
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for label, clients, sub, rate, recv, cpu, others, load in rows:
        print(f"| {label} | {clients} | {sub} | {rate:.1f} | {recv} | {cpu:.1f} | "
              f"{others:.0f} | {load:.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
