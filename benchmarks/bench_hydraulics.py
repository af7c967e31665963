"""Cost per call of the hydraulic right-hand side (run: python benchmarks/bench_hydraulics.py)."""

import timeit
from pathlib import Path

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
        ("derivatives (both circuits), neutral", lambda: derivatives(
            h, 0.2, -1.0, 0.0, 0.0, (1.5e7, 2.5e5, 0.0, 1.0e7, 2.5e5, 0.0), 0.0, 0.0)),
        ("actuator_torques (both circuits)", lambda: actuator_torques(
            h, 0.2, -1.0, 0.05, -0.3, (1.5e7, 2.5e5, 0.6, 1.0e7, 2.5e5, -0.8))),
        ("circuit_flows (diagnostics)", lambda: circuit_flows(
            b, h, 0.2, 0.05, 0.6, 1.5e7, 2.5e5)),
    ]
    print(f"{'call':48s} {'us/call':>8s}")
    print("-" * 57)
    for name, fn in cases:
        n = 20000
        best = min(timeit.repeat(fn, number=n, repeat=5)) / n
        print(f"{name:48s} {best * 1e6:8.2f}")


if __name__ == "__main__":
    main()
