"""teleop_node in a real terminal (tmux): keys sent, the status line read off the screen.

sim_node and monitor_node run as separate processes on a private domain; the teleop runs in
a detached tmux session (a real pty, so cbreak mode and the in-place status line are the
ones an operator sees). Keys go in with ``tmux send-keys``, the screen comes back with
``tmux capture-pane``; this process records the topics. tmux must be installed (the CI image
installs it: apt-get install -y tmux).
"""

import os
import re
import shutil
import subprocess
import sys
import time

import pytest
from domains import held_domain

from loglo_ros import ros
from loglo_ros.demo.launcher import launch_node, spin_until, stop_all
from loglo_ros.demo.recorder import Recorder

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def _tmux(*args, check=True):
    return subprocess.run(["tmux", *args], capture_output=True, text=True, timeout=10,
                          check=check)


@pytest.fixture
def teleop_session(request, tmp_path):
    assert shutil.which("tmux"), "tmux is needed for this test (apt-get install -y tmux)"
    domain = held_domain(request.node.name)
    ros.init(args=[], domain_id=domain)
    rec = Recorder(keep_records=False)
    procs = [launch_node("monitor_node", params={"stale_periods": 25}, domain_id=domain,
                         log_dir=tmp_path),
             launch_node("sim_node", domain_id=domain, log_dir=tmp_path)]
    spin_until(rec, lambda: rec.js_stamp is not None and "/tipover/state" in rec.latest,
               timeout=90.0, procs=procs, what="sim_node and monitor_node to come up")
    session = f"loglo_teleop_{os.getpid()}"
    cmd = (f"cd {REPO} && env ROS_DOMAIN_ID={domain} PYTHONPATH={REPO} COLUMNS=220 "
           f"{sys.executable} -m loglo_ros.nodes.teleop.node; sleep 30")
    _tmux("new-session", "-d", "-s", session, "-x", "220", "-y", "20", cmd)
    yield rec, session, procs
    _tmux("kill-session", "-t", session, check=False)
    stop_all(procs)
    rec.destroy_node()
    ros.try_shutdown()


def _screen(session):
    return _tmux("capture-pane", "-p", "-t", session).stdout


def _wait_screen(rec, session, pattern, timeout=30.0, keys=None):
    """Spin the recorder until the screen matches ``pattern`` (sending ``keys`` meanwhile)."""
    end = time.monotonic() + timeout
    while True:
        screen = _screen(session)
        m = re.search(pattern, screen)
        if m:
            return m, screen
        assert time.monotonic() < end, f"screen never showed {pattern!r}:\n{screen}"
        if keys:
            _tmux("send-keys", "-t", session, "-l", keys)
        t = time.monotonic() + 0.05
        while time.monotonic() < t:
            ros.spin_once(rec, timeout_sec=0.01)


def test_the_status_line_shows_the_machine_and_the_commands_sent(teleop_session):
    rec, session, procs = teleop_session
    _wait_screen(rec, session, r"Moving the boom, stick and swing")
    # the status line, fed by the monitor's topics
    m, screen = _wait_screen(rec, session,
                             r"keys \| scale b0\.50 s0\.50 w0\.50 \| "
                             r"sent b\+0\.00 s\+0\.00 w\+0\.00 \| "
                             r"tilt \+0\.00deg \| Mf (\d+)kNm \| -Mr (\d+)kNm \| "
                             r"monitor (stable|warning)")
    assert int(m.group(1)) > 0 and int(m.group(2)) > 0
    q0 = rec.values("/joint_states").v[-1][0][1]
    # hold "i" (boom up): the keys repeat as a held key does, the line shows what is sent
    m, screen = _wait_screen(rec, session, r"sent b\+0\.50 s\+0\.00 w\+0\.00", keys="iii")
    _wait_screen(rec, session, r"sent b\+0\.50", keys="iii")
    end = time.monotonic() + 1.5
    while time.monotonic() < end:
        _tmux("send-keys", "-t", session, "-l", "i")
        t = time.monotonic() + 0.05
        while time.monotonic() < t:
            ros.spin_once(rec, timeout_sec=0.01)
    assert rec.values("/joint_states").v[-1][0][1] > q0 + 0.005, "the boom did not rise"
    # released: back to zero on the same line (updated in place: one status line on screen)
    _, screen = _wait_screen(rec, session, r"sent b\+0\.00 s\+0\.00 w\+0\.00")
    # the swing key "h" swings left (> 0): the line shows the swing sent (";", which tmux
    # reads as its command separator, is covered by the pipe test in test_teleop_node.py)
    _wait_screen(rec, session, r"sent b\+0\.00 s\+0\.00 w\+0\.50", keys="hhh")
    _wait_screen(rec, session, r"sent b\+0\.00 s\+0\.00 w\+0\.00")
    assert len([ln for ln in screen.splitlines() if "| scale " in ln]) == 1, screen
    # the speed keys change the scales shown
    _tmux("send-keys", "-t", session, "-l", "q")
    _wait_screen(rec, session, r"scale b0\.55 s0\.55 w0\.55")
    # a quiet monitor: its latched state last changed seconds ago, and it still reads
    # (the margins beat for it), for longer than the line's 1 s staleness
    end = time.monotonic() + 2.5
    while time.monotonic() < end:
        _, screen = _wait_screen(rec, session, r"monitor (stable|warning) \|")
    # a silent monitor reads "?" (margins and /diagnostics gone: within monitor_timeout, 3 s)
    procs[0].popen.kill()
    procs[0].popen.wait(timeout=10)
    _wait_screen(rec, session, r"Mf \? \| -Mr \? \| monitor \? \|", timeout=10.0)
    # Ctrl-C quits cleanly: the shell's "sleep 30" follows, the status line is left behind
    _tmux("send-keys", "-t", session, "C-c")
    _wait_screen(rec, session, r"scale b0\.55 s0\.55 w0\.55[^\n]*\n")
