"""Spin a node (Jazzy ``main`` shape) until a signal; report what ended the spin."""

import json
import sys

from loglo_ros import runtime as rt


def main() -> None:
    rt.init(args=sys.argv)
    node = rt.Node("sigint_peer")
    reported = []

    def tick() -> None:
        if not reported:
            reported.append(1)
            timer.cancel()  # from here on the executor only waits
            sys.stdout.write(json.dumps({"event": "spinning"}) + "\n")
            sys.stdout.flush()

    timer = node.create_timer(0.01, tick)
    caught = "none"
    try:
        rt.spin(node)
    except KeyboardInterrupt:
        caught = "KeyboardInterrupt"
    except rt.ExternalShutdownException:
        caught = "ExternalShutdownException"
    finally:
        ok_after = rt.ok()
        node.destroy_node()
        rt.try_shutdown()
    sys.stdout.write(json.dumps({"event": "stopped", "exception": caught,
                                 "ok_after": ok_after}) + "\n")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
