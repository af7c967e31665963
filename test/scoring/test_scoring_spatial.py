"""The monitor scored on 3D runs (scoring/spatial.py, issue 20): side tips, per edge."""

import numpy as np
import pytest

from loglo_ros.model.scenario import load_scenario
from loglo_ros.model.spatial_runner import run_spatial
from loglo_ros.paths import data_path
from loglo_ros.scoring.rules import tip_events
from loglo_ros.scoring.spatial import (
    replay_spatial,
    score_spatial,
    side_tip_corpus,
    spatial_timelines,
)

CORPUS = data_path("scenarios", "spatial", "corpus")


def test_the_side_tip_corpus_is_regenerated_byte_for_byte(tmp_path):
    shipped = sorted(CORPUS.glob("*.yaml"))
    assert len(shipped) == 32
    made = side_tip_corpus(tmp_path, seed=2026, count=32)
    assert [p.name for p in made] == [p.name for p in shipped]
    for a, b in zip(made, shipped, strict=True):
        assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("name, edge", [("spatial_000_side_swing", "left"),
                                        ("spatial_005_braked_swing", "right"),
                                        ("spatial_009_cross_slope", "right")])
def test_a_side_tip_is_an_event_over_that_edge_and_the_monitor_announces_it(machine, name,
                                                                            edge):
    sc = load_scenario(CORPUS / f"{name}.yaml")
    r = run_spatial(sc, machine)
    s = score_spatial(r, machine)
    assert [e.edge for e in s.events] == [edge]
    ev = s.events[0]
    assert ev.detected and ev.lead_time is not None and ev.lead_time > 0.3


def test_the_monitors_side_margins_are_the_3d_models_edge_moments(machine):
    """The monitor, from joint states with the swing, and the model, from its own state:
    the same four moments at rest (the monitor differentiates the rates: within 2 kN m)."""
    sc = load_scenario(CORPUS / "spatial_000_side_swing.yaml")
    r = run_spatial(sc, machine)
    outs = replay_spatial(r, machine)
    c = r.columns
    at_rest = [i for i in range(50, len(outs)) if c["mode"][i] == "rest"]
    assert len(at_rest) > 200
    for name in ("left", "right", "front"):
        mon = np.array([getattr(outs[i], f"{name}_margin") for i in at_rest])
        model = np.array([c[f"moment_{name}"][i] for i in at_rest])
        assert float(np.max(np.abs(mon - model))) < 2e3


def test_a_swing_that_does_not_tip_has_no_tip_event(machine):
    sc = load_scenario(CORPUS / "spatial_012_stable_swing.yaml")
    r = run_spatial(sc, machine)
    outs = replay_spatial(r, machine)
    tl = spatial_timelines(r, outs)
    assert tip_events(tl.phases, tl.t_end) == []
    assert float(np.max(np.abs(r.columns["swing_angle"]))) > 1.0   # it did swing
