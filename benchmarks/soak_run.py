"""Print the load / soak / deadline runs of ``soak_tools`` as markdown tables.

    python benchmarks/soak_run.py load [--rate 1000] [--duration 60]
    python benchmarks/soak_run.py memory [--duration 600]
    python benchmarks/soak_run.py deadline [--rate 2000] [--duration 20] [--hogs N]

``load`` measures both the shipped sensor-data subscription (best effort, depth 5) and a
reliable keep-last 1000 one. ``deadline`` runs once without and once with the CPU hog.
Numbers depend on the machine and on whatever else runs on it: report them with the
machine (``nproc``, load average) they were measured on.
"""

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import soak_tools  # noqa: E402


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", choices=["load", "memory", "deadline"])
    ap.add_argument("--rate", type=float, default=None)
    ap.add_argument("--duration", type=float, default=None)
    ap.add_argument("--hogs", type=int, default=None)
    ns = ap.parse_args(argv)
    print(f"machine: {os.cpu_count()} cpus, load average {os.getloadavg()[0]:.2f}")
    if ns.run == "load":
        print(soak_tools.LOAD_HEADER)
        for reliable in (False, True):
            r = soak_tools.monitor_load(rate_hz=ns.rate or 1000.0,
                                        duration=ns.duration or 60.0, reliable=reliable,
                                        seed=f"bench{int(reliable)}")
            print(r.row(), flush=True)
    elif ns.run == "memory":
        r = soak_tools.soak(duration=ns.duration or 600.0, seed="benchmem")
        print(r.table())
        print(f"margins received: {r.margins}, longest gap {r.longest_gap:.3f} s, "
              f"monitor states seen: {r.states}")
    else:
        print(soak_tools.DEADLINE_HEADER)
        for hogs in (0, ns.hogs):
            r = soak_tools.deadline_run(hogs=hogs, rate_hz=ns.rate or 2000.0,
                                        duration=ns.duration or 20.0, seed="benchdl")
            print(r.row(), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
