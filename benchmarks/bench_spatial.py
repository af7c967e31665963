"""The 3D model's cost beside the planar one's (issue 20), one core, one process.

Run: ``taskset -c 1 python benchmarks/bench_spatial.py [--repeat N]``.

For every shipped planar scenario: the planar model on its compiled RODAS path and on scipy's
LSODA, and the 3D model (:class:`~loglo_ros.model.hybrid.spatial.SpatialSimulator`: LSODA
stepping over the compiled 3D right-hand side and guards) at swing 0, braked; then the three
side-tip stories of ``scenarios/spatial/`` on the 3D model. Each row: simulated seconds, the
best of ``--repeat`` CPU times (numba's compile paid before, in an untimed run), the real-time
factor (simulated over CPU seconds) and, for the 3D rows of planar scenarios, the 3D model's
cost over the planar RODAS path's. The issue's target for paper case 1 with the swing at rest
is 500x real time.
"""

import argparse
import os
import time

from loglo_ros.model.hybrid.integrators import Tolerances
from loglo_ros.model.hybrid.spatial import spatial_simulator
from loglo_ros.model.params import load_machine
from loglo_ros.model.runner import run_scenario
from loglo_ros.model.scenario import load_scenario
from loglo_ros.paths import data_path


def _cpu(fn, repeat):
    fn()                                   # compile / warm
    best = float("inf")
    for _ in range(repeat):
        c0 = time.process_time()
        fn()
        best = min(best, time.process_time() - c0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ns = ap.parse_args()
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (before)")
    print(f"{'scenario':28s} {'model':>12s} {'sim s':>6s} {'cpu s':>7s} {'x real':>8s} "
          f"{'3D / RODAS':>10s}")
    for f in sorted(data_path("scenarios").glob("*.yaml")):
        sc = load_scenario(f)
        m = load_machine(sc.machine_file)

        def spatial(sc=sc, m=m):
            sim = spatial_simulator(sc, m)
            sim.run(sc.duration)

        rows = [("planar RODAS", _cpu(lambda sc=sc, m=m: run_scenario(sc, machine=m),
                                      ns.repeat)),
                ("planar LSODA", _cpu(lambda sc=sc, m=m: run_scenario(
                    sc, machine=m, tolerances=Tolerances(method="LSODA")), ns.repeat)),
                ("3D (LSODA)", _cpu(spatial, ns.repeat))]
        for name, cpu in rows:
            ratio = f"{cpu / rows[0][1]:10.1f}" if name.startswith("3D") else ""
            print(f"{sc.name:28s} {name:>12s} {sc.duration:6.1f} {cpu:7.3f} "
                  f"{sc.duration / cpu:8.1f} {ratio}")
    for f in sorted(data_path("scenarios", "spatial").glob("*.yaml")):
        sc = load_scenario(f)
        m = load_machine(sc.machine_file)

        def story(sc=sc, m=m):
            sim = spatial_simulator(sc, m)
            sim.run(sc.duration)

        cpu = _cpu(story, ns.repeat)
        print(f"{sc.name:28s} {'3D (LSODA)':>12s} {sc.duration:6.1f} {cpu:7.3f} "
              f"{sc.duration / cpu:8.1f}")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} (after)")


if __name__ == "__main__":
    main()
