"""foxglove_node's pure parts: the channel table and the client-publish policy."""

import math
import struct

import pytest

from loglo_ros import ros
from loglo_ros.nodes.common import topics as tp
from loglo_ros.nodes.foxglove.bridge import (
    ROBOT_DESCRIPTION,
    PublishPolicy,
    float64_from_cdr,
    served_topics,
)


def _f64(value):
    return ros.serialize(ros.std_msgs.msg.Float64(data=value))


def test_every_topic_of_the_table_is_served_with_its_type_and_the_urdf_last():
    served = served_topics()
    assert [s.name for s in served[:-1]] == [t.name for t in tp.TOPICS]
    assert [s.type for s in served[:-1]] == [t.type for t in tp.TOPICS]
    assert (served[-1].name, served[-1].type, served[-1].latched) == (
        ROBOT_DESCRIPTION, "std_msgs/msg/String", True)
    latched = {s.name for s in served if s.latched}
    assert latched == {t.name for t in tp.TOPICS if t.qos is tp.QosKind.LATCHED} | {
        ROBOT_DESCRIPTION}


def test_a_missing_message_package_leaves_its_topics_out():
    names = {s.name for s in served_topics(["tf2_msgs"])}
    assert tp.TF not in names and tp.JOINT_STATES in names


@pytest.mark.parametrize("value", [0.0, -1.0, 0.25, 1.0])
def test_float64_from_cdr_reads_what_the_runtime_writes(value):
    assert float64_from_cdr(_f64(value)) == value


def test_float64_from_cdr_reads_big_endian_and_names_bad_bytes():
    assert float64_from_cdr(b"\x00\x00\x00\x00" + struct.pack(">d", 0.5)) == 0.5
    with pytest.raises(ValueError, match="3 bytes"):
        float64_from_cdr(b"\x00\x01\x00")
    with pytest.raises(ValueError, match="encapsulation header 0007"):
        float64_from_cdr(b"\x00\x07\x00\x00" + bytes(8))


def test_off_refuses_every_advertisement_saying_why():
    policy = PublishPolicy(enabled=False, via_guard=False)
    valve, why = policy.advertise("/boom/valve_command", "cdr", "std_msgs/msg/Float64")
    assert valve is None and "client_publish:=false" in why


def test_on_accepts_the_two_valves_only_and_names_the_allowed_topics():
    policy = PublishPolicy(enabled=True, via_guard=False)
    assert policy.advertise("/boom/valve_command", "cdr", "std_msgs/msg/Float64")[0] == "boom"
    assert policy.advertise("/stick/valve_command", "cdr", "std_msgs/Float64")[0] == "stick"
    valve, why = policy.advertise("/payload_mass", "cdr", "std_msgs/msg/Float64")
    assert valve is None
    assert "/payload_mass" in why and "/boom/valve_command, /stick/valve_command" in why
    valve, why = policy.advertise("/boom/valve_command", "json", "std_msgs/msg/Float64")
    assert valve is None and "json" in why
    valve, why = policy.advertise("/boom/valve_command", "cdr", "std_msgs/msg/String")
    assert valve is None and "std_msgs/msg/String" in why


def test_the_targets_follow_the_guard_and_the_namespace():
    direct = PublishPolicy(enabled=True, via_guard=False, namespace="/m1")
    guarded = PublishPolicy(enabled=True, via_guard=True, namespace="/m1")
    assert direct.advertise("/m1/boom/valve_command", "cdr", "std_msgs/msg/Float64")[0] == "boom"
    assert direct.advertise("/boom/valve_command", "cdr", "std_msgs/msg/Float64")[0] is None
    assert direct.target("boom") == tp.BOOM_COMMAND
    assert guarded.target("stick") == tp.OPERATOR_STICK_COMMAND


@pytest.mark.parametrize("data, words", [
    (b"", "0 bytes"),
    (b"\x00\x01\x00\x00" + struct.pack("<d", 1.5), "1.5 refused"),
    (b"\x00\x01\x00\x00" + struct.pack("<d", math.nan), "nan refused"),
    (b"\x01\x01\x00\x00" + struct.pack("<d", 0.5), "not CDR"),
])
def test_a_bad_command_is_refused_with_the_reason(data, words):
    value, why = PublishPolicy.command(data)
    assert value is None and words in why


def test_a_good_command_passes_with_its_value():
    assert PublishPolicy.command(_f64(-0.5)) == (-0.5, "")
