"""urdf/loglo_loader.urdf: structure, joint names, signs, inertials and limits vs the machine file.

The forward kinematics here is an independent reading of the URDF (xml.etree + numpy), checked
against the paper's planar formulas (frame 3 at the boom pivot d3 above the ground, boom a4,
stick a5, Table II centres of mass in the distal DH frames 4 and 5).
"""

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from loglo_ros import paths
from loglo_ros.nodes.common import topics

URDF = paths.data_path("urdf", "loglo_loader.urdf")


@pytest.fixture(scope="module")
def robot():
    return ET.parse(URDF).getroot()



def _floats(text, n=3):
    vals = [float(v) for v in (text or " ".join(["0"] * n)).split()]
    assert len(vals) == n
    return np.array(vals)


def _rot(axis, angle):
    """Rodrigues: rotation by ``angle`` about the unit ``axis``."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)


def _rpy(r, p, y):
    return _rot((0, 0, 1), y) @ _rot((0, 1, 0), p) @ _rot((1, 0, 0), r)


def _tf(R=None, xyz=(0.0, 0.0, 0.0)):
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = xyz
    return T


def _origin(elem):
    o = elem.find("origin")
    if o is None:
        return _tf()
    return _tf(_rpy(*_floats(o.get("rpy"))), _floats(o.get("xyz")))


def _joints(robot):
    out = {}
    for j in robot.findall("joint"):
        axis = j.find("axis")
        out[j.get("name")] = {
            "type": j.get("type"),
            "parent": j.find("parent").get("link"),
            "child": j.find("child").get("link"),
            "T": _origin(j),
            "axis": _floats(axis.get("xyz")) if axis is not None else np.array([1.0, 0, 0]),
            "limit": j.find("limit"),
        }
    return out


def fk(robot, q):
    """Pose (4x4) of every link in the root frame for joint positions ``q`` (name -> rad)."""
    joints = _joints(robot)
    children = {j["child"] for j in joints.values()}
    links = [lk.get("name") for lk in robot.findall("link")]
    (root,) = [lk for lk in links if lk not in children]
    poses = {root: np.eye(4)}
    pending = dict(joints)
    while pending:
        for name, j in list(pending.items()):
            if j["parent"] in poses:
                T = poses[j["parent"]] @ j["T"]
                if j["type"] in ("revolute", "continuous"):
                    T = T @ _tf(_rot(j["axis"], q.get(name, 0.0)))
                poses[j["child"]] = T
                del pending[name]
    return poses


def planar_tip(machine, q4, q5):
    """Stick tip (x, z) in base_footprint (ground below the pivot), the paper's planar chain."""
    d3, a4, a5 = machine.d3, machine.a4, machine.a5
    return np.array([a4 * math.cos(q4) + a5 * math.cos(q4 + q5),
                     d3 + a4 * math.sin(q4) + a5 * math.sin(q4 + q5)])


def _xz(T, point=(0.0, 0.0, 0.0)):
    p = T @ np.array([*point, 1.0])
    return np.array([p[0], p[2]]), p[1]


def test_urdf_is_a_tree_rooted_at_base_footprint(robot):
    joints = _joints(robot)
    links = [lk.get("name") for lk in robot.findall("link")]
    assert sorted(links) == sorted(["base_footprint", "base_link", "boom_link", "stick_link",
                                    "grapple_link"])
    children = [j["child"] for j in joints.values()]
    assert len(children) == len(set(children)), "a link has two parents"
    assert set(links) - set(children) == {"base_footprint"}
    for j in joints.values():
        assert j["parent"] in links and j["child"] in links
    assert {n: (j["parent"], j["child"]) for n, j in joints.items()} == {
        "base_tilt": ("base_footprint", "base_link"),
        "boom": ("base_link", "boom_link"),
        "stick": ("boom_link", "stick_link"),
        "grapple": ("stick_link", "grapple_link"),
    }


def test_non_fixed_joint_names_equal_the_joint_states_names(robot):
    moving = {j.get("name") for j in robot.findall("joint") if j.get("type") != "fixed"}
    assert moving == set(topics.JOINT_NAMES) == {"base_tilt", "boom", "stick"}


def test_frame_names_match_the_topic_module(robot):
    links = {lk.get("name") for lk in robot.findall("link")}
    assert {topics.FOOTPRINT_FRAME, topics.BASE_FRAME, topics.BOOM_FRAME, topics.STICK_FRAME,
            topics.GRAPPLE_FRAME} == links


def test_chain_lengths_equal_the_machine_geometry(robot, machine):
    joints = _joints(robot)
    assert joints["boom"]["T"][:3, 3] == pytest.approx([0.0, 0.0, machine.d3])
    assert joints["stick"]["T"][:3, 3] == pytest.approx([machine.a4, 0.0, 0.0])
    assert joints["grapple"]["T"][:3, 3] == pytest.approx([machine.a5, 0.0, 0.0])
    assert joints["base_tilt"]["T"][:3, 3] == pytest.approx([0.0, 0.0, 0.0])


def test_stick_tip_equals_the_planar_formula_over_random_poses(robot, machine):
    rng = np.random.default_rng(20240415)
    (lo4, hi4), (lo5, hi5) = machine.limits.boom_angle, machine.limits.stick_angle
    for q4, q5 in zip(rng.uniform(lo4, hi4, 50), rng.uniform(lo5, hi5, 50), strict=True):
        tip, y = _xz(fk(robot, {"boom": q4, "stick": q5})["grapple_link"])
        assert tip == pytest.approx(planar_tip(machine, q4, q5), abs=1e-9)
        assert y == pytest.approx(0.0, abs=1e-12)


def test_positive_boom_raises_and_positive_stick_moves_out(robot):
    # boom horizontal, stick straight: the tip at full reach 7 m, 1.5 m up
    tip0, _ = _xz(fk(robot, {})["grapple_link"])
    assert tip0 == pytest.approx([7.0, 1.5])
    up, _ = _xz(fk(robot, {"boom": 0.1})["grapple_link"])
    assert up[1] > tip0[1]
    # stick folded in at -130 deg, a positive step moves the tip away from the base
    folded, _ = _xz(fk(robot, {"boom": 0.87, "stick": -2.27})["grapple_link"])
    out, _ = _xz(fk(robot, {"boom": 0.87, "stick": -2.17})["grapple_link"])
    assert out[0] > folded[0]


def test_positive_base_tilt_tips_the_base_nose_down(robot):
    poses = fk(robot, {"base_tilt": 0.1})
    pivot, _ = _xz(poses["boom_link"])
    # the boom pivot (1.5 m up) moves forward and down when turning about the footprint
    assert pivot[0] > 0.0 and pivot[1] < 1.5


def test_centres_of_mass_equal_table_ii_in_frames_3_4_5(robot, machine):
    """Each inertial origin, mapped to the ground frame, equals the paper's placement."""
    rng = np.random.default_rng(7)
    links = {lk.get("name"): lk for lk in robot.findall("link")}
    for q4, q5 in rng.uniform(-1.5, 1.0, (10, 2)):
        poses = fk(robot, {"boom": q4, "stick": q5})

        def com(link, poses=poses):
            o = links[link].find("inertial/origin")
            return _xz(poses[link], _floats(o.get("xyz")))[0]

        def rot2(a):
            return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])

        pivot = np.array([0.0, machine.d3])          # frame 3 origin in the ground frame
        frame4 = pivot + rot2(q4) @ [machine.a4, 0.0]  # distal end of the boom
        frame5 = frame4 + rot2(q4 + q5) @ [machine.a5, 0.0]
        assert com("base_link") == pytest.approx(pivot + machine.base.cg, abs=1e-9)
        assert com("boom_link") == pytest.approx(frame4 + rot2(q4) @ machine.boom.cg, abs=1e-9)
        assert com("stick_link") == pytest.approx(
            frame5 + rot2(q4 + q5) @ machine.stick.cg, abs=1e-9)


@pytest.mark.parametrize(("link", "part"), [
    ("base_link", "base"), ("boom_link", "boom"), ("stick_link", "stick")])
def test_inertials_equal_the_machine_file(robot, machine, link, part):
    data = getattr(machine, part)
    (elem,) = [lk for lk in robot.findall("link") if lk.get("name") == link]
    inertial = elem.find("inertial")
    assert inertial is not None, f"{link} has no inertial"
    assert float(inertial.find("mass").get("value")) == pytest.approx(data.mass)
    i = {k: float(v) for k, v in inertial.find("inertia").attrib.items()}
    # the planar model's inertia is about the axis normal to the arm plane: ROS y
    assert i["iyy"] == pytest.approx(data.inertia)
    assert i["ixy"] == i["ixz"] == i["iyz"] == 0.0
    ixx, iyy, izz = i["ixx"], i["iyy"], i["izz"]
    assert min(ixx, iyy, izz) > 0.0
    assert ixx + iyy >= izz and iyy + izz >= ixx and izz + ixx >= iyy  # physical tensor


def test_links_without_mass_in_the_paper_have_no_inertial(robot):
    for lk in robot.findall("link"):
        if lk.get("name") in ("base_footprint", "grapple_link"):
            assert lk.find("inertial") is None


def test_joint_limits_equal_the_machine_file(robot, machine):
    joints = _joints(robot)
    for name, (lo, hi) in (("boom", machine.limits.boom_angle),
                           ("stick", machine.limits.stick_angle)):
        lim = joints[name]["limit"]
        assert float(lim.get("lower")) == pytest.approx(lo)
        assert float(lim.get("upper")) == pytest.approx(hi)
        assert float(lim.get("effort")) > 0.0 and float(lim.get("velocity")) > 0.0
    tilt = joints["base_tilt"]["limit"]
    assert float(tilt.get("effort")) == 0.0  # passive


@pytest.mark.parametrize("edge", ["front", "rear"])
@pytest.mark.parametrize("slope_deg", [0.0, -20.0, 12.0])
def test_footprint_pose_turns_the_urdf_about_the_supporting_edge(robot, machine, edge,
                                                                  slope_deg):
    """world -> base_footprint (topics.footprint_pose) + URDF = rotation about the edge."""
    slope = math.radians(slope_deg)
    x_e = getattr(machine.edges, edge)[0]
    tilt = 0.2 if edge == "front" else -0.15
    q4, q5 = 0.3, -1.2
    (x, y, z), (qx, qy, qz, qw) = topics.footprint_pose(tilt, x_e, slope)
    assert (qx, qz) == (0.0, 0.0) and y == 0.0
    assert qx * qx + qy * qy + qz * qz + qw * qw == pytest.approx(1.0)
    world_fp = _tf(_rot((0, 1, 0), 2.0 * math.atan2(qy, qw)), (x, y, z))
    poses = fk(robot, {"base_tilt": tilt, "boom": q4, "stick": q5})

    def ground_to_world(p):
        """The ground frame (x along the ground line, z normal) in the level world frame."""
        c, s = math.cos(slope), math.sin(slope)
        return np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])

    def tipped(p):
        """Point p of the resting machine turned clockwise by ``tilt`` about the edge."""
        c, s = math.cos(tilt), math.sin(tilt)
        d = np.asarray(p) - [x_e, 0.0]
        return np.array([x_e + c * d[0] + s * d[1], -s * d[0] + c * d[1]])

    tip = _xz(world_fp @ poses["grapple_link"])[0]
    assert tip == pytest.approx(ground_to_world(tipped(planar_tip(machine, q4, q5))), abs=1e-9)
    # the supporting edge stays where it was on the ground
    edge_w = _xz(world_fp @ poses["base_link"], (x_e, 0.0, 0.0))[0]
    assert edge_w == pytest.approx(ground_to_world([x_e, 0.0]), abs=1e-12)
    # and the other edge has lifted off the ground line (normal distance > 0)
    other = machine.edges.rear if edge == "front" else machine.edges.front
    lifted = _xz(world_fp @ poses["base_link"], (other[0], 0.0, 0.0))[0]
    normal = np.array([-math.sin(slope), math.cos(slope)])
    assert float(normal @ lifted) > 0.1


def test_footprint_pose_at_rest_is_the_slope_and_origin_only():
    (x, y, z), q = topics.footprint_pose(0.0, 1.0, math.radians(10.0), origin=(1.0, 2.0, 3.0))
    assert (x, y, z) == pytest.approx((1.0, 2.0, 3.0))
    # facing uphill: the nose is up, i.e. a rotation of -slope about +y
    assert 2.0 * math.atan2(q[1], q[3]) == pytest.approx(-math.radians(10.0))
