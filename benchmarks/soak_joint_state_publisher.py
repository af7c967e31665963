"""A JointState source for the load run: ``--rate`` Hz for ``--duration`` s, then a report.

Run by :func:`soak_tools.monitor_load` in its own process (own DDS participant, own GIL).
Each sample carries the wall-clock publish time in ``header.stamp`` and its sequence number
in ``effort[0]`` (the monitor ignores effort values, it only checks their count), the arm
sweeping slowly (boom 0.6 +- 0.1 rad at 0.2 Hz, stick -1.8 rad, base at rest). Waits for the
subscriber to match before the first sample; prints ``{"sent": N, ...}`` as its last line.
"""

import argparse
import json
import math
import sys
import time


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--rate", type=float, default=1000.0)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--qos", choices=["reliable", "best_effort"], default="reliable")
    ap.add_argument("--depth", type=int, default=1000)
    ap.add_argument("--topic", default="joint_states")
    ns = ap.parse_args(argv)

    from loglo_ros import ros

    ros.init(args=[])
    node = ros.Node("soak_joint_state_publisher")
    rel = (ros.ReliabilityPolicy.RELIABLE if ns.qos == "reliable"
           else ros.ReliabilityPolicy.BEST_EFFORT)
    qos = ros.QoSProfile(depth=ns.depth, reliability=rel,
                         durability=ros.DurabilityPolicy.VOLATILE,
                         history=ros.HistoryPolicy.KEEP_LAST)
    JointState = ros.sensor_msgs.msg.JointState
    pub = node.create_publisher(JointState, ns.topic, qos)
    try:
        end = time.monotonic() + 30.0
        while pub.get_subscription_count() < 1:
            if time.monotonic() > end:
                print("no subscriber matched within 30 s", file=sys.stderr)
                return 3
            ros.spin_once(node, timeout_sec=0.02)
        period = 1.0 / ns.rate
        n = int(round(ns.duration * ns.rate))
        t0 = time.monotonic()
        late = 0
        for k in range(n):
            due = t0 + k * period
            while (left := due - time.monotonic()) > 0.0:
                time.sleep(min(left, 0.0005) if left > 0.0002 else 0.0)
            if time.monotonic() - due > period:
                late += 1
            now = time.time()
            sec = int(now)
            m = JointState(name=["base_tilt", "boom", "stick"],
                           position=[0.0, 0.6 + 0.1 * math.sin(0.4 * math.pi * k * period),
                                     -1.8],
                           velocity=[0.0, 0.04 * math.pi * math.cos(0.4 * math.pi * k * period),
                                     0.0],
                           effort=[float(k), 0.0, 0.0])
            m.header.stamp.sec = sec
            m.header.stamp.nanosec = int((now - sec) * 1e9)
            pub.publish(m)
        elapsed = time.monotonic() - t0
        if ns.qos == "reliable":
            pub.wait_for_all_acked(timeout_sec=10.0)
        print(json.dumps({"sent": n, "elapsed": elapsed, "late": late,
                          "achieved_rate": n / elapsed if elapsed > 0 else 0.0}))
        return 0
    finally:
        node.destroy_node()
        ros.try_shutdown()


if __name__ == "__main__":
    sys.exit(main())
