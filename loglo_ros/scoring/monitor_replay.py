"""The monitor core run offline over a simulated trajectory (no ROS, deterministic).

:func:`replay` feeds the columns of a run (:class:`loglo_ros.model.runner.RunResult.columns`,
or a ``trajectory.csv`` read back) to a :class:`~loglo_ros.nodes.monitor.pipeline.MonitorPipeline`
sample by sample, as the live node would receive them: a JointState of base_tilt, boom and
stick (positions and velocities), the valve commands and the line pressures of the same
sample, the payload when it changes. The arrival clock is the stamp, so staleness never
fires and the same columns always give the same outputs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from types import SimpleNamespace
from typing import TYPE_CHECKING, Any

from ..nodes.monitor.inputs import Rejection
from ..nodes.monitor.lookahead import Forecast
from ..nodes.monitor.pipeline import MonitorConfig, MonitorPipeline, Output
from .timelines import Column

if TYPE_CHECKING:
    from ..model.params import Machine

_PRESSURES = ("boom_p_in", "boom_p_out", "stick_p_in", "stick_p_out")


def joint_state(t: float, tilt: float, q4: float, q5: float, v4: float, v5: float,
                tilt_rate: float = 0.0, swing: tuple[float, float] | None = None) -> Any:
    """A duck-typed sensor_msgs/JointState of (base_tilt, boom, stick) at stamp ``t`` (s).

    ``swing``: (angle rad, rate rad/s) of a ``swing`` joint, appended when given (a 3D run).
    """
    sec = int(t // 1)
    nsec = int(round((t - sec) * 1e9))
    if nsec >= 10**9:
        sec, nsec = sec + 1, nsec - 10**9
    names, pos, vel = ["base_tilt", "boom", "stick"], [tilt, q4, q5], [tilt_rate, v4, v5]
    if swing is not None:
        names.append("swing")
        pos.append(swing[0])
        vel.append(swing[1])
    return SimpleNamespace(
        header=SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nsec)),
        name=names, position=pos, velocity=vel, effort=[])


def replay(machine: Machine, columns: Mapping[str, Column], *,
           cfg: MonitorConfig | None = None, pipeline: MonitorPipeline | None = None,
           commands: bool = True, pressures: bool = True, announce_payload: bool = True,
           forecasts: list[Forecast] | None = None) -> list[Output]:
    """Run the monitor over ``columns``; one :class:`Output` per accepted sample.

    ``columns`` needs ``t``, ``base_tilt``, ``boom_angle``, ``stick_angle``, ``boom_rate``,
    ``stick_rate``; ``swing_angle`` and ``swing_rate`` are fed as the ``swing`` joint when
    present (a 3D run); ``boom_command``/``stick_command`` are fed when present (and
    ``commands``), the four line pressures ``boom_p_in`` ... ``stick_p_out`` when present
    (and ``pressures``), ``payload_mass`` when it changes (and ``announce_payload``; without
    it the monitor weighs the load from the pressures, as on a machine that announces none:
    each :class:`Output` carries ``load_utilisation``, ``estimated_payload`` and the
    ``payload_mass`` it used). ``cfg`` defaults to the monitor's
    defaults with the tilt read from the joint states and the first sample's payload. The
    look-ahead runs after each sample when due (:meth:`MonitorPipeline.predict`); each new
    forecast is appended to ``forecasts`` when a list is given.
    """
    cols = columns
    n = len(cols["t"])
    if pipeline is None:
        if cfg is None:
            m0 = float(cols["payload_mass"][0]) if "payload_mass" in cols else 0.0
            cfg = MonitorConfig(tilt_source="joint_states", payload_mass=m0)
        pipeline = MonitorPipeline(machine, cfg)
    outs: list[Output] = []
    payload = None
    for i in range(n):
        t = float(cols["t"][i])
        if announce_payload and "payload_mass" in cols:
            m = float(cols["payload_mass"][i])
            if m != payload:
                pipeline.on_payload(m)
                payload = m
        if commands:
            for c in ("boom", "stick"):
                key = f"{c}_command"
                if key in cols:
                    pipeline.on_command(c, float(cols[key][i]), t)
        swing = ((float(cols["swing_angle"][i]), float(cols["swing_rate"][i]))
                 if "swing_angle" in cols else None)
        msg = joint_state(t, float(cols["base_tilt"][i]), float(cols["boom_angle"][i]),
                          float(cols["stick_angle"][i]), float(cols["boom_rate"][i]),
                          float(cols["stick_rate"][i]), swing=swing)
        if pipeline.cfg.tilt_source == "base_tilt":
            pipeline.on_tilt_value(float(cols["base_tilt"][i]), t)
        if pressures and all(k in cols for k in _PRESSURES):
            pipeline.on_pressures([float(cols[k][i]) for k in _PRESSURES], t)
        out = pipeline.on_joint_state(msg, None, t)
        if isinstance(out, Rejection):
            continue
        f, changed = pipeline.predict(t)
        if f is not None and forecasts is not None:
            forecasts.append(f)
        if changed:  # the look-ahead raised caution on this sample
            out = dataclasses.replace(out, state=pipeline.state, warning=pipeline.warning,
                                      changed=True)
        outs.append(out)
    return outs


def state_changes(outs: Sequence[Output]) -> list[tuple[float, str]]:
    """(stamp s, new state) at each change of ``tipover/state`` in ``outs``."""
    res: list[tuple[float, str]] = []
    for o in outs:
        if not res or res[-1][1] != o.state.value:
            res.append((o.t, o.state.value))
    return res
