"""On the wire, between processes: what a plain Cyclone DDS peer with ROS 2 IDL sees and sends."""

from runtime_peers.harness import peer, runtime, spin_until, unique_domain, unique_topic


def test_sample_from_bare_cyclonedds_peer_reaches_our_subscription() -> None:
    domain = unique_domain()
    topic = "/" + unique_topic("bare_to_us")
    with runtime(domain) as rt:
        node = rt.Node("listener")
        js_type = rt.get_message("sensor_msgs/msg/JointState")
        got: list = []
        node.create_subscription(js_type, topic, got.append, 10)
        with peer("bare_cyclone_peer.py", "pub", topic, "3", domain=domain) as p:
            p.expect("matched")
            spin_until(node, lambda: len(got) >= 3, 15, "3 JointState from the bare peer")
        assert [m.name for m in got] == [["j0"], ["j1"], ["j2"]]
        assert [m.position for m in got] == [[0.0], [1.0], [2.0]]
        assert got[2].velocity == [0.5] and got[2].effort == []
        assert got[2].header.frame_id == "base"
        assert (got[2].header.stamp.sec, got[2].header.stamp.nanosec) == (2, 7)
        node.destroy_node()


def test_bare_cyclonedds_peer_receives_ours_and_sees_rmw_names_and_qos() -> None:
    domain = unique_domain()
    topic = "/" + unique_topic("us_to_bare")
    with runtime(domain) as rt, peer("bare_cyclone_peer.py", "sub", topic, domain=domain) as p:
        p.expect("ready")
        node = rt.Node("talker")
        js_type = rt.get_message("sensor_msgs/msg/JointState")
        pub = node.create_publisher(js_type, topic, 10)
        writer = p.expect("writer")
        spin_until(node, lambda: pub.get_subscription_count() >= 1, 15, "the bare reader")
        pub.publish(js_type(name=["boom"], position=[0.25]))
        msg = p.expect("msg")
        node.destroy_node()
    assert msg["data"]["name"] == ["boom"] and msg["data"]["position"] == [0.25]
    assert writer["topic"] == "rt" + topic
    assert writer["type"] == "sensor_msgs::msg::dds_::JointState_"
    qos = writer["qos"]
    assert "Policy.Reliability.Reliable(max_blocking_time=9223372036854775807)" in qos
    assert "Policy.Durability.Volatile" in qos
    assert "Policy.History.KeepLast(depth=10)" in qos
    assert "Policy.WriterDataLifecycle(autodispose=False)" in qos
    assert any(q.startswith("Policy.Userdata(data=b'typehash=RIHS01_") for q in qos)


def test_two_runtime_processes_exchange_messages_over_localhost() -> None:
    domain = unique_domain()
    topic = "/" + unique_topic("proc_to_proc")
    with peer("ros_peer.py", "sub", "--topic", topic, domain=domain) as sub, \
            peer("ros_peer.py", "pub", "--topic", topic, "--count", "4", domain=domain) as pub:
        sub.expect("ready")
        pub.expect("done")
        positions = [sub.expect("msg")["data"]["position"] for _ in range(4)]
    assert positions == [[0.0], [1.0], [2.0], [3.0]]
