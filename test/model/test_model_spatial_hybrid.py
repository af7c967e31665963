"""The 3D phase machine (hybrid/spatial.py, spatial_model.py, issue 20) against what it must do.

- The planar model is its special case: every shipped planar scenario at swing 0, braked, no
  cross slope gives the same events in the same order, event times within 1 ms and the peak
  tilt within 0.01 deg (the scoring corpus too, behind ``--run-soak``).
- A half turn of the swing trades the front and rear edges.
- The three side-tip stories (scenarios/spatial/) do what their files say, against runs that
  differ in the one thing that matters (a lighter load, the other way up the slope, a slow
  swing).
- Tipping toward a corner ends the run with a named event; a braked swing holds still.
"""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from loglo_ros.model.hybrid.integrators import Tolerances
from loglo_ros.model.hybrid.spatial import CORNER, spatial_simulator
from loglo_ros.model.runner import run_scenario
from loglo_ros.model.scenario import Schedule, load_scenario
from loglo_ros.model.spatial import rest_edge_moments
from loglo_ros.model.spatial_model import R_SWING, SWING
from loglo_ros.paths import data_path

SHIPPED = sorted(p.stem for p in data_path("scenarios").glob("*.yaml"))
CORPUS = sorted(data_path("scenarios", "corpus").glob("*.yaml"))
SPATIAL = data_path("scenarios", "spatial")


def _agreement(path, machine, method="RODAS"):
    sc = load_scenario(path)
    planar = run_scenario(sc, machine=machine, tolerances=Tolerances(method=method))
    sim = spatial_simulator(sc, machine)
    sim.run(sc.duration)
    tr = sim.sample(planar.columns["t"])
    kinds_p = [e.kind.value for e in planar.events]
    kinds_s = [e.kind for e in sim.events]
    assert kinds_s == kinds_p
    dt = [abs(a.t - b.t) for a, b in zip(planar.events, sim.events, strict=True)]
    assert max(dt, default=0.0) < 1e-3
    peak_p = math.degrees(float(np.max(np.abs(planar.columns["base_tilt"]))))
    peak_s = math.degrees(float(np.max(np.abs(tr.pitch))))
    assert abs(peak_p - peak_s) < 0.01
    # and the whole tilt, not only its peak, while the base turns on the front or rear edge
    assert float(np.max(np.abs(planar.columns["base_tilt"] - tr.pitch))) < math.radians(0.05)
    assert np.all(tr.y[:, SWING] == 0.0) and np.all(tr.y[:, R_SWING] == 0.0)


@pytest.mark.parametrize("name", SHIPPED)
def test_at_swing_zero_a_shipped_planar_scenario_is_reproduced(machine, name):
    _agreement(data_path("scenarios", f"{name}.yaml"), machine)


@pytest.mark.soak
@pytest.mark.parametrize("path", CORPUS, ids=[p.stem for p in CORPUS])
def test_at_swing_zero_a_corpus_scenario_is_reproduced(machine, path):
    """Against the planar model on the same integrator (scipy's LSODA, as the 3D one).

    The shift scenarios chain a hundred triggers, some on an arm settling (a rate below
    0.5 deg/s): there the planar model's own two integrators, RODAS and LSODA, differ by up
    to 26 ms (measured: corpus_2026_070, _078), and the 3D model agrees with each to that
    integrator's spread; on the same integrator it agrees within 0.1 ms.
    """
    _agreement(path, machine, "LSODA")


def test_a_half_turn_trades_the_front_edge_for_the_rear(machine):
    """Paper case 1 with the upper structure turned 180 deg: the same story over the rear.

    The footprint is symmetric about the swing axis (the machine file puts it midway between
    the edges); the carriage's centre, 0.01 m off it in the machine file, is put on it here,
    so that the turned machine is the mirror image of the other and the runs mirror each
    other to the integrator's tolerance.
    """
    sw = machine.swing
    cc = sw.carriage_cg
    machine = replace(machine, swing=replace(sw, carriage_cg=(sw.axis[0], cc[1], cc[2])))
    sc = load_scenario(data_path("scenarios", "paper_case1_horizontal.yaml"))
    ahead = spatial_simulator(sc, machine)
    ahead.run(sc.duration)
    behind = spatial_simulator(replace(sc, swing_angle=math.pi), machine)
    behind.run(sc.duration)
    tips_a = [(e.t, e.edge) for e in ahead.events if e.kind == "tip_onset"]
    tips_b = [(e.t, e.edge) for e in behind.events if e.kind == "tip_onset"]
    assert tips_a[0][1] == "front" and tips_b[0][1] == "rear"
    assert tips_b[0][0] == pytest.approx(tips_a[0][0], abs=1e-4)
    # up to the operator's "retract at 6 deg" (a trigger on the forward tilt, which the rear
    # tip never reaches) both runs have the same inputs: the pitch mirrors
    fired = next(e.t for e in ahead.events if e.kind == "trigger" and "retract" in e.detail)
    ts = np.linspace(0.0, fired, 2001)
    pa = ahead.sample(ts).pitch
    pb = behind.sample(ts).pitch
    assert math.degrees(float(np.max(pa))) > 5.9
    assert float(np.max(np.abs(pa + pb))) < math.radians(0.001)


def _tips(sim):
    return [e for e in sim.events if e.kind == "tip_onset"]


def test_story_a_load_stable_over_the_front_tips_over_the_side_when_swung(machine):
    sc = load_scenario(SPATIAL / "side_tip_swing.yaml")
    z = np.zeros(3)
    m0 = rest_edge_moments(_chain(machine, sc), 0.0, sc.boom_angle, sc.stick_angle, z, z)
    assert m0[0] > 100e3                              # over the front: stable by 100 kN m
    sim = spatial_simulator(sc, machine)
    sim.run(sc.duration)
    tips = _tips(sim)
    assert tips and {e.edge for e in tips} == {"left"}
    assert math.radians(30.0) < sim.sample(np.array([tips[0].t])).y[0, SWING] < math.pi / 2
    assert sim.events[-1].kind == "overturn" and sim.events[-1].edge == "left"
    lighter = spatial_simulator(replace(sc, payload_mass=2000.0), machine)
    lighter.run(sc.duration)
    assert _tips(lighter) == []


def _chain(machine, sc):
    from loglo_ros.model.spatial import pack_spatial

    return pack_spatial(machine, sc.payload_mass, sc.slope, sc.cross_slope)


def test_story_on_a_cross_slope_the_swing_downhill_tips_over_the_lower_track(machine):
    sc = load_scenario(SPATIAL / "cross_slope_pick.yaml")
    down = spatial_simulator(sc, machine)
    down.run(sc.duration)
    assert {e.edge for e in _tips(down)} == {"right"}
    assert not any(e.kind in ("overturn", CORNER) for e in down.events)
    end = down.sample(np.array([sc.duration]))
    assert end.edge == [-1]                           # back at rest
    uphill = replace(sc, commands={"swing": Schedule(
        tuple(sc.commands["swing"].times), tuple(-v for v in sc.commands["swing"].values),
        sc.commands["swing"].interp)})
    up = spatial_simulator(uphill, machine)
    up.run(sc.duration)
    assert _tips(up) == []
    level = spatial_simulator(replace(sc, cross_slope=0.0), machine)
    level.run(sc.duration)
    assert _tips(level) == []


def test_story_a_fast_swing_braked_hard_tips_a_load_that_never_tips_at_rest(machine):
    sc = load_scenario(SPATIAL / "side_tip_braked_swing.yaml")
    z = np.zeros(3)
    chain = _chain(machine, sc)
    static = [rest_edge_moments(chain, psi, sc.boom_angle, sc.stick_angle, z, z)
              for psi in np.linspace(-math.pi, math.pi, 361)]
    assert min(min(m[2], m[3]) for m in static) > 10e3       # no side tip at rest, anywhere
    sim = spatial_simulator(sc, machine)
    sim.run(sc.duration)
    assert _tips(sim) and {e.edge for e in _tips(sim)} == {"left"}
    end = sim.sample(np.array([sc.duration]))
    assert end.edge == [-1]                                  # it comes back to rest
    # the same swing, slowly (a quarter of the speed) over the same angle: no tip
    psi_end = end.y[0, SWING]
    slow = replace(sc, duration=25.0, commands={"swing": Schedule(
        (0.0, 1.0, 1.2, 23.0, 23.05), (0.0, 0.0, 0.34, 0.34, 0.0), "linear")})
    calm = spatial_simulator(slow, machine)
    calm.run(slow.duration)
    ys = calm.sample(np.linspace(0.0, slow.duration, 501)).y
    assert float(np.max(np.abs(ys[:, R_SWING]))) < 0.3
    assert float(np.max(ys[:, SWING])) > psi_end - 0.1      # it swung as far round
    assert _tips(calm) == []


def test_tipping_toward_a_corner_ends_the_run_with_a_named_event(machine, tmp_path):
    path = Path(tmp_path) / "corner.yaml"
    path.write_text("""
name: corner
duration: 4.0
hydraulics: true
initial: {boom_angle_deg: 0.0, stick_angle_deg: -40.0, swing_deg: 30.8, payload_mass: 6500.0}
commands:
  stick: {interp: linear, points: [[0.0, 0.0], [0.5, 0.0], [1.5, 1.0]]}
""")
    sc = load_scenario(path)
    sim = spatial_simulator(sc, machine)
    sim.run(sc.duration)
    last = sim.events[-1]
    assert last.kind == CORNER and "outside the model" in last.detail
    # nothing is integrated after it: the state holds
    ts = np.array([last.t + 0.01, sc.duration])
    held = sim.sample(ts).y
    np.testing.assert_array_equal(held[0], held[1])


def test_a_braked_swing_holds_on_a_cross_slope_and_lets_go_when_the_spool_opens(machine,
                                                                               tmp_path):
    path = Path(tmp_path) / "brake.yaml"
    path.write_text("""
name: brake
duration: 4.0
cross_slope_deg: 10.0
hydraulics: true
initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0, swing_deg: 45.0, payload_mass: 1000.0}
commands:
  swing: {interp: linear, points: [[0.0, 0.0], [2.0, 0.0], [2.2, 0.6]]}
""")
    sc = load_scenario(path)
    sim = spatial_simulator(sc, machine)
    sim.run(sc.duration)
    ts = np.linspace(0.0, 2.0, 201)
    psi = sim.sample(ts).y[:, SWING]
    np.testing.assert_array_equal(psi, np.full_like(psi, math.pi / 4))
    kinds = [e.kind for e in sim.events]
    assert "swing_released" in kinds
    assert sim.sample(np.array([sc.duration])).y[0, SWING] > math.pi / 4 + 0.05
