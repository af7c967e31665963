"""foxglove_node live, against Foxglove WebSocket clients we did not write.

Two foxglove_nodes (client publish off, the default; and on) and a sim_node run as child
processes on a domain of this test's own, beside an in-process recorder. The clients:
``websockets`` speaking the published protocol (test/foxglove_ws.py), and Foxglove's own
``@foxglove/ws-protocol`` 0.8.0 from npm under node (installed by the test into
``~/.cache/loglo_ros/``; skipped with the reason where node, npm or the registry are missing).
"""

import base64
import json
import os
import re
import shutil
import socket
import subprocess
import time
from pathlib import Path

import pytest
from domains import domain_for, held_domain
from foxglove_ws import LEGACY_SUBPROTOCOL, SUBPROTOCOL, FoxgloveClient, free_port, wait_for_port
from mcap.reader import make_reader
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory
from websockets.exceptions import InvalidStatus

from loglo_ros import ros
from loglo_ros.demo.launcher import launch_node, stop_all
from loglo_ros.demo.mcap import write_mcap
from loglo_ros.demo.recorder import Record, Recorder
from loglo_ros.nodes.common import topics as tp
from loglo_ros.nodes.common.msgdef import ros2msg_definition
from loglo_ros.nodes.foxglove.bridge import served_topics

BOOM = 1  # index of the boom joint in JointState.position


class Bridges:
    """The running nodes, the recorder and the two ports."""

    def __init__(self, rec, procs, off, on):
        self.rec, self.procs, self.off, self.on = rec, procs, off, on

    def spin(self, seconds, client=None):
        """Spin the recorder (and read the client) for ``seconds``."""
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            for _ in range(50):  # one callback a call on rclpy; the recorder has 37 topics
                ros.spin_once(self.rec, timeout_sec=0.001)
            if client is not None:
                client.pump(0.005)

    def boom(self):
        """The boom angle (rad) of the newest joint state."""
        return self.rec.values("/joint_states").v[-1][0][BOOM]

    def alive(self):
        return all(p.alive() for p in self.procs)


@pytest.fixture(scope="module")
def bridges(tmp_path_factory):
    logs = tmp_path_factory.mktemp("foxglove_logs")
    with domain_for("foxglove_node") as domain:
        ros.init(args=[], domain_id=domain)
        rec = Recorder(keep_records=True)
        off, on = free_port(), free_port()
        procs = []
        try:
            procs.append(launch_node("foxglove_node", params={"port": off}, domain_id=domain,
                                     log_dir=logs, log_name="foxglove_off"))
            procs.append(launch_node("foxglove_node", params={"port": on,
                                                              "client_publish": True},
                                     remaps=[("__node", "foxglove_publish")],
                                     domain_id=domain, log_dir=logs, log_name="foxglove_on"))
            procs.append(launch_node("sim_node", domain_id=domain, log_dir=logs))
            for port, p in ((off, procs[0]), (on, procs[1])):
                wait_for_port(port, 60.0, p.alive)
            b = Bridges(rec, procs, off, on)
            deadline = time.monotonic() + 120.0  # the simulator may compile the model first
            while not rec.values("/joint_states").t:
                assert time.monotonic() < deadline, procs[2].log()[-2000:]
                assert b.alive(), [p.log()[-1000:] for p in procs]
                b.spin(0.1)
            yield b
        finally:
            stop_all(procs)
            rec.destroy_node()
            ros.try_shutdown()


def _client(port):
    return FoxgloveClient(f"ws://127.0.0.1:{port}")


def _advertised(client):
    want = len(served_topics(ros.MISSING_OPTIONAL))
    client.pump_until(lambda: len(client.channels) >= want, 10.0, "advertisement")
    return client.by_topic()


def test_every_topic_is_advertised_with_the_mcap_schema(bridges, tmp_path):
    c = _client(bridges.off)
    try:
        assert c.subprotocol == SUBPROTOCOL
        channels = _advertised(c)
        assert "clientPublish" not in c.server_info["capabilities"]
        served = served_topics(ros.MISSING_OPTIONAL)
        assert set(channels) == {bridges.rec.resolve_topic_name(s.name) for s in served}
        for s in served:
            ch = channels[bridges.rec.resolve_topic_name(s.name)]
            assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"]) == (
                "cdr", "ros2msg", s.type)
            assert ch["schema"] == ros2msg_definition(s.type)
        # the very text the demo's MCAP file carries for that type
        data = next(r.data for r in bridges.rec.records if r.topic == "/joint_states")
        write_mcap(tmp_path / "one.mcap",
                   [Record("/joint_states", "sensor_msgs/msg/JointState", 1, data)])
        with open(tmp_path / "one.mcap", "rb") as f:
            schema = next(iter(make_reader(f).get_summary().schemas.values()))
        assert channels["/joint_states"]["schema"] == schema.data.decode()
    finally:
        c.close()


def test_every_topic_the_shipped_layout_reads_is_served_under_that_name(bridges):

    layout = (Path(__file__).resolve().parents[3] / "foxglove" / "loglo_monitor.json").read_text()
    paths = set(re.findall(r'"(/[A-Za-z_/]+)', layout))  # topic or topic.field paths
    assert {"/joint_states", "/tipover/warning", "/boom/valve_command"} <= paths
    c = _client(bridges.off)
    try:
        assert paths <= set(_advertised(c))
    finally:
        c.close()


def test_messages_are_the_bytes_dds_carried_and_decode_with_the_schema(bridges):
    c = _client(bridges.off)
    try:
        channels = _advertised(c)
        js = c.subscribe(channels["/joint_states"]["id"])
        edge = c.subscribe(channels["/tipover/predicted/edge"]["id"])
        bridges.spin(0.5, c)
        pub = bridges.rec.create_publisher(ros.std_msgs.msg.String, tp.PREDICTED_EDGE,
                                           tp.qos_for(ros, tp.PREDICTED_EDGE))
        deadline = time.monotonic() + 10.0  # until the bridge hears this publisher
        while not c.received(edge):
            assert time.monotonic() < deadline, "the bridge never heard the publisher"
            pub.publish(ros.std_msgs.msg.String(data="warm-up"))
            bridges.spin(0.1, c)
        c.messages.clear()
        for word in ("front", "rear", "none"):
            pub.publish(ros.std_msgs.msg.String(data=word))
            bridges.spin(0.1, c)
        try:
            c.pump_until(lambda: len(c.received(edge)) >= 3 and len(c.received(js)) >= 20,
                         10.0, "messages")
        except TimeoutError as exc:
            raise AssertionError(f"{len(c.received(edge))} edges, {len(c.received(js))} joint "
                                 f"states: {c.received(edge)}") from exc
        # what another process receives: the CDR bytes with the RTPS payload's padding to 4
        # (the in-process path and ros.serialize stop at the message's last byte)
        wire = [data + bytes(-len(data) % 4) for data in (
            ros.serialize(ros.std_msgs.msg.String(data=w)) for w in ("front", "rear", "none"))]
        assert c.received(edge) == wire
        ch = channels["/joint_states"]
        decode = DecoderFactory().decoder_for("cdr", Schema(
            id=1, name=ch["schemaName"], encoding="ros2msg", data=ch["schema"].encode()))
        for data in c.received(js)[-5:]:
            msg = decode(data)
            assert list(msg.name) == list(tp.JOINT_NAMES)
            assert len(msg.position) == 3
        bridges.rec.destroy_publisher(pub)
    finally:
        c.close()


def test_unsubscribe_stops_the_stream_and_a_new_connection_starts_over(bridges):
    c = _client(bridges.off)
    try:
        channels = _advertised(c)
        sub = c.subscribe(channels["/joint_states"]["id"])
        c.pump_until(lambda: len(c.received(sub)) >= 10, 10.0, "joint states")
        c.unsubscribe(sub)
        c.pump(0.5)  # what was under way
        before = len(c.received(sub))
        c.pump(1.0)
        assert len(c.received(sub)) == before
    finally:
        c.close()
    again = _client(bridges.off)
    try:
        channels = _advertised(again)
        urdf = again.subscribe(channels["/robot_description"]["id"])
        phase = again.subscribe(channels["/model/phase"]["id"])
        again.pump_until(lambda: again.received(urdf) and again.received(phase), 10.0,
                         "the latched URDF and phase")
        String = ros.std_msgs.msg.String
        assert "<robot" in ros.deserialize(again.received(urdf)[0], String).data
        assert ros.deserialize(again.received(phase)[-1], String).data == "stable"
    finally:
        again.close()


def test_a_client_offering_only_the_legacy_subprotocol_is_refused_with_400(bridges):

    with pytest.raises(InvalidStatus) as err:
        FoxgloveClient(f"ws://127.0.0.1:{bridges.off}", subprotocols=(LEGACY_SUBPROTOCOL,))
    assert err.value.response.status_code == 400
    # both offered (what newer apps send): the server picks its own
    both = FoxgloveClient(f"ws://127.0.0.1:{bridges.off}",
                          subprotocols=(LEGACY_SUBPROTOCOL, SUBPROTOCOL))
    assert both.subprotocol == SUBPROTOCOL
    both.close()


def _press(bridges, client, channel, data, seconds):
    """Send ``data`` on ``channel`` at 20 Hz for ``seconds`` while spinning."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        client.publish(channel, data)
        bridges.spin(0.05, client)


def test_by_default_a_publish_is_refused_and_the_boom_does_not_move(bridges):
    c = _client(bridges.off)
    try:
        _advertised(c)
        commands = bridges.rec.counts.get("/boom/valve_command", 0)
        start = bridges.boom()
        c.advertise(1, "/boom/valve_command")
        c.pump_until(lambda: c.statuses, 5.0, "a status")
        assert c.statuses[0]["level"] == 2 and "clientPublish" in c.statuses[0]["message"]
        _press(bridges, c, 1, ros.serialize(ros.std_msgs.msg.Float64(data=1.0)), 1.5)
        assert bridges.rec.counts.get("/boom/valve_command", 0) == commands
        assert abs(bridges.boom() - start) < 1e-3
        assert bridges.alive()
    finally:
        c.close()


def test_when_enabled_a_valve_command_moves_the_boom_and_anything_else_is_refused(bridges):
    c = _client(bridges.on)
    try:
        _advertised(c)
        assert "clientPublish" in c.server_info["capabilities"]
        c.advertise(7, "/payload_mass")
        c.pump_until(lambda: any("/payload_mass" in s["message"] for s in c.statuses), 5.0,
                     "the refusal of /payload_mass")
        refusal = next(s for s in c.statuses if "/payload_mass" in s["message"])
        assert refusal["level"] == 2 and "/boom/valve_command" in refusal["message"]
        c.publish(7, ros.serialize(ros.std_msgs.msg.Float64(data=9000.0)))
        c.advertise(1, "/boom/valve_command")
        start = bridges.boom()
        _press(bridges, c, 1, ros.serialize(ros.std_msgs.msg.Float64(data=1.0)), 2.0)
        assert bridges.boom() - start > 0.01, (start, bridges.boom())
        sent = [ros.deserialize(r.data, ros.std_msgs.msg.Float64).data
                for r in bridges.rec.records if r.topic == "/boom/valve_command"]
        assert sent and set(sent) == {1.0}
        assert not [r for r in bridges.rec.records if r.topic == "/payload_mass"]
        # bad bytes and a value out of range: refused with the reason, the node runs on
        c.statuses.clear()
        c.publish(1, b"\x00")
        c.publish(1, ros.serialize(ros.std_msgs.msg.Float64(data=5.0)))
        c.pump_until(lambda: len(c.statuses) >= 2, 5.0, "two refusals")
        words = " ".join(s["message"] for s in c.statuses)
        assert "not a valve command" in words and "5.0 refused" in words
        _press(bridges, c, 1, ros.serialize(ros.std_msgs.msg.Float64(data=0.0)), 0.3)
        assert bridges.alive()
        log = bridges.procs[1].log()
        assert "boom command +1.000 -> /boom/valve_command" in log
        assert log.count("boom command +1.000") >= len([v for v in sent if v == 1.0])
    finally:
        c.close()


# -- Foxglove's own JS client, @foxglove/ws-protocol 0.8.0 (npm) --------------------------------
#: What the test installs (into a cache directory of its own, once per machine).
JS_PACKAGE = {"name": "loglo-ros-foxglove-client-test", "private": True,
              "dependencies": {"@foxglove/ws-protocol": "0.8.0", "ws": "8.18.0"}}
#: A headless FoxgloveClient over the `ws` package: one JSON line per event.
JS_CLIENT = r"""
const { FoxgloveClient } = require("@foxglove/ws-protocol");
const WebSocket = require("ws");
const [url, mode, want] = process.argv.slice(2);
const say = (o) => process.stdout.write(JSON.stringify(o) + "\n");
// as shipped the client offers only its SUPPORTED_SUBPROTOCOL; since 0.7.5 it does not check
// what the socket negotiated, so a socket offering foxglove.sdk.v1 can carry it
const protocols = mode === "legacy" ? [FoxgloveClient.SUPPORTED_SUBPROTOCOL] : ["foxglove.sdk.v1"];
const client = new FoxgloveClient({ ws: new WebSocket(url, protocols) });
const channels = new Map();
const subs = new Map();
let jsSub = null, jsAfter = 0, urdf = 0, js = 0, done = false;
setTimeout(() => { say({ event: "timeout" }); process.exit(3); }, 20000);
client.on("error", (e) => { say({ event: "error", message: String(e && e.message || e) });
  if (mode === "legacy") process.exit(0); });
client.on("serverInfo", (i) => say({ event: "serverInfo", capabilities: i.capabilities }));
client.on("status", (s) => say({ event: "status", level: s.level, message: s.message }));
client.on("advertise", (list) => {
  for (const c of list) channels.set(c.topic, c);
  if (channels.size < Number(want) || subs.size) return;
  say({ event: "channels", channels: [...channels.values()] });
  subs.set(client.subscribe(channels.get("/robot_description").id), "/robot_description");
  jsSub = client.subscribe(channels.get("/joint_states").id);
  subs.set(jsSub, "/joint_states");
  client.advertise({ topic: "/boom/valve_command", encoding: "cdr",
                     schemaName: "std_msgs/msg/Float64" });
});
client.on("message", (m) => {
  const topic = subs.get(m.subscriptionId);
  if (done) { if (topic === "/joint_states") jsAfter++; return; }
  const data = Buffer.from(m.data.buffer, m.data.byteOffset, m.data.byteLength);
  if (topic === "/robot_description") urdf++;
  if (topic === "/joint_states") js++;
  if (urdf <= 1 && (topic === "/robot_description" || js <= 3))
    say({ event: "message", topic, data: data.toString("base64") });
  if (urdf >= 1 && js >= 20 && !done) {
    done = true;
    client.unsubscribe(jsSub);
    setTimeout(() => { jsAfter = 0; setTimeout(() => {
      say({ event: "unsubscribed", received_after: jsAfter }); client.close(); process.exit(0);
    }, 1000); }, 500);
  }
});
"""


@pytest.fixture(scope="module")
def ws_protocol_js():
    """Where @foxglove/ws-protocol 0.8.0 is installed (npm, once, into a cache directory)."""

    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        pytest.skip("node and npm are not on PATH (Foxglove's JS client needs them)")
    cache = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "loglo_ros" / (
        "foxglove-ws-protocol-0.8.0")
    cache.mkdir(parents=True, exist_ok=True)
    (cache / "package.json").write_text(json.dumps(JS_PACKAGE, indent=2) + "\n")
    (cache / "client.js").write_text(JS_CLIENT)
    installed = cache / "node_modules" / "@foxglove" / "ws-protocol" / "package.json"
    if not installed.exists() or json.loads(installed.read_text())["version"] != "0.8.0":
        proc = subprocess.run([npm, "install", "--no-audit", "--no-fund", "--loglevel=error"],
                              cwd=cache, capture_output=True, text=True, timeout=300)
        if proc.returncode != 0:
            pytest.skip(f"npm install of @foxglove/ws-protocol 0.8.0 failed (offline?): "
                        f"{proc.stderr[-500:]}")
    return node, cache


def _run_js(ws_protocol_js, port, mode, want):

    node, cache = ws_protocol_js
    proc = subprocess.run([node, "client.js", f"ws://127.0.0.1:{port}", mode, str(want)],
                          cwd=cache, capture_output=True, text=True, timeout=60)
    events = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    return proc, events


def test_foxglove_ws_protocol_as_shipped_is_refused_with_400(bridges, ws_protocol_js):
    proc, events = _run_js(ws_protocol_js, bridges.off, "legacy", 0)
    errors = [e["message"] for e in events if e["event"] == "error"]
    assert proc.returncode == 0 and errors, (proc.stdout, proc.stderr)
    assert "400" in errors[0]


def test_foxglove_ws_protocol_on_an_sdk_v1_socket_reads_decodes_and_is_refused_a_publish(
        bridges, ws_protocol_js):

    served = served_topics(ros.MISSING_OPTIONAL)
    proc, events = _run_js(ws_protocol_js, bridges.off, "sdk", len(served))
    assert proc.returncode == 0, (proc.stdout[-2000:], proc.stderr[-2000:])
    (info,) = [e for e in events if e["event"] == "serverInfo"]
    assert "clientPublish" not in info["capabilities"]
    (listed,) = [e["channels"] for e in events if e["event"] == "channels"]
    by_topic = {c["topic"]: c for c in listed}
    for s in served:
        ch = by_topic[bridges.rec.resolve_topic_name(s.name)]
        assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"], ch["schema"]) == (
            "cdr", "ros2msg", s.type, ros2msg_definition(s.type))
    got = {}
    for e in events:
        if e["event"] == "message":
            got.setdefault(e["topic"], []).append(base64.b64decode(e["data"]))
    String = ros.std_msgs.msg.String
    assert "<robot" in ros.deserialize(got["/robot_description"][0], String).data
    ch = by_topic["/joint_states"]
    decode = DecoderFactory().decoder_for("cdr", Schema(
        id=1, name=ch["schemaName"], encoding="ros2msg", data=ch["schema"].encode()))
    assert all(list(decode(d).name) == list(tp.JOINT_NAMES) for d in got["/joint_states"])
    statuses = [e for e in events if e["event"] == "status"]
    assert statuses and statuses[0]["level"] == 2 and "clientPublish" in statuses[0]["message"]
    (after,) = [e for e in events if e["event"] == "unsubscribed"]
    assert after["received_after"] == 0


def test_a_port_in_use_ends_the_node_with_one_line_naming_it(tmp_path):

    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        p = launch_node("foxglove_node", params={"port": port},
                        domain_id=held_domain("foxglove_busy_port"), log_dir=tmp_path)
        assert p.popen.wait(timeout=60) == 2
    last = p.log().strip().splitlines()[-1]
    assert last.startswith("foxglove_node: cannot serve on host '127.0.0.1' port "
                           f"{port} (parameters host, port)"), last
    assert "Traceback" not in p.log()
