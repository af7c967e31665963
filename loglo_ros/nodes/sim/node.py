"""sim_node: the hybrid log-loader model integrated live and published as sensor topics.

The node owns a :class:`loglo_ros.model.hybrid.simulator.Simulator` and advances it, tick by tick,
to the simulated time the wall clock says it should have reached (``real_time_factor``
simulated seconds per wall second; the Simulator integrates with its own adaptive step and
events in between). At each tick (``publish_rate_hz`` ticks per *simulated* second) it
publishes, in this order: ``/clock`` (when off wall time), ``joint_states``, ``base_tilt``,
``imu/data``, ``hydraulics/pressures``, ``/tf`` (world -> base_footprint) and, on change,
the latched ``model/phase``.

Inputs: ``boom/valve_command``, ``stick/valve_command`` (std_msgs/Float64 in [-1, 1]),
``payload_mass`` (kg) and ``sim/reset`` (std_msgs/Empty).

Time. With ``real_time_factor`` = 1 stamps are wall-clock times (the model's t = 0 is the
moment the run starts). Otherwise the node publishes ``/clock`` and stamps with the
simulated time itself; other nodes follow it with ``use_sim_time``. A reset restarts the
model, not the clock: time never goes backwards on the node's topics.

Fail safe (issue 5): see :mod:`loglo_ros.nodes.sim.core` for the command rules; an
integrator failure or a state the model cannot describe (``both_lift``, ``overturned``)
puts the node in a fault state: it stops integrating, keeps publishing the last valid
state (diagnostics ERROR, the fault named) and recovers on ``sim/reset``. No non-finite
number is ever published.
"""

from __future__ import annotations

import dataclasses
import math
import sys
import time
from pathlib import Path
from typing import Any

from ... import ros
from ...errors import ConfigError
from ...model.hybrid.records import SimState
from ...model.hybrid.simulator import Simulator
from ...model.params import Machine, load_machine
from ...model.scenario import check_in_limits, load_scenario, planar_only
from ...paths import default_machine_file, scenario_file
from ..common import topics as tp
from ..common.diagnostics import StatusWrapper, Updater, to_msg
from ..common.schema import Values
from ..common.support import run_node
from .core import (
    CommandChannel,
    IssueLog,
    Pacer,
    SimStart,
    check_payload,
    machine_rules,
    scenario_start,
    time_msg_parts,
)
from .params import SIM_NODE
from .sensors import Readings, SensorModel
from .status import SimView, fill_status
from .supervisor import Advance, FaultSupervisor

std_msgs = ros.std_msgs
sensor_msgs = ros.sensor_msgs
geometry_msgs = ros.geometry_msgs
tf2_msgs = ros.tf2_msgs
rosgraph_msgs = ros.rosgraph_msgs
diagnostic_msgs = ros.diagnostic_msgs
builtin_interfaces = ros.builtin_interfaces

# Commands accepted at once above max_command_rate_hz (the token bucket's size): a whole
# burst of a sane source's queue (depth 10) and then some.
_COMMAND_BURST = 50


class SimNode(ros.Node):
    """The live simulator node (parameters: :data:`loglo_ros.nodes.sim.params.SIM_NODE`)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("sim_node", **kwargs)
        self.params = v = SIM_NODE.declare(
            self, defaults={"publish_clock": lambda d: d.real_time_factor != 1.0})
        self.rtf = v.real_time_factor
        self.publish_clock = v.publish_clock
        self.world_frame = v.world_frame
        self.base_frame = v.frame_prefix + v.base_frame
        self.imu_frame = v.frame_prefix + v.imu_frame
        self.start = SIM_NODE.config(SimStart, v)
        machine_file = v.machine_file
        if v.scenario:
            machine_file = machine_file or self._apply_scenario(v.scenario)
        path = Path(machine_file) if machine_file else default_machine_file()
        t_machine = time.perf_counter()   # the model's start-up: machine file to first advance
        self.machine: Machine = load_machine(path)
        s = self.start
        self.get_logger().info(
            f"machine {path}; slope {math.degrees(s.slope):.2f} deg; start boom "
            f"{math.degrees(s.initial_boom_angle):.1f} deg, stick "
            f"{math.degrees(s.initial_stick_angle):.1f} deg, payload "
            f"{s.initial_payload_mass:g} kg; {v.publish_rate_hz:g} Hz, real-time factor "
            f"{self.rtf:g}")
        self._check_start(bool(v.scenario))

        self.pacer = Pacer(rate_hz=v.publish_rate_hz, rtf=self.rtf)
        self.sensors = SensorModel(front_x=self.machine.edges.front[0],
                                   rear_x=self.machine.edges.rear[0],
                                   gravity=self.machine.gravity, dt=self.pacer.dt,
                                   origin=(v.origin[0], v.origin[1], v.origin[2]))
        self.channels = {c: CommandChannel(c, timeout=v.command_timeout,
                                           max_rate_hz=v.max_command_rate_hz,
                                           burst=_COMMAND_BURST) for c in ("boom", "stick")}
        self.issue_log = IssueLog()
        self.payload_issues = 0
        self.ticks = 0
        self.t_epoch = 0.0
        self.t_node = 0.0          # simulated time of the last served tick (s)
        self._started = False
        self._last_phase: str | None = None
        self.supervisor = FaultSupervisor(self._new_simulator(0.0),
                                          hydraulics=self.start.hydraulics)
        self.slope = self.start.slope  # of the running model (rad): a change waits the reset
        if self._sim.compiled:
            # compile the model (or load it from numba's disk cache) now, not in the first tick
            w0 = time.perf_counter()
            self._sim.copy().advance_to(0.05)
            t_ready = time.perf_counter()
            self.get_logger().info(f"compiled model ready in {t_ready - w0:.2f} s "
                                   f"({t_ready - t_machine:.2f} s from the machine file)")

        def pub(msg_type: Any, topic: str) -> Any:
            return self.create_publisher(msg_type, topic, tp.qos_for(ros, topic))

        def sub(msg_type: Any, topic: str, callback: Any) -> None:
            self.create_subscription(msg_type, topic, callback, tp.qos_for(ros, topic))

        self.pub_js = pub(sensor_msgs.msg.JointState, tp.JOINT_STATES)
        self.pub_tilt = pub(std_msgs.msg.Float64, tp.BASE_TILT)
        self.pub_imu = pub(sensor_msgs.msg.Imu, tp.IMU)
        self.pub_p = pub(std_msgs.msg.Float64MultiArray, tp.PRESSURES)
        self.pub_phase = pub(std_msgs.msg.String, tp.PHASE)
        self.pub_tf = pub(tf2_msgs.msg.TFMessage, tp.TF)
        self.pub_clock = pub(rosgraph_msgs.msg.Clock, tp.CLOCK) if self.publish_clock else None
        self.pub_diag = pub(diagnostic_msgs.msg.DiagnosticArray, tp.DIAGNOSTICS)
        sub(std_msgs.msg.Float64, tp.BOOM_COMMAND, lambda m: self._on_command("boom", m))
        sub(std_msgs.msg.Float64, tp.STICK_COMMAND, lambda m: self._on_command("stick", m))
        sub(std_msgs.msg.Float64, tp.PAYLOAD_MASS, self._on_payload)
        sub(std_msgs.msg.Empty, tp.SIM_RESET, self._on_reset)
        self.updater = Updater(self.get_name(), self._publish_diagnostics,
                               period=v.diagnostic_period, hardware_id=v.hardware_id,
                               node=self.get_fully_qualified_name())
        self.updater.add("simulator", self._diagnose)
        self._publish_phase(self.last_valid.phase.value)
        if not v.start_on_command:
            self._start()
        else:
            self.get_logger().info("waiting for the first valve command to start")
        self.timer = self.create_timer(self.pacer.wall_period, self._tick)
        self.add_on_set_parameters_callback(SIM_NODE.callback(
            self, self._apply_params, extra=machine_rules(self.machine)))

    # -- the supervisor's state, as the node's --------------------------------------------
    @property
    def _sim(self) -> Any:
        return self.supervisor.sim

    @_sim.setter
    def _sim(self, sim: Any) -> None:
        self.supervisor.sim = sim

    @property
    def last_valid(self) -> SimState:
        """The state published: the last valid one (flagged where the model stopped)."""
        return self.supervisor.last_valid

    @property
    def fault(self) -> str | None:
        """Why the node stopped integrating, None while it runs."""
        return self.supervisor.fault

    # -- set-up ---------------------------------------------------------------------------
    def _apply_scenario(self, name: str) -> str:
        """Take the initial state, slope and hydraulics from a scenario; its machine file."""
        sc = load_scenario(scenario_file(name))
        planar_only(sc, "sim_node")
        self.start = scenario_start(sc)
        self.get_logger().info(f"initial state, slope and machine from scenario {sc.name!r} "
                               f"(overrides the initial_*, slope and hydraulics parameters)")
        return str(sc.machine_file)

    def _check_start(self, from_scenario: bool) -> None:
        """The initial state within the machine's limits (ConfigError naming the key)."""
        lim = self.machine.limits
        s = self.start
        check_in_limits(s.initial_boom_angle, *lim.boom_angle, src_file=None,
                        key="initial_boom_angle")
        check_in_limits(s.initial_stick_angle, *lim.stick_angle, src_file=None,
                        key="initial_stick_angle")
        rules = machine_rules(self.machine)
        names = ["initial_payload_mass"] if from_scenario else list(rules)
        for name in names:
            value = (s.initial_payload_mass if name == "initial_payload_mass"
                     else self.params[name])
            why = rules[name](value)
            if why is not None:
                raise ConfigError(why, key=name)

    def _apply_params(self, v: Values, changed: set[str]) -> None:
        """Apply accepted run-time changes (rules checked already)."""
        for ch in self.channels.values():
            ch.timeout = v.command_timeout
            ch.max_rate_hz = v.max_command_rate_hz
        self.updater.period = v.diagnostic_period
        start = {f.name for f in dataclasses.fields(SimStart)} & changed
        if start:
            self.start = dataclasses.replace(self.start, **{k: v[k] for k in start})
        self.get_logger().info(SIM_NODE.change_note(changed))

    def _new_simulator(self, t0: float) -> Simulator:
        s = self.start
        return Simulator(self.machine, slope=s.slope, boom_angle=s.initial_boom_angle,
                         stick_angle=s.initial_stick_angle,
                         payload_mass=s.initial_payload_mass, hydraulics=s.hydraulics, t0=t0)

    def _start(self) -> None:
        self._started = True
        self.t_epoch = time.time()
        self.pacer.start(time.monotonic())

    # -- time -----------------------------------------------------------------------------
    def now_sim(self) -> float:
        """Simulated time now (s), between ticks too."""
        if not self._started:
            return self.t_node
        return self.pacer.sim_time(time.monotonic())

    def _stamp(self, t: float) -> Any:
        sec, nsec = time_msg_parts(t if self.publish_clock else self.t_epoch + t)
        return builtin_interfaces.msg.Time(sec=sec, nanosec=nsec)

    # -- inputs ---------------------------------------------------------------------------
    def _on_command(self, circuit: str, msg: Any) -> None:
        ch = self.channels[circuit]
        issue = ch.receive(msg.data, self.now_sim())
        if issue is not None:
            if self.issue_log.first(f"{circuit}:{issue.kind}"):
                self.get_logger().warn(f"{issue.detail} (reported once; counted in "
                                       f"/diagnostics)")
                self.updater.force_update(time.monotonic())
            if issue.kind in ("non_finite", "rate_exceeded"):
                return
        if not self._started:
            self.get_logger().info(f"first valve command ({circuit}): starting")
            self._start()
        if ch.poll(self.now_sim()) == "resumed":
            self.get_logger().info(f"{circuit} command fresh again: resumed")
            self.updater.force_update(time.monotonic())

    def _on_payload(self, msg: Any) -> None:
        mass, problem = check_payload(msg.data, self.machine.payload.max_mass)
        if problem is not None:
            self.payload_issues += 1
            key = "payload:non_finite" if mass is None else "payload:out_of_range"
            if self.issue_log.first(key):
                self.get_logger().warn(f"{problem} (reported once; counted in /diagnostics)")
                self.updater.force_update(time.monotonic())
        if mass is None or self.fault is not None:
            return
        if not self._report(self.supervisor.set_payload(mass)):
            self.get_logger().info(f"payload {mass:g} kg at t = {self.t_node:.3f} s")

    def _on_reset(self, _msg: Any) -> None:
        t0 = self.t_node
        out, was = self.supervisor.reset(lambda: self._new_simulator(t0),
                                         hydraulics=self.start.hydraulics)
        if self._report(out):
            return
        self.slope = self.start.slope
        for ch in self.channels.values():
            ch.reset_watchdog()
        self.sensors.reset()
        self.get_logger().info(f"reset at t = {t0:.3f} s" + (f" (cleared fault: {was})"
                                                             if was else ""))
        self._publish_phase(self.last_valid.phase.value)
        self.updater.force_update(time.monotonic())

    # -- the tick -------------------------------------------------------------------------
    def _tick(self) -> None:
        wall = time.monotonic()
        self.updater.tick(wall)
        if not self._started:
            self._publish_clock(self.t_node)
            return
        slips = self.pacer.slips
        k = self.pacer.due(wall)
        if k is None:
            return
        if self.pacer.slips > slips:
            self.get_logger().warn(
                f"the model integrates slower than real_time_factor {self.rtf:g} asks: "
                f"simulated time slipped {self.pacer.slipped:.2f} s so far (achieved "
                f"{self.pacer.achieved_rtf(wall):.2f})", throttle_duration_sec=5.0)
        t = k * self.pacer.dt
        self.t_node = t
        self.ticks += 1
        for c, ch in self.channels.items():
            change = ch.poll(t)
            if change == "timed_out":
                self.get_logger().warn(f"{c} command older than {ch.timeout:g} s: holding "
                                       f"the spool neutral until a fresh command")
                self.updater.force_update(wall)
        self._advance(t)
        self._publish_state(t, self.last_valid)

    def _advance(self, t: float) -> None:
        self._report(self.supervisor.advance(t, boom=self.channels["boom"].effective(t),
                                             stick=self.channels["stick"].effective(t)))

    def _report(self, out: Advance) -> bool:
        """Log the events and the fault of ``out``; True when it entered a fault."""
        for ev in out.events:
            self.get_logger().info(f"event {ev.kind} at t = {ev.t:.3f} s: "
                                   f"{ev.phase_before.value} -> {ev.phase_after.value}"
                                   + (f" ({ev.detail})" if ev.detail else ""))
        if out.fault is None:
            return False
        self.get_logger().error(f"fault: {out.fault}; integration stopped, publishing the "
                                f"last valid state")
        self.updater.force_update(time.monotonic())
        return True

    # -- outputs --------------------------------------------------------------------------
    def _publish_clock(self, t: float) -> None:
        """``/clock`` at simulated time ``t`` (s), when the node publishes it."""
        if self.pub_clock is not None:
            self.pub_clock.publish(rosgraph_msgs.msg.Clock(clock=self._stamp(t)))

    def _publish_state(self, t: float, st: SimState) -> None:
        stamp = self._stamp(t)
        self._publish_clock(t)
        r = self.sensors.read(st, slope=self.slope, frozen=self.fault is not None)
        js = sensor_msgs.msg.JointState(name=list(tp.JOINT_NAMES), position=list(r.position),
                                        velocity=list(r.velocity), effort=list(r.effort))
        js.header.stamp = stamp
        self.pub_js.publish(js)
        self.pub_tilt.publish(std_msgs.msg.Float64(data=r.base_tilt))
        self.pub_imu.publish(self._imu_msg(stamp, r))
        if self.supervisor.hydraulics:
            p = std_msgs.msg.Float64MultiArray(data=list(r.pressures))
            p.layout.dim = [std_msgs.msg.MultiArrayDimension(label=tp.PRESSURE_DIM_LABEL,
                                                             size=4, stride=4)]
            self.pub_p.publish(p)
        self.pub_tf.publish(self._tf_msg(stamp, r))
        self._publish_phase(st.phase.value)

    def _imu_msg(self, stamp: Any, r: Readings) -> Any:
        imu = sensor_msgs.msg.Imu()
        imu.header.stamp = stamp
        imu.header.frame_id = self.imu_frame
        o = imu.orientation
        o.x, o.y, o.z, o.w = r.imu_orientation
        imu.angular_velocity.y = r.imu_rate
        imu.linear_acceleration.x, imu.linear_acceleration.z = r.imu_force
        return imu

    def _tf_msg(self, stamp: Any, r: Readings) -> Any:
        ts = geometry_msgs.msg.TransformStamped()
        ts.header.stamp = stamp
        ts.header.frame_id = self.world_frame
        ts.child_frame_id = self.base_frame
        tr = ts.transform
        (tr.translation.x, tr.translation.y, tr.translation.z), q = r.pose
        tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = q
        return tf2_msgs.msg.TFMessage(transforms=[ts])

    def _publish_phase(self, phase: str) -> None:
        if phase != self._last_phase:
            self._last_phase = phase
            self.pub_phase.publish(std_msgs.msg.String(data=phase))

    # -- diagnostics ----------------------------------------------------------------------
    def _diagnose(self, stat: StatusWrapper) -> None:
        fill_status(stat, SimView(
            t=self.t_node, state=self.last_valid, now=time.monotonic(), fault=self.fault,
            started=self._started, channels=self.channels, pacer=self.pacer, rtf=self.rtf,
            ticks=self.ticks, payload_issues=self.payload_issues))

    def _publish_diagnostics(self, stats: list[StatusWrapper]) -> None:
        self.pub_diag.publish(to_msg(diagnostic_msgs, stats, self._stamp(self.t_node)))


def main(args: list[str] | None = None) -> int:
    """Run sim_node (``ros2 run loglo_ros sim_node`` / ``python -m loglo_ros.nodes.sim.node``)."""
    return run_node("sim_node", SimNode, args)


if __name__ == "__main__":
    sys.exit(main())
