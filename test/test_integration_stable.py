"""A stable scenario played live never warns.

``stable_pick_and_place`` (2000 kg to mid reach and back, the base on both edges
throughout) at twice real time: from the monitor's first valid sample to the end, the
warning stays false, the state stays ``stable`` and the simulator never leaves phase 1.
"""

import math


def test_a_stable_scenario_never_warns(live_runs):
    run = live_runs.get("stable_pick_and_place")
    rec = run.rec
    assert run.result.completed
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
