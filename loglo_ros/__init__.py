"""loglo_ros: live tip-over monitoring of hydraulic mobile manipulators (ROS 2 Jazzy).

The numerical core lives in :mod:`loglo_ros.model` (no ROS imports); the rclpy /
embedded-runtime seam is :mod:`loglo_ros.ros`; the nodes are in :mod:`loglo_ros.nodes`.
"""

__version__ = "0.1.0"
