"""The 3D side-tip corpus (scenarios/spatial/corpus/) and the monitor's score on it, per edge.

Run: ``python tools/spatial_scores.py --write`` regenerates the corpus (seed 2026, 32
scenarios: 8 each of a static swing to the side, a fast braked swing, a swing downhill on a
cross slope and swings that do not tip, :func:`loglo_ros.scoring.spatial.side_tip_corpus`)
and prints, per edge, the tip events, misses, lead times and false alarms of the monitor
core replayed on each 3D run, the table of docs/scoring.md. Without ``--write`` it scores the
shipped files. A repository tool: it is not installed.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "scenarios" / "spatial" / "corpus"
SEED, COUNT = 2026, 32


def main(argv: Sequence[str] | None = None) -> int:
    """Regenerate (``--write``) and score the corpus; print the per-edge table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help="regenerate the corpus files first")
    ap.add_argument("--dir", default=str(CORPUS), help="the corpus directory")
    ns = ap.parse_args(argv)
    from loglo_ros.model.params import load_machine
    from loglo_ros.model.scenario import load_scenario
    from loglo_ros.model.spatial_runner import run_spatial
    from loglo_ros.paths import default_machine_file
    from loglo_ros.scoring.spatial import score_spatial, side_tip_corpus

    d = Path(ns.dir)
    if ns.write:
        for old in d.glob("*.yaml"):
            old.unlink()
        side_tip_corpus(d, seed=SEED, count=COUNT)
    machine = load_machine(default_machine_file())
    per_edge: dict[str, list[float | None]] = defaultdict(list)
    false_alarms = 0
    hours = stable_hours = 0.0
    for p in sorted(d.glob("*.yaml")):
        sc = load_scenario(p)
        s = score_spatial(run_spatial(sc, machine), machine)
        for ev in s.events:
            per_edge[ev.edge].append(ev.lead_time if ev.detected else None)
        false_alarms += len(s.false_alarms)
        hours += s.duration / 3600.0
        stable_hours += s.stable_time / 3600.0
        said = [f"{ev.edge} lead " + ("miss" if not ev.detected else f"{ev.lead_time:.2f} s")
                for ev in s.events]
        print(f"{sc.name}: " + (", ".join(said) or "no tip")
              + (f"; {len(s.false_alarms)} false alarm(s)" if s.false_alarms else ""),
              file=sys.stderr)
    print("| edge | tip events | misses | median lead (s) [min, max] |")
    print("|---|---|---|---|")
    for edge in sorted(per_edge):
        leads = [x for x in per_edge[edge] if x is not None]
        misses = sum(1 for x in per_edge[edge] if x is None)
        med = (f"{statistics.median(leads):.2f} [{min(leads):.2f}, {max(leads):.2f}]"
               if leads else "-")
        print(f"| {edge} | {len(per_edge[edge])} | {misses} | {med} |")
    print(f"\n{false_alarms} false alarm(s) in {hours * 60:.1f} min of runs "
          f"({stable_hours * 60:.1f} min stable): "
          f"{false_alarms / stable_hours if stable_hours else 0.0:.0f} per stable hour")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
