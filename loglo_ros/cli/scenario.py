"""``loglo-ros scenario run|check|list``: a scenario offline.

``loglo-ros scenario run FILE --out DIR [--rate HZ] [--progress] [--no-plots]`` runs a
scenario offline and writes trajectory.csv, columns.json, events.json, summary.json and PNG
plots into DIR. A shipped scenario may be named without its path (``paper_case1_horizontal``).
A bad file prints one line naming file, key, line and rule, and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING

from ..paths import data_path, scenario_file
from .common import EXIT_OK, EXIT_USAGE, HANDLED, error, failure

if TYPE_CHECKING:
    from ..model.params import Machine
    from ..model.scenario import Scenario


def arguments(sc: argparse.ArgumentParser) -> None:
    """The options of ``loglo-ros scenario run|check|list``."""
    ssub = sc.add_subparsers(dest="action", required=True)
    run = ssub.add_parser("run", help="run a scenario and write its results")
    run.add_argument("file", help="scenario YAML file, or the name of a shipped scenario")
    run.add_argument("--out", required=True, help="output directory (created)")
    run.add_argument("--rate", type=float, default=100.0,
                     help="output sample rate in Hz (default 100); the integration itself "
                          "does not depend on it")
    run.add_argument("--machine", default=None,
                     help="machine file overriding the scenario's")
    run.add_argument("--progress", action="store_true",
                     help="show a progress bar on stderr even when it is not a terminal")
    run.add_argument("--no-plots", action="store_true", help="skip the PNG plots")
    run.add_argument("--no-monitor", action="store_true", help="skip the offline monitor's "
                                                               "columns (loglo_ros.scoring)")
    run.add_argument("--quiet", action="store_true", help="print nothing on success")
    chk = ssub.add_parser("check", help="validate a scenario file")
    chk.add_argument("file")
    ssub.add_parser("list", help="list the shipped scenarios")


def run(ns: argparse.Namespace) -> int:
    """Run ``scenario run|check|list`` from parsed options; returns the exit status."""
    if ns.action == "run":
        return _scenario_run(ns)
    if ns.action == "check":
        return _scenario_check(ns)
    return _scenario_list()


def _scenario_run(ns: argparse.Namespace) -> int:
    # the model (numba, 0.5 s) is imported when a scenario runs, not to build the parser of
    # every loglo-ros subcommand
    from ..model.params import load_machine
    from ..model.runner import run_scenario, write_outputs
    from ..model.scenario import load_scenario

    if not ns.rate > 0.0 or ns.rate != ns.rate or ns.rate == float("inf"):
        error(f"--rate must be a positive number of Hz, got {ns.rate}")
        return EXIT_USAGE
    try:
        scenario = load_scenario(scenario_file(ns.file))
        machine = load_machine(ns.machine or scenario.machine_file)
        if scenario.spatial:
            return _spatial_run(ns, scenario, machine)
        progress = ns.progress or sys.stderr.isatty()
        if scenario.hydraulics:
            from ..model.warmup import warm_up

            warm_up()  # load (or first compile) the kernels outside the run's own timing
        result = run_scenario(scenario, rate=ns.rate, machine=machine, progress=progress)
        written = write_outputs(result, ns.out, plots=not ns.no_plots)
        if not ns.no_monitor:  # monitor_state, warning, time_to_tip, predicted_edge columns
            from ..scoring.offline import add_monitor_columns

            add_monitor_columns(result, machine, ns.out)
    except HANDLED as exc:
        return failure(exc, writing=f"results to {ns.out}")
    if not ns.quiet:
        s = result.summary
        print(f"{scenario.name}: final phase {s['final_phase']}, tipped "
              f"{s['tip_edge'] or 'never'}"
              + (f" at {s['tip_onset_time_s']:.3f} s" if s["tipped"] else "")
              + f", peak tilt {s['peak_tilt_deg']:.2f} deg, {s['impacts']} impacts, "
              f"{s['run']['real_time_factor']:.1f}x real time")
        print(f"wrote {len(written)} files to {ns.out}")
    return EXIT_OK


def _spatial_run(ns: argparse.Namespace, scenario: Scenario, machine: Machine) -> int:
    """A scenario that swings or stands on a cross slope: the 3D model (issue 20).

    The offline monitor's columns are the planar monitor's and are not written here.
    """
    # the 3D model, when such a scenario runs (as the planar model's imports above)
    from ..model.spatial_runner import run_spatial, write_spatial_outputs

    try:
        result = run_spatial(scenario, machine, rate=ns.rate)
        written = write_spatial_outputs(result, ns.out, plots=not ns.no_plots)
    except HANDLED as exc:
        return failure(exc, writing=f"results to {ns.out}")
    if not ns.quiet:
        s = result.summary
        tipped = ("tipped over the " + ", ".join(s["tip_edges"]) + f" edge(s), first at "
                  f"{s['tip_onset_time_s']:.3f} s") if s["tipped"] else "never tipped"
        end = f", ended: {s['end']} at {s['end_time_s']:.3f} s" if s["end"] else ""
        print(f"{scenario.name} (3D): {tipped}{end}, peak pitch {s['peak_pitch_deg']:.2f} deg, "
              f"peak roll {s['peak_roll_deg']:.2f} deg, {s['impacts']} impacts, final "
              f"{s['final_mode']}")
        print(f"wrote {len(written)} files to {ns.out}")
    return EXIT_OK


def _scenario_check(ns: argparse.Namespace) -> int:
    # as _scenario_run: the model when the check runs
    from ..model.params import load_machine
    from ..model.runner import build_simulator
    from ..model.scenario import load_scenario

    try:
        scenario = load_scenario(scenario_file(ns.file))
        if scenario.spatial:
            # the 3D model, for a scenario that needs it
            from ..model.hybrid.spatial import spatial_simulator

            spatial_simulator(scenario, load_machine(scenario.machine_file))
        else:
            build_simulator(scenario, load_machine(scenario.machine_file))
    except HANDLED as exc:
        return failure(exc)
    print(f"{scenario.file}: ok ({scenario.name}, {scenario.duration:g} s)")
    return EXIT_OK


def _scenario_list() -> int:
    for p in sorted(data_path("scenarios").glob("*.yaml")):
        print(p.stem)
    for p in sorted(data_path("scenarios", "spatial").glob("*.yaml")):
        print(f"{p.stem} (3D)")
    return EXIT_OK
