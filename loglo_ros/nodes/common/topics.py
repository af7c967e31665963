"""Topic names, message types, QoS profiles and frame ids of loglo_ros, in one place.

Every node takes its topic names and QoS from here so that publisher and subscriber always
agree. Names are relative (they resolve inside the node's namespace, so two machines run side
by side in two namespaces) except ``/tf``, ``/tf_static``, ``/clock`` and ``/diagnostics``,
which are global by ROS convention.

QoS follows the house style (STYLE.md):

- ``COMMAND``: reliable, volatile, keep last 10. Commands and events (valve commands,
  payload changes, reset), ``/diagnostics`` and RViz markers.
- ``SENSOR``: the sensor-data profile (best effort, keep last 5). High-rate streams (joint
  states, IMU, pressures, margins at the publish rate). A best-effort reader matches both
  best-effort and reliable writers, so ``robot_state_publisher`` (which subscribes
  ``joint_states`` with ``SensorDataQoS``) and RViz always match.
- ``LATCHED``: reliable, transient local, keep last 1. Latched state that a late joiner must
  see at once: ``tipover/warning``, ``tipover/state``, ``model/phase``.
- ``TF``: reliable, volatile, keep last 100 (tf2_ros ``DynamicBroadcasterQoS``).
- ``CLOCK``: reliable, volatile, keep last 1. rclpy/rclcpp subscribe ``/clock`` best effort
  depth 1 (``ClockQoS``); a reliable writer matches those readers and reliable ones too.

Frames and /tf (RViz): the URDF (``urdf/loglo_loader.urdf``) is the tree
``base_footprint -> base_link -> boom_link -> stick_link -> grapple_link`` with the joints
``base_tilt`` (revolute about +y at the ground point below the boom pivot), ``boom``,
``stick`` (revolute about -y) and ``grapple`` (fixed). ``robot_state_publisher`` turns
``joint_states`` into those transforms. The simulator broadcasts only
``world -> base_footprint`` (NOT ``world -> base_link``, which would give ``base_link`` two
parents): the pose from :func:`footprint_pose`, which carries the slope and shifts the
footprint so that the URDF's tilt about the footprint origin becomes a rotation about the
edge the base actually stands on. With ``frame_prefix`` set, every frame but ``world`` is
prefixed (robot_state_publisher's convention).

The profiles are built by :func:`qos` from the seam module (``loglo_ros.ros``), never imported
from rclpy here, so the same code runs on rclpy and on the embedded runtime.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass
from enum import Enum
from typing import Any


class QosKind(Enum):
    """Which of the package's QoS profiles a topic uses."""

    COMMAND = "command"
    SENSOR = "sensor"
    LATCHED = "latched"
    TF = "tf"
    CLOCK = "clock"


@dataclass(frozen=True)
class Topic:
    """One topic: its name, ``pkg/msg/Type``, QoS kind, who writes and reads it, and what it is."""

    name: str
    type: str
    qos: QosKind
    publishers: tuple[str, ...]
    subscribers: tuple[str, ...]
    description: str


# --- names --------------------------------------------------------------------------------
JOINT_STATES = "joint_states"
BASE_TILT = "base_tilt"
IMU = "imu/data"
PRESSURES = "hydraulics/pressures"
PHASE = "model/phase"
TF = "/tf"
CLOCK = "/clock"
BOOM_COMMAND = "boom/valve_command"
STICK_COMMAND = "stick/valve_command"
SWING_COMMAND = "swing/valve_command"
PAYLOAD_MASS = "payload_mass"
SIM_RESET = "sim/reset"
FRONT_MARGIN = "tipover/front_margin"
REAR_MARGIN = "tipover/rear_margin"
LEFT_MARGIN = "tipover/left_margin"
RIGHT_MARGIN = "tipover/right_margin"
ENERGY_STABILITY_FRONT = "tipover/energy_stability_front"
ENERGY_STABILITY_REAR = "tipover/energy_stability_rear"
FORCE_ANGLE_FRONT = "tipover/force_angle_front"
FORCE_ANGLE_REAR = "tipover/force_angle_rear"
WARNING = "tipover/warning"
STATE = "tipover/state"
MARKERS = "tipover/markers"
PREDICTED_TIME_TO_TIP = "tipover/predicted/time_to_tip"
PREDICTED_EDGE = "tipover/predicted/edge"
PREDICTED_PEAK_TILT = "tipover/predicted/peak_tilt"
LOAD_UTILISATION = "tipover/load_utilisation"
ESTIMATED_PAYLOAD = "tipover/estimated_payload"
DIAGNOSTICS = "/diagnostics"
OPERATOR_BOOM_COMMAND = "operator/boom/valve_command"
OPERATOR_STICK_COMMAND = "operator/stick/valve_command"
GUARD_SPEED_SCALING = "guard/speed_scaling"
GUARD_STATE = "guard/state"
GUARD_ADVISED_BOOM = "guard/advised/boom/valve_command"
GUARD_ADVISED_STICK = "guard/advised/stick/valve_command"
JOY = "joy"

# --- joint names (the URDF's non-fixed joints; JointState.name in this order) -------------
JOINT_NAMES: tuple[str, ...] = ("base_tilt", "boom", "stick")

# --- hydraulics/pressures layout -----------------------------------------------------------
#: Element order of ``hydraulics/pressures`` (std_msgs/Float64MultiArray, Pa, gauge: the
#: model's chamber pressures relative to atmosphere, as :mod:`loglo_ros.model.hydraulics`).
PRESSURE_LABELS: tuple[str, ...] = ("boom_p_in", "boom_p_out", "stick_p_in", "stick_p_out")
#: ``layout.dim[0].label`` of that message: the element names joined by commas, so that a
#: recorded bag describes itself (size 4, stride 4, data_offset 0).
PRESSURE_DIM_LABEL = ",".join(PRESSURE_LABELS)

# --- frames ---------------------------------------------------------------------------------
WORLD_FRAME = "world"
FOOTPRINT_FRAME = "base_footprint"
BASE_FRAME = "base_link"
BOOM_FRAME = "boom_link"
STICK_FRAME = "stick_link"
GRAPPLE_FRAME = "grapple_link"

SIM = "sim_node"
MONITOR = "monitor_node"
TELEOP = "teleop_node"
PLAYER = "scenario_player"
RSP = "robot_state_publisher"
RVIZ = "rviz2"
GUARD = "guard_node"
JOY_NODE = "joy_node"
FOXGLOVE = "foxglove_node"

TOPICS: tuple[Topic, ...] = (
    Topic(JOINT_STATES, "sensor_msgs/msg/JointState", QosKind.SENSOR, (SIM,),
          (MONITOR, PLAYER, RSP, GUARD),
          "positions (rad), velocities (rad/s) and efforts (N m) of base_tilt, boom, stick"),
    Topic(BASE_TILT, "std_msgs/msg/Float64", QosKind.SENSOR, (SIM,), (MONITOR, TELEOP),
          "base rotation relative to the ground (rad), > 0 tipping forward over the front edge"),
    Topic(IMU, "sensor_msgs/msg/Imu", QosKind.SENSOR, (SIM,), (MONITOR,),
          "base_link orientation, angular velocity (rad/s), specific force (m/s^2)"),
    Topic(PRESSURES, "std_msgs/msg/Float64MultiArray", QosKind.SENSOR, (SIM,), (MONITOR, GUARD),
          "chamber pressures (Pa, gauge): " + PRESSURE_DIM_LABEL),
    Topic(PHASE, "std_msgs/msg/String", QosKind.LATCHED, (SIM,), (),
          "the simulator's true phase: stable, tip_rear, tip_front, both_lift, overturned"),
    Topic(TF, "tf2_msgs/msg/TFMessage", QosKind.TF, (SIM, RSP), (RVIZ,),
          "world -> base_footprint from the simulator, the arm from robot_state_publisher"),
    Topic(CLOCK, "rosgraph_msgs/msg/Clock", QosKind.CLOCK, (SIM,), (MONITOR, PLAYER, RSP),
          "simulation time"),
    Topic(BOOM_COMMAND, "std_msgs/msg/Float64", QosKind.COMMAND,
          (TELEOP, PLAYER, GUARD, FOXGLOVE),
          (SIM, MONITOR), "boom spool command in [-1, 1], > 0 raises the boom"),
    Topic(STICK_COMMAND, "std_msgs/msg/Float64", QosKind.COMMAND,
          (TELEOP, PLAYER, GUARD, FOXGLOVE),
          (SIM, MONITOR), "stick spool command in [-1, 1], > 0 moves the stick out"),
    Topic(SWING_COMMAND, "std_msgs/msg/Float64", QosKind.COMMAND, (TELEOP, PLAYER), (),
          "swing spool command in [-1, 1], > 0 swings the boom to the left (counter-clockwise "
          "seen from above); for the 3D model"),
    Topic(PAYLOAD_MASS, "std_msgs/msg/Float64", QosKind.COMMAND, (TELEOP, PLAYER),
          (SIM, MONITOR, GUARD), "payload at the stick tip (kg); 0 drops it"),
    Topic(SIM_RESET, "std_msgs/msg/Empty", QosKind.COMMAND, (TELEOP,), (SIM,),
          "reset the simulator to its initial state"),
    Topic(FRONT_MARGIN, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (GUARD, PLAYER, TELEOP),
          "M_f (N m) of each joint state, unfiltered; > 0 while stable about the front edge"),
    Topic(REAR_MARGIN, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (PLAYER, TELEOP),
          "-M_r (N m) of each joint state, unfiltered; > 0 while stable about the rear edge"),
    Topic(LEFT_MARGIN, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "moment (N m) about the track footprint's left edge of each joint state, "
          "unfiltered; > 0 while stable about it (at swing 0 without a swing joint)"),
    Topic(RIGHT_MARGIN, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "moment (N m) about the track footprint's right edge of each joint state, "
          "unfiltered; > 0 while stable about it (at swing 0 without a swing joint)"),
    Topic(ENERGY_STABILITY_FRONT, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "energy stability level of the front edge (J)"),
    Topic(ENERGY_STABILITY_REAR, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "energy stability level of the rear edge (J)"),
    Topic(FORCE_ANGLE_FRONT, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "Force-Angle measure of the front edge (N m rad), < 0 tipping"),
    Topic(FORCE_ANGLE_REAR, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "Force-Angle measure of the rear edge (N m rad), < 0 tipping"),
    Topic(WARNING, "std_msgs/msg/Bool", QosKind.LATCHED, (MONITOR,), (),
          "true while a margin is below its warning level, from a tip's start until the base "
          "is back at rest, and while inputs are stale"),
    Topic(STATE, "std_msgs/msg/String", QosKind.LATCHED, (MONITOR,), (GUARD, TELEOP),
          "stable, caution, warning, tipping_front, tipping_rear, overturned or stale "
          "(latched per tip event)"),
    Topic(PREDICTED_TIME_TO_TIP, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (TELEOP,),
          "look-ahead: time (s) to the next tip onset with the valve commands held, +inf "
          "when none within the horizon"),
    Topic(PREDICTED_EDGE, "std_msgs/msg/String", QosKind.SENSOR, (MONITOR,), (),
          "look-ahead: the edge of that tip: front, rear or none"),
    Topic(PREDICTED_PEAK_TILT, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "look-ahead: the largest base tilt (rad, > 0 forward) within the horizon"),
    Topic(LOAD_UTILISATION, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (GUARD,),
          "payload / ISO 10567 rated load at the present load point (machine file's chart); "
          ">= utilisation_caution raises caution, >= utilisation_warning warning"),
    Topic(ESTIMATED_PAYLOAD, "std_msgs/msg/Float64", QosKind.SENSOR, (MONITOR,), (),
          "payload (kg) weighed from the boom pressures and the pose, while the estimate is "
          "valid"),
    Topic(MARKERS, "visualization_msgs/msg/MarkerArray", QosKind.COMMAND, (MONITOR,), (RVIZ,),
          "centre of gravity, net force, support edges for RViz"),
    Topic(DIAGNOSTICS, "diagnostic_msgs/msg/DiagnosticArray", QosKind.COMMAND,
          (SIM, MONITOR, GUARD), (TELEOP,), "health: input rates, staleness, rejected inputs, "
          "margins, guard interventions; every status names its node (value `node`)"),
    Topic(OPERATOR_BOOM_COMMAND, "std_msgs/msg/Float64", QosKind.COMMAND,
          (TELEOP, PLAYER, FOXGLOVE),
          (GUARD,), "the operator's boom command in [-1, 1] when guard_node is in the loop "
          "(teleop and player remapped onto it)"),
    Topic(OPERATOR_STICK_COMMAND, "std_msgs/msg/Float64", QosKind.COMMAND,
          (TELEOP, PLAYER, FOXGLOVE),
          (GUARD,), "the operator's stick command in [-1, 1] when guard_node is in the loop"),
    Topic(GUARD_SPEED_SCALING, "std_msgs/msg/Float64", QosKind.COMMAND, (GUARD,), (TELEOP,),
          "factor 0..1 the guard applies to the motions that lower the margin (1: free)"),
    Topic(GUARD_STATE, "std_msgs/msg/String", QosKind.LATCHED, (GUARD,), (TELEOP,),
          "pass, limit, recover, fail_closed or override"),
    Topic(GUARD_ADVISED_BOOM, "std_msgs/msg/Float64", QosKind.COMMAND, (GUARD,), (),
          "the boom command the guard would send (advisory mode sends the operator's)"),
    Topic(GUARD_ADVISED_STICK, "std_msgs/msg/Float64", QosKind.COMMAND, (GUARD,), (),
          "the stick command the guard would send"),
    Topic(JOY, "sensor_msgs/msg/Joy", QosKind.SENSOR, (JOY_NODE,), (TELEOP,),
          "joystick axes and buttons (teleop_node mode:=joy; the deadman button enables)"),
)

#: Depth of each profile (keep last).
DEPTH: Mapping[QosKind, int] = {
    QosKind.COMMAND: 10,
    QosKind.SENSOR: 5,
    QosKind.LATCHED: 1,
    QosKind.TF: 100,
    QosKind.CLOCK: 1,
}


def topic(name: str) -> Topic:
    """Return the :class:`Topic` called ``name``; a ``KeyError`` names unknown topics."""
    for t in TOPICS:
        if t.name == name:
            return t
    raise KeyError(f"unknown loglo_ros topic {name!r} (known: {', '.join(t.name for t in TOPICS)})")


def qos(ros: Any, kind: QosKind | str) -> Any:
    """Build the QoS profile ``kind`` with the seam module ``ros`` (``loglo_ros.ros``).

    ``ros`` needs ``QoSProfile``, ``ReliabilityPolicy``, ``DurabilityPolicy``,
    ``HistoryPolicy`` and ``qos_profile_sensor_data``, which both rclpy and the embedded
    runtime provide; passing the module keeps this file free of any runtime import.
    """
    kind = QosKind(kind)
    if kind is QosKind.SENSOR:
        return ros.qos_profile_sensor_data
    reliable = ros.ReliabilityPolicy.RELIABLE
    durability = (ros.DurabilityPolicy.TRANSIENT_LOCAL if kind is QosKind.LATCHED
                  else ros.DurabilityPolicy.VOLATILE)
    return ros.QoSProfile(depth=DEPTH[kind], reliability=reliable, durability=durability,
                          history=ros.HistoryPolicy.KEEP_LAST)


def qos_for(ros: Any, name: str) -> Any:
    """The QoS profile of the topic ``name`` (see :data:`TOPICS`)."""
    return qos(ros, topic(name).qos)


def prefixed(prefix: str, frame: str) -> str:
    """``frame`` with ``robot_state_publisher``'s ``frame_prefix`` convention (plain concat)."""
    return f"{prefix}{frame}"


def footprint_pose(base_tilt: float, pivot_x: float, slope: float = 0.0, *,
                   origin: tuple[float, float, float] = (0.0, 0.0, 0.0),
                   ) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
    """Pose of ``base_footprint`` in ``world`` that makes the URDF tilt turn about an edge.

    The URDF joint ``base_tilt`` rotates ``base_link`` about the ``base_footprint`` origin
    (on the ground below the boom pivot, axis +y, so a positive angle tips the nose down).
    The real base turns about the edge it stands on, at ``pivot_x`` metres ahead of that
    origin on the ground (front edge +1.0, rear edge -4.0 for the Cat 215B, reading B).
    The simulator therefore broadcasts ``world -> base_footprint`` as this pose: a rotation
    of ``-slope`` about +y (the ground line, front edge higher when ``slope > 0``) and a
    shift ``R_ground (p - R_tilt p)`` with ``p = (pivot_x, 0, 0)``, so that
    ``world -> base_link`` equals a rotation by ``base_tilt`` about the edge. At rest
    (``base_tilt == 0``) the shift is zero and ``pivot_x`` does not matter. ``origin`` (m)
    places the resting footprint in the world (e.g. two machines side by side).

    Returns ``((x, y, z), (qx, qy, qz, qw))`` in metres and a unit quaternion.
    """
    c, s = math.cos(base_tilt), math.sin(base_tilt)
    # p - Ry(tilt) p for p = (px, 0, 0): Ry(a) (px, 0, 0) = (px cos a, 0, -px sin a)
    dx, dz = pivot_x * (1.0 - c), pivot_x * s
    cg, sg = math.cos(-slope), math.sin(-slope)
    # Ry(b) (dx, 0, dz) = (dx cos b + dz sin b, 0, -dx sin b + dz cos b)
    x = dx * cg + dz * sg
    z = -dx * sg + dz * cg
    half = -slope / 2.0
    ox, oy, oz = origin
    return (ox + x, oy, oz + z), (0.0, math.sin(half), 0.0, math.cos(half))
