"""``loglo-ros demo``: the options, the run and what it writes into ``--out``."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .. import ros
from ..cli.common import EXIT_FAILED, EXIT_OK, EXIT_USAGE
from ..errors import ConfigError
from ..nodes.monitor.params import MONITOR_NODE
from .launcher import private_domain_id
from .mcap import write_mcap
from .play import plan, play
from .recorder import Recorder
from .report import plot, summarize
from .view import LiveView, snapshot


def build_parser() -> argparse.ArgumentParser:
    """Options of ``loglo-ros demo``."""
    p = argparse.ArgumentParser(prog="loglo-ros demo", description=(
        "Run sim_node, monitor_node and scenario_player live; record, plot, summarize."))
    p.add_argument("--scenario", default="paper_case1_horizontal",
                   help="shipped scenario name or file (default paper_case1_horizontal)")
    p.add_argument("--speed", type=float, default=2.0,
                   help="simulated seconds per wall second (default 2: case 1 in ~10 s)")
    p.add_argument("--out", default="out/demo", help="output directory (default out/demo)")
    p.add_argument("--domain-id", type=int, default=None,
                   help="ROS_DOMAIN_ID (default: a private one from the process id)")
    p.add_argument("--rate", type=float, default=100.0,
                   help="simulator publish rate per simulated second (default 100)")
    p.add_argument("--timeout", type=float, default=None,
                   help="give up after this many wall seconds (default: duration/speed + 60)")
    p.add_argument("--no-plots", action="store_true", help="skip demo.png")
    p.add_argument("--no-mcap", action="store_true", help="skip recording.mcap")
    p.add_argument("--plain", action="store_true", help="plain output lines even on a TTY")
    p.add_argument("--guard", action="store_true",
                   help="put guard_node between the scenario player and the valves")
    p.add_argument("--foxglove", action="store_true",
                   help="serve every topic live to the Foxglove app (foxglove_node on "
                        "ws://127.0.0.1:PORT; client publish off)")
    p.add_argument("--foxglove-port", type=int, default=8765,
                   help="foxglove_node's port with --foxglove (default 8765)")
    return p



def run(ns: argparse.Namespace) -> int:
    """Run the demo described by the parsed options."""
    if not (math.isfinite(ns.speed) and 0.05 <= ns.speed <= 50.0):
        print(f"loglo-ros demo: error: --speed must be within [0.05, 50], got {ns.speed}",
              file=sys.stderr)
        return EXIT_USAGE
    if not 1 <= ns.foxglove_port <= 65535:
        print(f"loglo-ros demo: error: --foxglove-port must be within [1, 65535], got "
              f"{ns.foxglove_port}", file=sys.stderr)
        return EXIT_USAGE
    try:
        pl = plan(ns.scenario, speed=ns.speed, rate=ns.rate, guard=ns.guard,
                  foxglove_port=ns.foxglove_port if ns.foxglove else None)
    except (ConfigError, FileNotFoundError) as exc:
        print(f"loglo-ros demo: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    out = Path(ns.out)
    out.mkdir(parents=True, exist_ok=True)
    domain = ns.domain_id if ns.domain_id is not None else private_domain_id()
    os.environ["ROS_DOMAIN_ID"] = str(domain)
    print(f"loglo-ros demo: scenario {ns.scenario} ({pl.duration:g} s) at speed {ns.speed:g}, "
          f"ROS_DOMAIN_ID={domain}, runtime {ros.RUNTIME}; output in {out}", flush=True)
    # the compiled model is loaded (or compiled, about 15 s) after the options and the plan
    # are checked, so a bad option fails at once
    from ..model.warmup import warm_up

    print("loglo-ros demo: preparing the compiled model (the first run in a new environment "
          "compiles it, about 15 s)", flush=True)
    print(f"loglo-ros demo: model ready in {warm_up():.1f} s", flush=True)
    if pl.foxglove is not None:
        print(f"loglo-ros demo: live view for Foxglove on ws://127.0.0.1:{ns.foxglove_port} "
              f"(subprotocol foxglove.sdk.v1; open it as a Foxglove WebSocket connection)",
              flush=True)
    ros.init(args=["loglo_demo"])
    rec = Recorder(keep_records=not ns.no_mcap)
    view = LiveView(tty=sys.stdout.isatty() and not ns.plain)
    timeout = ns.timeout if ns.timeout is not None else pl.duration / ns.speed + 60.0
    rc = EXIT_OK
    codes: dict[str, int] = {}
    try:
        res = play(rec, pl, domain_id=domain, log_dir=out / "logs", timeout=timeout,
                   on_update=lambda t0: view.show(snapshot(rec, t0)))
        codes = res.exit_codes
        if not res.completed:
            print(f"\nloglo-ros demo: timed out after {timeout:g} s", file=sys.stderr)
            rc = EXIT_FAILED
    except KeyboardInterrupt:
        print("\nloglo-ros demo: interrupted", file=sys.stderr)
        rc = EXIT_FAILED
    except RuntimeError as exc:
        print(f"\nloglo-ros demo: error: {exc}", file=sys.stderr)
        rc = EXIT_FAILED
    finally:
        view.close()
    t0 = rec.values("/joint_states").t[0] if rec.values("/joint_states").t else 0.0
    summary = summarize(rec, t0)
    summary.update(scenario=ns.scenario, speed=ns.speed, domain_id=domain,
                   exit_codes=codes, messages=dict(sorted(rec.counts.items())))
    written = []
    if not ns.no_mcap:
        write_mcap(out / "recording.mcap", rec.records)
        written.append(out / "recording.mcap")
    if not ns.no_plots and rec.values("/joint_states").t:
        plot(out / "demo.png", rec, t0, warning_levels(pl))
        written.append(out / "demo.png")
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    written.append(out / "summary.json")
    rec.destroy_node()
    ros.try_shutdown()
    first = summary.get("first_warning_t")
    print(f"peak tilt {summary.get('peak_tilt_deg', math.nan):+.2f} deg; first warning at "
          f"{'-' if first is None else f'{first:.2f} s'}; tipping edge "
          f"{summary.get('tipping_edge')}; wrote {', '.join(str(p) for p in written)}")
    return rc


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``loglo-ros demo``; returns the exit code."""
    ns = build_parser().parse_args(list(argv) if argv is not None else None)
    return run(ns)


def warning_levels(pl: Any) -> tuple[float, float]:
    """The monitor's warning thresholds of the run (N m): the plan's, else the defaults."""

    def level(name: str) -> float:
        return float(pl.monitor.get(name, MONITOR_NODE[name].default))

    return level("warning_margin_front"), level("warning_margin_rear")

