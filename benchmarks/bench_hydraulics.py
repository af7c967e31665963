"""Cost per call of the hydraulic right-hand side (run: python benchmarks/bench_hydraulics.py)."""

import timeit
from pathlib import Path

import numpy as np

from loglo_ros.model.hydraulics import (
    actuator_torques,
    circuit_derivatives,
    circuit_flows,
    derivatives,
    hydraulics_from_mapping,
)
from loglo_ros.model.yamlio import load_yaml

MACHINE = Path(__file__).resolve().parents[1] / "msg_config" / "machines" / "cat215b.yaml"


def main() -> None:
    data, src = load_yaml(MACHINE)
    h = hydraulics_from_mapping(data["hydraulics"], src)
    b = h.boom
    y_np = np.array([0.2, -1.0, 0.05, -0.3, 1.5e7, 2.5e5, 0.6, 1.0e7, 2.5e5, -0.8])
    cases = [
        ("circuit_derivatives, spool neutral", lambda: circuit_derivatives(
            b, h, 0.2, 0.0, 0.0, 1.5e7, 2.5e5, 0.0)),
        ("circuit_derivatives, s = +0.6 (bypass split)", lambda: circuit_derivatives(
            b, h, 0.2, 0.05, 0.6, 1.5e7, 2.5e5, 0.6)),
        ("circuit_derivatives, s = +1 (lifting)", lambda: circuit_derivatives(
            b, h, 0.2, 0.05, 1.0, 1.5e7, 2.5e5, 1.0)),
        ("circuit_derivatives, s = -1 (lowering)", lambda: circuit_derivatives(
            b, h, 0.2, -0.1, -1.0, 1.5e7, 2.0e6, -1.0)),
        ("circuit_derivatives, stalled on relief", lambda: circuit_derivatives(
            b, h, 0.2, 0.0, 1.0, 2.7e7, 2.5e5, 1.0)),
        ("derivatives (both circuits), typical", lambda: derivatives(
            h, 0.2, -1.0, 0.05, -0.3, (1.5e7, 2.5e5, 0.6, 1.0e7, 2.5e5, -0.8), 0.6, -0.8)),
        ("derivatives (both circuits), numpy state slice", lambda: derivatives(
            h, y_np[0], y_np[1], y_np[2], y_np[3], y_np[4:10], 0.6, -0.8)),
        ("derivatives (both circuits), neutral", lambda: derivatives(
            h, 0.2, -1.0, 0.0, 0.0, (1.5e7, 2.5e5, 0.0, 1.0e7, 2.5e5, 0.0), 0.0, 0.0)),
        ("actuator_torques (both circuits)", lambda: actuator_torques(
            h, 0.2, -1.0, 0.05, -0.3, (1.5e7, 2.5e5, 0.6, 1.0e7, 2.5e5, -0.8))),
        ("circuit_flows (diagnostics)", lambda: circuit_flows(
            b, h, 0.2, 0.05, 0.6, 1.5e7, 2.5e5)),
    ]
    rng = np.random.default_rng(3)
    cols = np.column_stack([rng.uniform(-0.6, 1.2, 2000), rng.uniform(-0.5, 0.5, 2000),
                            rng.uniform(-1, 1, 2000), rng.uniform(0, 2.8e7, (2000, 2))])
    states = [tuple(float(v) for v in row) for row in cols]

    def random_states() -> None:
        for q, qd, s, pi, po in states:
            circuit_derivatives(b, h, q, qd, s, pi, po, s)

    print(f"{'call':48s} {'us/call':>8s}")
    print("-" * 57)
    for name, fn in cases:
        n = 20000
        best = min(timeit.repeat(fn, number=n, repeat=5)) / n
        print(f"{name:48s} {best * 1e6:8.2f}")
    print(f"{'circuit_derivatives, 2000 random states (mean)':48s} "
          f"{min(timeit.repeat(random_states, number=1, repeat=5)) / len(states) * 1e6:8.2f}")


if __name__ == "__main__":
    main()
