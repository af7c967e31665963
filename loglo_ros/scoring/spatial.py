"""The monitor scored on 3D runs: tips over the side of the tracks (issue 20).

A 3D run (:func:`~loglo_ros.model.spatial_runner.run_spatial`) is fed to the monitor core
offline as the planar runs are (:func:`~.monitor_replay.replay`), with the swing as a joint of
the joint states, the pitch as the planar ``base_tilt`` and the scenario's slopes; its phases
are the 3D modes (``stable``, ``tip_front`` .. ``tip_right``) and the rules of
:mod:`.rules` score it per edge. :func:`side_tip_corpus` writes seeded 3D scenarios of the
three side-tip stories and of swings that do not tip, the corpus the per-edge score is
measured on (docs/scoring.md).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from ..model.params import Machine
from ..model.spatial_runner import SpatialResult
from ..nodes.monitor.pipeline import MonitorConfig, Output
from .monitor_replay import replay
from .rules import RunScore, score_run
from .timelines import Timelines, changes

__all__ = ["monitor_columns", "score_spatial", "side_tip_corpus", "spatial_timelines"]


def monitor_columns(result: SpatialResult) -> dict[str, np.ndarray]:
    """The columns :func:`~.monitor_replay.replay` reads, from a 3D run's."""
    c = result.columns
    return {"t": c["t"], "base_tilt": c["base_pitch"], "boom_angle": c["boom_angle"],
            "stick_angle": c["stick_angle"], "boom_rate": c["boom_rate"],
            "stick_rate": c["stick_rate"], "swing_angle": c["swing_angle"],
            "swing_rate": c["swing_rate"], "payload_mass": c["payload_mass"]}


def replay_spatial(result: SpatialResult, machine: Machine,
                   cfg: MonitorConfig | None = None) -> list[Output]:
    """The monitor core over a 3D run (its slopes and first payload in the default config)."""
    sc = result.scenario
    cfg = cfg or MonitorConfig(tilt_source="joint_states", slope=sc.slope,
                               cross_slope=sc.cross_slope,
                               payload_mass=float(result.columns["payload_mass"][0]))
    return replay(machine, monitor_columns(result), cfg=cfg, commands=False, pressures=False)


def spatial_timelines(result: SpatialResult, outs: Sequence[Output]) -> Timelines:
    """What is scored: the 3D modes as phases, the monitor's states."""
    c = result.columns
    phases = changes(c["t"], ["stable" if m == "rest" else f"tip_{m}" for m in c["mode"]])
    states = tuple((o.t, o.state.value) for i, o in enumerate(outs)
                   if i == 0 or outs[i - 1].state is not o.state)
    return Timelines(result.scenario.name, str(result.scenario.file or ""), phases, states,
                     float(c["t"][0]), float(c["t"][-1]))


def score_spatial(result: SpatialResult, machine: Machine,
                  cfg: MonitorConfig | None = None) -> RunScore:
    """Score the monitor on one 3D run: its tip events per edge, lead times, false alarms."""
    outs = replay_spatial(result, machine, cfg)
    tl = spatial_timelines(result, outs)
    return score_run(tl.name, tl.phases, tl.states, t_start=tl.t_start, t_end=tl.t_end,
                     source=tl.source)


# -- the side-tip corpus -------------------------------------------------------------------
def _swing(points: Sequence[tuple[float, float]]) -> dict[str, Any]:
    return {"interp": "linear", "points": [[round(t, 3), round(u, 3)] for t, u in points]}


def _story(rng: np.random.Generator, kind: str, i: int) -> dict[str, Any]:
    """One seeded 3D scenario of ``kind`` (a mapping in the scenario file's layout)."""
    boom = float(rng.uniform(5.0, 15.0))
    stick = float(rng.uniform(-60.0, -45.0))
    side = 1.0 if rng.random() < 0.5 else -1.0          # to the left (+) or the right (-)
    init: dict[str, Any] = {"boom_angle_deg": round(boom, 2), "stick_angle_deg": round(stick, 2)}
    top: dict[str, Any] = {"machine": "default", "hydraulics": True, "slope_deg": 0.0}
    if kind == "side_swing":        # stable over the front, swung to the side: a static tip
        u = float(rng.uniform(0.45, 0.6))
        t_off = float(rng.uniform(3.5, 4.5))
        init.update(swing_deg=0.0, payload_mass=round(float(rng.uniform(2800.0, 3800.0))))
        cmd = [(0.0, 0.0), (1.0, 0.0), (1.3, side * u), (t_off, side * u),
               (t_off + 0.3, 0.0)]
        top["duration"] = 10.0
    elif kind == "braked_swing":    # a load that stands at rest anywhere, swung fast, braked
        t_off = float(rng.uniform(4.8, 5.3))
        init.update(swing_deg=-90.0 * side,
                    payload_mass=round(float(rng.uniform(1900.0, 2150.0))))
        cmd = [(0.0, 0.0), (1.0, 0.0), (1.2, side), (t_off, side), (t_off + 0.05, 0.0)]
        top["duration"] = 10.0
    elif kind == "cross_slope":     # swung downhill on a cross slope
        cross = float(rng.uniform(8.0, 12.0))
        top["cross_slope_deg"] = round(side * cross, 2)   # > 0: the left track higher
        u = float(rng.uniform(0.45, 0.6))
        init.update(swing_deg=0.0, payload_mass=round(float(rng.uniform(1800.0, 2500.0))))
        cmd = [(0.0, 0.0), (1.0, 0.0), (1.3, -side * u), (4.0, -side * u), (4.3, 0.0)]
        top["duration"] = 12.0
    else:                           # swings that do not tip: light loads, tucked poses
        init.update(swing_deg=0.0, payload_mass=round(float(rng.uniform(0.0, 1500.0))),
                    boom_angle_deg=round(float(rng.uniform(20.0, 40.0)), 2),
                    stick_angle_deg=round(float(rng.uniform(-110.0, -80.0)), 2))
        u = float(rng.uniform(0.4, 1.0))
        t_off = float(rng.uniform(3.0, 6.0))
        cmd = [(0.0, 0.0), (1.0, 0.0), (1.3, side * u), (t_off, side * u), (t_off + 0.3, 0.0),
               (t_off + 2.0, 0.0), (t_off + 2.3, -side * u), (2.0 * t_off, -side * u),
               (2.0 * t_off + 0.3, 0.0)]
        top["duration"] = round(2.0 * t_off + 4.0, 2)
    name = f"spatial_{i:03d}_{kind}"
    return {"name": name, "description": f"seeded 3D scenario ({kind})", **top,
            "initial": init, "commands": {"swing": _swing(cmd)}}


#: the kinds of the side-tip corpus and how many of each per 16 scenarios
KINDS: Mapping[str, int] = {"side_swing": 4, "braked_swing": 4, "cross_slope": 4,
                            "stable_swing": 4}


def side_tip_corpus(out: str | Path, *, seed: int, count: int) -> list[Path]:
    """Write ``count`` seeded 3D scenarios into ``out`` (the kinds of :data:`KINDS` in turn).

    The same seed and count give the same files, byte for byte.
    """
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    rng = np.random.default_rng(seed)
    kinds = [k for k, n in KINDS.items() for _ in range(n)]
    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    paths = []
    for i in range(count):
        data = _story(rng, kinds[i % len(kinds)], i)
        p = d / f"{data['name']}.yaml"
        p.write_text("# generated by loglo_ros.scoring.spatial.side_tip_corpus(seed="
                     f"{seed}, count={count})\n" + yaml.safe_dump(data, sort_keys=False))
        paths.append(p)
    return paths
