"""The judgement through the live nodes: a seeded subset of the corpus run by ``loglo-ros demo``.

sim_node, monitor_node and scenario_player run as separate processes over DDS; the demo
records every topic to MCAP; ``loglo-ros score`` reads the recordings (the simulator's
``model/phase`` against the monitor's ``tipover/state``) and must find no miss, no false
alarm and a median lead time of at least 1 s, as the offline scoring of the whole corpus.
"""

import json
import os
import random
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

from loglo_ros.cli import main
from loglo_ros.scoring.corpus import SHIFT_FAMILIES

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "scenarios" / "corpus"
LABELS = json.loads((CORPUS / "labels.json").read_text(encoding="utf-8"))["scenarios"]
#: The subset's seed: two tipping scenarios and one stable one, drawn from the labels.
SUBSET_SEED = 11


def subset(seed=SUBSET_SEED):
    """Two tipping (not overturning) corpus scenarios and a stable one, drawn by ``seed``."""
    rng = random.Random(seed)
    names = sorted(LABELS)
    tipping = [n for n in names if LABELS[n]["class"] in ("tip_front", "tip_rear")]
    # the short stable scenarios (the shift stretches of generator version 4 last minutes)
    stable = [n for n in names if LABELS[n]["class"] == "stable"
              and LABELS[n]["family"] not in SHIFT_FAMILIES]
    return rng.sample(tipping, 2) + rng.sample(stable, 1)


def _domain(tag):
    return 50 + (os.getpid() * 31 + zlib.crc32(tag.encode())) % 50


@pytest.fixture(scope="module")
def live(tmp_path_factory):
    out = {}
    for name in subset():
        d = tmp_path_factory.mktemp(name)
        proc = subprocess.run(
            [sys.executable, "-m", "loglo_ros", "demo", "--scenario",
             str(CORPUS / LABELS[name]["file"]), "--speed", "1", "--out", str(d),
             "--domain-id", str(_domain(name)), "--no-plots", "--plain"],
            capture_output=True, text=True, timeout=240)
        assert proc.returncode == 0, proc.stderr[-2000:]
        out[name] = d / "recording.mcap"
    return out


def test_the_subset_is_seeded_and_mixed():
    s = subset()
    assert s == subset() and len(set(s)) == 3
    assert [LABELS[n]["class"] == "stable" for n in s] == [False, False, True]


def test_live_nodes_on_the_subset_meet_the_judgement(live, capsys):
    assert main(["score", *map(str, live.values()), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    t = doc["totals"]
    tipping = sum(LABELS[n]["class"] != "stable" for n in live)
    assert t["events"] >= tipping  # every simulated tip was seen in model/phase
    assert t["misses"] == 0
    assert t["false_alarms"] == 0
    assert t["median_lead_time"] >= 1.0
    assert doc["judgement"]["pass"]
