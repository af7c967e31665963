"""Thin ROS 2 nodes of loglo_ros: parse inputs, call the model core, publish.

One room per node, each with its thin node (``node.py``), its pure cores and its
parameter table (``params.py``): :mod:`.sim`, :mod:`.monitor`, :mod:`.guard`,
:mod:`.player`, :mod:`.teleop` and :mod:`.foxglove`. What two or more of them use is in
:mod:`.common` (topic names and QoS in :mod:`loglo_ros.nodes.common.topics`). Nodes import
ROS only through :mod:`loglo_ros.ros`.
"""

#: Executable (console script, installed into ``lib/loglo_ros`` for ``ros2 run``) -> room.
ROOMS = {"sim_node": "sim", "monitor_node": "monitor", "teleop_node": "teleop",
         "scenario_player": "player", "guard_node": "guard", "foxglove_node": "foxglove"}


def node_module(executable: str) -> str:
    """The module whose ``main`` is ``executable`` (``python -m`` runs it too)."""
    try:
        return f"loglo_ros.nodes.{ROOMS[executable]}.node"
    except KeyError:
        raise ValueError(f"no node executable {executable!r} (known: "
                         f"{', '.join(ROOMS)})") from None
