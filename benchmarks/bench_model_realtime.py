"""Real-time factor of every shipped scenario (simulated seconds per wall second, one core).

Run: ``python benchmarks/bench_model_realtime.py [--rate HZ] [--repeat N] [--profile NAME]``.
Prints a table: the integration with output sampling at ``--rate`` (default 100 Hz, as the
CLI), the best of ``--repeat`` runs by wall time, its CPU time (the same on an idle core, and
less disturbed when the machine is shared), and what the run cost (steps are not exposed by
every scipy solver, so the right-hand-side evaluations are counted; us/eval is CPU time per
evaluation, everything included). ``--profile NAME`` runs one
scenario under cProfile and prints where the time goes.
"""

import argparse
import cProfile
import pstats
import time

from loglo_ros.model.params import load_machine
from loglo_ros.model.runner import run_scenario
from loglo_ros.model.scenario import load_scenario
from loglo_ros.paths import data_path


def bench(rate: float, repeat: int) -> None:
    files = sorted(data_path("scenarios").glob("*.yaml"))
    print(f"{'scenario':26s} {'hyd':>4s} {'sim s':>6s} {'wall s':>7s} {'x real':>7s} "
          f"{'cpu s':>6s} {'x (cpu)':>7s} {'RHS evals':>9s} {'us/eval':>8s} {'events':>6s}")
    for f in files:
        sc = load_scenario(f)
        machine = load_machine(sc.machine_file)
        best = None
        for _ in range(repeat):
            t0 = time.perf_counter()
            c0 = time.process_time()
            r = run_scenario(sc, rate=rate, machine=machine)
            cpu = time.process_time() - c0
            wall = time.perf_counter() - t0
            if best is None or wall < best[0]:
                best = (wall, cpu, r)
        wall, cpu, r = best
        n = r.summary["run"]["rhs_evaluations"]
        print(f"{sc.name:26s} {'on' if sc.hydraulics else 'off':>4s} {sc.duration:6.1f} "
              f"{wall:7.3f} {sc.duration / wall:7.1f} {cpu:6.3f} {sc.duration / cpu:7.1f} "
              f"{n:9d} {1e6 * cpu / n:8.1f} {len(r.events):6d}")


def profile(name: str, rate: float) -> None:
    sc = load_scenario(data_path("scenarios", name + ".yaml"))
    machine = load_machine(sc.machine_file)
    pr = cProfile.Profile()
    pr.enable()
    run_scenario(sc, rate=rate, machine=machine)
    pr.disable()
    pstats.Stats(pr).sort_stats("tottime").print_stats(20)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--rate", type=float, default=100.0)
    p.add_argument("--repeat", type=int, default=2)
    p.add_argument("--profile", default=None)
    a = p.parse_args()
    if a.profile:
        profile(a.profile, a.rate)
    else:
        bench(a.rate, a.repeat)


if __name__ == "__main__":
    main()
