"""sim_node: the hybrid log-loader model integrated live and published as sensor topics.

The node owns a :class:`loglo_ros.model.hybrid.Simulator` and advances it, tick by tick,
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

Fail safe (issue 5): see :mod:`loglo_ros.nodes.sim_core` for the command rules; an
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

from .. import ros
from ..model.errors import ConfigError, LogloError
from ..model.hybrid import SimState, Simulator
from ..model.params import Machine, load_machine
from ..model.scenario import check_in_limits
from ..model.stability import Phase
from ..paths import default_machine_file, scenario_file
from . import topics as tp
from .diagnostics import Level, StatusWrapper, Updater, to_msg
from .node_support import (
    Rule,
    check_start,
    non_empty,
    positive,
    rules_callback,
    run_node,
    vector3,
    within,
)
from .sim_core import (
    CommandChannel,
    IssueLog,
    Pacer,
    check_payload,
    imu_specific_force,
    pivot_x,
    quaternion_about_y,
    time_msg_parts,
)

std_msgs = ros.std_msgs
sensor_msgs = ros.sensor_msgs
geometry_msgs = ros.geometry_msgs
tf2_msgs = ros.tf2_msgs
rosgraph_msgs = ros.rosgraph_msgs
diagnostic_msgs = ros.diagnostic_msgs
builtin_interfaces = ros.builtin_interfaces

#: SimState fields that must be finite before a state is published (the pressures only
#: with hydraulics: without them the Simulator reports NaN pressures and none are published).
_FINITE_FIELDS = ("base_tilt", "boom_angle", "stick_angle", "base_tilt_rate", "boom_rate",
                  "stick_rate", "boom_torque", "stick_torque")
_PRESSURE_FIELDS = ("boom_p_in", "boom_p_out", "stick_p_in", "stick_p_out")
_INVALID_PHASES = (Phase.BOTH_LIFT, Phase.OVERTURNED)


def state_is_finite(st: SimState, *, hydraulics: bool) -> bool:
    """True when every field of ``st`` that is published is a finite number."""
    fields = _FINITE_FIELDS + (_PRESSURE_FIELDS if hydraulics else ())
    return all(math.isfinite(float(getattr(st, f))) for f in fields)


#: Rules of the parameters that do not depend on the machine (checked at start and on
#: every run-time change; the machine-dependent ones are added once it is loaded).
_BASE_RULES: dict[str, Rule] = {
    "publish_rate_hz": positive,
    "real_time_factor": positive,
    "command_timeout": positive,
    "max_command_rate_hz": positive,
    "diagnostic_period": positive,
    "slope": within(-math.radians(45.0), math.radians(45.0), " rad"),
    "origin": vector3,
    "world_frame": non_empty,
    "base_frame": non_empty,
    "imu_frame": non_empty,
}


# The diagnostics stay WARN this long (wall s) after the last missed publish deadline, so a
# monitoring tool polling /diagnostics sees an intermittent overload, not only a lucky instant.
_MISS_WARN_HOLD = 10.0

# Commands accepted at once above max_command_rate_hz (the token bucket's size): a whole
# burst of a sane source's queue (depth 10) and then some.
_COMMAND_BURST = 50


class SimNode(ros.Node):
    """The live simulator node (parameters in ``msg_config/sim_node.yaml``)."""

    def __init__(self, **kwargs: Any) -> None:
        super().__init__("sim_node", **kwargs)
        p = self.declare_parameter
        machine_file = str(p("machine_file", "").value)
        scenario = str(p("scenario", "").value)
        rate = float(p("publish_rate_hz", 100.0).value)
        self.rtf = float(p("real_time_factor", 1.0).value)
        self.slope = float(p("slope", 0.0).value)
        self.q4_0 = float(p("initial_boom_angle", 0.8727).value)
        self.q5_0 = float(p("initial_stick_angle", -2.2689).value)
        self.m_p0 = float(p("initial_payload_mass", 5000.0).value)
        self.use_hydraulics = bool(p("hydraulics", True).value)
        timeout = float(p("command_timeout", 0.25).value)
        max_rate = float(p("max_command_rate_hz", 1000.0).value)
        prefix = str(p("frame_prefix", "").value)
        self.world_frame = str(p("world_frame", tp.WORLD_FRAME).value)
        self.base_frame = prefix + str(p("base_frame", tp.FOOTPRINT_FRAME).value)
        self.imu_frame = prefix + str(p("imu_frame", tp.BASE_FRAME).value)
        origin = [float(v) for v in p("origin", [0.0, 0.0, 0.0]).value]
        self.start_on_command = bool(p("start_on_command", False).value)
        self.publish_clock = bool(p("publish_clock", self.rtf != 1.0).value)
        diag_period = float(p("diagnostic_period", 1.0).value)
        hardware_id = str(p("hardware_id", "loglo_sim").value)
        check_start(self, _BASE_RULES)
        self.origin = (origin[0], origin[1], origin[2])

        if scenario:
            self._apply_scenario(scenario)
            if not machine_file:
                machine_file = str(self._scenario_machine)
        path = Path(machine_file) if machine_file else default_machine_file()
        self.machine: Machine = load_machine(path)
        self.get_logger().info(
            f"machine {path}; slope {math.degrees(self.slope):.2f} deg; start boom "
            f"{math.degrees(self.q4_0):.1f} deg, stick {math.degrees(self.q5_0):.1f} deg, "
            f"payload {self.m_p0:g} kg; {rate:g} Hz, real-time factor {self.rtf:g}")
        lim = self.machine.limits
        check_in_limits(self.q4_0, *lim.boom_angle, src_file=None, key="initial_boom_angle")
        check_in_limits(self.q5_0, *lim.stick_angle, src_file=None, key="initial_stick_angle")
        self.rules = {**_BASE_RULES, **self._machine_rules()}
        if not scenario:
            check_start(self, self.rules)
        why = self.rules["initial_payload_mass"](self.m_p0)
        if why is not None:
            raise ConfigError(why, key="initial_payload_mass")
        self.front_x = self.machine.edges.front[0]
        self.rear_x = self.machine.edges.rear[0]

        self.pacer = Pacer(rate_hz=rate, rtf=self.rtf)
        self.channels = {c: CommandChannel(c, timeout=timeout, max_rate_hz=max_rate,
                                           burst=_COMMAND_BURST) for c in ("boom", "stick")}
        self.issue_log = IssueLog()
        self.payload_issues = 0
        self.fault: str | None = None
        self.ticks = 0
        self.t_epoch = 0.0
        self.t_node = 0.0          # simulated time of the last served tick (s)
        self._started = False
        self._last_phase: str | None = None
        self._last_rate = 0.0
        self._sim = self._new_simulator(0.0)
        if self._sim.compiled:
            # compile the model (or load it from numba's disk cache) now, not in the first tick
            w0 = time.perf_counter()
            self._sim.copy().advance_to(0.05)
            self.get_logger().info(f"compiled model ready in {time.perf_counter() - w0:.2f} s")
        self.last_valid: SimState = self._sim.state

        qos = tp.qos_for
        self.pub_js = self.create_publisher(sensor_msgs.msg.JointState, tp.JOINT_STATES,
                                            qos(ros, tp.JOINT_STATES))
        self.pub_tilt = self.create_publisher(std_msgs.msg.Float64, tp.BASE_TILT,
                                              qos(ros, tp.BASE_TILT))
        self.pub_imu = self.create_publisher(sensor_msgs.msg.Imu, tp.IMU, qos(ros, tp.IMU))
        self.pub_p = self.create_publisher(std_msgs.msg.Float64MultiArray, tp.PRESSURES,
                                           qos(ros, tp.PRESSURES))
        self.pub_phase = self.create_publisher(std_msgs.msg.String, tp.PHASE,
                                               qos(ros, tp.PHASE))
        self.pub_tf = self.create_publisher(tf2_msgs.msg.TFMessage, tp.TF, qos(ros, tp.TF))
        self.pub_clock = (self.create_publisher(rosgraph_msgs.msg.Clock, tp.CLOCK,
                                                qos(ros, tp.CLOCK))
                          if self.publish_clock else None)
        self.pub_diag = self.create_publisher(diagnostic_msgs.msg.DiagnosticArray,
                                              tp.DIAGNOSTICS, qos(ros, tp.DIAGNOSTICS))
        self.create_subscription(std_msgs.msg.Float64, tp.BOOM_COMMAND,
                                 lambda m: self._on_command("boom", m),
                                 qos(ros, tp.BOOM_COMMAND))
        self.create_subscription(std_msgs.msg.Float64, tp.STICK_COMMAND,
                                 lambda m: self._on_command("stick", m),
                                 qos(ros, tp.STICK_COMMAND))
        self.create_subscription(std_msgs.msg.Float64, tp.PAYLOAD_MASS, self._on_payload,
                                 qos(ros, tp.PAYLOAD_MASS))
        self.create_subscription(std_msgs.msg.Empty, tp.SIM_RESET, self._on_reset,
                                 qos(ros, tp.SIM_RESET))
        self.updater = Updater(self.get_name(), self._publish_diagnostics,
                               period=diag_period, hardware_id=hardware_id)
        self.updater.add("simulator", self._diagnose)
        self._publish_phase(self.last_valid.phase.value)
        if not self.start_on_command:
            self._start()
        else:
            self.get_logger().info("waiting for the first valve command to start")
        self.timer = self.create_timer(self.pacer.wall_period, self._tick)
        self.add_on_set_parameters_callback(rules_callback(self.rules, apply=self._apply_params))

    # -- set-up ---------------------------------------------------------------------------
    def _apply_scenario(self, name: str) -> None:
        from ..model.scenario import load_scenario

        sc = load_scenario(scenario_file(name))
        self.slope, self.q4_0, self.q5_0 = sc.slope, sc.boom_angle, sc.stick_angle
        self.m_p0 = sc.payload_mass
        self.use_hydraulics = sc.hydraulics
        self._scenario_machine = sc.machine_file
        self.get_logger().info(f"initial state, slope and machine from scenario {sc.name!r} "
                               f"(overrides the initial_*, slope and hydraulics parameters)")

    def _machine_rules(self) -> dict[str, Rule]:
        lim = self.machine.limits
        deg = math.degrees
        return {
            "initial_boom_angle": within(*lim.boom_angle, unit=f" rad (the boom's joint limits,"
                                         f" {deg(lim.boom_angle[0]):.1f} to "
                                         f"{deg(lim.boom_angle[1]):.1f} deg)"),
            "initial_stick_angle": within(*lim.stick_angle, unit=f" rad (the stick's joint "
                                          f"limits, {deg(lim.stick_angle[0]):.1f} to "
                                          f"{deg(lim.stick_angle[1]):.1f} deg)"),
            "initial_payload_mass": within(0.0, self.machine.payload.max_mass,
                                           unit=" kg (the machine's payload range)"),
        }

    def _apply_params(self, new: dict[str, Any]) -> None:
        """Apply accepted run-time changes (rules checked already)."""
        later = []
        for name, value in new.items():
            if name == "command_timeout":
                for ch in self.channels.values():
                    ch.timeout = float(value)
            elif name == "max_command_rate_hz":
                for ch in self.channels.values():
                    ch.max_rate_hz = float(value)
            elif name == "diagnostic_period":
                self.updater.period = float(value)
            elif name == "initial_boom_angle":
                self.q4_0 = float(value)
            elif name == "initial_stick_angle":
                self.q5_0 = float(value)
            elif name == "initial_payload_mass":
                self.m_p0 = float(value)
            elif name == "slope":
                self.slope = float(value)
            elif name == "hydraulics":
                self.use_hydraulics = bool(value)
            elif name != "use_sim_time":
                later.append(name)
        applied = sorted(set(new) - set(later))
        if applied:
            self.get_logger().info(f"parameters {applied} set (command_timeout, "
                                   f"max_command_rate_hz and diagnostic_period now; the "
                                   f"initial state, slope and hydraulics at the next "
                                   f"sim/reset)")
        if later:
            self.get_logger().warn(f"parameters {sorted(later)} set; they take effect when "
                                   f"the node restarts")

    def _new_simulator(self, t0: float) -> Simulator:
        return Simulator(self.machine, slope=self.slope, boom_angle=self.q4_0,
                         stick_angle=self.q5_0, payload_mass=self.m_p0,
                         hydraulics=self.use_hydraulics, t0=t0)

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
        try:
            self._sim.set_payload(mass)
        except (ValueError, LogloError) as exc:
            self._enter_fault(f"payload change to {mass:g} kg failed: {exc}")
            return
        self.get_logger().info(f"payload {mass:g} kg at t = {self.t_node:.3f} s")

    def _on_reset(self, _msg: Any) -> None:
        t0 = self.t_node
        try:
            sim = self._new_simulator(t0)
        except (ValueError, LogloError) as exc:
            self._enter_fault(f"reset failed: {exc}")
            return
        self._sim = sim
        self.last_valid = self._sim.state
        for ch in self.channels.values():
            ch.reset_watchdog()
        was = self.fault
        self.fault = None
        self._last_rate = 0.0
        self.get_logger().info(f"reset at t = {t0:.3f} s" + (f" (cleared fault: {was})"
                                                             if was else ""))
        self._publish_phase(self.last_valid.phase.value)
        self.updater.force_update(time.monotonic())

    # -- the tick -------------------------------------------------------------------------
    def _tick(self) -> None:
        wall = time.monotonic()
        self.updater.tick(wall)
        if not self._started:
            if self.pub_clock is not None:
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
        if self.fault is None:
            self._advance(t)
        self._publish_state(t, self.last_valid)

    def _advance(self, t: float) -> None:
        sim = self._sim
        try:
            sim.set_command(boom=self.channels["boom"].effective(t),
                            stick=self.channels["stick"].effective(t))
            st = sim.advance_to(t)
        except Exception as exc:  # any failure of the numerics: fail safe, never crash
            self._enter_fault(f"integrator failed at t = {t:.3f} s: "
                              f"{type(exc).__name__}: {exc}")
            return
        if st.phase in _INVALID_PHASES:
            # The state where the model stops is published (flagged), with any field the
            # model leaves undefined there (e.g. the torques) held at its last valid value.
            self.last_valid = self._patched(st)
            self._log_events(st)
            self._enter_fault(f"the model left its validity: {st.phase.value} at "
                              f"t = {st.t:.3f} s (reset with sim/reset)")
            return
        if not state_is_finite(st, hydraulics=self.use_hydraulics):
            self._enter_fault(f"non-finite state at t = {t:.3f} s; last valid state kept")
            return
        self.last_valid = st
        self._log_events(st)

    def _patched(self, st: SimState) -> SimState:
        fields = _FINITE_FIELDS + (_PRESSURE_FIELDS if self.use_hydraulics else ())
        bad = {f: getattr(self.last_valid, f) for f in fields
               if not math.isfinite(float(getattr(st, f)))}
        return dataclasses.replace(st, **bad) if bad else st

    def _log_events(self, st: SimState) -> None:
        for ev in st.events:
            self.get_logger().info(f"event {ev.kind} at t = {ev.t:.3f} s: "
                                   f"{ev.phase_before.value} -> {ev.phase_after.value}"
                                   + (f" ({ev.detail})" if ev.detail else ""))

    def _enter_fault(self, reason: str) -> None:
        self.fault = reason
        self.get_logger().error(f"fault: {reason}; integration stopped, publishing the last "
                                f"valid state")
        self.updater.force_update(time.monotonic())

    # -- outputs --------------------------------------------------------------------------
    def _publish_clock(self, t: float) -> None:
        msg = rosgraph_msgs.msg.Clock()
        msg.clock = self._stamp(t)
        self.pub_clock.publish(msg)

    def _publish_state(self, t: float, st: SimState) -> None:
        stamp = self._stamp(t)
        if self.pub_clock is not None:
            self._publish_clock(t)
        frozen = self.fault is not None
        tilt_rate = 0.0 if frozen else st.base_tilt_rate
        js = sensor_msgs.msg.JointState()
        js.header.stamp = stamp
        js.name = list(tp.JOINT_NAMES)
        js.position = [st.base_tilt, st.boom_angle, st.stick_angle]
        js.velocity = ([0.0, 0.0, 0.0] if frozen
                       else [st.base_tilt_rate, st.boom_rate, st.stick_rate])
        js.effort = [0.0, st.boom_torque, st.stick_torque]
        self.pub_js.publish(js)
        self.pub_tilt.publish(std_msgs.msg.Float64(data=st.base_tilt))
        self.pub_imu.publish(self._imu(stamp, st, tilt_rate))
        if self.use_hydraulics:
            self.pub_p.publish(self._pressures(st))
        self.pub_tf.publish(self._tf(stamp, st))
        self._publish_phase(st.phase.value)

    def _imu(self, stamp: Any, st: SimState, tilt_rate: float) -> Any:
        # The model's own tilt acceleration where the Simulator reports it, else a
        # difference of the rates between ticks.
        acc = getattr(st, "base_tilt_acc", None)
        if acc is None:
            acc = (tilt_rate - self._last_rate) / self.pacer.dt
        self._last_rate = tilt_rate
        if self.fault is not None or not math.isfinite(acc):
            acc = 0.0
        edge = pivot_x(st.base_tilt, self.front_x, self.rear_x)
        fx, fz = imu_specific_force(base_tilt=st.base_tilt, base_tilt_rate=tilt_rate,
                                    base_tilt_acc=acc, slope=self.slope, edge_x=edge,
                                    gravity=self.machine.gravity)
        m = sensor_msgs.msg.Imu()
        m.header.stamp = stamp
        m.header.frame_id = self.imu_frame
        x, y, z, w = quaternion_about_y(st.base_tilt - self.slope)
        m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w = x, y, z, w
        m.angular_velocity.y = tilt_rate
        m.linear_acceleration.x = fx
        m.linear_acceleration.z = fz
        return m

    def _pressures(self, st: SimState) -> Any:
        m = std_msgs.msg.Float64MultiArray()
        dim = std_msgs.msg.MultiArrayDimension(label=tp.PRESSURE_DIM_LABEL, size=4, stride=4)
        m.layout.dim = [dim]
        m.data = [st.boom_p_in, st.boom_p_out, st.stick_p_in, st.stick_p_out]
        return m

    def _tf(self, stamp: Any, st: SimState) -> Any:
        (x, y, z), (qx, qy, qz, qw) = tp.footprint_pose(
            st.base_tilt, pivot_x(st.base_tilt, self.front_x, self.rear_x), self.slope,
            origin=self.origin)
        ts = geometry_msgs.msg.TransformStamped()
        ts.header.stamp = stamp
        ts.header.frame_id = self.world_frame
        ts.child_frame_id = self.base_frame
        tr = ts.transform
        tr.translation.x, tr.translation.y, tr.translation.z = x, y, z
        tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = qx, qy, qz, qw
        return tf2_msgs.msg.TFMessage(transforms=[ts])

    def _publish_phase(self, phase: str) -> None:
        if phase != self._last_phase:
            self._last_phase = phase
            self.pub_phase.publish(std_msgs.msg.String(data=phase))

    # -- diagnostics ----------------------------------------------------------------------
    def _diagnose(self, stat: StatusWrapper) -> None:
        st = self.last_valid
        t = self.t_node
        if self.fault is not None:
            stat.summary(Level.ERROR, f"fault: {self.fault}")
        elif not self._started:
            stat.summary(Level.OK, "waiting for the first valve command")
        else:
            stat.summary(Level.OK, f"running, phase {st.phase.value}")
        for c, ch in self.channels.items():
            if ch.timed_out(t):
                stat.merge_summary(Level.WARN, f"{c} command timed out: neutral")
            if ch.counts["non_finite"]:
                stat.merge_summary(Level.WARN, f"{c}: {ch.counts['non_finite']} non-finite "
                                               f"commands rejected")
            if ch.counts["out_of_range"]:
                stat.merge_summary(Level.WARN, f"{c}: {ch.counts['out_of_range']} commands "
                                               f"clamped to [-1, 1]")
            if ch.counts["rate_exceeded"]:
                stat.merge_summary(Level.WARN, f"{c}: {ch.counts['rate_exceeded']} commands "
                                               f"rejected above {ch.max_rate_hz:g} Hz")
        if self.payload_issues:
            stat.merge_summary(Level.WARN, f"{self.payload_issues} bad payload messages")
        now = time.monotonic()
        since_miss = now - self.pacer.last_slip
        if since_miss < _MISS_WARN_HOLD:
            stat.merge_summary(Level.WARN, f"publish deadlines missed ({self.pacer.slips} in all, "
                                           f"the last {since_miss:.1f} s ago): "
                                           f"simulated time slipped {self.pacer.slipped:.3f} s "
                                           f"behind real time")
        stat.add("fault", self.fault or "")
        stat.add("sim_time", t)
        stat.add("phase", st.phase.value)
        stat.add("base_tilt", st.base_tilt)
        stat.add("real_time_factor", self.rtf)
        stat.add("ticks", self.ticks)
        stat.add("sim_time_slipped", self.pacer.slipped)
        stat.add("deadline_misses", self.pacer.slips)
        stat.add("real_time_factor_achieved", self.pacer.achieved_rtf(now))
        for c, ch in self.channels.items():
            stat.add(f"{c}_command", ch.effective(t))
            stat.add(f"{c}_command_timed_out", ch.timed_out(t))
            stat.add(f"{c}_non_finite_rejected", ch.counts["non_finite"])
            stat.add(f"{c}_out_of_range_clamped", ch.counts["out_of_range"])
            stat.add(f"{c}_rate_exceeded_rejected", ch.counts["rate_exceeded"])
            stat.add(f"{c}_timeouts", ch.counts["timeouts"])
        stat.add("payload_mass", st.payload_mass)
        stat.add("payload_rejected_or_clamped", self.payload_issues)

    def _publish_diagnostics(self, stats: list[StatusWrapper]) -> None:
        self.pub_diag.publish(to_msg(diagnostic_msgs, stats, self._stamp(self.t_node)))


def main(args: list[str] | None = None) -> int:
    """Run sim_node (``ros2 run loglo_ros sim_node`` / ``python -m loglo_ros.nodes.sim_node``)."""
    return run_node("sim_node", SimNode, args)


if __name__ == "__main__":
    sys.exit(main())
