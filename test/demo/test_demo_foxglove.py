"""``loglo-ros demo --foxglove`` watched live by a headless Foxglove client (issue 22's judge).

Paper case 1 (the front tip-over): a client of the published WebSocket protocol
(``websockets``, test/foxglove_ws.py) connects while the demo runs, finds every topic
advertised with the schema the run's MCAP file carries, sees ``/tipover/warning`` go from
false to true, decodes ``/joint_states`` with the MCAP's own ``ros2msg`` definition, and is
refused a publish (client publish is off by default).
"""

import subprocess
import sys
import time

import pytest
from domains import held_domain
from foxglove_ws import SUBPROTOCOL, FoxgloveClient, free_port, wait_for_port
from mcap.reader import make_reader
from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory

from loglo_ros import ros
from loglo_ros.nodes.common import topics as tp
from loglo_ros.nodes.foxglove.bridge import served_topics


@pytest.fixture(scope="module")
def watched(tmp_path_factory):
    """Run the demo with --foxglove and a client on it; (client, demo process, out dir)."""
    out = tmp_path_factory.mktemp("demo_foxglove")
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "loglo_ros", "demo", "--scenario", "paper_case1_horizontal",
         "--speed", "2", "--no-plots", "--out", str(out), "--domain-id",
         str(held_domain("demo_foxglove")), "--foxglove", "--foxglove-port", str(port)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    client = None
    try:
        wait_for_port(port, 120.0, lambda: proc.poll() is None)  # a cold model compiles first
        client = FoxgloveClient(f"ws://127.0.0.1:{port}")
        want = len(served_topics(ros.MISSING_OPTIONAL))
        client.pump_until(lambda: len(client.channels) >= want, 10.0, "advertisements")
        channels = client.by_topic()
        client.subscribe(channels["/tipover/warning"]["id"])
        client.subscribe(channels["/joint_states"]["id"])
        client.advertise(1, "/boom/valve_command")
        client.publish(1, ros.serialize(ros.std_msgs.msg.Float64(data=1.0)))
        deadline = time.monotonic() + 120.0
        while proc.poll() is None and time.monotonic() < deadline:
            client.pump(0.1)
        client.pump(0.5)
        text, _ = proc.communicate(timeout=60)
        yield client, proc, text, out
    finally:
        if client is not None:
            client.close()
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def _sub_of(client, topic):
    """The subscription id the fixture took for ``topic`` (ids follow subscribe order)."""
    return {"/tipover/warning": 1, "/joint_states": 2}[topic]


def _mcap_schemas(out):
    with open(out / "recording.mcap", "rb") as f:
        summary = make_reader(f).get_summary()
    return {ch.topic: summary.schemas[ch.schema_id] for ch in summary.channels.values()}


def test_the_demo_ran_to_the_end_with_the_foxglove_node(watched):
    client, proc, text, out = watched
    assert proc.returncode == 0, text[-3000:]
    assert client.subprotocol == SUBPROTOCOL
    assert "live view for Foxglove on ws://127.0.0.1:" in text
    assert (out / "logs" / "foxglove_node.log").stat().st_size > 0


def test_every_topic_is_advertised_with_the_schema_of_the_recording(watched):
    client, _, _, out = watched
    recorded = _mcap_schemas(out)
    channels = client.by_topic()
    for s in served_topics(ros.MISSING_OPTIONAL):
        name = s.name if s.name.startswith("/") else "/" + s.name
        ch = channels[name]
        assert (ch["encoding"], ch["schemaEncoding"], ch["schemaName"]) == (
            "cdr", "ros2msg", s.type)
        if name in recorded:
            assert ch["schema"] == recorded[name].data.decode(), name
    assert "/joint_states" in recorded and "/tipover/warning" in recorded


def test_the_warning_goes_true_in_case_1(watched):
    client, _, _, _ = watched
    values = [ros.deserialize(d, ros.std_msgs.msg.Bool).data
              for d in client.received(_sub_of(client, "/tipover/warning"))]
    # true while the monitor's inputs are stale at start, false once samples flow, then
    # true again at the tip
    assert False in values, values
    assert True in values[values.index(False):], values


def test_joint_states_decode_with_the_mcap_definition(watched):
    client, _, _, out = watched
    mcap_schema = _mcap_schemas(out)["/joint_states"]
    decode = DecoderFactory().decoder_for("cdr", Schema(
        id=1, name=mcap_schema.name, encoding=mcap_schema.encoding, data=mcap_schema.data))
    received = client.received(_sub_of(client, "/joint_states"))
    assert len(received) > 100
    msgs = [decode(d) for d in received]
    assert all(list(m.name) == list(tp.JOINT_NAMES) for m in msgs)
    tilts = [m.position[0] for m in msgs]
    assert max(tilts) > 0.01  # case 1 tips over the front edge (base_tilt > 0)


def test_a_publish_is_refused_by_default_with_the_reason(watched):
    client, _, _, _ = watched
    assert "clientPublish" not in client.server_info["capabilities"]
    refusals = [s for s in client.statuses if s["level"] == 2]
    assert refusals and "clientPublish" in refusals[0]["message"]
