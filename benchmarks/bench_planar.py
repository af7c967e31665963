"""Cost per call of the rigid-body model: fast planar path vs the DH reference.

Run: ``python benchmarks/bench_planar.py``. Prints a table (microseconds per call).
"""

import math
import timeit

import numpy as np

from loglo_ros.model import dynamics as dy
from loglo_ros.model import impact as im
from loglo_ros.model import kinematics as kin
from loglo_ros.model import planar as pl
from loglo_ros.model import stability as st
from loglo_ros.model.params import load_machine
from loglo_ros.paths import default_machine_file


def _time(fn, number):
    best = min(timeit.repeat(fn, number=number, repeat=5))
    return best / number * 1e6


def main() -> None:
    m = load_machine(default_machine_file())
    payload = 5000.0
    g = kin.ground_gravity(9.81, math.radians(-20))
    rows = []
    q2, v2, t2 = [0.6, -1.8], [0.3, -0.4], [2e5, 5e4]
    q3, v3, t3 = [-0.05, 0.6, -1.8], [-0.1, 0.3, -0.4], [0.0, 2e5, 5e4]
    q5, v5 = [0.0, 0.0, -0.05, 0.6, -1.8], [0.0, 0.0, -0.1, 0.3, -0.4]
    p1 = pl.phase1_model(m, payload)
    p2b = pl.phase2_model(m, "front", payload)
    p2a = pl.phase2_model(m, "rear", payload)
    p5 = pl.five_link_model(m, "front", payload)
    rows.append(("planar phase 1: terms (D, Cv+H)", _time(lambda: p1.terms(q2, v2, g), 20000)))
    rows.append(("planar phase 1: accelerations", _time(
        lambda: p1.accelerations(q2, v2, t2, g), 20000)))
    rows.append(("planar phase 2b: terms", _time(lambda: p2b.terms(q3, v3, g), 20000)))
    rows.append(("planar phase 2b: accelerations", _time(
        lambda: p2b.accelerations(q3, v3, t3, g), 20000)))
    rows.append(("planar phase 2a: accelerations", _time(
        lambda: p2a.accelerations(q3, v3, t3, g), 20000)))
    rows.append(("planar five-link: terms", _time(lambda: p5.terms(q5, v5, g), 5000)))
    rows.append(("planar model build (payload change)", _time(
        lambda: pl.phase2_model(m, "front", payload), 5000)))
    rows.append(("stability.moments (wrench + M_f, M_r)", _time(
        lambda: st.moments(m, 0.6, -1.8, 0.3, -0.4, 0.1, 0.2, payload, slope=-0.3), 20000)))
    rows.append(("stability.tipping_angle", _time(
        lambda: st.tipping_angle(m, 0.6, -1.8, payload, "front"), 20000)))
    rows.append(("stability.recovery_limit_angle", _time(
        lambda: st.recovery_limit_angle(m, payload, "front"), 10)))
    rows.append(("impact.base_impact", _time(
        lambda: im.base_impact(m, "front", q3, [0.2, 0.3, -0.4], payload), 500)))
    ch3 = dy.phase2_chain(m, "front", payload)
    ch5 = dy.five_link_chain(m, "front", payload)
    a3, a5 = np.array(q3), np.array(q5)
    rows.append(("DH reference phase 2b: mass_matrix + bias", _time(
        lambda: (dy.mass_matrix(ch3, a3), dy.bias(ch3, a3, v3, g)), 200)))
    rows.append(("DH reference five-link: mass_matrix + bias", _time(
        lambda: (dy.mass_matrix(ch5, a5), dy.bias(ch5, a5, v5, g)), 50)))
    width = max(len(r[0]) for r in rows)
    print(f"{'call':<{width}}  {'us/call':>10}")
    print("-" * (width + 12))
    for name, us in rows:
        print(f"{name:<{width}}  {us:>10.1f}")


if __name__ == "__main__":
    main()
