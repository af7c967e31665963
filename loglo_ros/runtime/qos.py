"""rclpy's QoS profiles and policies, and their mapping to Cyclone DDS QoS.

The mapping is the one of rmw_cyclonedds_cpp's ``create_readwrite_qos`` (Jazzy):
history KEEP_LAST(depth) / KEEP_ALL; RELIABLE with an infinite max blocking time or
BEST_EFFORT; VOLATILE, or TRANSIENT_LOCAL plus a durability-service QoS with the same
history and unlimited resource limits (that is what Cyclone uses to keep samples for late
joiners); lifespan and deadline when given; automatic liveliness; writer auto-dispose off;
XCDR1 data representation; ``typehash=RIHS01_...;`` user data.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any

from cyclonedds.qos import Policy, Qos

_INFINITE_NS = 9223372036854775807  # DDS_INFINITY


class ReliabilityPolicy(enum.IntEnum):
    """rclpy.qos.ReliabilityPolicy (values of rmw_qos_reliability_policy_e)."""

    SYSTEM_DEFAULT = 0
    RELIABLE = 1
    BEST_EFFORT = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4


class DurabilityPolicy(enum.IntEnum):
    """rclpy.qos.DurabilityPolicy (values of rmw_qos_durability_policy_e)."""

    SYSTEM_DEFAULT = 0
    TRANSIENT_LOCAL = 1
    VOLATILE = 2
    UNKNOWN = 3
    BEST_AVAILABLE = 4


class HistoryPolicy(enum.IntEnum):
    """rclpy.qos.HistoryPolicy (values of rmw_qos_history_policy_e)."""

    SYSTEM_DEFAULT = 0
    KEEP_LAST = 1
    KEEP_ALL = 2
    UNKNOWN = 3


class LivelinessPolicy(enum.IntEnum):
    """rclpy.qos.LivelinessPolicy (values of rmw_qos_liveliness_policy_e)."""

    SYSTEM_DEFAULT = 0
    AUTOMATIC = 1
    MANUAL_BY_TOPIC = 3
    UNKNOWN = 4
    BEST_AVAILABLE = 5


# older rclpy aliases
QoSReliabilityPolicy = ReliabilityPolicy
QoSDurabilityPolicy = DurabilityPolicy
QoSHistoryPolicy = HistoryPolicy
QoSLivelinessPolicy = LivelinessPolicy


class InvalidQoSProfileException(Exception):
    """rclpy.qos.InvalidQoSProfileException: the profile cannot be realised."""


@dataclass(frozen=True)
class _Span:
    nanoseconds: int


def _ns(value: Any) -> int:
    """Nanoseconds of a Duration-like value (``nanoseconds`` attribute) or seconds (float)."""
    if value is None:
        return 0
    ns = getattr(value, "nanoseconds", None)
    if ns is not None:
        return int(ns)
    return int(round(float(value) * 1e9))


class QoSProfile:
    """rclpy.qos.QoSProfile: ``QoSProfile(depth=10, reliability=..., durability=..., ...)``.

    As in rclpy, either ``history`` or ``depth`` is required; ``depth`` alone means
    KEEP_LAST(depth); the other policies default to RELIABLE, VOLATILE, AUTOMATIC.
    """

    __slots__ = ("history", "depth", "reliability", "durability", "liveliness",
                 "deadline_ns", "lifespan_ns", "liveliness_lease_duration_ns",
                 "avoid_ros_namespace_conventions")

    def __init__(self, **kwargs: Any) -> None:
        known = {"history", "depth", "reliability", "durability", "liveliness", "deadline",
                 "lifespan", "liveliness_lease_duration", "avoid_ros_namespace_conventions"}
        unknown = set(kwargs) - known
        if unknown:
            raise TypeError(f"QoSProfile: unknown argument(s) {sorted(unknown)}")
        if "history" not in kwargs and "depth" not in kwargs:
            raise InvalidQoSProfileException("History and/or depth settings are required.")
        self.history = HistoryPolicy(kwargs.get("history", HistoryPolicy.KEEP_LAST))
        depth = int(kwargs.get("depth", 0))
        if depth < 0:
            raise InvalidQoSProfileException(f"QoSProfile: depth must be >= 0, got {depth}")
        self.depth = depth
        self.reliability = ReliabilityPolicy(
            kwargs.get("reliability", ReliabilityPolicy.RELIABLE))
        self.durability = DurabilityPolicy(kwargs.get("durability", DurabilityPolicy.VOLATILE))
        self.liveliness = LivelinessPolicy(kwargs.get("liveliness", LivelinessPolicy.AUTOMATIC))
        self.deadline_ns = _ns(kwargs.get("deadline"))
        self.lifespan_ns = _ns(kwargs.get("lifespan"))
        self.liveliness_lease_duration_ns = _ns(kwargs.get("liveliness_lease_duration"))
        self.avoid_ros_namespace_conventions = bool(
            kwargs.get("avoid_ros_namespace_conventions", False))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, QoSProfile):
            return NotImplemented
        return all(getattr(self, s) == getattr(other, s) for s in self.__slots__)

    def __repr__(self) -> str:
        return (f"QoSProfile(history={self.history.name}, depth={self.depth}, "
                f"reliability={self.reliability.name}, durability={self.durability.name})")


def as_profile(qos: QoSProfile | int) -> QoSProfile:
    """Accept a depth (int) wherever a profile is asked for, as rclpy does."""
    if isinstance(qos, QoSProfile):
        return qos
    if isinstance(qos, bool) or not isinstance(qos, int):
        raise TypeError(f"qos must be a QoSProfile or an int depth, got {type(qos).__name__}")
    return QoSProfile(depth=qos)


qos_profile_system_default = QoSProfile(history=HistoryPolicy.SYSTEM_DEFAULT,
                                        reliability=ReliabilityPolicy.SYSTEM_DEFAULT,
                                        durability=DurabilityPolicy.SYSTEM_DEFAULT)
qos_profile_sensor_data = QoSProfile(depth=5, reliability=ReliabilityPolicy.BEST_EFFORT)
qos_profile_parameters = QoSProfile(depth=1000)
qos_profile_services_default = QoSProfile(depth=10)
qos_profile_parameter_events = QoSProfile(depth=1000)
# rcl's /rosout publisher: depth 1000, reliable, transient local, 10 s lifespan
qos_profile_rosout_default = QoSProfile(depth=1000, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                        lifespan=_Span(10_000_000_000))
# rclpy TimeSource's /clock subscription
qos_profile_clock = QoSProfile(depth=1, reliability=ReliabilityPolicy.BEST_EFFORT)


def to_dds_qos(profile: QoSProfile, *, writer: bool, type_hash: str = "") -> Qos:
    """The Cyclone DDS QoS rmw_cyclonedds_cpp would create for ``profile``.

    BEST_AVAILABLE (Jazzy) is resolved as rmw_dds_common does for the side that does not
    look at the graph: a writer offers RELIABLE / TRANSIENT_LOCAL (matches every reader),
    a reader asks for BEST_EFFORT / VOLATILE (matches every writer).
    """
    policies: list[Any] = [Policy.WriterDataLifecycle(autodispose=False)]
    if profile.history is HistoryPolicy.KEEP_ALL:
        history: Any = Policy.History.KeepAll
    else:
        depth = profile.depth if profile.depth > 0 else 1
        if profile.history is HistoryPolicy.UNKNOWN:
            raise InvalidQoSProfileException("QoS history UNKNOWN cannot be used")
        history = Policy.History.KeepLast(depth)
    policies.append(history)

    rel = profile.reliability
    if rel is ReliabilityPolicy.BEST_AVAILABLE:
        rel = ReliabilityPolicy.RELIABLE if writer else ReliabilityPolicy.BEST_EFFORT
    if rel is ReliabilityPolicy.UNKNOWN:
        raise InvalidQoSProfileException("QoS reliability UNKNOWN cannot be used")
    if rel is ReliabilityPolicy.BEST_EFFORT:
        policies.append(Policy.Reliability.BestEffort)
    else:
        policies.append(Policy.Reliability.Reliable(max_blocking_time=_INFINITE_NS))

    dur = profile.durability
    if dur is DurabilityPolicy.BEST_AVAILABLE:
        dur = DurabilityPolicy.TRANSIENT_LOCAL if writer else DurabilityPolicy.VOLATILE
    if dur is DurabilityPolicy.UNKNOWN:
        raise InvalidQoSProfileException("QoS durability UNKNOWN cannot be used")
    if dur is DurabilityPolicy.TRANSIENT_LOCAL:
        policies.append(Policy.Durability.TransientLocal)
        policies.append(Policy.DurabilityService(
            cleanup_delay=0, history=history, max_samples=-1, max_instances=-1,
            max_samples_per_instance=-1))
    else:
        policies.append(Policy.Durability.Volatile)

    if profile.lifespan_ns > 0:
        policies.append(Policy.Lifespan(lifespan=profile.lifespan_ns))
    if profile.deadline_ns > 0:
        policies.append(Policy.Deadline(deadline=profile.deadline_ns))
    lease = profile.liveliness_lease_duration_ns or _INFINITE_NS
    if profile.liveliness is LivelinessPolicy.MANUAL_BY_TOPIC:
        policies.append(Policy.Liveliness.ManualByTopic(lease_duration=lease))
    else:
        policies.append(Policy.Liveliness.Automatic(lease_duration=lease))
    policies.append(Policy.DataRepresentation(use_cdrv0_representation=True))
    if type_hash:
        policies.append(Policy.Userdata(data=f"typehash={type_hash};".encode()))
    return Qos(*policies)
