"""A Fast DDS peer (Jazzy's default RMW is rmw_fastrtps_cpp) with sim_node and monitor_node.

``runtime_peers/fastdds_peer.cpp`` on Debian's Fast DDS 2.9 (libfastrtps-dev), its types
from fastddsgen (2.3) over the IDL generated from the rosbags Jazzy store, built with g++ in
the test's temporary directory. Its participant has rmw_fastrtps' LOCALHOST settings
(``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``: unicast discovery to 127.0.0.1 over 32
participant ports, shared memory + UDPv4). What works is pinned here and written in
docs/runtime.md ("Fast DDS").

Needs ``libfastrtps-dev``, ``fastddsgen`` and ``g++``; ``.ci/run`` installs them and sets
``LOGLO_ROS_REQUIRE_C_PEER=1``, under which their absence fails instead of skipping.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from runtime_peers import netns
from runtime_peers.harness import PEERS
from test_runtime_rmw_peers import ALSO_LOOPBACK, run_absence, run_graph

ROS_TYPES = ["sensor_msgs/msg/JointState", "std_msgs/msg/Float64", "std_msgs/msg/Bool",
             "std_msgs/msg/String"]
HEADER = Path("/usr/include/fastdds/dds/domain/DomainParticipant.hpp")


def _missing() -> str:
    need = [t for t in ("fastddsgen", "g++") if shutil.which(t) is None]
    if not HEADER.exists():
        need.append("/usr/include/fastdds (libfastrtps-dev)")
    return ", ".join(need)


MISSING = _missing()
if MISSING and os.environ.get("LOGLO_ROS_REQUIRE_C_PEER") == "1":
    raise RuntimeError(f"LOGLO_ROS_REQUIRE_C_PEER=1 but missing: {MISSING}")
REASON = MISSING and f"the Fast DDS peer cannot be built, missing: {MISSING} (apt-get " \
    "install libfastrtps-dev fastddsgen g++, or run .ci/run)"
if REASON:
    print(f"test_runtime_fastdds_peer: skipped: {REASON}")
NETNS = netns.unavailable()
pytestmark = [pytest.mark.skipif(bool(REASON), reason=REASON or "Fast DDS peer buildable"),
              pytest.mark.skipif(bool(NETNS), reason=NETNS or "namespaces available")]


@pytest.fixture(scope="module")
def fastdds_peer(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("fastdds_peer")
    idl = out / "ros_types.idl"
    subprocess.run([sys.executable, str(PEERS / "ros_idl.py"), "--no-final", str(idl),
                    *ROS_TYPES], check=True, timeout=120)
    for cmd in (["fastddsgen", "-replace", "-d", str(out), str(idl)],
                ["g++", "-std=c++17", "-O1", "-o", str(out / "fastdds_peer"),
                 str(PEERS / "fastdds_peer.cpp"), str(out / "ros_types.cxx"),
                 str(out / "ros_typesPubSubTypes.cxx"), f"-I{out}", "-lfastrtps", "-lfastcdr"]):
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, cwd=out)
        assert r.returncode == 0, f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}"
    return out / "fastdds_peer"


def _run(tmp_path, peer, veth, node_env=None, peer_env=None):
    run_graph(tmp_path, veth, peer_argv=[str(peer), "1.0"], peer_script="fastdds_peer",
              node_env=node_env, peer_env=peer_env)


def test_fastdds_localhost_peer_and_our_nodes_talk_on_a_loopback_only_host(tmp_path,
                                                                            fastdds_peer):
    _run(tmp_path, fastdds_peer, veth=False)


@pytest.mark.parametrize("node_env", [{"CYCLONEDDS_URI": ALSO_LOOPBACK},
                                      {"LOGLO_ROS_LOOPBACK_ONLY": "1"}],
                         ids=["also_loopback_uri", "strict_loopback_only"])
def test_fastdds_localhost_peer_needs_our_nodes_on_loopback_too_with_a_network_interface(
        tmp_path, fastdds_peer, node_env):
    """rmw_fastrtps LOCALHOST sends discovery to 127.0.0.1 only (Fast DDS also turns its own
    interface addresses into 127.0.0.1); Cyclone 11 drops participant announcements that
    arrive on an interface it did not select, and with rmw's fragment it selects the veth
    end, not lo. Either setting on our side makes lo one of our interfaces."""
    _run(tmp_path, fastdds_peer, veth=True, node_env=node_env)


#: Fast DDS 2.9.1's (Debian bookworm) assertion, seen with SUBNET on both sides since
#: monitor_node reads the valve commands too (docs/runtime.md): some runs, not every run.
FASTDDS_STATISTICS_ABORT = "OutputTrafficManager.hpp:87"


def test_fastdds_and_our_nodes_talk_with_subnet_discovery_on_both_sides(tmp_path,
                                                                         fastdds_peer):
    """Both ways with SUBNET on both sides, or the peer's own known abort (an xfail naming it).

    The Fast DDS 2.9.1 peer sometimes aborts on an assertion in its statistics module; that
    abort, and only it, is an expected failure: any other failure fails, and a run without
    it is held to the full exchange.
    """
    subnet = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}
    try:
        _run(tmp_path, fastdds_peer, veth=True, node_env=subnet, peer_env=subnet)
    except AssertionError as exc:
        if FASTDDS_STATISTICS_ABORT not in str(exc):
            raise
        pytest.xfail("Fast DDS 2.9.1 (Debian bookworm) aborted in its statistics module "
                     "(OutputTrafficManager.hpp:87 set_statistics_message_data: Assertion "
                     "'it != collection_.end()'), not a refusal of our data (docs/runtime.md)")


def test_fastdds_localhost_peer_and_our_default_nodes_see_nothing_of_each_other(
        tmp_path, fastdds_peer):
    """What does not work, measured: the defaults on both sides with a network interface."""
    run_absence(tmp_path, peer_argv=[str(fastdds_peer), "1.0"], peer_script="fastdds_peer")
