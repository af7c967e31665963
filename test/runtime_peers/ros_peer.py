"""A peer process for the runtime tests: publishes, subscribes or echoes over the runtime.

Usage: ``ros_peer.py MODE --topic T [--type pkg/msg/T] [--count N] [--depth D]
[--best-effort] [--transient-local] [--node NAME] [--out TOPIC] [-- ros args]``.
Every line on stdout is JSON: ``{"event": "ready"}``, ``{"event": "matched"}``,
``{"event": "msg", "data": ...}``, ``{"event": "done"}``. The peer stops when its stdin
closes (the test owns the lifetime) or after ``--lifetime`` seconds; with ``--wait-go`` a
publisher writes only after a ``go`` line on stdin, which the test sends once the reader
side has matched too (a sample written before the reader knows the writer is not
delivered to a volatile reader).
"""

import argparse
import json
import sys
import threading
import time

from loglo_ros import runtime as rt


def _emit(**event: object) -> None:
    sys.stdout.write(json.dumps(event) + "\n")
    sys.stdout.flush()


def _qos(args: argparse.Namespace) -> rt.QoSProfile:
    return rt.QoSProfile(
        depth=args.depth,
        history=rt.HistoryPolicy.KEEP_ALL if args.keep_all else rt.HistoryPolicy.KEEP_LAST,
        reliability=(rt.ReliabilityPolicy.BEST_EFFORT if args.best_effort
                     else rt.ReliabilityPolicy.RELIABLE),
        durability=(rt.DurabilityPolicy.TRANSIENT_LOCAL if args.transient_local
                    else rt.DurabilityPolicy.VOLATILE))


def _watch_stdin(stop: threading.Event, go: threading.Event) -> None:
    for line in sys.stdin:
        if line.strip() == "go":
            go.set()
    stop.set()


def _fields(msg: object) -> dict:
    return {f: getattr(msg, f) for f in msg.get_fields_and_field_types()
            if isinstance(getattr(msg, f), (int, float, str, list, bool))}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("mode", choices=["pub", "sub", "echo", "count"])
    parser.add_argument("--topic", required=True)
    parser.add_argument("--out", default="")
    parser.add_argument("--type", default="sensor_msgs/msg/JointState")
    parser.add_argument("--count", type=int, default=1)
    parser.add_argument("--depth", type=int, default=10)
    parser.add_argument("--best-effort", action="store_true")
    parser.add_argument("--transient-local", action="store_true")
    parser.add_argument("--keep-all", action="store_true")
    parser.add_argument("--no-wait-match", action="store_true")
    parser.add_argument("--wait-acked", action="store_true")
    parser.add_argument("--wait-go", action="store_true",
                        help="publish only after a 'go' line on stdin (the reader matched)")
    parser.add_argument("--node", default="peer")
    parser.add_argument("--tag", default="j")
    parser.add_argument("--period", type=float, default=0.0)
    parser.add_argument("--lifetime", type=float, default=30.0)
    argv = rt.remove_ros_args(sys.argv[1:])
    args = parser.parse_args(argv)
    rt.init(args=sys.argv)
    stop = threading.Event()
    go = threading.Event()
    threading.Thread(target=_watch_stdin, args=(stop, go), daemon=True).start()
    msg_type = rt.get_message(args.type)
    node = rt.Node(args.node)
    end = time.monotonic() + args.lifetime
    try:
        if args.mode == "pub":
            pub = node.create_publisher(msg_type, args.topic, _qos(args))
            _emit(event="ready", topic=pub.topic_name)
            while not args.no_wait_match and pub.get_subscription_count() < 1:
                if stop.is_set() or time.monotonic() > end:
                    return
                rt.spin_once(node, timeout_sec=0.01)
            _emit(event="matched")
            while args.wait_go and not go.is_set():
                if stop.is_set() or time.monotonic() > end:
                    return
                rt.spin_once(node, timeout_sec=0.01)
            for i in range(args.count):
                msg = msg_type()
                if args.period:
                    rt.spin_once(node, timeout_sec=args.period)
                if hasattr(msg, "position"):
                    msg.name = [f"{args.tag}{i}"]
                    msg.position = [float(i)]
                elif hasattr(msg, "data"):
                    msg.data = type(msg.data)(i) if not isinstance(msg.data, str) else str(i)
                pub.publish(msg)
            _emit(event="done")
            if args.wait_acked:
                _emit(event="acked", ok=pub.wait_for_all_acked(10.0))
            while not stop.is_set() and time.monotonic() < end:
                rt.spin_once(node, timeout_sec=0.05)
        else:
            out = node.create_publisher(msg_type, args.out, _qos(args)) if args.out else None

            counted = [0]

            def on_msg(msg: object) -> None:
                if out is not None:
                    out.publish(msg)
                elif args.mode == "count":
                    if getattr(msg, "name", None) == ["__report__"]:
                        _emit(event="count", n=counted[0])
                        counted[0] = 0
                    else:
                        counted[0] += 1
                else:
                    _emit(event="msg", data=_fields(msg))

            sub = node.create_subscription(msg_type, args.topic, on_msg, _qos(args))
            _emit(event="ready", topic=sub.topic_name)
            matched = False
            executor = rt.SingleThreadedExecutor()
            executor.add_node(node)
            while not stop.is_set() and time.monotonic() < end:
                executor.spin_once(timeout_sec=0.02)
                if not matched and sub.get_publisher_count() >= 1:
                    matched = True
                    _emit(event="matched")
            executor.shutdown()
    finally:
        node.destroy_node()
        rt.try_shutdown()


if __name__ == "__main__":
    main()
