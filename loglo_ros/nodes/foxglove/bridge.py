"""foxglove_node's pure parts: which channels it serves and which client publishes it takes.

:func:`served_topics` is the channel table: every topic of
:data:`loglo_ros.nodes.common.topics.TOPICS` (whose message package this runtime has) and
``/robot_description``, each with its type and whether it is latched (a client that
subscribes late is sent the last message, as a transient-local reader would be).

:class:`PublishPolicy` decides on a client's advertisement and on each message it sends:
valve commands only (``std_msgs/msg/Float64`` in CDR, finite, in [-1, 1]) and only when
``client_publish`` is on; everything else is refused with the reason the client is sent.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Iterable
from dataclasses import dataclass

from ..common import topics as tp

#: The URDF for the 3D panel, as robot_state_publisher publishes it (a latched String).
ROBOT_DESCRIPTION = "/robot_description"
ROBOT_DESCRIPTION_TYPE = "std_msgs/msg/String"
#: The schema a client's valve command must carry.
COMMAND_TYPE = "std_msgs/msg/Float64"
#: Client topic -> the valve it commands (the topics a client may publish on).
VALVES = {tp.BOOM_COMMAND: "boom", tp.STICK_COMMAND: "stick"}
#: Where a valve's command goes: straight to the simulator, or to the guard's operator input.
DIRECT = {"boom": tp.BOOM_COMMAND, "stick": tp.STICK_COMMAND}
GUARDED = {"boom": tp.OPERATOR_BOOM_COMMAND, "stick": tp.OPERATOR_STICK_COMMAND}


@dataclass(frozen=True)
class Served:
    """One channel: ROS topic name (relative as in TOPICS), type, latched."""

    name: str
    type: str
    latched: bool


def served_topics(missing_packages: Iterable[str] = ()) -> list[Served]:
    """Every topic of TOPICS whose package is not in ``missing_packages``, then the URDF."""
    missing = set(missing_packages)
    out = [Served(t.name, t.type, t.qos is tp.QosKind.LATCHED) for t in tp.TOPICS
           if t.type.split("/")[0] not in missing]
    out.append(Served(ROBOT_DESCRIPTION, ROBOT_DESCRIPTION_TYPE, True))
    return out


def float64_from_cdr(data: bytes) -> float:
    """The value of a CDR-encoded ``std_msgs/msg/Float64`` (ValueError naming what is wrong)."""
    if len(data) < 12:
        raise ValueError(f"{len(data)} bytes: a CDR std_msgs/msg/Float64 has 12 (a 4-byte "
                         f"encapsulation header and the 8-byte double)")
    kind = bytes(data[:2])
    if kind == b"\x00\x01":
        fmt = "<d"
    elif kind == b"\x00\x00":
        fmt = ">d"
    else:
        raise ValueError(f"encapsulation header {kind.hex()} is not CDR (0001 little-endian "
                         f"or 0000 big-endian)")
    value: float = struct.unpack_from(fmt, data, 4)[0]
    return value


class PublishPolicy:
    """What foxglove_node takes from its clients.

    Args:
        enabled: ``client_publish``: valve commands are accepted.
        via_guard: accepted commands go to the guard's operator topics.
        namespace: the node's namespace (a client names topics fully qualified).
    """

    def __init__(self, *, enabled: bool, via_guard: bool, namespace: str = "/") -> None:
        self.enabled = enabled
        self.targets = GUARDED if via_guard else DIRECT
        self.prefix = namespace.rstrip("/") + "/"

    def relative(self, topic: str) -> str:
        """``topic`` without the node's namespace (``/ns/boom/valve_command`` -> ``boom/...``)."""
        if topic.startswith(self.prefix):
            return topic[len(self.prefix):]
        return topic.lstrip("/") if self.prefix == "/" else topic

    def advertise(self, topic: str, encoding: str, schema_name: str) -> tuple[str | None, str]:
        """``(valve, why)`` for a client's channel: the valve it may command, else None, why."""
        if not self.enabled:
            return None, (f"publishing on {topic} refused: client publish is off "
                          f"(foxglove_node client_publish:=false)")
        valve = VALVES.get(self.relative(topic))
        if valve is None:
            return None, (f"publishing on {topic} refused: clients may publish only on "
                          f"{', '.join(self.prefix + t for t in VALVES)}")
        if encoding != "cdr" or schema_name not in (COMMAND_TYPE, "std_msgs/Float64"):
            return None, (f"publishing on {topic} refused: expected {COMMAND_TYPE} in cdr, "
                          f"got {schema_name or '(no schema)'} in {encoding or '(none)'}")
        return valve, f"{topic} accepted: {valve} commands go to {self.target(valve)}"

    def target(self, valve: str) -> str:
        """The ROS topic (relative) a valve's accepted commands are published on."""
        return self.targets[valve]

    @staticmethod
    def command(data: bytes) -> tuple[float | None, str]:
        """``(value, "")`` for a valid valve command's bytes, else ``(None, why)``."""
        try:
            value = float64_from_cdr(data)
        except ValueError as exc:
            return None, f"not a valve command: {exc}"
        if not math.isfinite(value) or not -1.0 <= value <= 1.0:
            return None, f"valve command {value!r} refused: must be finite, in [-1, 1]"
        return value, ""
