"""The monitor node's computation without ROS: messages in, margins, state and forecast out.

The same online and offline (:class:`MonitorPipeline`; pure, deterministic: every decision
is made on the joint-state stamps, ``mono`` only times staleness, so offline pass the
stamp)::

    pipe = MonitorPipeline(machine, MonitorConfig(tilt_source="joint_states", ...))
    pipe.on_payload(kg); pipe.on_command("boom", u, mono); pipe.on_pressures([4 Pa], mono)
    out = pipe.on_joint_state(msg, None, mono)   # Output (margins, state) or a Rejection
    forecast, changed = pipe.predict(mono)       # the look-ahead when due (20 Hz of stamps)
    pipe.state, pipe.warning, pipe.ahead.forecast, pipe.latch.tips (events, changes)

The pipeline is made of five stages, each an object with one job, built from the settings
by one construction path (:meth:`MonitorPipeline.reconfigure` builds them again from the
running ones, which keep their state):

- :class:`InputStage` (``pipe.inputs``): the validators (:mod:`.inputs`), the inputs as
  last heard (tilt, valve commands, pressures) and how fresh they are (:mod:`.watch`);
- :class:`FilterStage` (``pipe.filters``): the arm's rates and accelerations, the base tilt
  rate, the running medians the state is decided on and the caution band's minima;
- :class:`LoadStage` (``pipe.load``): the payload in use and the load utilisation
  (:mod:`.capacity`);
- :class:`LatchStage` (``pipe.latch``): the margin warning with hysteresis and the latched
  state (:mod:`.tip_state`);
- :class:`LookAheadStage` (``pipe.ahead``): when to predict, the newest forecast and its
  caution (:mod:`.lookahead`).

The look-ahead runs in :meth:`MonitorPipeline.predict` with a :class:`LookAhead` built by
the ``lookahead`` factory (the class itself by default); the node passes None and runs it in
a worker process (:mod:`.lookahead_worker`) through
:meth:`~MonitorPipeline.begin_prediction` / :meth:`~MonitorPipeline.finish_prediction`.
:func:`loglo_ros.scoring.monitor_replay.replay` feeds a simulated run's columns (commands,
pressures, payload, joint states) and returns one :class:`Output` per sample;
:func:`loglo_ros.demo.tip_report.tip_report` scores states against the simulator's phase.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

from ...capacity.payload import PayloadEstimate, WeighingParams
from ...model.assessment import Assessment, assess
from ...model.edge_moments import EdgeMoments
from ...model.footprint import PerEdge
from ...model.modes import Phase
from ...model.params import Machine
from ...model.plant import ModelPlant, make_plant
from ..common import topics as tp
from .capacity import CapacityWatch, check_utilisation_levels
from .filters import PolynomialDifferentiator
from .inputs import (
    MAX_PAYLOAD,
    DropLog,
    ImuTiltValidator,
    JointSample,
    JointStateValidator,
    Rejection,
    check_float,
)
from .lookahead import Estimate, Forecast, LookAhead, check_pressures
from .params import TILT_SOURCES
from .tip_state import (
    Decision,
    MedianWindow,
    MinWindow,
    MonitorState,
    TipStateConfig,
    TipStateMachine,
)
from .watch import StaleWatch, WarningLatch

#: The valve circuits whose commands the look-ahead holds over its horizon.
CIRCUITS = ("boom", "stick")

#: Window (s) of the linear fit that gives the base tilt rate for the at-rest test.
TILT_RATE_WINDOW = 0.1
#: The look-ahead runs the planar model: it predicts while the swing joint, when heard, is
#: within this of 0 (rad, the boom's plane along the tracks); with the arm swung further no
#: forecast is made and the last one's caution is dropped, until the look-ahead swings too
#: (issue 20). The margins, all four of them, are the footprint's at every swing.
LOOKAHEAD_SWING_LIMIT = math.radians(2.0)


class Forecaster(Protocol):
    """What the pipeline predicts with: a :class:`LookAhead`, or a test's stand-in."""

    def forecast(self, e: Estimate) -> Forecast | str:
        """Predict from ``e`` with its commands held; a reason (str) when it cannot."""
        ...


#: Builds the pipeline's forecaster for (machine, slope rad, horizon s); :class:`LookAhead`
#: is one. Called at start and again when the slope or the horizon changes.
LookAheadFactory = Callable[[Machine, float, float], Forecaster]




@dataclass(frozen=True)
class MonitorConfig:
    """The monitor's settings (the node's parameters, validated by :meth:`check`).

    Margins and thresholds in N m, angles in rad, times in s, mass in kg, rates in Hz.
    ``caution_band``: a decision margin below its warning level plus this raises
    ``caution``; ``margin_window``: the running median of the decision margins;
    ``clear_after``, ``min_on_time``, ``edge_switch_tilt``: the latch
    (:class:`~loglo_ros.nodes.monitor.tip_state.TipStateConfig`); ``predict_rate_hz`` (0 turns the
    look-ahead off) and ``horizon``: the look-ahead; ``command_timeout``: once a valve
    command has been heard, none valid for this long (monotonic s) makes the inputs stale
    (not after a neutral one: silence is what the valve's deadman holds then).
    ``utilisation_caution`` / ``utilisation_warning``: the load utilisation (fractions of
    the rated load) that raises ``caution`` / ``warning``; ``estimate_payload``: without an
    announced payload_mass, use the payload estimated from the boom pressures
    (:mod:`~loglo_ros.nodes.monitor.capacity`). ``swing_joint``: the swing's JointState name
    (read when present); ``cross_slope`` (rad, > 0 left track higher) and
    ``warning_margin_side`` (N m, the left and right margins' warning level): the track
    footprint's side edges (:mod:`~loglo_ros.model.footprint`).
    """

    boom_joint: str = "boom"
    stick_joint: str = "stick"
    tilt_joint: str = "base_tilt"
    swing_joint: str = "swing"
    tilt_source: str = "base_tilt"
    slope: float = 0.0
    cross_slope: float = 0.0
    payload_mass: float = 0.0
    warning_margin_front: float = 50000.0
    warning_margin_rear: float = 50000.0
    warning_margin_side: float = 50000.0
    hysteresis: float = 10000.0
    caution_band: float = 20000.0
    margin_window: float = 0.1
    tilt_deadband: float = 0.0087
    clear_after: float = 1.0
    min_on_time: float = 0.5
    edge_switch_tilt: float = math.radians(2.0)
    stale_timeout: float = 0.03
    accel_window: float = 0.1
    max_future: float = 0.5
    predict_rate_hz: float = 20.0
    horizon: float = 2.0
    command_timeout: float = 0.5
    utilisation_caution: float = 0.9
    utilisation_warning: float = 1.0
    estimate_payload: bool = True

    def check(self) -> None:
        """Raise ValueError naming the first bad setting."""
        if self.tilt_source not in TILT_SOURCES:
            raise ValueError(f"tilt_source must be one of {TILT_SOURCES}, got "
                             f"{self.tilt_source!r}")
        if self.swing_joint in (self.boom_joint, self.stick_joint, self.tilt_joint):
            raise ValueError(f"swing_joint must differ from boom_joint, stick_joint and "
                             f"tilt_joint, got {self.swing_joint!r}")
        for name in ("slope", "cross_slope", "payload_mass", "warning_margin_front",
                     "warning_margin_rear", "warning_margin_side", "hysteresis",
                     "caution_band", "margin_window", "tilt_deadband",
                     "clear_after", "min_on_time", "edge_switch_tilt", "stale_timeout",
                     "accel_window", "max_future", "predict_rate_hz", "horizon",
                     "command_timeout"):
            v = getattr(self, name)
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v}")
        for name in ("stale_timeout", "accel_window", "max_future", "horizon",
                     "command_timeout"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        for name in ("payload_mass", "hysteresis", "caution_band", "margin_window",
                     "tilt_deadband", "clear_after", "min_on_time", "edge_switch_tilt",
                     "predict_rate_hz"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        check_utilisation_levels(self.utilisation_caution, self.utilisation_warning)

    def tip_config(self) -> TipStateConfig:
        """The latch's settings."""
        return TipStateConfig(clear_after=self.clear_after, min_on_time=self.min_on_time,
                              tilt_deadband=self.tilt_deadband,
                              edge_switch_tilt=self.edge_switch_tilt)


@dataclass(frozen=True)
class Output:
    """One assessed sample: the published numbers and the state.

    ``t`` is the joint-state stamp (s); margins N m (front = M_f, rear = -M_r, left, right:
    the moments about the track footprint's side edges; all > 0 when stable) as published
    (raw), ``decision_front``/``decision_rear``/``decision_left``/``decision_right`` the
    running medians the state is decided on; ``swing`` (rad) and ``swing_rate`` (rad/s) the
    swing joint's, None when the joint state did not carry it (the margins at swing 0);
    ``assessment`` the model's full answer (planar); ``base_tilt`` (rad) and
    ``tilt_rate`` (rad/s) measured; ``acc`` the estimated arm accelerations (rad/s^2);
    ``changed`` whether the state differs from the previous output.
    """

    t: float
    front_margin: float
    rear_margin: float
    assessment: Assessment
    base_tilt: float
    acc: tuple[float, float]
    warning: bool
    state: MonitorState
    changed: bool
    decision_front: float = math.nan
    decision_rear: float = math.nan
    tilt_rate: float = 0.0
    rates: tuple[float, float] = (0.0, 0.0)
    angles: tuple[float, float] = (0.0, 0.0)
    #: payload over the rated load at the load point (None: not rated this sample)
    load_utilisation: float | None = None
    #: the payload estimate of this sample (kg) when the tracker vouched for it, else None
    estimated_payload: float | None = None
    #: the payload the margins used (kg) and where it came from (PAYLOAD_SOURCES)
    payload_mass: float = 0.0
    payload_source: str = "initial"
    left_margin: float = math.nan
    right_margin: float = math.nan
    decision_left: float = math.nan
    decision_right: float = math.nan
    swing: float | None = None
    swing_rate: float | None = None


# ----------------------------------------------------------------------------------------
# The stages. Each is built from the settings and, at run time, from the running one
# (``carry``), whose state it keeps: the one construction path of the pipeline.
# ----------------------------------------------------------------------------------------

class InputStage:
    """The inputs as last heard, validated, and how fresh they are.

    Joint states and IMU samples go through their validators (:mod:`.inputs`); the base
    tilt, the valve commands and the line pressures are held as last heard; a
    :class:`~.watch.StaleWatch` per input times its silence (monotonic s). ``drops``
    counts what was rejected (the node logs and reports it), ``unknown_names`` the joint
    names that are not mapped.

    From ``carry``: new joint names, stamp limit, slope and timeouts apply at once; the
    stamp order, the watches' last samples and the held values go on.
    """

    def __init__(self, cfg: MonitorConfig, carry: InputStage | None = None) -> None:
        self.cfg = cfg
        self.joints = JointStateValidator(boom_joint=cfg.boom_joint,
                                          stick_joint=cfg.stick_joint,
                                          base_joint=cfg.tilt_joint,
                                          swing_joint=cfg.swing_joint,
                                          max_future=cfg.max_future)
        self.imu = ImuTiltValidator(slope=cfg.slope, max_future=cfg.max_future)
        self.joint_watch = StaleWatch(cfg.stale_timeout)
        self.tilt_watch = StaleWatch(cfg.stale_timeout)
        self.command_watch = {c: StaleWatch(cfg.command_timeout) for c in CIRCUITS}
        self.commands: dict[str, float | None] = {c: None for c in CIRCUITS}
        self.tilt: float | None = None
        self.pressures: tuple[float, float, float, float] | None = None
        self.pressures_mono: float | None = None
        self.drops = DropLog()
        self.unknown_names: set[str] = set()
        #: the last joint state started a new time base (its publisher restarted)
        self.restarted = False
        if carry is not None:
            self.joints.order.carry_from(carry.joints.order)
            self.imu.order.carry_from(carry.imu.order)
            self.joint_watch.last = carry.joint_watch.last
            self.tilt_watch.last = carry.tilt_watch.last
            for c in CIRCUITS:
                self.command_watch[c].last = carry.command_watch[c].last
            self.commands = carry.commands
            self.tilt = carry.tilt
            self.pressures, self.pressures_mono = carry.pressures, carry.pressures_mono
            self.drops = carry.drops
            self.unknown_names = carry.unknown_names

    def on_tilt_value(self, value: Any, mono: float) -> Rejection | None:
        """A ``base_tilt`` Float64 (rad) arrived at monotonic time ``mono`` (s)."""
        v = check_float(value)
        if isinstance(v, Rejection):
            return v
        self.tilt = v
        self.tilt_watch.feed(mono)
        return None

    def on_imu(self, msg: Any, now: float | None, mono: float) -> Rejection | None:
        """An ``imu/data`` sample; ``now`` is the node clock (s) for the future check."""
        s = self.imu.check(msg, now)
        if isinstance(s, Rejection):
            return s
        self.tilt = s.base_tilt
        self.tilt_watch.feed(mono)
        return None

    def on_command(self, circuit: str, value: Any, mono: float) -> Rejection | None:
        """A valve command of ``circuit`` ("boom" or "stick"), in [-1, 1], at ``mono`` (s).

        A non-finite or out-of-range command is rejected (the last valid one stays).
        """
        if circuit not in CIRCUITS:
            raise ValueError(f"circuit must be one of {CIRCUITS}, got {circuit!r}")
        v = check_float(value)
        if isinstance(v, Rejection):
            return v
        if not -1.0 <= v <= 1.0:
            return Rejection("out_of_range", "data",
                             f"{circuit} valve command {v:g} outside [-1, 1]")
        self.commands[circuit] = v
        self.command_watch[circuit].feed(mono)
        return None

    def on_pressures(self, data: Any, mono: float) -> Rejection | None:
        """A ``hydraulics/pressures`` payload (4 values, Pa) arrived at ``mono`` (s)."""
        p = check_pressures(data)
        if isinstance(p, str):
            kind = "length_mismatch" if "expected 4" in p else "non_finite"
            return Rejection(kind, "data", p)
        self.pressures, self.pressures_mono = p, mono
        return None

    def on_joint_state(self, msg: Any, now: float | None) -> JointSample | Rejection:
        """Validate one JointState (``now``: node clock, s) and note its unmapped names.

        With ``tilt_source`` joint_states a sample without the tilt joint is rejected (its
        stamp counts as heard). The watches are fed by :meth:`feed`, once the sample is
        known to be assessable.
        """
        s = self.joints.check(msg, now)
        if isinstance(s, Rejection):
            self.restarted = False
            return s
        self.restarted = self.joints.order.restarted
        self.unknown_names.update(s.unknown)
        if self.cfg.tilt_source == "joint_states" and s.base_tilt is None:
            return Rejection("missing_joint", "name",
                             f"no joint named {self.cfg.tilt_joint!r} (tilt_source is "
                             f"joint_states)")
        return s

    def feed(self, s: JointSample, mono: float) -> tuple[float | None, float | None,
                                                          float | None]:
        """Count ``s`` (arrived at ``mono`` s) as heard; returns what :meth:`unfeed` needs."""
        before = (self.joint_watch.last, self.tilt_watch.last, self.tilt)
        self.joint_watch.feed(mono)
        if self.cfg.tilt_source == "joint_states":
            self.tilt = s.base_tilt
            self.tilt_watch.feed(mono)
        return before

    def unfeed(self, before: tuple[float | None, float | None, float | None]) -> None:
        """Take back a :meth:`feed` whose sample the model could not assess."""
        self.joint_watch.last, self.tilt_watch.last, self.tilt = before

    def fresh_pressures(self, mono: float) -> tuple[float, float, float, float] | None:
        """The pressures when they arrived within ``stale_timeout`` of ``mono`` (s)."""
        fresh = (self.pressures is not None and self.pressures_mono is not None
                 and mono - self.pressures_mono <= self.cfg.stale_timeout)
        return self.pressures if fresh else None

    def stale(self, mono: float) -> list[str]:
        """Names of the inputs that are stale at ``mono`` (s).

        Valve commands count once heard, unless the last one was neutral (0).
        """
        out = []
        if self.joint_watch.stale(mono):
            out.append(tp.JOINT_STATES)
        if self.cfg.tilt_source == "base_tilt" and self.tilt_watch.stale(mono):
            out.append(tp.BASE_TILT)
        if self.cfg.tilt_source == "imu" and self.tilt_watch.stale(mono):
            out.append(tp.IMU)
        # a circuit whose last command was neutral may fall silent: the valve's deadman
        # (sim_node command_timeout) holds neutral too, so the look-ahead loses nothing
        for c, name in zip(CIRCUITS, (tp.BOOM_COMMAND, tp.STICK_COMMAND), strict=True):
            w = self.command_watch[c]
            if w.last is not None and self.commands[c] != 0.0 and w.stale(mono):
                out.append(name)
        return out


class FilterStage:
    """The filters on the stamps: arm rates and accelerations, tilt rate, decision windows.

    With velocities in the message their filtered derivative is the acceleration; without,
    the first and second derivatives of the positions' fit. One filter runs at a time;
    switching source restarts the other one's history. The swing has filters of its own,
    the same (its angle unwrapped first, so a swing reported in (-pi, pi] is differentiated
    across the wrap), run only on samples that carry it. The running medians of the margins
    (``margin_window``, all four edges) are what the state is decided on; the minima over
    the ``horizon`` hold the caution band.

    From ``carry``: a new window restarts its filter, the others go on.
    """

    def __init__(self, cfg: MonitorConfig, carry: FilterStage | None = None) -> None:
        def arm_filter() -> PolynomialDifferentiator:
            return PolynomialDifferentiator(2, window=cfg.accel_window, order=2)

        def swing_filter() -> PolynomialDifferentiator:
            return PolynomialDifferentiator(1, window=cfg.accel_window, order=2)

        self.pos = arm_filter()
        self.vel = arm_filter()
        self.swing_pos = swing_filter()
        self.swing_vel = swing_filter()
        #: the last swing angle heard (rad, as sent) and its unwrapped value, None: none yet
        self.swing_last: float | None = None
        self.swing_unwrapped = 0.0
        self.tilt = PolynomialDifferentiator(1, window=TILT_RATE_WINDOW, order=1)
        self.med_front = MedianWindow(cfg.margin_window)
        self.med_rear = MedianWindow(cfg.margin_window)
        self.min_front = MinWindow(cfg.horizon)
        self.min_rear = MinWindow(cfg.horizon)
        self.med_left = MedianWindow(cfg.margin_window)
        self.med_right = MedianWindow(cfg.margin_window)
        self.min_left = MinWindow(cfg.horizon)
        self.min_right = MinWindow(cfg.horizon)
        if carry is not None:
            if carry.pos.window == cfg.accel_window:
                self.pos, self.vel = carry.pos, carry.vel
                self.swing_pos, self.swing_vel = carry.swing_pos, carry.swing_vel
                self.swing_last = carry.swing_last
                self.swing_unwrapped = carry.swing_unwrapped
            self.tilt = carry.tilt
            if carry.med_front.window == cfg.margin_window:
                self.med_front, self.med_rear = carry.med_front, carry.med_rear
                self.med_left, self.med_right = carry.med_left, carry.med_right
            # the caution band's minima take a new horizon at once, keeping their samples
            self.min_front, self.min_rear = carry.min_front, carry.min_rear
            self.min_left, self.min_right = carry.min_left, carry.min_right
            for w in (self.min_front, self.min_rear, self.min_left, self.min_right):
                w.window = cfg.horizon

    def reset(self) -> None:
        """Forget every history (the joint states started a new time base)."""
        for f in (self.pos, self.vel, self.tilt):
            f.reset()
        self.reset_swing()
        for w in (self.med_front, self.med_rear, self.min_front, self.min_rear,
                  self.med_left, self.med_right, self.min_left, self.min_right):
            w.reset()

    def reset_swing(self) -> None:
        """Forget the swing's history (a sample without the swing joint, a new time base)."""
        self.swing_pos.reset()
        self.swing_vel.reset()
        self.swing_last = None
        self.swing_unwrapped = 0.0

    def arm(self, s: JointSample) -> tuple[float, float, float, float]:
        """The arm's rates and accelerations of ``s``: (v4, v5) rad/s, (a4, a5) rad/s^2."""
        if s.boom_rate is not None and s.stick_rate is not None:
            self.pos.reset()
            dv = self.vel.update(s.t, (s.boom_rate, s.stick_rate))
            return s.boom_rate, s.stick_rate, float(dv.rate[0]), float(dv.rate[1])
        self.vel.reset()
        d = self.pos.update(s.t, (s.boom_angle, s.stick_angle))
        return float(d.rate[0]), float(d.rate[1]), float(d.acc[0]), float(d.acc[1])

    def swing(self, s: JointSample) -> tuple[float, float] | None:
        """The swing's rate and acceleration of ``s`` (rad/s, rad/s^2), None without it.

        Filtered as :meth:`arm` does: the differentiated velocity when the message carries
        it, else the fit of the (unwrapped) angle.
        """
        if s.swing is None:
            if self.swing_last is not None:
                self.reset_swing()
            return None
        if self.swing_last is None:
            self.swing_unwrapped = s.swing
        else:
            self.swing_unwrapped += math.remainder(s.swing - self.swing_last, 2.0 * math.pi)
        self.swing_last = s.swing
        if s.swing_rate is not None:
            self.swing_pos.reset()
            dv = self.swing_vel.update(s.t, (s.swing_rate,))
            return s.swing_rate, float(dv.rate[0])
        self.swing_vel.reset()
        d = self.swing_pos.update(s.t, (self.swing_unwrapped,))
        return float(d.rate[0]), float(d.acc[0])

    def tilt_rate(self, t: float, tilt: float) -> float:
        """The base tilt rate (rad/s) at stamp ``t`` (s)."""
        return float(self.tilt.update(t, (tilt,)).rate[0])

    def decision(self, t: float, front: float, rear: float) -> tuple[float, float]:
        """The decision margins (N m): running medians of the raw ones."""
        return self.med_front.update(t, front), self.med_rear.update(t, rear)

    def side_decision(self, t: float, left: float, right: float) -> tuple[float, float]:
        """The side decision margins (N m): running medians of the raw left and right ones."""
        return self.med_left.update(t, left), self.med_right.update(t, right)

    def reset_minima(self) -> None:
        """Restart the caution band's minima (a tip is latched)."""
        for w in (self.min_front, self.min_rear, self.min_left, self.min_right):
            w.reset()


class LoadStage:
    """The payload in use and the load utilisation.

    The payload is the one announced on ``payload_mass`` once a message came, before that
    the held estimate weighed from the boom pressures (``estimate_payload``) or the setting
    (``payload_source``: initial, announced, estimated). :class:`~.capacity.CapacityWatch`
    weighs and rates; ``utilisation_level`` is the newest level, held when not rated.

    From ``carry``: the payload and the levels go on; the capacity watch takes the new
    settings (a new slope restarts the weighing).
    """

    def __init__(self, machine: Machine, cfg: MonitorConfig, *,
                 weighing: WeighingParams | None, carry: LoadStage | None = None) -> None:
        self.cfg = cfg
        if carry is None:
            self.capacity = CapacityWatch(machine, slope=cfg.slope,
                                          caution=cfg.utilisation_caution,
                                          warning=cfg.utilisation_warning,
                                          estimate_payload=cfg.estimate_payload,
                                          weighing=weighing)
            self.payload_mass = cfg.payload_mass
            #: the last payload_mass message (kg), None until one arrived
            self.announced_payload: float | None = None
            self.payload_source = "initial"
            #: the newest utilisation level ("ok", "caution", "warning"), held when not rated
            self.utilisation_level = "ok"
        else:
            self.capacity = carry.capacity
            self.capacity.reconfigure(slope=cfg.slope, caution=cfg.utilisation_caution,
                                      warning=cfg.utilisation_warning,
                                      estimate_payload=cfg.estimate_payload)
            self.payload_mass = carry.payload_mass
            self.announced_payload = carry.announced_payload
            self.payload_source = carry.payload_source
            self.utilisation_level = carry.utilisation_level

    def on_payload(self, value: Any) -> Rejection | None:
        """A ``payload_mass`` message (kg): finite and >= 0 or rejected."""
        v = check_float(value)
        if isinstance(v, Rejection):
            return v
        if v < 0.0 or v > MAX_PAYLOAD:
            return Rejection("out_of_range", "data",
                             f"payload mass {v:g} kg outside [0, {MAX_PAYLOAD:g}] kg")
        self.payload_mass = self.announced_payload = v
        self.payload_source = "announced"
        return None

    def weigh(self, t: float, q4: float, q5: float, v4: float, v5: float, base: float,
              pressures: tuple[float, float, float, float] | None
              ) -> PayloadEstimate | None:
        """Feed the payload estimate and choose the payload in use (:attr:`payload_mass`).

        ``base``: 0 when the base rests on both edges, else the tilt (rad, non-zero);
        ``pressures``: fresh ones or None.
        """
        est = self.capacity.weigh(t, q4, q5, v4, v5, base, pressures)
        if self.payload_source != "announced":
            mass, src = self.capacity.payload(self.announced_payload, self.cfg.payload_mass)
            if src == "estimated" or self.payload_source == "estimated":
                self.payload_mass, self.payload_source = mass, src
        return est

    def utilisation(self, q4: float, q5: float) -> float | None:
        """Rate the payload in use at the pose; the utilisation, or None when not rated."""
        u = self.capacity.utilisation(self.payload_mass, q4, q5)
        self.utilisation_level = u.level if u is not None else self.utilisation_level
        return u.value if u is not None else None


class LatchStage:
    """The warning and the state: margins against thresholds, then the event latch.

    ``margins`` (:class:`~.watch.WarningLatch`) raises the margin warning with hysteresis;
    ``tips`` (:class:`~.tip_state.TipStateMachine`) latches events and publishes the state;
    ``decision`` is the newest :class:`~.tip_state.Decision` fed to it, ``stale_episodes``
    counts the times the state went stale.

    From ``carry``: thresholds and latch settings apply at once; what is raised and latched
    stays.
    """

    def __init__(self, cfg: MonitorConfig, carry: LatchStage | None = None) -> None:
        self.margins = WarningLatch(front_threshold=cfg.warning_margin_front,
                                    rear_threshold=cfg.warning_margin_rear,
                                    side_threshold=cfg.warning_margin_side,
                                    hysteresis=cfg.hysteresis)
        tip_cfg = cfg.tip_config()
        if carry is None:
            self.tips = TipStateMachine(tip_cfg)
            self.decision: Decision | None = None
            self.stale_episodes = 0
        else:
            tip_cfg.check()
            self.margins.raised = carry.margins.raised
            self.tips = carry.tips
            self.tips.cfg = tip_cfg
            self.decision = carry.decision
            self.stale_episodes = carry.stale_episodes

    def update(self, decision: Decision, *, stale: bool) -> bool:
        """Feed ``decision`` (shown stale when ``stale``); True when the state changed."""
        self.decision = decision
        was = self.tips.state
        changed = self.tips.update(decision, stale=stale)
        if changed and stale and was is not MonitorState.STALE:
            self.stale_episodes += 1
        return changed

    def set_stale(self) -> bool:
        """The inputs went stale; True when the state changed."""
        was = self.tips.state
        changed = self.tips.set_stale()
        if changed and was is not MonitorState.STALE:
            self.stale_episodes += 1
        return changed

    def raise_caution(self, *, stale: bool) -> bool:
        """Raise caution on the newest decision now (a predicted tip); True if it changed."""
        d = self.decision
        if d is None or d.caution:
            return False
        self.decision = dataclasses.replace(d, caution=True)
        return self.tips.update(self.decision, stale=stale)


class LookAheadStage:
    """The look-ahead's schedule and its newest answer.

    ``forecaster`` predicts here (None: the node predicts in a worker process); a
    prediction is due at the first sample, then every ``1 / predict_rate_hz`` of stamps.
    ``forecast`` is the newest :class:`~.lookahead.Forecast` (None after a failure),
    ``forecast_caution`` whether it predicted a tip; ``predictions`` and
    ``prediction_failures`` count the answers, ``prediction_error`` is the newest reason.

    From ``carry``: the forecaster is built again when the slope, the horizon or whether
    to predict at all changed; the schedule and the answers go on.
    """

    def __init__(self, machine: Machine, cfg: MonitorConfig, *,
                 factory: LookAheadFactory | None, carry: LookAheadStage | None = None
                 ) -> None:
        self.rate_hz = cfg.predict_rate_hz
        self.settings = (cfg.slope, cfg.horizon, cfg.predict_rate_hz > 0.0)
        self.forecaster: Forecaster | None
        if carry is not None and carry.settings == self.settings:
            self.forecaster = carry.forecaster
        else:
            self.forecaster = (factory(machine, cfg.slope, cfg.horizon)
                               if factory is not None and cfg.predict_rate_hz > 0.0 else None)
        self.forecast: Forecast | None = carry.forecast if carry else None
        self.forecast_caution: bool = carry.forecast_caution if carry else False
        self.predictions: int = carry.predictions if carry else 0
        self.prediction_failures: int = carry.prediction_failures if carry else 0
        self.prediction_error: str = carry.prediction_error if carry else ""
        #: the stamp (s) of the last estimate predicted from, None: none yet
        self.last_t: float | None = carry.last_t if carry else None

    def due(self, t: float) -> bool:
        """True when a prediction is due from a sample stamped ``t`` (s)."""
        if self.rate_hz <= 0.0:
            return False
        return self.last_t is None or t - self.last_t >= 1.0 / self.rate_hz - 1e-9

    def take(self, result: Forecast | str) -> Forecast | None:
        """Record an answer; the forecast, or None when it was a reason (none from here)."""
        if isinstance(result, str):
            # no answer is no news: a caution raised by the last forecast stays up (the
            # model fails to start e.g. from a pose whose load exceeds the relief pressure)
            self.prediction_failures += 1
            self.prediction_error = result
            self.forecast = None
            return None
        self.predictions += 1
        self.forecast = result
        # a predicted tip (the base leaving the at-rest band, or an overturn) raises caution;
        # the predicted margin minima alone do not: they carry the impulses of predicted
        # impacts and end stops (a lever held 2 s into the boom's stop: -M_r 30 kN m)
        self.forecast_caution = result.tips()
        return result


class MonitorPipeline:
    """Everything the monitor node computes, without ROS: feed messages, get outputs.

    Deterministic: every decision is made on the joint-state stamps; the only other clock
    is ``mono`` (s), the time each input arrived, used for staleness (offline, pass the
    stamp). Inputs: :meth:`on_joint_state`, :meth:`on_tilt_value` / :meth:`on_imu`,
    :meth:`on_payload`, :meth:`on_command`, :meth:`on_pressures`. Read :attr:`state`,
    :attr:`warning`, :attr:`last` (an :class:`Output`, margins included) and the stages
    (``inputs``, ``filters``, ``load``, ``latch``, ``ahead``; the module docstring).

    Args:
        machine: the machine the margins are computed for.
        cfg: the settings.
        lookahead: builds the look-ahead :meth:`predict` runs (:class:`LookAhead` by
            default); None runs none here (the node runs it in a worker process, through
            :meth:`begin_prediction` / :meth:`finish_prediction`).
        weighing: the payload estimate's assumptions (None: the machine file's
            ``weighing`` section).
    """

    cfg: MonitorConfig
    #: the compiled model on the slope, for the margins and the tipping angles
    plant: ModelPlant
    inputs: InputStage
    filters: FilterStage
    latch: LatchStage
    ahead: LookAheadStage
    load: LoadStage

    def __init__(self, machine: Machine, cfg: MonitorConfig, *,
                 lookahead: LookAheadFactory | None = LookAhead,
                 weighing: WeighingParams | None = None) -> None:
        self.machine = machine
        #: the track footprint's edge moments (None: the machine file has no footprint and
        #: swing sections, so no side margins)
        self.edges: EdgeMoments | None = (EdgeMoments(machine) if machine.swing is not None
                                          and machine.footprint is not None else None)
        self._lookahead_factory = lookahead
        self._weighing = weighing
        #: the newest output, and how many samples were assessed
        self.last: Output | None = None
        self.samples = 0
        self._build(cfg, running=False)

    def _build(self, cfg: MonitorConfig, *, running: bool) -> None:
        """Build the stages for ``cfg``: new, or from the ``running`` ones (their state kept).

        Every stage is built before any is replaced, so a setting refused on the way leaves
        the pipeline as it was.
        """
        cfg.check()
        plant: ModelPlant = (self.plant if running and cfg.slope == self.cfg.slope
                 else make_plant(self.machine, cfg.slope))
        inputs = InputStage(cfg, self.inputs if running else None)
        filters = FilterStage(cfg, self.filters if running else None)
        latch = LatchStage(cfg, self.latch if running else None)
        ahead = LookAheadStage(self.machine, cfg, factory=self._lookahead_factory,
                               carry=self.ahead if running else None)
        load = LoadStage(self.machine, cfg, weighing=self._weighing,
                         carry=self.load if running else None)
        self.cfg, self.plant = cfg, plant
        self.inputs, self.filters, self.latch, self.ahead, self.load = (
            inputs, filters, latch, ahead, load)

    @property
    def state(self) -> MonitorState:
        """``tipover/state`` now."""
        return self.latch.tips.state

    @property
    def warning(self) -> bool:
        """``tipover/warning`` now."""
        return self.latch.tips.warning

    def reconfigure(self, cfg: MonitorConfig) -> None:
        """Apply new settings at run time, keeping the state and the counters.

        Thresholds, hysteresis, caution band, latch settings, deadband, staleness, joint
        names, stamp limit, slope and the filter windows take effect at once (a new window
        restarts its filter); the tilt source is fixed at start (it decides the
        subscriptions).
        """
        cfg.check()
        if cfg.tilt_source != self.cfg.tilt_source:
            raise ValueError("tilt_source cannot change at run time (restart the node)")
        self._build(cfg, running=True)

    # -- inputs ---------------------------------------------------------------------------
    def on_tilt_value(self, value: Any, mono: float) -> Rejection | None:
        """A ``base_tilt`` Float64 (rad) arrived at monotonic time ``mono`` (s)."""
        return self.inputs.on_tilt_value(value, mono)

    def on_imu(self, msg: Any, now: float | None, mono: float) -> Rejection | None:
        """An ``imu/data`` sample; ``now`` is the node clock (s) for the future check."""
        return self.inputs.on_imu(msg, now, mono)

    def on_payload(self, value: Any) -> Rejection | None:
        """A ``payload_mass`` message (kg): finite and >= 0 or rejected."""
        return self.load.on_payload(value)

    def on_command(self, circuit: str, value: Any, mono: float) -> Rejection | None:
        """A valve command of ``circuit`` ("boom" or "stick"), in [-1, 1], at ``mono`` (s).

        A non-finite or out-of-range command is rejected (the last valid one stays); once
        a circuit has been heard, silence for ``command_timeout`` after a command other
        than neutral makes the inputs stale.
        """
        return self.inputs.on_command(circuit, value, mono)

    def on_pressures(self, data: Any, mono: float) -> Rejection | None:
        """A ``hydraulics/pressures`` payload (4 values, Pa) arrived at ``mono`` (s)."""
        return self.inputs.on_pressures(data, mono)

    def on_joint_state(self, msg: Any, now: float | None, mono: float) -> Output | Rejection:
        """Validate and assess one JointState (``now``: node clock, ``mono``: monotonic s)."""
        s = self.inputs.on_joint_state(msg, now)
        if self.inputs.restarted:
            self.filters.reset()
            self.ahead.last_t = None
        if isinstance(s, Rejection):
            return s
        # the watches are fed now (the state below must see this sample) and put back if
        # the model cannot assess it
        before = self.inputs.feed(s, mono)
        v4, v5, a4, a5 = self.filters.arm(s)
        sw = self.filters.swing(s)
        swing = None if sw is None or s.swing is None else (s.swing, sw[0], sw[1])
        tilt = self.inputs.tilt if self.inputs.tilt is not None else 0.0
        est = self._weigh(s.t, s.boom_angle, s.stick_angle, v4, v5, tilt, mono)
        weighed = max(est.mass, 0.0) if est is not None and est.valid else None
        out = self._assess(s.t, s.boom_angle, s.stick_angle, v4, v5, a4, a5, tilt, mono,
                           weighed, swing)
        if isinstance(out, Rejection):
            self.inputs.unfeed(before)
        return out

    def _weigh(self, t: float, q4: float, q5: float, v4: float, v5: float, tilt: float,
               mono: float) -> PayloadEstimate | None:
        """Feed the payload estimate and choose the payload in use.

        The pressures count when they arrived within ``stale_timeout`` of ``mono``; the base
        is at rest for the weighing while |tilt| is below the latch's ``rest_tilt`` and no
        tip is latched.
        """
        tips = self.latch.tips
        rest_tilt = tips.cfg.rest_tilt
        resting = abs(tilt) < rest_tilt and not tips.latched
        # the tracker takes any non-zero tilt as "base not at rest"
        base = 0.0 if resting else (tilt if tilt != 0.0 else rest_tilt)
        return self.load.weigh(t, q4, q5, v4, v5, base, self.inputs.fresh_pressures(mono))

    @staticmethod
    def _finite_assessment(a: Assessment) -> bool:
        return all(math.isfinite(v) for v in (
            a.moment_front, a.moment_rear, a.energy_stability_front, a.energy_stability_rear,
            a.force_angle_front, a.force_angle_rear, *a.centre_of_gravity, *a.net_force))

    def edge_moments(self, q4: float, q5: float, v4: float, v5: float, a4: float, a5: float,
                     swing: tuple[float, float, float] | None) -> PerEdge | None:
        """The footprint's four edge moments (N m, > 0 stable) of one sample, or None.

        ``swing``: (angle rad, rate rad/s, acceleration rad/s^2) of the swing joint, None
        without it (swing 0, at rest). None when the machine has no footprint.
        """
        if self.edges is None:
            return None
        psi, vpsi, apsi = swing if swing is not None else (0.0, 0.0, 0.0)
        return self.edges.moments(psi, q4, q5, swing_rate=vpsi, boom_rate=v4, stick_rate=v5,
                                  swing_acc=apsi, boom_acc=a4, stick_acc=a5,
                                  payload_mass=self.load.payload_mass, slope=self.cfg.slope,
                                  cross_slope=self.cfg.cross_slope)

    def _assess(self, t: float, q4: float, q5: float, v4: float, v5: float, a4: float,
                a5: float, tilt: float, mono: float, weighed: float | None = None,
                swing: tuple[float, float, float] | None = None) -> Output | Rejection:
        payload = self.load.payload_mass
        a = assess(self.machine, q4, q5, v4, v5, a4, a5, base_tilt=tilt,
                   slope=self.cfg.slope, payload_mass=payload, plant=self.plant)
        edges = self.edge_moments(q4, q5, v4, v5, a4, a5, swing)
        if not self._finite_assessment(a) or (
                edges is not None and not all(math.isfinite(v) for v in edges)):
            # last guard: nothing non-finite is published (e.g. a huge filtered
            # acceleration after a jump); the sample is dropped and counted
            sw = "" if swing is None else (f", swing {swing[0]:g} rad, {swing[1]:g} rad/s, "
                                           f"{swing[2]:g} rad/s^2")
            return Rejection("non_finite", "assessment",
                             f"the model gave a non-finite result for boom {q4:g} rad, stick "
                             f"{q5:g} rad, rates ({v4:g}, {v5:g}) rad/s, accelerations "
                             f"({a4:g}, {a5:g}) rad/s^2, payload {payload:g} kg{sw}")
        if swing is not None and edges is not None:
            # the swing measured: every edge from the footprint (at swing 0 the front and
            # rear ones are the planar M_f and -M_r)
            front, rear = edges.front, edges.rear
        else:
            # the planar path: front and rear exactly as the planar model gives them
            front, rear = a.moment_front, -a.moment_rear
        left, right = (edges.left, edges.right) if edges is not None else (math.inf, math.inf)
        self.samples += 1
        f = self.filters
        tilt_rate = f.tilt_rate(t, tilt)
        dec_front, dec_rear = f.decision(t, front, rear)
        dec_left, dec_right = (f.side_decision(t, left, right) if edges is not None
                               else (math.inf, math.inf))
        margin_warning = self.latch.margins.update(dec_front, dec_rear, dec_left, dec_right)
        # caution: a decision margin within caution_band of its level in the last horizon
        # (a later minimum is not fed while an earlier one already says caution)
        side_level = self.cfg.warning_margin_side + self.cfg.caution_band
        caution = (f.min_front.update(t, dec_front)
                   < self.cfg.warning_margin_front + self.cfg.caution_band
                   or f.min_rear.update(t, dec_rear)
                   < self.cfg.warning_margin_rear + self.cfg.caution_band
                   or (edges is not None
                       and (f.min_left.update(t, dec_left) < side_level
                            or f.min_right.update(t, dec_right) < side_level))
                   or self.ahead.forecast_caution)
        # the load utilisation raises caution / warning as a margin does (same latch)
        u = self.load.utilisation(q4, q5)
        caution = caution or self.load.utilisation_level != "ok"
        margin_warning = margin_warning or self.load.utilisation_level == "warning"
        decision = Decision(t=t, tilt=tilt, tilt_rate=tilt_rate, front_margin=dec_front,
                            rear_margin=dec_rear, margin_warning=margin_warning,
                            caution=caution, overturned=self._overturned(tilt, q4, q5),
                            raw_front=front, raw_rear=rear)
        # stale: the latch keeps following the inputs, but stale is what is shown
        changed = self.latch.update(decision, stale=self._stale(mono))
        if self.latch.tips.latched:
            # during a tip the margins say nothing about the pose after it: the caution
            # band looks only at the samples since the event ended
            f.reset_minima()
        out = Output(t, front, rear, a, tilt, (a4, a5), self.warning, self.state, changed,
                     decision_front=dec_front, decision_rear=dec_rear, tilt_rate=tilt_rate,
                     rates=(v4, v5), angles=(q4, q5), load_utilisation=u,
                     estimated_payload=weighed, payload_mass=self.load.payload_mass,
                     payload_source=self.load.payload_source,
                     left_margin=left if edges is not None else math.nan,
                     right_margin=right if edges is not None else math.nan,
                     decision_left=dec_left if edges is not None else math.nan,
                     decision_right=dec_right if edges is not None else math.nan,
                     swing=swing[0] if swing is not None else None,
                     swing_rate=swing[1] if swing is not None else None)
        self.last = out
        return out

    def _overturned(self, tilt: float, q4: float, q5: float) -> bool:
        if abs(tilt) <= self.cfg.tilt_deadband:
            return False
        # tipping_angle is a magnitude for either edge (rad > 0)
        edge = Phase.TIP_FRONT if tilt > 0.0 else Phase.TIP_REAR
        return abs(tilt) > self.plant.tipping_angle(edge, q4, q5, self.load.payload_mass)

    def _stale(self, mono: float) -> bool:
        return bool(self.inputs.stale(mono))

    def refresh(self, mono: float) -> bool:
        """Periodic check: go stale (and raise the warning) when inputs stopped.

        Returns True when the state or warning changed. Leaving the stale state needs a
        fresh sample (:meth:`on_joint_state`).
        """
        if self._stale(mono):
            return self.latch.set_stale()
        return False

    def stale_inputs(self, mono: float) -> list[str]:
        """Names of the inputs that are stale now (:meth:`InputStage.stale`)."""
        return self.inputs.stale(mono)

    # -- the look-ahead ----------------------------------------------------------------------
    def prediction_due(self) -> bool:
        """True when a prediction is due from the newest sample.

        Due at the first sample, then once the stamps have advanced ``1 / predict_rate_hz``
        since the last one: the schedule runs on the stamps, so an offline run repeats.
        """
        return self.last is not None and self.ahead.due(self.last.t)

    def estimate(self, mono: float) -> Estimate | None:
        """The state estimate of the newest sample, or None before the first.

        Valve commands as last seen (neutral before the first one); pressures when they
        arrived within ``stale_timeout`` of ``mono``, else None (estimated).
        """
        o = self.last
        if o is None:
            return None
        commands = self.inputs.commands
        return Estimate(t=o.t, boom_angle=o.angles[0], stick_angle=o.angles[1],
                        boom_rate=o.rates[0], stick_rate=o.rates[1], base_tilt=o.base_tilt,
                        base_tilt_rate=o.tilt_rate, payload_mass=self.load.payload_mass,
                        boom_command=commands["boom"] or 0.0,
                        stick_command=commands["stick"] or 0.0,
                        pressures=self.inputs.fresh_pressures(mono))

    def begin_prediction(self, mono: float) -> Estimate | None:
        """The estimate to predict from if a prediction is due (and mark it done), or None."""
        if not self.prediction_due():
            return None
        est = self.estimate(mono)
        if est is not None:
            self.ahead.last_t = est.t
            swing = self.last.swing if self.last is not None else None
            if swing is not None and abs(math.remainder(swing, 2.0 * math.pi)) \
                    > LOOKAHEAD_SWING_LIMIT:
                self.ahead.forecast = None
                self.ahead.forecast_caution = False
                return None
        return est

    def finish_prediction(self, result: Forecast | str, mono: float
                          ) -> tuple[Forecast | None, bool]:
        """Take a look-ahead answer (a :class:`~.lookahead.Forecast` or a reason string).

        A reason (no prediction from this state) publishes nothing and keeps the caution of
        the last forecast. Returns ``(forecast or None, changed)``: a predicted tip raises
        ``caution`` at once (``changed``: ``tipover/state`` changed).
        """
        f = self.ahead.take(result)
        if f is None or not self.ahead.forecast_caution:
            return f, False
        return f, self.latch.raise_caution(stale=self._stale(mono))

    def predict(self, mono: float) -> tuple[Forecast | None, bool]:
        """Run the look-ahead here, synchronously, from the newest sample if it is due.

        Returns :meth:`finish_prediction`'s answer; ``(None, False)`` when none was due or
        there is no look-ahead here.
        """
        forecaster = self.ahead.forecaster
        if forecaster is None:
            return None, False
        est = self.begin_prediction(mono)
        if est is None:
            return None, False
        return self.finish_prediction(forecaster.forecast(est), mono)
