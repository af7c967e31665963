"""Thin ROS 2 nodes of loglo_ros: parse inputs, call the model core, publish.

Executables (console scripts, installed into ``lib/loglo_ros`` for ``ros2 run``):
``sim_node``, ``monitor_node``, ``teleop_node``, ``scenario_player``. Topic names and QoS
are in :mod:`loglo_ros.nodes.topics`. Nodes import ROS only through :mod:`loglo_ros.ros`.
"""
