"""Domain id and discovery range from the ROS 2 environment, as a Cyclone DDS XML config.

``ROS_DOMAIN_ID`` (default 0) picks the DDS domain. ``ROS_AUTOMATIC_DISCOVERY_RANGE``:

- ``LOCALHOST`` (the embedded default when unset): the loopback interface only, no
  multicast, unicast discovery to ``localhost`` over the participant indices
  0..MaxAutoParticipantIndex (``ParticipantIndex auto``), as rmw_cyclonedds (Jazzy) does
  for LOCALHOST, plus the loopback interface so it works where ``lo`` has no multicast.
- ``SUBNET``: Cyclone's defaults (multicast on the default interface) plus static peers;
  explicit opt-in. ``SYSTEM_DEFAULT``: Cyclone's configuration untouched (as rmw).
- ``OFF``: no multicast, ``ParticipantIndex none`` and a per-process domain ``Tag`` (as
  rmw_cyclonedds): no other process discovers it or is discovered; static peers ignored.

``ROS_STATIC_PEERS`` (``;``/``,`` separated) adds unicast peers (LOCALHOST, SUBNET);
``ROS_LOCALHOST_ONLY=1`` (deprecated) means LOCALHOST. ``CYCLONEDDS_URI``, when set, is
appended after our fragment, so a user file can refine it (as rmw_cyclonedds does).
"""

from __future__ import annotations

import enum
import os
from collections.abc import Mapping
from dataclasses import dataclass
from xml.sax.saxutils import quoteattr

from loglo_ros.runtime.errors import RosArgumentError

MAX_AUTO_PARTICIPANT_INDEX = 32
_MAX_DOMAIN_ID = 232  # the RTPS port formula leaves room for domain ids 0..232


class DiscoveryRange(enum.Enum):
    """The values of ``ROS_AUTOMATIC_DISCOVERY_RANGE``."""

    OFF = "OFF"
    LOCALHOST = "LOCALHOST"
    SUBNET = "SUBNET"
    SYSTEM_DEFAULT = "SYSTEM_DEFAULT"


@dataclass(frozen=True)
class DiscoverySettings:
    """Where and how far a participant looks for peers."""

    domain_id: int
    range: DiscoveryRange
    static_peers: tuple[str, ...]
    user_uri: str


def settings_from_env(env: Mapping[str, str] | None = None) -> DiscoverySettings:
    """Read ``ROS_DOMAIN_ID``, ``ROS_AUTOMATIC_DISCOVERY_RANGE``, ``ROS_STATIC_PEERS``."""
    env = os.environ if env is None else env
    raw_id = env.get("ROS_DOMAIN_ID", "").strip()
    if raw_id:
        try:
            domain_id = int(raw_id)
        except ValueError:
            raise RosArgumentError(
                f"ROS_DOMAIN_ID={raw_id!r}: not an integer") from None
        if not 0 <= domain_id <= _MAX_DOMAIN_ID:
            raise RosArgumentError(f"ROS_DOMAIN_ID={domain_id}: must be in 0..{_MAX_DOMAIN_ID}")
    else:
        domain_id = 0
    raw_range = env.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "").strip().upper()
    if not raw_range:
        rng = DiscoveryRange.LOCALHOST
    else:
        try:
            rng = DiscoveryRange(raw_range)
        except ValueError:
            raise RosArgumentError(
                f"ROS_AUTOMATIC_DISCOVERY_RANGE={raw_range!r}: expected one of "
                "OFF, LOCALHOST, SUBNET, SYSTEM_DEFAULT") from None
    if rng in (DiscoveryRange.OFF, DiscoveryRange.SYSTEM_DEFAULT):
        peers_allowed = False
    else:
        peers_allowed = True
    if env.get("ROS_LOCALHOST_ONLY", "").strip() == "1" and not raw_range:
        rng = DiscoveryRange.LOCALHOST
    peers = tuple(p.strip() for p in env.get("ROS_STATIC_PEERS", "").replace(",", ";").split(";")
                  if p.strip()) if peers_allowed else ()
    return DiscoverySettings(domain_id, rng, peers, env.get("CYCLONEDDS_URI", "").strip())


def cyclone_config(settings: DiscoverySettings) -> str | None:
    """The Cyclone DDS configuration for ``settings`` (None: Cyclone's own defaults)."""
    peers = "".join(f"<Peer address={quoteattr(p)}/>" for p in settings.static_peers)
    if settings.range is DiscoveryRange.LOCALHOST:
        body = (
            "<General><Interfaces><NetworkInterface address=\"127.0.0.1\" multicast=\"false\"/>"
            "</Interfaces><AllowMulticast>false</AllowMulticast></General>"
            "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
            f"<MaxAutoParticipantIndex>{MAX_AUTO_PARTICIPANT_INDEX}</MaxAutoParticipantIndex>"
            f"<Peers><Peer address=\"localhost\"/>{peers}</Peers></Discovery>")
    elif settings.range is DiscoveryRange.OFF:
        body = (
            "<General><Interfaces><NetworkInterface address=\"127.0.0.1\" multicast=\"false\"/>"
            "</Interfaces><AllowMulticast>false</AllowMulticast></General>"
            "<Discovery><ParticipantIndex>none</ParticipantIndex>"
            f"<Tag>ros_discovery_off_{os.getpid()}</Tag></Discovery>")
    elif peers:
        body = ("<Discovery><ParticipantIndex>auto</ParticipantIndex>"
                f"<MaxAutoParticipantIndex>{MAX_AUTO_PARTICIPANT_INDEX}</MaxAutoParticipantIndex>"
                f"<Peers>{peers}</Peers></Discovery>")
    else:
        body = ""
    fragment = (f"<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">{body}"
                "</Domain></CycloneDDS>") if body else ""
    parts = [p for p in (fragment, settings.user_uri) if p]
    return ",".join(parts) if parts else None
