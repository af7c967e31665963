"""A Foxglove WebSocket protocol client for the tests, on the ``websockets`` package.

Not ours in what matters: the handshake (subprotocol negotiation, HTTP 400 on a refused one)
is the ``websockets`` library's, the framing is the published protocol's
(https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md): JSON ``serverInfo``,
``advertise``, ``status``; binary message data ``0x01 | u32 subscription | u64 time |
payload``; the client's ``subscribe``, ``unsubscribe``, ``advertise`` and binary
``0x01 | u32 channel | payload``.
"""

from __future__ import annotations

import json
import socket
import struct
import time
from dataclasses import dataclass, field
from typing import Any

from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

SUBPROTOCOL = "foxglove.sdk.v1"
LEGACY_SUBPROTOCOL = "foxglove.websocket.v1"


def free_port() -> int:
    """A TCP port nobody listens on now (the server binds it a moment later)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def wait_for_port(port: int, timeout: float, alive: Any = None) -> None:
    """Until 127.0.0.1:port accepts a TCP connection (``alive()`` False: give up)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if alive is not None and not alive():
            raise RuntimeError(f"the server process ended before port {port} opened")
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return
        except OSError:
            time.sleep(0.1)
    raise TimeoutError(f"nothing listens on 127.0.0.1:{port} after {timeout:g} s")


@dataclass
class FoxgloveClient:
    """One connection: what the server advertised, said and sent."""

    url: str
    subprotocols: tuple[str, ...] = (SUBPROTOCOL,)
    server_info: dict[str, Any] = field(default_factory=dict)
    channels: dict[int, dict[str, Any]] = field(default_factory=dict)
    statuses: list[dict[str, Any]] = field(default_factory=list)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)  # (sub, time, data)

    def __post_init__(self) -> None:
        # entered as a context manager (websockets >= 17.1 warns otherwise), left by close()
        self.ws = connect(self.url, subprotocols=list(self.subprotocols), open_timeout=10,
                          max_size=None).__enter__()
        self._next_sub = 1
        self.closed = False

    @property
    def subprotocol(self) -> str | None:
        """The subprotocol the server chose."""
        return self.ws.subprotocol

    def close(self) -> None:
        """Close the connection."""
        self.ws.close()

    def by_topic(self) -> dict[str, dict[str, Any]]:
        """Advertised channels by topic."""
        return {c["topic"]: c for c in self.channels.values()}

    def pump(self, seconds: float) -> None:
        """Read what arrives for ``seconds``."""
        end = time.monotonic() + seconds
        while not self.closed:
            left = end - time.monotonic()
            if left <= 0:
                return
            try:
                frame = self.ws.recv(timeout=left)
            except TimeoutError:
                return
            except ConnectionClosed:  # the server went away: what came before is kept
                self.closed = True
                return
            self._handle(frame)

    def pump_until(self, cond: Any, timeout: float, what: str) -> None:
        """Read until ``cond()`` holds; TimeoutError naming ``what`` otherwise."""
        end = time.monotonic() + timeout
        while not cond():
            if time.monotonic() > end or self.closed:
                raise TimeoutError(f"no {what} within {timeout:g} s"
                                   + (" (the server closed the connection)" if self.closed
                                      else ""))
            self.pump(0.05)

    def _handle(self, frame: str | bytes) -> None:
        if isinstance(frame, str):
            msg = json.loads(frame)
            op = msg.get("op")
            if op == "serverInfo":
                self.server_info = msg
            elif op == "advertise":
                for c in msg["channels"]:
                    self.channels[c["id"]] = c
            elif op == "unadvertise":
                for cid in msg["channelIds"]:
                    self.channels.pop(cid, None)
            elif op == "status":
                self.statuses.append(msg)
            return
        if frame[0] == 0x01:
            sub, stamp = struct.unpack_from("<IQ", frame, 1)
            self.messages.append((sub, stamp, bytes(frame[13:])))

    def subscribe(self, channel_id: int) -> int:
        """Subscribe ``channel_id``; returns the subscription id."""
        sub = self._next_sub
        self._next_sub += 1
        self.ws.send(json.dumps({"op": "subscribe",
                                 "subscriptions": [{"id": sub, "channelId": channel_id}]}))
        return sub

    def unsubscribe(self, sub: int) -> None:
        """End subscription ``sub``."""
        self.ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [sub]}))

    def received(self, sub: int) -> list[bytes]:
        """The payloads received on subscription ``sub``."""
        return [d for s, _, d in self.messages if s == sub]

    def advertise(self, channel_id: int, topic: str, schema_name: str = "std_msgs/msg/Float64",
                  schema: str = "float64 data", encoding: str = "cdr") -> None:
        """Advertise a client channel (to publish on ``topic``)."""
        self.ws.send(json.dumps({"op": "advertise", "channels": [{
            "id": channel_id, "topic": topic, "encoding": encoding, "schemaName": schema_name,
            "schema": schema, "schemaEncoding": "ros2msg"}]}))

    def publish(self, channel_id: int, data: bytes) -> None:
        """Send ``data`` on client channel ``channel_id``."""
        self.ws.send(struct.pack("<BI", 0x01, channel_id) + data)
