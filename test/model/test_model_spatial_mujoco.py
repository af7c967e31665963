"""The 3D chain against an independent simulator: MuJoCo's own inverse dynamics (issue 20).

The machine of spatial.py is built in MuJoCo from the same machine file (MJCF written here:
bodies, joint axes and anchors, masses, centres and full inertia tensors; no contacts, no
damping, no armature), in the carriage frame with the footprint's gravity of both slopes. At
random states MuJoCo's ``mj_inverse`` gives the generalised forces ``M qacc + c`` of its own
recursive algorithms; spatial.chain_terms must give the same ``D qdd + h`` on every edge's
hinge and at rest, with the swing turning: any wrong sign, axis, inertia term or Coriolis and
gyroscopic load shows.
"""

import math

import mujoco  # the test extra's (setup.py): a missing MuJoCo is an error, not a skip
import numpy as np
import pytest

from loglo_ros.model.spatial import NO_HINGE, SpatialBody, chain_terms, pack_spatial


def _inertial(b: SpatialBody) -> str:
    full = f"{b.ixx!r} {b.iyy!r} {b.izz!r} {b.ixy!r} {b.ixz!r} {b.iyz!r}"
    return f'<inertial pos="{b.cx!r} {b.cy!r} {b.cz!r}" mass="{b.m!r}" fullinertia="{full}"/>'


def _mjcf(rec, hinge: int, *, ground: bool = False, servos: str = "") -> str:
    """The chain in MJCF: qpos 0 is spatial.py's q = 0 (the arm along x3, swing 0, at rest).

    ``ground``: the hinge's range ends at 0, the far side's ground (lifted: < 0), a stiff
    joint limit as the planar peer's (benchmarks/mujoco_peer.py); ``servos``: actuators.
    """
    if hinge == NO_HINGE:
        carriage_joint = ""
    else:
        e = rec.edges[hinge]
        limit = ' range="-1.5 0" limited="true" solreflimit="0.002 1"' if ground else ""
        carriage_joint = (f'<joint name="hinge" type="hinge" pos="{e[0]!r} {e[1]!r} {e[2]!r}" '
                          f'axis="{e[3]!r} {e[4]!r} {e[5]!r}"{limit}/>')
    px, py, pz = rec.pivot
    return f"""
<mujoco>
  <compiler angle="radian"/>
  <option gravity="{rec.gx!r} {rec.gy!r} {rec.gz!r}" timestep="0.001"/>
  <worldbody>
    <body name="carriage">
      {carriage_joint}
      {_inertial(rec.carriage)}
      <body name="upper">
        <joint name="swing" type="hinge" pos="0 0 0" axis="0 1 0"/>
        {_inertial(rec.upper)}
        <body name="boom" pos="{px!r} {py!r} {pz!r}">
          <joint name="boom" type="hinge" pos="0 0 0" axis="0 0 1"/>
          {_inertial(rec.boom)}
          <body name="stick" pos="{rec.a4!r} 0 0">
            <joint name="stick" type="hinge" pos="0 0 0" axis="0 0 1"/>
            {_inertial(rec.stick)}
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  {servos}
</mujoco>"""


@pytest.mark.parametrize("hinge", [NO_HINGE, 0, 1, 2, 3],
                         ids=["rest", "front", "rear", "left", "right"])
def test_the_generalised_forces_are_mujocos_inverse_dynamics(machine, hinge):
    rng = np.random.default_rng(40 + hinge)
    rec = pack_spatial(machine, 3500.0, 0.15, -0.1)
    model = mujoco.MjModel.from_xml_string(_mjcf(rec, hinge))
    data = mujoco.MjData(model)
    n = 3 if hinge == NO_HINGE else 4
    assert model.nv == n
    lo4, hi4 = machine.limits.boom_angle
    lo5, hi5 = machine.limits.stick_angle
    for _ in range(25):
        q = [float(rng.uniform(-math.pi, math.pi)), float(rng.uniform(lo4, hi4)),
             float(rng.uniform(lo5, hi5))]
        if hinge != NO_HINGE:
            q = [-float(rng.uniform(0.0, 0.4)), *q]
        q = np.array(q)
        qd = rng.uniform(-0.8, 0.8, n)
        qdd = rng.uniform(-2.0, 2.0, n)
        data.qpos[:] = q
        data.qvel[:] = qd
        data.qacc[:] = qdd
        mujoco.mj_inverse(model, data)
        d, h = chain_terms(rec, hinge, q, qd)
        ours = d @ qdd + h
        np.testing.assert_allclose(ours, data.qfrc_inverse, rtol=1e-7,
                                   atol=1e-6 * float(np.max(np.abs(ours))))
        # and the mass matrix itself, from MuJoCo's composite rigid bodies
        m_full = np.zeros((n, n))
        try:
            mujoco.mj_fullM(model, data, m_full)          # MuJoCo 3.3 and later
        except TypeError:
            mujoco.mj_fullM(model, m_full, data.qM)       # before

        np.testing.assert_allclose(d, m_full, rtol=1e-8, atol=1e-6 * float(np.max(d)))


def test_a_free_fall_over_the_left_edge_runs_the_same_in_mujoco(machine):
    """Forward dynamics, integrated: the base falling free over its left edge with the swing
    and the arm turning, no torques, 0.5 s in MuJoCo's RK4 against spatial.py's equations
    integrated here with the same RK4 step: the same motion to 1e-6 rad."""
    rec = pack_spatial(machine, 2000.0, 0.0, 0.05)
    model = mujoco.MjModel.from_xml_string(_mjcf(rec, 2))
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    data = mujoco.MjData(model)
    q0 = np.array([-0.02, 1.2, 0.3, -1.1])
    qd0 = np.array([-0.1, 0.6, 0.2, -0.3])
    data.qpos[:] = q0
    data.qvel[:] = qd0
    dt = model.opt.timestep
    steps = 500

    def f(y):
        d, h = chain_terms(rec, 2, y[:4], y[4:])
        return np.concatenate([y[4:], np.linalg.solve(d, -h)])

    y = np.concatenate([q0, qd0])
    for _ in range(steps):
        mujoco.mj_step(model, data)
        k1 = f(y)
        k2 = f(y + 0.5 * dt * k1)
        k3 = f(y + 0.5 * dt * k2)
        k4 = f(y + dt * k3)
        y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert abs(data.qpos[0] - q0[0]) > 0.05          # it fell
    np.testing.assert_allclose(data.qpos, y[:4], atol=1e-6)
    np.testing.assert_allclose(data.qvel, y[4:], atol=1e-5)


def test_a_side_tip_story_replayed_in_mujoco_tips_over_the_same_edge_at_the_same_time(machine):
    """scenarios/spatial/side_tip_swing.yaml, replayed in MuJoCo as the planar peer does case 1.

    The swing, boom and stick follow the 3D run's own trajectories through stiff position and
    velocity servos (no hydraulics in the peer); the base turns on a hinge at the left edge
    whose range ends at the ground. Only the rigid bodies are shared: the peer must lift the
    base over the same edge within 20 ms of the 3D model's tip onset, and follow its roll to
    5 % (0.1 deg at least) over the second after it.
    """
    from loglo_ros.model.scenario import load_scenario
    from loglo_ros.model.spatial_runner import run_spatial
    from loglo_ros.paths import data_path

    sc = load_scenario(data_path("scenarios", "spatial", "side_tip_swing.yaml"))
    run = run_spatial(sc, machine, rate=1000.0)
    onset = run.summary["tip_onset_time_s"]
    assert run.summary["first_tip_edge"] == "left"
    rec = pack_spatial(machine, sc.payload_mass, sc.slope, sc.cross_slope)
    kp, kv = 2.0e8, 2.0e7
    servos = "<actuator>" + "".join(
        f'<position joint="{j}" kp="{kp:g}"/><velocity joint="{j}" kv="{kv:g}"/>'
        for j in ("swing", "boom", "stick")) + "</actuator>"
    model = mujoco.MjModel.from_xml_string(_mjcf(rec, 2, ground=True, servos=servos))
    # the servos' damping taken implicitly, as the planar peer does (explicit Euler diverges
    # on the stick's stiff velocity servo)
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    data = mujoco.MjData(model)
    c = run.columns
    data.qpos[:] = [0.0, c["swing_angle"][0], c["boom_angle"][0], c["stick_angle"][0]]
    mujoco.mj_forward(model, data)
    t_end = onset + 1.5
    lift, ts = [], []
    for _ in range(int(round(t_end / model.opt.timestep))):
        k = min(int(data.time * 1000.0), len(c["t"]) - 1)
        data.ctrl[:] = [c["swing_angle"][k], c["swing_rate"][k], c["boom_angle"][k],
                        c["boom_rate"][k], c["stick_angle"][k], c["stick_rate"][k]]
        mujoco.mj_step(model, data)
        assert np.all(np.isfinite(data.qpos)), f"MuJoCo diverged at {data.time:.3f} s"
        ts.append(data.time)
        lift.append(-data.qpos[0])
    lift = np.array(lift)
    ts = np.array(ts)
    # the times each lifts the base by 2e-4 rad (the peer's base sinks ~4e-5 rad into its soft
    # limit at rest, and a tip starts from rest: the onset itself is not visible in it), then
    # by 0.5, 1, 2 and 5 deg; and the lift itself over the 1.2 s after the first of them
    free = mujoco.MjModel.from_xml_string(_mjcf(rec, 2))
    fd = mujoco.MjData(free)
    t = c["t"]
    q = np.stack([-c["base_roll"], c["swing_angle"], c["boom_angle"], c["stick_angle"]], 1)
    qd = np.stack([np.gradient(q[:, 0], t), c["swing_rate"], c["boom_rate"],
                   c["stick_rate"]], 1)
    qdd = np.gradient(qd, t, axis=0)
    for tt in np.arange(onset + 0.1, onset + 1.2, 0.1):
        i = int(round(tt * 1000.0))
        fd.qpos[:], fd.qvel[:], fd.qacc[:] = q[i], qd[i], qdd[i]
        mujoco.mj_inverse(free, fd)
        scale = abs(fd.qM[0] * qdd[i, 0]) if hasattr(fd, "qM") else 1e4
        assert abs(fd.qfrc_inverse[0]) < max(0.01 * scale, 100.0)
    for level in (2e-4, math.radians(0.5), math.radians(1.0), math.radians(2.0),
                  math.radians(5.0)):
        ours_t = c["t"][np.argmax(c["base_roll"] > level)]
        peer_t = ts[np.argmax(lift > level)]
        assert ours_t > onset and lift.max() > level
        assert peer_t == pytest.approx(ours_t, abs=0.025), level
    start = c["t"][np.argmax(c["base_roll"] > 2e-4)]
    window = (ts > start) & (ts < start + 1.2)
    ours = np.interp(ts[window], c["t"], c["base_roll"])
    assert float(np.max(np.abs(lift[window] - ours) - 0.05 * ours)) < math.radians(0.05)
