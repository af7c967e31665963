"""foxglove_node: every loglo_ros topic served live to the Foxglove app, no ROS needed.

A Python stand-in for foxglove_bridge (a C++ ROS node, not on PyPI) over the ``foxglove-sdk``
WebSocket server: it subscribes every topic of
:data:`loglo_ros.nodes.common.topics.TOPICS` raw (the CDR bytes exactly as DDS carried them,
on rclpy and on the embedded runtime) and serves each as a ``cdr`` channel with its
``ros2msg`` schema, the very text the demo's MCAP file carries
(:func:`loglo_ros.nodes.common.msgdef.ros2msg_definition`), under its fully qualified name
(``/joint_states``, as foxglove_bridge names it, so ``foxglove/loglo_monitor.json`` opens
unchanged). ``/robot_description`` carries the URDF for the 3D panel. Latched topics are sent
again to a client that subscribes after their last message.

Client publish is off by default (the server does not offer it; the SDK refuses a client's
advertisement with a reason that client sees). ``client_publish:=true`` accepts valve
commands on ``boom/valve_command`` and ``stick/valve_command`` only (``via_guard:=true``:
onto the guard's operator topics), logs each one, and refuses every other channel with a
status message naming the client and the reason (:class:`.bridge.PublishPolicy`).

The server's callbacks run on the SDK's threads; they only queue what came, and a timer of
this node publishes it (ROS entities are used from the executor's thread alone).

Run: ``ros2 run loglo_ros foxglove_node`` / ``python -m loglo_ros.nodes.foxglove.node``, or
``loglo-ros demo --foxglove``; then open ``ws://127.0.0.1:8765`` in Foxglove.
Parameters: :data:`loglo_ros.nodes.foxglove.params.FOXGLOVE_NODE`.
"""

import queue
import time
from collections.abc import Callable
from typing import Any

import foxglove
from foxglove.websocket import Capability, ChannelView, Client, ClientChannel, ServerListener

from loglo_ros import ros
from loglo_ros.nodes.common import topics as tp
from loglo_ros.nodes.common.msgdef import ros2msg_definition
from loglo_ros.nodes.common.support import run_node
from loglo_ros.nodes.foxglove.bridge import ROBOT_DESCRIPTION, PublishPolicy, served_topics
from loglo_ros.nodes.foxglove.params import FOXGLOVE_NODE
from loglo_ros.paths import share_dir
from loglo_ros.ros import std_msgs

NODE_NAME = "foxglove_node"
#: How often the node publishes what the clients sent (s).
DRAIN_PERIOD = 0.02


class Listener(ServerListener):
    """foxglove-sdk's server listener: queues what clients do for the node's timer.

    Called on the SDK's threads; nothing here touches ROS, and nothing raises (a bad client
    message must not end the server's task).
    """

    def __init__(self, policy: PublishPolicy, events: "queue.SimpleQueue[tuple[Any, ...]]"
                 ) -> None:
        self.policy = policy
        self.events = events
        self.valves: dict[tuple[int, int], str] = {}     # (client, client channel) -> valve

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:  # noqa: D102
        self.events.put(("subscribe", channel.id))

    def on_unsubscribe(self, client: Client, channel: ChannelView) -> None:  # noqa: D102
        return None

    def on_client_advertise(self, client: Client, channel: ClientChannel) -> None:  # noqa: D102
        try:
            valve, why = self.policy.advertise(channel.topic, channel.encoding,
                                               channel.schema_name)
        except Exception as exc:  # noqa: BLE001 - a client's input never ends the server
            valve, why = None, f"advertisement refused ({exc})"
        if valve is not None:
            self.valves[(client.id, channel.id)] = valve
        self.events.put(("advertise", client.id, channel.topic, valve, why))

    def on_client_unadvertise(self, client: Client, client_channel_id: int) -> None:  # noqa: D102
        self.valves.pop((client.id, client_channel_id), None)

    def on_message_data(self, client: Client, client_channel_id: int, data: bytes  # noqa: D102
                        ) -> None:
        valve = self.valves.get((client.id, client_channel_id))
        if valve is None:
            self.events.put(("refused", client.id, client_channel_id, ""))
            return
        value, why = self.policy.command(bytes(data))
        self.events.put(("command", client.id, valve, value, why))


class FoxgloveNode(ros.Node):
    """Serves every topic over Foxglove's WebSocket protocol (see the module docstring)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        self.params = FOXGLOVE_NODE.declare(self)
        self.fox_context = foxglove.Context()
        self.channels: dict[int, foxglove.Channel] = {}
        self.last: dict[int, bytes] = {}          # latched channels: their last message
        self.latched: set[int] = set()
        self.forwarded = 0
        for served in served_topics(ros.MISSING_OPTIONAL):
            fq = self.resolve_topic_name(served.name)
            channel = foxglove.Channel(
                fq, message_encoding="cdr", context=self.fox_context,
                schema=foxglove.Schema(name=served.type, encoding="ros2msg",
                                       data=ros2msg_definition(served.type).encode()))
            self.channels[channel.id()] = channel
            if served.latched:
                self.latched.add(channel.id())
            if served.name == ROBOT_DESCRIPTION:
                urdf = (share_dir() / "urdf" / "loglo_loader.urdf").read_text()
                self.last[channel.id()] = ros.serialize(std_msgs.msg.String(data=urdf))
                continue
            self.create_subscription(ros.message_class(served.type), served.name,
                                     self._forward(channel, served.latched),
                                     tp.qos_for(ros, served.name), raw=True)
        self.client_publish = bool(self.params.client_publish)
        self.policy = PublishPolicy(enabled=self.client_publish,
                                    via_guard=bool(self.params.via_guard),
                                    namespace=self.get_namespace())
        f64 = std_msgs.msg.Float64
        self._valve_pubs: dict[str, Any] = {}
        if self.client_publish:
            for name in ((tp.OPERATOR_BOOM_COMMAND, tp.OPERATOR_STICK_COMMAND)
                         if self.params.via_guard else (tp.BOOM_COMMAND, tp.STICK_COMMAND)):
                self._valve_pubs[name] = self.create_publisher(f64, name,
                                                               tp.qos_for(ros, name))
        self.events: queue.SimpleQueue[tuple[Any, ...]] = queue.SimpleQueue()
        self.listener = Listener(self.policy, self.events)
        try:
            self.server = foxglove.start_server(
                name="loglo_ros foxglove_node", host=str(self.params.host),
                port=int(self.params.port), context=self.fox_context,
                server_listener=self.listener,
                capabilities=[Capability.ClientPublish] if self.client_publish else [],
                supported_encodings=["cdr"] if self.client_publish else None)
        except Exception as exc:  # noqa: BLE001 - the SDK's error, said with where
            raise RuntimeError(f"cannot serve on host {self.params.host!r} port "
                               f"{self.params.port} (parameters host, port): {exc}") from None
        self.create_timer(DRAIN_PERIOD, self.drain)
        self.get_logger().info(
            f"serving {len(self.channels)} channels on ws://{self.params.host}:"
            f"{self.server.port} (subprotocol foxglove.sdk.v1); client publish "
            + ("on: valve commands to " + ", ".join(self._valve_pubs) if self.client_publish
               else "off"))

    def _forward(self, channel: foxglove.Channel, latched: bool) -> Callable[..., None]:
        cid = channel.id()

        # one argument: rclpy 7.1.6's EventsExecutor fails a raw subscription whose callback
        # takes the message info too ("SystemError: null argument to internal routine")
        def cb(data: Any) -> None:
            raw = bytes(data)
            if latched:
                self.last[cid] = raw
            if channel.has_sinks():
                channel.log(raw, log_time=time.time_ns())
                self.forwarded += 1

        return cb

    def drain(self) -> None:
        """Publish the clients' accepted commands, log and report the refused ones."""
        log = self.get_logger()
        while True:
            try:
                event = self.events.get_nowait()
            except queue.Empty:
                return
            kind = event[0]
            if kind == "subscribe":  # a late subscriber to a latched channel: its last message
                cid = event[1]
                if cid in self.last and cid in self.channels:
                    self.channels[cid].log(self.last[cid], log_time=time.time_ns())
            elif kind == "advertise":
                _, client, topic, valve, why = event
                if valve is None:
                    log.warning(f"client {client}: {why}")
                    self.server.publish_status(f"client {client}: {why}",
                                               foxglove.StatusLevel.Error)
                else:
                    log.info(f"client {client}: {why}")
            elif kind == "refused":
                _, client, cid, _why = event
                log.warning(f"client {client}: message on its channel {cid} dropped (that "
                            f"channel was refused)", throttle_duration_sec=1.0)
            elif kind == "command":
                _, client, valve, value, why = event
                if value is None:
                    log.warning(f"client {client}: {why}")
                    self.server.publish_status(f"client {client}: {why}",
                                               foxglove.StatusLevel.Warning)
                    continue
                target = self.policy.target(valve)
                self._valve_pubs[target].publish(std_msgs.msg.Float64(data=value))
                log.info(f"client {client}: {valve} command {value:+.3f} -> "
                         f"{self.resolve_topic_name(target)}")

    def destroy_node(self) -> None:  # noqa: D102
        self.server.stop()
        super().destroy_node()


def main(args: list[str] | None = None) -> int:
    """Entry point (``ros2 run loglo_ros foxglove_node``)."""
    return run_node(NODE_NAME, FoxgloveNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
