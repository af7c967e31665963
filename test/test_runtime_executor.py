"""The single-threaded executor: one callback at a time, on the spinning thread; shutdown."""

import signal
import threading
import time

import pytest
from runtime_peers.harness import peer, runtime, spin_until, unique_domain, unique_topic

from loglo_ros.runtime import ExternalShutdownException, SingleThreadedExecutor


@pytest.fixture()
def rt():
    with runtime(unique_domain()) as module:
        yield module


def test_timers_and_subscriptions_interleave_without_overlap(rt) -> None:
    node = rt.Node("busy")
    js = rt.get_message("sensor_msgs/msg/JointState")
    topic = unique_topic("loop")
    pub = node.create_publisher(js, topic, 10)
    log: list[tuple[str, str, int]] = []
    inside: list[int] = []          # non-empty while a callback runs
    overlaps: list[str] = []

    def record(kind: str) -> None:
        if inside:
            overlaps.append(kind)
        inside.append(1)
        log.append(("enter", kind, threading.get_ident()))
        time.sleep(0.0005)  # widen the window in which an overlap would show
        log.append(("exit", kind, threading.get_ident()))
        inside.pop()

    def fast() -> None:
        record("fast")
        pub.publish(js(position=[1.0]))

    node.create_timer(0.001, fast)
    node.create_timer(0.003, lambda: record("slow"))
    node.create_subscription(js, topic, lambda m: record("sub"), 10)
    spin_until(node, lambda: sum(1 for e in log if e[:2] == ("exit", "sub")) >= 20, 20,
               "20 subscription callbacks")
    assert overlaps == []
    assert {tid for _, _, tid in log} == {threading.get_ident()}
    kinds = [k for e, k, _ in log if e == "enter"]
    assert {"fast", "slow", "sub"} <= set(kinds)
    for i in range(0, len(log), 2):  # strictly enter/exit pairs
        assert log[i][0] == "enter" and log[i + 1][0] == "exit" and log[i][1] == log[i + 1][1]
    node.destroy_node()


def test_timer_cancel_reset_and_period(rt) -> None:
    node = rt.Node("t")
    calls: list[float] = []
    timer = node.create_timer(0.01, lambda: calls.append(time.monotonic()))
    spin_until(node, lambda: len(calls) >= 3, 10, "3 timer calls")
    timer.cancel()
    assert timer.is_canceled()
    n = len(calls)
    for _ in range(5):
        rt.spin_once(node, timeout_sec=0.02)
    assert len(calls) == n
    timer.reset()
    assert not timer.is_canceled()
    spin_until(node, lambda: len(calls) >= n + 2, 10, "calls after reset")
    assert timer.timer_period_ns == 10_000_000
    node.destroy_timer(timer)
    node.destroy_node()


def test_spin_once_returns_after_its_timeout(rt) -> None:
    node = rt.Node("idle")
    t0 = time.monotonic()
    rt.spin_once(node, timeout_sec=0.05)
    assert 0.04 <= time.monotonic() - t0 < 2.0
    node.destroy_node()


def test_shutdown_from_another_thread_ends_spin_with_external_shutdown() -> None:
    with runtime(unique_domain()) as rt:
        node = rt.Node("spinner")
        started = threading.Event()
        node.create_timer(0.01, started.set)
        stopper = threading.Thread(target=lambda: (started.wait(10), rt.shutdown()))
        stopper.start()
        with pytest.raises(ExternalShutdownException):
            rt.spin(node)
        stopper.join(10)
        assert not rt.ok()


def test_an_executor_runs_several_nodes(rt) -> None:
    a, b = rt.Node("a"), rt.Node("b")
    hits: list[str] = []
    a.create_timer(0.005, lambda: hits.append("a"))
    b.create_timer(0.005, lambda: hits.append("b"))
    ex = SingleThreadedExecutor()
    ex.add_node(a)
    ex.add_node(b)
    end = time.monotonic() + 10
    while not ({"a", "b"} <= set(hits)) and time.monotonic() < end:
        ex.spin_once(timeout_sec=0.05)
    assert {"a", "b"} <= set(hits)
    ex.shutdown()
    a.destroy_node()
    b.destroy_node()


def test_sigint_raises_keyboard_interrupt_in_spin_and_shuts_down() -> None:
    domain = unique_domain()
    with peer("spin_until_sigint.py", domain=domain) as p:
        p.expect("spinning")
        p.proc.send_signal(signal.SIGINT)
        result = p.expect("stopped")
    assert result["exception"] == "KeyboardInterrupt"
    assert result["ok_after"] is False
