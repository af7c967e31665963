"""Launch two simulated log-loaders side by side, in the namespaces m1 and m2.

Each machine is ``loglo_sim.launch.py`` included with its own namespace, TF frame prefix
(``m1/``, ``m2/``), lateral position in the world (``spacing`` metres apart) and its own
``clock`` topic (``isolate_clock``), so the two simulators, monitors and players never
cross-talk; ``/tf`` and ``/diagnostics`` are shared (the frames and the hardware ids differ).

    ros2 launch loglo_ros two_machines.launch.py
    ros2 launch loglo_ros two_machines.launch.py scenario_m2:=paper_case2_slope speed:=2.0
"""

from pathlib import Path

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration, PythonExpression

#: The machines: (namespace, scenario argument, default scenario, origin_y factor).
MACHINES: tuple[tuple[str, str, str, float], ...] = (
    ("m1", "scenario_m1", "paper_case1_horizontal", 0.0),
    ("m2", "scenario_m2", "stable_pick_and_place", 1.0),
)

ARGUMENTS: tuple[tuple[str, str, str], ...] = (
    *((arg, default, f"scenario of machine {ns} ('' = none)")
      for ns, arg, default, _ in MACHINES),
    ("speed", "1.0", "simulated seconds per wall second, both machines"),
    ("spacing", "10.0", "lateral distance between the machines in the world frame (m)"),
    ("use_rsp", "true", "start a robot_state_publisher per machine"),
)

SINGLE = Path(__file__).resolve().parent / "loglo_sim.launch.py"


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments and include one loglo_sim.launch.py per machine."""
    entities: list = [DeclareLaunchArgument(name, default_value=default, description=desc)
                      for name, default, desc in ARGUMENTS]
    for ns, scenario_arg, _, factor in MACHINES:
        entities.append(IncludeLaunchDescription(
            PythonLaunchDescriptionSource(str(SINGLE)),
            launch_arguments={
                "namespace": ns,
                "frame_prefix": f"{ns}/",
                "isolate_clock": "true",
                "scenario": LaunchConfiguration(scenario_arg),
                "speed": LaunchConfiguration("speed"),
                "origin_y": PythonExpression([repr(factor), " * ", LaunchConfiguration("spacing")]),
                "use_rsp": LaunchConfiguration("use_rsp"),
                "use_rviz": "false",
            }.items()))
    return LaunchDescription(entities)
