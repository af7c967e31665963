"""scenario_player end to end: a scenario's swing schedule on ``swing/valve_command``.

The player runs as its own process (as ``ros2 run`` starts it) on a private domain, in
wall-clock mode; this process subscribes to its valve commands (which also lets it start:
it waits for a subscriber on the boom and stick commands).
"""

import time

from domains import held_domain

from loglo_ros import ros
from loglo_ros.demo.launcher import launch_node, stop_all
from loglo_ros.nodes.common import topics as tp

Float64 = ros.std_msgs.msg.Float64

SWING = """
duration: 2.0
hydraulics: true
initial: {boom_angle_deg: 10.0, stick_angle_deg: -50.0, payload_mass: 0.0}
commands:
  swing: {interp: step, points: [[0.0, 0.6], [1.0, -0.4]]}
"""


def _scenario(tmp_path):
    p = tmp_path / "swing_live.yaml"
    p.write_text(SWING)
    return p


def test_allow_swing_plays_the_swing_schedule_then_neutral(tmp_path):
    domain = held_domain("player_swing")
    ros.init(args=[], domain_id=domain)
    node = ros.Node("player_probe")
    got = {name: [] for name in (tp.BOOM_COMMAND, tp.STICK_COMMAND, tp.SWING_COMMAND)}
    for name, values in got.items():
        node.create_subscription(Float64, name, lambda m, v=values: v.append(m.data),
                                 tp.qos_for(ros, name))
    proc = launch_node("scenario_player", params={"scenario": str(_scenario(tmp_path)),
                                                  "allow_swing": True, "exit_at_end": True},
                       domain_id=domain, log_dir=tmp_path)
    try:
        end = time.monotonic() + 60.0
        while proc.alive() and time.monotonic() < end:
            ros.spin_once(node, timeout_sec=0.01)
        deadline = time.monotonic() + 0.5   # the last messages in flight
        while time.monotonic() < deadline:
            ros.spin_once(node, timeout_sec=0.01)
        assert not proc.alive(), f"the player did not finish: ...{proc.log()[-600:]}"
        assert proc.popen.returncode == 0, proc.log()
        swing = got[tp.SWING_COMMAND]
        assert swing, f"no swing command arrived: ...{proc.log()[-600:]}"
        # the schedule in order: +0.6 for the first second, -0.4 after, neutral at the end
        assert set(swing) <= {0.6, -0.4, 0.0}, sorted(set(swing))
        assert swing.count(0.6) >= 20 and swing.count(-0.4) >= 20
        assert max(i for i, v in enumerate(swing) if v == 0.6) < swing.index(-0.4)
        assert swing[-1] == 0.0
        # boom and stick stay neutral, sent alongside
        assert set(got[tp.BOOM_COMMAND]) == {0.0} and set(got[tp.STICK_COMMAND]) == {0.0}
    finally:
        stop_all([proc])
        node.destroy_node()
        ros.try_shutdown()


def test_a_scenario_that_swings_is_refused_without_allow_swing(tmp_path):
    proc = launch_node("scenario_player", params={"scenario": str(_scenario(tmp_path))},
                       domain_id=held_domain("player_swing_refused"), log_dir=tmp_path)
    try:
        assert proc.popen.wait(timeout=60.0) == 2, proc.log()
        log = proc.log()
        assert "commands.swing" in log and "allow_swing:=true" in log, log
        assert "Traceback" not in log
    finally:
        stop_all([proc])
