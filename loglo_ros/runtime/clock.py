"""rclpy's Time, Duration, Clock and ClockType (integer nanoseconds throughout)."""

from __future__ import annotations

import enum
import threading
import time
from typing import Any

from loglo_ros.runtime.messages import get_message

_S = 1_000_000_000


class ClockType(enum.IntEnum):
    """rclpy.clock.ClockType."""

    UNINITIALIZED = 0
    ROS_TIME = 1
    SYSTEM_TIME = 2
    STEADY_TIME = 3


def _total_ns(seconds: float | int, nanoseconds: int) -> int:
    """Integer nanoseconds; whole seconds stay exact (no float round trip)."""
    if isinstance(seconds, int):
        return seconds * _S + int(nanoseconds)
    return int(float(seconds) * 1e9) + int(nanoseconds)


class Duration:
    """rclpy.duration.Duration: a signed span of time in integer nanoseconds."""

    __slots__ = ("_ns",)

    def __init__(self, *, seconds: float | int = 0, nanoseconds: int = 0) -> None:
        self._ns = _total_ns(seconds, nanoseconds)

    @property
    def nanoseconds(self) -> int:
        return self._ns

    def to_msg(self) -> Any:
        sec, nsec = divmod(self._ns, _S)
        return get_message("builtin_interfaces/msg/Duration")(sec=sec, nanosec=nsec)

    @classmethod
    def from_msg(cls, msg: Any) -> Duration:
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Duration) and self._ns == other._ns

    def __lt__(self, other: Duration) -> bool:
        return self._ns < other._ns

    def __le__(self, other: Duration) -> bool:
        return self._ns <= other._ns

    def __gt__(self, other: Duration) -> bool:
        return self._ns > other._ns

    def __ge__(self, other: Duration) -> bool:
        return self._ns >= other._ns

    def __hash__(self) -> int:
        return hash(self._ns)

    def __add__(self, other: Duration) -> Duration:
        return Duration(nanoseconds=self._ns + other._ns)

    def __sub__(self, other: Duration) -> Duration:
        return Duration(nanoseconds=self._ns - other._ns)

    def __mul__(self, factor: float) -> Duration:
        return Duration(nanoseconds=int(self._ns * factor))

    def __repr__(self) -> str:
        return f"Duration(nanoseconds={self._ns})"


class Time:
    """rclpy.time.Time: a point on one clock, integer nanoseconds since its epoch."""

    __slots__ = ("_ns", "_clock_type")

    def __init__(self, *, seconds: float | int = 0, nanoseconds: int = 0,
                 clock_type: ClockType = ClockType.SYSTEM_TIME) -> None:
        ns = _total_ns(seconds, nanoseconds)
        if ns < 0:
            raise ValueError(f"Time: negative time {ns} ns is not allowed")
        self._ns = ns
        self._clock_type = ClockType(clock_type)

    @property
    def nanoseconds(self) -> int:
        return self._ns

    @property
    def clock_type(self) -> ClockType:
        return self._clock_type

    def seconds_nanoseconds(self) -> tuple[int, int]:
        """(whole seconds, remaining nanoseconds), as rclpy."""
        return divmod(self._ns, _S)

    def to_msg(self) -> Any:
        sec, nsec = divmod(self._ns, _S)
        return get_message("builtin_interfaces/msg/Time")(sec=sec, nanosec=nsec)

    @classmethod
    def from_msg(cls, msg: Any, clock_type: ClockType = ClockType.ROS_TIME) -> Time:
        return cls(seconds=msg.sec, nanoseconds=msg.nanosec, clock_type=clock_type)

    def _check(self, other: Time) -> None:
        if not isinstance(other, Time):
            raise TypeError(f"cannot compare Time with {type(other).__name__}")
        if other._clock_type != self._clock_type:
            raise TypeError("Can't compare times with different clock types")

    def __add__(self, other: Duration) -> Time:
        if not isinstance(other, Duration):
            return NotImplemented
        return Time(nanoseconds=self._ns + other.nanoseconds, clock_type=self._clock_type)

    __radd__ = __add__

    def __sub__(self, other: Time | Duration) -> Any:
        if isinstance(other, Time):
            self._check(other)
            return Duration(nanoseconds=self._ns - other._ns)
        if isinstance(other, Duration):
            return Time(nanoseconds=self._ns - other.nanoseconds, clock_type=self._clock_type)
        return NotImplemented

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Time):
            return NotImplemented
        self._check(other)
        return self._ns == other._ns

    def __lt__(self, other: Time) -> bool:
        self._check(other)
        return self._ns < other._ns

    def __le__(self, other: Time) -> bool:
        self._check(other)
        return self._ns <= other._ns

    def __gt__(self, other: Time) -> bool:
        self._check(other)
        return self._ns > other._ns

    def __ge__(self, other: Time) -> bool:
        self._check(other)
        return self._ns >= other._ns

    def __hash__(self) -> int:
        return hash((self._ns, self._clock_type))

    def __repr__(self) -> str:
        return f"Time(nanoseconds={self._ns}, clock_type={self._clock_type.name})"


class Clock:
    """rclpy.clock.Clock. A ROS_TIME clock follows ``/clock`` while sim time is active."""

    def __init__(self, *, clock_type: ClockType = ClockType.SYSTEM_TIME) -> None:
        self._type = ClockType(clock_type)
        self._lock = threading.Lock()
        self._override_ns: int | None = None

    @property
    def clock_type(self) -> ClockType:
        return self._type

    def now(self) -> Time:
        if self._type is ClockType.STEADY_TIME:
            return Time(nanoseconds=time.monotonic_ns(), clock_type=self._type)
        with self._lock:
            override = self._override_ns
        if override is not None:
            return Time(nanoseconds=override, clock_type=self._type)
        return Time(nanoseconds=time.time_ns(), clock_type=self._type)

    # sim time, driven by the node's /clock subscription
    @property
    def ros_time_is_active(self) -> bool:
        return self._override_ns is not None

    def _set_ros_time_override(self, ns: int | None) -> None:
        if self._type is not ClockType.ROS_TIME:
            raise TypeError("only a ROS_TIME clock follows /clock")
        with self._lock:
            self._override_ns = ns


class ROSClock(Clock):
    """rclpy.clock.ROSClock."""

    def __init__(self) -> None:
        super().__init__(clock_type=ClockType.ROS_TIME)
