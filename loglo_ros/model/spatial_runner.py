"""A 3D scenario offline: the swing and the footprint's four edges, to files and a figure.

What :mod:`.runner` is for the planar model, for :class:`~.hybrid.spatial.SpatialSimulator`
(issue 20): ``loglo-ros scenario run`` hands it every scenario that swings or stands on a
cross slope (:attr:`~.scenario.Scenario.spatial`). It writes ``trajectory.csv`` (the columns
of :data:`SPATIAL_COLUMNS`, SI), ``events.json``, ``summary.json`` and ``spatial.png`` (the
swing, the base's pitch and roll, the edge moments), the shape of the paper's figures with
the side edges added.
"""

from __future__ import annotations

import csv
import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .footprint import FOOTPRINT_EDGES
from .hybrid.integrators import Tolerances
from .hybrid.spatial import SpatialEvent, spatial_simulator
from .jit import python_entry
from .params import Machine
from .scenario import Scenario, check_scenario_limits
from .spatial import NO_HINGE, rest_edge_moments
from .spatial_model import (
    BOOM,
    R_BOOM,
    R_HINGE,
    R_STICK,
    R_SWING,
    STICK,
    SWING,
    accelerations3,
    joint_torques3,
    pack_segment3,
)

__all__ = ["SPATIAL_COLUMNS", "SpatialResult", "run_spatial", "write_spatial_outputs"]

_edge_moments = python_entry(rest_edge_moments)
_accelerations = python_entry(accelerations3)
_torques = python_entry(joint_torques3)

#: the columns of a 3D run: name -> (unit, meaning)
SPATIAL_COLUMNS: dict[str, tuple[str, str]] = {
    "t": ("s", "time"),
    "mode": ("-", "rest, or the edge the base turns on (front, rear, left, right)"),
    "swing_angle": ("rad", "the upper structure's angle on the carriage, > 0 to the left"),
    "boom_angle": ("rad", "q4"),
    "stick_angle": ("rad", "q5"),
    "swing_rate": ("rad/s", "d swing_angle / dt"),
    "boom_rate": ("rad/s", "d boom_angle / dt"),
    "stick_rate": ("rad/s", "d stick_angle / dt"),
    "base_pitch": ("rad", "the base's tilt over the front (> 0) or the rear (< 0) edge: the "
                          "planar base_tilt"),
    "base_roll": ("rad", "the base's tilt over the left (> 0) or the right (< 0) edge"),
    "base_lift_rate": ("rad/s", "the rate of the base's lift over its edge (> 0 lifting)"),
    "moment_front": ("N m", "moment about the front edge line with the base held at rest, "
                            "> 0 stable"),
    "moment_rear": ("N m", "the same about the rear edge, > 0 stable (the planar -M_r)"),
    "moment_left": ("N m", "the same about the left edge, > 0 stable"),
    "moment_right": ("N m", "the same about the right edge, > 0 stable"),
    "payload_mass": ("kg", "payload at the stick tip"),
}


@dataclass(frozen=True)
class SpatialResult:
    """A finished 3D run: its columns, events and summary, and the scenario."""

    scenario: Scenario
    columns: dict[str, np.ndarray]
    events: tuple[SpatialEvent, ...]
    summary: dict[str, Any]


def run_spatial(scenario: Scenario, machine: Machine, *, rate: float = 100.0,
                tolerances: Tolerances | None = None) -> SpatialResult:
    """Integrate a scenario on the 3D model for its duration, sampled at ``rate`` Hz."""
    if not rate > 0.0 or not math.isfinite(rate):
        raise ValueError(f"output rate must be a positive number of Hz, got {rate!r}")
    check_scenario_limits(scenario, machine)
    sim = spatial_simulator(scenario, machine, tolerances=tolerances)
    wall0 = time.perf_counter()
    sim.run(scenario.duration)
    wall = time.perf_counter() - wall0
    n = int(math.floor(scenario.duration * rate + 1e-9))
    times = np.arange(n + 1) / rate
    tr = sim.sample(times)
    y = tr.y
    payload = np.array(tr.payload)
    moments = np.empty((len(times), 4))
    zero = (0.0,) * 6
    for i in range(len(times)):
        rec = sim.model(float(payload[i]))
        # the mode is all the accelerations read of S: the torques come from the pressures
        S = pack_segment3(tr.edge[i], float(times[i]), zero, zero, zero, locked=tr.locked[i])
        tau_w, tau4, tau5 = _torques(float(times[i]), y[i], rec, S)
        _, aw, a4, a5, _ = _accelerations(y[i], rec, S, tau_w, tau4, tau5)
        moments[i] = _edge_moments(rec.chain, y[i, SWING], y[i, BOOM], y[i, STICK],
                                   np.array([y[i, R_SWING], y[i, R_BOOM], y[i, R_STICK]]),
                                   np.array([aw, a4, a5]))
    lift_rate = np.array([-y[i, R_HINGE] if tr.edge[i] != NO_HINGE else 0.0
                          for i in range(len(times))])
    cols: dict[str, np.ndarray] = {
        "t": times,
        "mode": np.array(["rest" if e == NO_HINGE else FOOTPRINT_EDGES[e] for e in tr.edge]),
        "swing_angle": y[:, SWING], "boom_angle": y[:, BOOM], "stick_angle": y[:, STICK],
        "swing_rate": y[:, R_SWING], "boom_rate": y[:, R_BOOM], "stick_rate": y[:, R_STICK],
        "base_pitch": tr.pitch, "base_roll": tr.roll, "base_lift_rate": lift_rate,
        "moment_front": moments[:, 0], "moment_rear": moments[:, 1],
        "moment_left": moments[:, 2], "moment_right": moments[:, 3],
        "payload_mass": payload,
    }
    tips = [e for e in sim.events if e.kind == "tip_onset"]
    ends = [e for e in sim.events if e.kind in ("overturn", "both_lift", "corner",
                                                 "swing_brake_slip")]
    lift = np.maximum(np.abs(tr.pitch), np.abs(tr.roll))
    summary = {
        "scenario": scenario.name,
        "model": "3D (swing, track footprint)",
        "duration_s": scenario.duration,
        "tipped": bool(tips),
        "tip_edges": sorted({e.edge for e in tips if e.edge is not None}),
        "tip_onset_time_s": tips[0].t if tips else None,
        "first_tip_edge": tips[0].edge if tips else None,
        "end": ends[0].kind if ends else None,
        "end_time_s": ends[0].t if ends else None,
        "final_mode": str(cols["mode"][-1]),
        "peak_pitch_deg": math.degrees(float(np.max(np.abs(tr.pitch)))),
        "peak_roll_deg": math.degrees(float(np.max(np.abs(tr.roll)))),
        "peak_lift_deg": math.degrees(float(np.max(lift))),
        "impacts": sum(1 for e in sim.events if e.kind == "impact"),
        "least_moment_kNm": {name: float(np.min(moments[:, k])) / 1e3
                             for k, name in enumerate(FOOTPRINT_EDGES)},
        "run": {"wall_s": wall, "real_time_factor": scenario.duration / wall if wall else None},
    }
    return SpatialResult(scenario, cols, tuple(sim.events), summary)


def write_spatial_outputs(result: SpatialResult, out: str | Path, *, plots: bool = True
                          ) -> list[Path]:
    """trajectory.csv, columns.json, events.json, summary.json (and spatial.png) in ``out``."""
    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    written = []
    cols = result.columns
    p = d / "trajectory.csv"
    with p.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(SPATIAL_COLUMNS))
        for i in range(len(cols["t"])):
            w.writerow([cols[k][i] if k == "mode" else repr(float(cols[k][i]))
                        for k in SPATIAL_COLUMNS])
    written.append(p)
    for name, data in (("columns.json", {k: {"unit": u, "meaning": m}
                                         for k, (u, m) in SPATIAL_COLUMNS.items()}),
                       ("events.json", [asdict(e) for e in result.events]),
                       ("summary.json", result.summary)):
        p = d / name
        p.write_text(json.dumps(data, indent=2) + "\n")
        written.append(p)
    if plots:
        p = d / "spatial.png"
        plot_spatial(result, p)
        written.append(p)
    return written


def plot_spatial(result: SpatialResult, path: Path) -> None:
    """The figure of a 3D run: swing angle, base pitch and roll, the four edge moments."""
    # imported here: matplotlib takes a second to import, and only the figures need it
    import matplotlib

    matplotlib.use("Agg")
    # imported here, after the backend is chosen
    import matplotlib.pyplot as plt

    c = result.columns
    t = c["t"]
    fig, ax = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    ax[0].plot(t, np.degrees(c["swing_angle"]), label="swing")
    ax[0].plot(t, np.degrees(c["boom_angle"]), label="boom q4")
    ax[0].plot(t, np.degrees(c["stick_angle"]), label="stick q5")
    ax[0].set_ylabel("angle (deg)")
    ax[0].legend(loc="best")
    ax[1].plot(t, np.degrees(c["base_pitch"]), label="pitch (front +)")
    ax[1].plot(t, np.degrees(c["base_roll"]), label="roll (left +)")
    ax[1].set_ylabel("base tilt (deg)")
    ax[1].legend(loc="best")
    for name in FOOTPRINT_EDGES:
        ax[2].plot(t, c[f"moment_{name}"] / 1e3, label=name)
    ax[2].axhline(0.0, color="k", lw=0.8)
    ax[2].set_ylabel("edge moment (kN m)")
    ax[2].set_xlabel("t (s)")
    ax[2].legend(loc="best")
    for e in result.events:
        if e.kind in ("tip_onset", "impact", "overturn", "corner", "both_lift"):
            for a in ax:
                a.axvline(e.t, color="0.7", lw=0.6, ls="--")
    ax[0].set_title(f"{result.scenario.name} (3D model)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
