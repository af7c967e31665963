"""Offline runs: a scenario through the hybrid :class:`~.hybrid.simulator.Simulator` to files.

``run_scenario`` integrates a scenario and samples it at a fixed output rate (the samples are
read from the dense output, so the events and the state do not depend on the rate);
``write_outputs`` writes, into one directory:

- ``trajectory.csv``: one header row of column names (``hybrid.records.CSV_FIELDS``), then
  one row per sample; SI units and radians, the ``phase`` column as its string value;
- ``columns.json``: every column's unit and meaning;
- ``events.json``: every event (phase change, impact, trigger, payload change) with the
  velocities and kinetic energies before and after;
- ``summary.json``: tip onset time and edge, peak tilt, recovery time, final phase, counts of
  impacts, the run's cost;
- PNG plots in the manner of the paper's Figs. 8-11 (:mod:`loglo_ros.model.plots`).
"""

from __future__ import annotations

import csv
import json
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from itertools import groupby
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ConfigError, ModelValidityError
from .hybrid.integrators import Tolerances
from .hybrid.records import CSV_FIELDS, HybridEvent, SimState
from .hybrid.simulator import Simulator
from .modes import Phase
from .params import Machine, load_machine
from .plots import plot_run
from .scenario import Scenario, check_scenario_limits, planar_only

__all__ = ["COLUMNS", "RunResult", "build_simulator", "run_scenario", "summarize",
           "write_outputs"]

#: Unit and meaning of every trajectory column.
COLUMNS: dict[str, tuple[str, str]] = {
    "t": ("s", "simulation time"),
    "phase": ("-", "model phase: stable, tip_front, tip_rear, both_lift, overturned"),
    "base_tilt": ("rad", "base rotation from the ground, > 0 tipping forward over the front edge"),
    "boom_angle": ("rad", "q4: boom from the base x axis, raised > 0"),
    "stick_angle": ("rad", "q5: stick relative to the boom, folded in < 0"),
    "base_tilt_rate": ("rad/s", "d base_tilt / dt"),
    "boom_rate": ("rad/s", "d q4 / dt"),
    "stick_rate": ("rad/s", "d q5 / dt"),
    "boom_torque": ("N m", "actuator torque on the boom joint (eq. 16), + raises"),
    "stick_torque": ("N m", "actuator torque on the stick joint (eq. 16), + opens outward"),
    "moment_front": ("N m", "M_f, eq. (17) general form, base held at its tilt; > 0 stable"),
    "moment_rear": ("N m", "M_r, eq. (18) general form, base held at its tilt; < 0 stable"),
    "energy_stability_front": ("J", "energy stability level of the front edge (Fig. 11)"),
    "energy_stability_rear": ("J", "energy stability level of the rear edge"),
    "force_angle_front": ("N m rad", "Force-Angle measure of the front edge, < 0 tipping"),
    "force_angle_rear": ("N m rad", "Force-Angle measure of the rear edge, < 0 tipping"),
    "boom_p_in": ("Pa", "boom head-side (inlet for a positive spool) pressure, gauge"),
    "boom_p_out": ("Pa", "boom rod-side pressure, gauge"),
    "stick_p_in": ("Pa", "stick head-side pressure, gauge"),
    "stick_p_out": ("Pa", "stick rod-side pressure, gauge"),
    "boom_command": ("-", "boom spool command in [-1, 1]"),
    "stick_command": ("-", "stick spool command in [-1, 1]"),
    "payload_mass": ("kg", "payload at the stick tip"),
    "base_tilt_acc": ("rad/s^2", "d base_tilt_rate / dt"),
    "boom_acc": ("rad/s^2", "d boom_rate / dt"),
    "stick_acc": ("rad/s^2", "d stick_rate / dt"),
}


@dataclass(frozen=True)
class RunResult:
    """A finished run: samples (one array per CSV column.

    ``phase`` as strings), events, summary (as written to summary.json) and the scenario.
    """

    scenario: Scenario
    columns: dict[str, np.ndarray]
    events: tuple[HybridEvent, ...]
    summary: dict[str, Any]


def build_simulator(scenario: Scenario, machine: Machine | None = None, *,
                    tolerances: Tolerances | None = None) -> Simulator:
    """A :class:`Simulator` set up with the scenario's initial state, schedules, triggers.

    Payload events too. Initial angles outside the joint limits are a ConfigError, and so is
    a scenario of the 3D model (:func:`~.scenario.planar_only`).
    """
    planar_only(scenario, "the planar simulator")
    if machine is None:
        machine = load_machine(scenario.machine_file)
    check_scenario_limits(scenario, machine)
    try:
        sim = Simulator(machine, slope=scenario.slope, boom_angle=scenario.boom_angle,
                        stick_angle=scenario.stick_angle, payload_mass=scenario.payload_mass,
                        hydraulics=scenario.hydraulics, tolerances=tolerances)
    except ModelValidityError as exc:
        raise ConfigError(f"the initial pose cannot be held: {exc}", file=scenario.file,
                          key="initial") from exc
    with sim.batched_inputs():   # one restart for all of them
        for circuit, sched in scenario.commands.items():
            sim.set_command_schedule(circuit, sched)
        for joint, sched in scenario.arm.items():
            sim.set_joint_trajectory(joint, sched)
        for ev in scenario.payload_events:
            sim.add_payload_event(ev.t, ev.mass)
        for trig in scenario.triggers:
            sim.add_trigger(trig)
    return sim


def run_scenario(scenario: Scenario, *, rate: float = 100.0, machine: Machine | None = None,
                 tolerances: Tolerances | None = None, progress: bool = False,
                 on_sample: Callable[[SimState], None] | None = None) -> RunResult:
    """Integrate ``scenario`` for its duration, sampled at ``rate`` Hz (t = 0 included)."""
    if not rate > 0.0 or not math.isfinite(rate):
        raise ValueError(f"output rate must be a positive number of Hz, got {rate!r}")
    sim = build_simulator(scenario, machine, tolerances=tolerances)
    sim.run_ahead_to(scenario.duration)  # offline: nothing changes the inputs from outside
    n = int(math.floor(scenario.duration * rate + 1e-9))
    times = (np.arange(n + 1) / rate).tolist()   # k / rate, as floats divide
    if times[-1] < scenario.duration - 1e-12:
        times.append(scenario.duration)
    bar = _progress(progress, scenario.duration, scenario.name)
    cols: dict[str, np.ndarray] = {}
    wall0 = time.perf_counter()
    if on_sample is None and bar is None:
        # the whole run at once: the columns computed per piece of solution (Simulator.sample)
        values, phases = sim.sample(times)
        # the phase column from runs of one phase (an Enum's hash is Python code)
        runs = [(p.value, len(list(run))) for p, run in groupby(phases)]
        names = np.array([name for name, _ in runs])
        counts = [count for _, count in runs]
        for f in CSV_FIELDS:
            cols[f] = np.repeat(names, counts) if f == "phase" else values[f]
        n_rows = len(times)
    else:
        rows: list[SimState] = []
        last = 0.0
        for t in times:
            s = sim.advance_to(t)
            rows.append(s)
            if on_sample is not None:
                on_sample(s)
            if bar is not None and t - last >= 0.1:
                bar.update(t - last)
                last = t
        if bar is not None:
            bar.update(scenario.duration - last)
            bar.close()
        for f in CSV_FIELDS:
            if f == "phase":
                cols[f] = np.array([r.phase.value for r in rows])
            else:
                cols[f] = np.array([float(getattr(r, f)) for r in rows])
        n_rows = len(rows)
    wall = time.perf_counter() - wall0
    events = tuple(sim.events)
    summary = summarize(scenario, cols, events)
    summary["run"] = {"wall_time_s": wall, "real_time_factor": scenario.duration / wall
                      if wall > 0 else math.inf, "rhs_evaluations": sim.nfev,
                      "output_rate_hz": rate, "samples": n_rows,
                      "method": sim.method}
    return RunResult(scenario, cols, events, summary)


def _progress(enabled: bool, total: float, name: str) -> Any | None:
    if not enabled:
        return None
    # tqdm imports in ~0.1 s: only with a progress bar
    from tqdm import tqdm

    return tqdm(total=total, unit="sim s", desc=name, file=sys.stderr,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} sim s "
                           "[{elapsed}<{remaining}]")


def summarize(scenario: Scenario, cols: dict[str, np.ndarray],
              events: Sequence[HybridEvent]) -> dict[str, Any]:
    """The story of a run.

    When and over which edge it tipped, how far, when it was back at rest, how it ended, how many
    impacts (and how many of them rocked the base over the other edge).
    """
    tilt = cols["base_tilt"]
    t = cols["t"]
    onset = next((e for e in events if e.kind == "tip_onset"), None)
    impacts = [e for e in events if e.kind == "impact"]
    rocking = [e for e in impacts if e.phase_after in (Phase.TIP_FRONT, Phase.TIP_REAR)]
    k_max = int(np.argmax(np.abs(tilt))) if len(tilt) else 0
    final = str(cols["phase"][-1]) if len(t) else Phase.STABLE.value
    recovery = None
    if onset is not None and final == Phase.STABLE.value:
        rests = [e for e in events if e.phase_after is Phase.STABLE and e.t >= onset.t]
        if rests:
            recovery = rests[-1].t
    return {
        "scenario": scenario.name,
        "file": scenario.file,
        "duration_s": scenario.duration,
        "slope_rad": scenario.slope,
        "hydraulics": scenario.hydraulics,
        "tipped": onset is not None,
        "tip_onset_time_s": onset.t if onset else None,
        "tip_edge": (None if onset is None else
                     "front" if onset.phase_after is Phase.TIP_FRONT else
                     "rear" if onset.phase_after is Phase.TIP_REAR else "both"),
        "peak_tilt_rad": float(tilt[k_max]) if len(tilt) else 0.0,
        "peak_tilt_deg": math.degrees(float(tilt[k_max])) if len(tilt) else 0.0,
        "peak_tilt_time_s": float(t[k_max]) if len(t) else 0.0,
        "max_forward_tilt_rad": float(max(0.0, tilt.max())) if len(tilt) else 0.0,
        "max_rearward_tilt_rad": float(min(0.0, tilt.min())) if len(tilt) else 0.0,
        "recovery_time_s": recovery,
        "final_phase": final,
        "overturned": any(e.kind == "overturn" for e in events),
        "both_lift": any(e.kind == "both_lift" for e in events),
        "impacts": len(impacts),
        "rocking_impacts": len(rocking),
        "tip_onsets": sum(1 for e in events if e.kind == "tip_onset"),
        "triggers_fired": [e.detail for e in events if e.kind == "trigger"],
        "payload_changes": [{"t": e.t, "detail": e.detail, "base_tilt_rad": e.base_tilt}
                            for e in events if e.kind == "payload"
                            or (e.kind == "trigger" and "payload" in e.detail)],
        "events": len(events),
    }


def write_outputs(result: RunResult, out_dir: str | Path, *, plots: bool = True) -> list[Path]:
    """Write trajectory.csv, columns.json, events.json, summary.json and the plots."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    p = out / "trajectory.csv"
    cols = result.columns
    with p.open("w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(CSV_FIELDS)
        n = len(cols["t"])
        for k in range(n):
            w.writerow([cols[f][k] if f == "phase" else repr(float(cols[f][k]))
                        for f in CSV_FIELDS])
    written.append(p)
    p = out / "columns.json"
    p.write_text(json.dumps({f: {"unit": COLUMNS[f][0], "description": COLUMNS[f][1]}
                             for f in CSV_FIELDS}, indent=2) + "\n", encoding="utf-8")
    written.append(p)
    p = out / "events.json"
    p.write_text(json.dumps([e.as_dict() for e in result.events], indent=2) + "\n",
                 encoding="utf-8")
    written.append(p)
    p = out / "summary.json"
    p.write_text(json.dumps(result.summary, indent=2, default=str) + "\n", encoding="utf-8")
    written.append(p)
    if plots:
        written.extend(plot_run(result, out))
    return written
