"""The ``ros2msg`` text of a message type: what the demo's MCAP file and foxglove_node carry.

One source for both, so a Foxglove client decodes the live stream with exactly the schema the
recording has: the rosbags Jazzy type store's ``generate_msgdef`` (what rosbag2's MCAP storage
writes: the type's own definition, then each type it uses after a ``====`` line).
"""

from __future__ import annotations

import functools
from typing import Any


@functools.lru_cache(maxsize=1)
def _typestore() -> Any:
    # rosbags' type store loads only when a schema is first asked for (start-up time: the
    # nodes and `loglo-ros demo --no-mcap` never need it)
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


@functools.cache
def ros2msg_definition(typename: str) -> str:
    """The ``ros2msg`` schema text of ``pkg/msg/Type`` (rosbags names an unknown type)."""
    text, _ = _typestore().generate_msgdef(typename, ros_version=2)
    return str(text)
