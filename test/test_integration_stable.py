"""A stable scenario played live never warns.

``stable_pick_and_place`` (2000 kg to mid reach and back, the base on both edges
throughout) at twice real time: from the monitor's first valid sample to the end, the
warning stays false, the state stays ``stable`` and the simulator never leaves phase 1.
"""

import math
import os
import zlib

import pytest

from loglo_ros import ros
from loglo_ros.demo import Recorder, plan, play

# Staleness is tested on its own (test_integration_monitor_node.py); here a simulator
# stalled by a busy machine for a few ticks must not count as a warning.
LENIENT = {"stale_periods": 25}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    log_dir = tmp_path_factory.mktemp("stable_logs")
    domain = 50 + (os.getpid() * 29 + zlib.crc32(b"stable")) % 50
    ros.init(args=[], domain_id=domain)
    rec = Recorder(keep_records=False)
    try:
        res = play(rec, plan("stable_pick_and_place", speed=2.0, monitor=LENIENT), domain_id=domain,
                   log_dir=log_dir, timeout=90.0)
    finally:
        rec.destroy_node()
        ros.try_shutdown()
    return rec, res


def test_a_stable_scenario_never_warns(run):
    rec, res = run
    assert res.completed
    states = rec.values("/tipover/state")
    first = next(i for i, v in enumerate(states.v) if v == "stable")
    assert set(states.v[first:]) == {"stable"}, states.v[first:]
    w = rec.values("/tipover/warning")
    after = [v for t, v in zip(w.t, w.v, strict=True)
             if math.isfinite(t) and t >= states.t[first]]
    assert after and not any(after)
    assert set(rec.values("/model/phase").v) == {"stable"}
    margins = rec.values("/tipover/front_margin").v
    assert len(margins) > 300 and min(margins) > 50e3  # above the warning level throughout
    js = rec.values("/joint_states")
    assert all(v[0][0] == 0.0 for v in js.v)  # never tilted
