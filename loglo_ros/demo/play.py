"""One live demo run: the nodes' parameters for a scenario and the run itself."""

from __future__ import annotations

import socket
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .. import ros
from ..model.scenario import load_scenario
from ..nodes.common import topics as tp
from ..nodes.player.core import check_playable
from ..paths import scenario_file
from .launcher import NodeProcess, launch_node, spin_until, stop_all


@dataclass(frozen=True)
class DemoPlan:
    """The nodes' parameters for one demo run.

    ``guard``: guard_node's (None: no guard); ``foxglove``: foxglove_node's (None: none).
    """

    sim: dict[str, Any]
    monitor: dict[str, Any]
    player: dict[str, Any]
    duration: float
    sim_time: bool
    guard: dict[str, Any] | None = None
    foxglove: dict[str, Any] | None = None


def plan(scenario_name: str, *, speed: float, rate: float = 100.0,
         monitor: Mapping[str, Any] | None = None, guard: bool = False,
         foxglove_port: int | None = None) -> DemoPlan:
    """Parameters of sim_node, monitor_node and scenario_player for ``scenario_name``.

    The simulator takes the scenario's initial state and starts on the first command; off
    real time (``speed`` != 1) it publishes ``/clock`` and the others follow it.
    ``monitor`` overrides monitor_node parameters; ``guard`` adds guard_node's (the
    scenario's machine, slope and payload); ``foxglove_port`` adds foxglove_node's (its
    client publish off, its valve commands through the guard when one runs).
    """
    path = scenario_file(scenario_name)
    sc = load_scenario(path)
    check_playable(sc)
    sim_time = speed != 1.0
    sim = {"scenario": str(path), "real_time_factor": float(speed),
           "publish_rate_hz": float(rate), "start_on_command": True}
    mon = {"machine_file": str(sc.machine_file), "slope": float(sc.slope),
               "initial_payload_mass": float(sc.payload_mass),
               "expected_rate_hz": float(rate), "stale_periods": 10,
               "accel_filter_window": 0.035, "use_sim_time": sim_time}
    mon.update(monitor or {})
    player = {"scenario": str(path), "speed": 1.0, "use_sim_time": sim_time}
    grd = ({"machine_file": str(sc.machine_file), "slope": float(sc.slope),
            "initial_payload_mass": float(sc.payload_mass), "use_sim_time": sim_time}
           if guard else None)
    fox = (None if foxglove_port is None else
           {"port": int(foxglove_port), "via_guard": guard})
    return DemoPlan(sim, mon, player, sc.duration, sim_time, grd, fox)


def port_open(port: int, host: str = "127.0.0.1") -> bool:
    """True when ``host:port`` accepts a TCP connection now."""
    try:
        socket.create_connection((host, port), timeout=0.2).close()
    except OSError:
        return False
    return True


@dataclass(frozen=True)
class PlayResult:
    """How a live run ended: each node's exit code, and whether the player finished."""

    exit_codes: dict[str, int]
    completed: bool


def play(rec: Any, pl: DemoPlan, *, domain_id: int, log_dir: Path | None, timeout: float,
         on_update: Any = None, tail: float = 0.5) -> PlayResult:
    """Run one scenario live: monitor and simulator first, the player once they are up.

    With a guard in the plan, guard_node starts before the player and the player's
    commands are remapped onto the operator topics, so the guard drives the valves.

    ``rec`` (a :class:`Recorder` on the same domain) is spun throughout; ``on_update(t0)``
    is called after each spin once samples flow (``t0``: stamp of the first joint state).
    Returns when the player has finished (plus ``tail`` seconds of recording) or after
    ``timeout`` wall seconds; every child process is stopped on the way out, whatever
    happens (Ctrl-C included).
    """
    procs: list[NodeProcess] = []
    completed = False
    codes: dict[str, int] = {}
    t_start = time.monotonic()
    try:
        procs.append(launch_node("monitor_node", params=pl.monitor, domain_id=domain_id,
                                 log_dir=log_dir))
        procs.append(launch_node("sim_node", params=pl.sim, domain_id=domain_id,
                                 log_dir=log_dir))
        # The player starts once the simulator and the monitor are up (their latched
        # topics arrived), so the run is recorded from its first sample.
        spin_until(rec, lambda: ("/model/phase" in rec.latest
                                 and "/tipover/state" in rec.latest), procs=procs,
                   timeout=60.0, what="the simulator and the monitor to come up")
        if pl.foxglove is not None:  # the live view is up before the run starts
            procs.append(launch_node("foxglove_node", params=pl.foxglove, domain_id=domain_id,
                                     log_dir=log_dir))
            port = int(pl.foxglove["port"])
            spin_until(rec, lambda: port_open(port), procs=procs, timeout=60.0,
                       what=f"foxglove_node to listen on port {port}")
        remaps: list[tuple[str, str]] = []
        if pl.guard is not None:  # the player becomes the operator; the guard drives
            procs.append(launch_node("guard_node", params=pl.guard, domain_id=domain_id,
                                     log_dir=log_dir))
            spin_until(rec, lambda: "/guard/state" in rec.latest, procs=procs, timeout=60.0,
                       what="the guard to come up")
            remaps = [(tp.BOOM_COMMAND, tp.OPERATOR_BOOM_COMMAND),
                      (tp.STICK_COMMAND, tp.OPERATOR_STICK_COMMAND)]
        player = launch_node("scenario_player", params=pl.player, domain_id=domain_id,
                             log_dir=log_dir, remaps=remaps)
        procs.append(player)
        t0: float | None = None
        while time.monotonic() - t_start < timeout:
            ros.spin_once(rec, timeout_sec=0.02)
            if t0 is None and rec.js_stamp is not None:
                t0 = rec.js_stamp
            if t0 is not None and on_update is not None:
                on_update(t0)
            if not player.alive():
                completed = player.popen.returncode == 0
                if not completed:
                    raise RuntimeError(f"scenario_player failed (code "
                                       f"{player.popen.returncode}): ...{player.log()[-800:]}")
                break
            for p in procs:
                if not p.alive() and p is not player:
                    raise RuntimeError(f"{p.name} exited early (code {p.popen.returncode}):"
                                       f" ...{p.log()[-800:]}")
        end = time.monotonic() + tail
        while time.monotonic() < end:
            ros.spin_once(rec, timeout_sec=0.02)
    finally:
        codes = stop_all(procs)
    return PlayResult(codes, completed)
