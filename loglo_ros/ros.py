"""The seam between the nodes and ROS 2: real rclpy when it imports, else the embedded runtime.

Nodes import only from here::

    from loglo_ros import ros
    from loglo_ros.ros import sensor_msgs
    ros.init(args=args); node = ros.Node("monitor"); ros.spin(node)

``LOGLO_ROS_RUNTIME=rclpy`` forces rclpy (ImportError naming what is missing when it is
absent), ``LOGLO_ROS_RUNTIME=embedded`` forces the embedded runtime over Cyclone DDS
(:mod:`loglo_ros.runtime`); unset picks rclpy when rclpy and every message package below
import. The choice is written once to stderr at import and kept in :data:`RUNTIME`.
"""

from __future__ import annotations

import importlib
import os
import sys
from types import ModuleType
from typing import Any

MESSAGE_PACKAGES = ("std_msgs", "sensor_msgs", "geometry_msgs", "diagnostic_msgs", "tf2_msgs",
                    "visualization_msgs", "builtin_interfaces", "rosgraph_msgs",
                    "rcl_interfaces")

_ENV = "LOGLO_ROS_RUNTIME"


def _import_rclpy() -> dict[str, Any]:
    """The seam's names from rclpy and the real message packages (ImportError if absent)."""
    rclpy = importlib.import_module("rclpy")
    node = importlib.import_module("rclpy.node")
    qos = importlib.import_module("rclpy.qos")
    parameter = importlib.import_module("rclpy.parameter")
    executors = importlib.import_module("rclpy.executors")
    exceptions = importlib.import_module("rclpy.exceptions")
    time_mod = importlib.import_module("rclpy.time")
    duration = importlib.import_module("rclpy.duration")
    clock = importlib.import_module("rclpy.clock")
    utilities = importlib.import_module("rclpy.utilities")
    logging = importlib.import_module("rclpy.logging")
    names: dict[str, Any] = {}
    for pkg in MESSAGE_PACKAGES:
        importlib.import_module(f"{pkg}.msg")
        names[pkg] = importlib.import_module(pkg)
    rcl_msg = names["rcl_interfaces"].msg
    names.update(
        init=rclpy.init, shutdown=rclpy.shutdown, try_shutdown=rclpy.try_shutdown,
        ok=rclpy.ok, spin=rclpy.spin, spin_once=rclpy.spin_once,
        spin_until_future_complete=rclpy.spin_until_future_complete,
        Node=node.Node, QoSProfile=qos.QoSProfile, ReliabilityPolicy=qos.ReliabilityPolicy,
        DurabilityPolicy=qos.DurabilityPolicy, HistoryPolicy=qos.HistoryPolicy,
        qos_profile_sensor_data=qos.qos_profile_sensor_data,
        qos_profile_system_default=qos.qos_profile_system_default,
        ParameterDescriptor=rcl_msg.ParameterDescriptor, ParameterType=rcl_msg.ParameterType,
        SetParametersResult=rcl_msg.SetParametersResult,
        ExternalShutdownException=executors.ExternalShutdownException,
        SingleThreadedExecutor=executors.SingleThreadedExecutor,
        Parameter=parameter.Parameter, Time=time_mod.Time, Duration=duration.Duration,
        Clock=clock.Clock, ClockType=clock.ClockType, remove_ros_args=utilities.remove_ros_args,
        get_logger=logging.get_logger, LoggingSeverity=logging.LoggingSeverity,
        ParameterNotDeclaredException=exceptions.ParameterNotDeclaredException,
        ParameterAlreadyDeclaredException=exceptions.ParameterAlreadyDeclaredException,
        InvalidParameterTypeException=exceptions.InvalidParameterTypeException,
        InvalidParameterValueException=exceptions.InvalidParameterValueException,
        ParameterUninitializedException=exceptions.ParameterUninitializedException,
    )
    return names


def _import_embedded() -> dict[str, Any]:
    from loglo_ros import runtime as rt

    names: dict[str, Any] = {pkg: rt.package(pkg) for pkg in MESSAGE_PACKAGES}
    for name in ("init", "shutdown", "try_shutdown", "ok", "spin", "spin_once",
                 "spin_until_future_complete", "Node", "QoSProfile", "ReliabilityPolicy",
                 "DurabilityPolicy", "HistoryPolicy", "qos_profile_sensor_data",
                 "qos_profile_system_default", "ParameterDescriptor", "ParameterType",
                 "SetParametersResult", "ExternalShutdownException", "SingleThreadedExecutor",
                 "Parameter", "Time", "Duration", "Clock", "ClockType", "remove_ros_args",
                 "get_logger", "LoggingSeverity", "ParameterNotDeclaredException",
                 "ParameterAlreadyDeclaredException", "InvalidParameterTypeException",
                 "InvalidParameterValueException", "ParameterUninitializedException"):
        names[name] = getattr(rt, name)
    return names


def _choose() -> tuple[str, dict[str, Any], str]:
    wanted = os.environ.get(_ENV, "").strip().lower()
    if wanted not in ("", "rclpy", "embedded"):
        raise ImportError(f"{_ENV}={wanted!r}: expected 'rclpy' or 'embedded'")
    if wanted == "embedded":
        return "embedded", _import_embedded(), f"{_ENV}=embedded"
    try:
        names = _import_rclpy()
    except ImportError as exc:
        if wanted == "rclpy":
            raise ImportError(
                f"{_ENV}=rclpy but rclpy or a message package does not import: {exc}. "
                "Source a ROS 2 Jazzy install, or unset the variable to use the embedded "
                "runtime.") from exc
        return "embedded", _import_embedded(), f"rclpy not importable ({exc})"
    return "rclpy", names, f"{_ENV}=rclpy" if wanted else "rclpy imports"


RUNTIME: str
RUNTIME, _names, _why = _choose()
globals().update(_names)
sys.stderr.write(f"[loglo_ros.ros] runtime: {RUNTIME} ({_why})\n")

# names for static checkers; the values were bound above
init: Any
shutdown: Any
try_shutdown: Any
ok: Any
spin: Any
spin_once: Any
spin_until_future_complete: Any
Node: Any
QoSProfile: Any
ReliabilityPolicy: Any
DurabilityPolicy: Any
HistoryPolicy: Any
qos_profile_sensor_data: Any
qos_profile_system_default: Any
ParameterDescriptor: Any
ParameterType: Any
SetParametersResult: Any
ExternalShutdownException: Any
SingleThreadedExecutor: Any
Parameter: Any
Time: Any
Duration: Any
Clock: Any
ClockType: Any
remove_ros_args: Any
get_logger: Any
LoggingSeverity: Any
ParameterNotDeclaredException: Any
ParameterAlreadyDeclaredException: Any
InvalidParameterTypeException: Any
InvalidParameterValueException: Any
ParameterUninitializedException: Any
std_msgs: ModuleType
sensor_msgs: ModuleType
geometry_msgs: ModuleType
diagnostic_msgs: ModuleType
tf2_msgs: ModuleType
visualization_msgs: ModuleType
builtin_interfaces: ModuleType
rosgraph_msgs: ModuleType
rcl_interfaces: ModuleType

__all__ = ["RUNTIME", "MESSAGE_PACKAGES", *sorted(_names)]
