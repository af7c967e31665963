"""Launch one simulated log-loader with its tip-over monitor.

Starts ``sim_node``, ``monitor_node``, ``scenario_player`` (unless ``scenario:=''``),
``robot_state_publisher`` with ``urdf/loglo_loader.urdf`` (``use_rsp``) and RViz with
``rviz/loglo.rviz`` (``use_rviz``), and ``foxglove_node`` (``foxglove``: the Foxglove app's
live view, ws://127.0.0.1:8765). The scenario file also sets the simulator's and the
monitor's initial conditions (machine file, slope, initial pose and payload), so the nodes
and the scenario always agree.

    ros2 launch loglo_ros loglo_sim.launch.py
    ros2 launch loglo_ros loglo_sim.launch.py scenario:=paper_case2_slope speed:=4.0 use_rviz:=true
    ros2 launch loglo_ros loglo_sim.launch.py scenario:='' namespace:=m1   # teleop session

``speed`` is the simulator's real_time_factor. When it is not 1 the simulator publishes
``/clock`` and every other node follows it (``use_sim_time``); the player then plays at
speed 1 in simulated time.
"""

import math
from pathlib import Path
from typing import Any

import yaml
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from loglo_ros import paths

PACKAGE = "loglo_ros"

#: (name, default, description) of every launch argument.
ARGUMENTS: tuple[tuple[str, str, str], ...] = (
    ("scenario", "paper_case1_horizontal",
     "scenario name (scenarios/<name>.yaml) or path; '' starts no scenario_player"),
    ("speed", "1.0", "simulated seconds per wall second (sim_node real_time_factor), > 0"),
    ("namespace", "", "namespace of every node of this machine ('' = none)"),
    ("frame_prefix", "", "prefix of this machine's TF frames, e.g. 'm1/' ('' = none)"),
    ("origin_y", "0.0", "lateral position of this machine in the world frame (m)"),
    ("isolate_clock", "false",
     "remap /clock into the namespace (several simulators side by side)"),
    ("use_rsp", "true", "start robot_state_publisher with the URDF"),
    ("use_rviz", "false", "start RViz with rviz/loglo.rviz"),
    ("guard", "false", "put guard_node between the operator (scenario_player; teleop remapped "
     "onto operator/*/valve_command) and the valves"),
    ("foxglove", "false", "start foxglove_node: every topic live to the Foxglove app on "
     "ws://127.0.0.1:8765 (msg_config/foxglove_node.yaml; no ROS needed on the viewer)"),
)

_TRUE = {"true", "1", "yes", "on"}
_FALSE = {"false", "0", "no", "off"}


def parse_bool(name: str, text: str) -> bool:
    """A launch argument given as true/false (also 1/0, yes/no, on/off)."""
    t = str(text).strip().lower()
    if t in _TRUE:
        return True
    if t in _FALSE:
        return False
    raise ValueError(f"launch argument {name}: expected true or false, got {text!r}")


def parse_float(name: str, text: str, *, positive: bool = False) -> float:
    """A launch argument given as a finite number (> 0 when ``positive``)."""
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"launch argument {name}: expected a number, got {text!r}") from None
    if not math.isfinite(v) or (positive and v <= 0.0):
        rule = "a finite number > 0" if positive else "a finite number"
        raise ValueError(f"launch argument {name}: expected {rule}, got {text!r}")
    return v


def node_params(share: Path, node: str) -> dict[str, Any]:
    """The ``ros__parameters`` of ``msg_config/<node>.yaml`` (``/**`` section)."""
    path = share / "msg_config" / f"{node}.yaml"
    data = yaml.safe_load(path.read_text())
    try:
        return dict(data["/**"]["ros__parameters"])
    except (KeyError, TypeError):
        raise ValueError(f"{path}: expected the ROS 2 params layout '/**: ros__parameters:'"
                         ) from None


def scenario_overrides(scenario: str) -> tuple[str, dict[str, Any], dict[str, Any]]:
    """Resolve ``scenario`` and read the initial conditions it sets.

    Returns the scenario file path (``""`` for none), the ``sim_node`` parameters and the
    ``monitor_node`` parameters taken from it.
    """
    if not scenario:
        return "", {}, {}
    import dataclasses

    from loglo_ros.model.scenario import load_scenario
    from loglo_ros.nodes.sim.core import scenario_start

    path = paths.scenario_file(scenario)
    sc = load_scenario(path)
    machine = str(sc.machine_file)
    sim = {"machine_file": machine, **dataclasses.asdict(scenario_start(sc))}
    monitor = {k: sim[k] for k in ("machine_file", "slope", "initial_payload_mass")}
    return str(path), sim, monitor


def machine_actions(*, scenario: str, speed: float, namespace: str, frame_prefix: str,
                    origin_y: float, isolate_clock: bool, use_rsp: bool, use_rviz: bool,
                    guard: bool = False, foxglove: bool = False,
                    share: Path | None = None) -> list[Any]:
    """The nodes of one machine (launch_ros ``Node`` actions), from parsed arguments."""
    share = paths.share_dir() if share is None else share
    sim_time = speed != 1.0
    remaps = [("/clock", "clock")] if isolate_clock else []
    scenario_path, sim_over, monitor_over = scenario_overrides(scenario)
    cfg = share / "msg_config"

    sim_params = {**sim_over, "real_time_factor": speed, "frame_prefix": frame_prefix,
                  "origin": [0.0, origin_y, 0.0]}
    monitor_params = {**monitor_over, "use_sim_time": sim_time, "frame_prefix": frame_prefix}
    if namespace:  # tell the machines apart in /diagnostics
        ns = namespace.strip("/")
        for params, node in ((sim_params, "sim_node"), (monitor_params, "monitor_node")):
            params["hardware_id"] = f"{node_params(share, node)['hardware_id']}/{ns}"
    actions: list[Any] = [
        Node(package=PACKAGE, executable="sim_node", name="sim_node", namespace=namespace,
             output="screen", parameters=[str(cfg / "sim_node.yaml"), sim_params],
             remappings=remaps),
        Node(package=PACKAGE, executable="monitor_node", name="monitor_node",
             namespace=namespace, output="screen",
             parameters=[str(cfg / "monitor_node.yaml"), monitor_params], remappings=remaps),
    ]
    # With the guard, the operator's commands go to operator/*/valve_command and the guard
    # alone drives the valves (teleop_node: run it with the same remappings).
    operator = [("boom/valve_command", "operator/boom/valve_command"),
                ("stick/valve_command", "operator/stick/valve_command")] if guard else []
    if guard:
        guard_params = {"machine_file": monitor_over.get("machine_file", ""),
                        "slope": float(monitor_over.get("slope", 0.0)),
                        "initial_payload_mass": float(monitor_over.get(
                            "initial_payload_mass", 0.0)),
                        "use_sim_time": sim_time}
        actions.append(
            Node(package=PACKAGE, executable="guard_node", name="guard_node",
                 namespace=namespace, output="screen",
                 parameters=[str(cfg / "guard_node.yaml"), guard_params], remappings=remaps))
    if scenario_path:
        actions.append(
            Node(package=PACKAGE, executable="scenario_player", name="scenario_player",
                 namespace=namespace, output="screen",
                 parameters=[str(cfg / "scenario_player.yaml"),
                             {"scenario": scenario_path, "speed": 1.0,
                              "use_sim_time": sim_time}],
                 remappings=remaps + operator))
    if use_rsp:
        urdf = (share / "urdf" / "loglo_loader.urdf").read_text()
        rate = float(node_params(share, "sim_node")["publish_rate_hz"])
        actions.append(
            Node(package="robot_state_publisher", executable="robot_state_publisher",
                 name="robot_state_publisher", namespace=namespace, output="screen",
                 parameters=[{"robot_description": urdf, "frame_prefix": frame_prefix,
                              "publish_frequency": rate, "use_sim_time": sim_time}],
                 remappings=remaps))
    if foxglove:  # client valve commands (when enabled) go through the guard when it runs
        actions.append(
            Node(package=PACKAGE, executable="foxglove_node", name="foxglove_node",
                 namespace=namespace, output="screen",
                 parameters=[str(cfg / "foxglove_node.yaml"), {"via_guard": guard}],
                 remappings=remaps))
    if use_rviz:
        actions.append(
            Node(package="rviz2", executable="rviz2", name="rviz2", namespace=namespace,
                 output="screen", arguments=["-d", str(share / "rviz" / "loglo.rviz")],
                 parameters=[{"use_sim_time": sim_time}], remappings=remaps))
    return actions


def parse_arguments(values: dict[str, str]) -> dict[str, Any]:
    """Turn the launch arguments (strings) into the keywords of :func:`machine_actions`."""
    return {
        "scenario": values["scenario"].strip(),
        "speed": parse_float("speed", values["speed"], positive=True),
        "namespace": values["namespace"].strip(),
        "frame_prefix": values["frame_prefix"].strip(),
        "origin_y": parse_float("origin_y", values["origin_y"]),
        "isolate_clock": parse_bool("isolate_clock", values["isolate_clock"]),
        "use_rsp": parse_bool("use_rsp", values["use_rsp"]),
        "use_rviz": parse_bool("use_rviz", values["use_rviz"]),
        "guard": parse_bool("guard", values.get("guard", "false")),
        "foxglove": parse_bool("foxglove", values.get("foxglove", "false")),
    }


def _setup(context: Any, *args: Any, **kwargs: Any) -> list[Any]:
    values = {name: LaunchConfiguration(name).perform(context) for name, _, _ in ARGUMENTS}
    return machine_actions(**parse_arguments(values))


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments; the nodes are built once they are known (OpaqueFunction)."""
    declared = [DeclareLaunchArgument(name, default_value=default, description=desc)
                for name, default, desc in ARGUMENTS]
    return LaunchDescription([*declared, OpaqueFunction(function=_setup)])
