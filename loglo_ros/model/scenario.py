"""Scenario files: valve schedules, arm trajectories, triggers, payload events, slope.

A scenario says what the operator does to the machine over time. It is read once, validated
with :class:`~loglo_ros.model.yamlio.Source` (every error names file, key, line and rule) and
turned into frozen dataclasses that the :class:`~.hybrid.simulator.Simulator` consumes.

Layout (all keys documented in ``docs/model.md``)::

    name: paper_case1_horizontal        # optional, default: the file stem
    description: "..."                  # optional
    machine: default                    # optional: "default" or a path (relative to this file)
    duration: 20.0                      # s
    slope_deg: 0.0                      # or slope (rad); > 0 facing uphill
    hydraulics: true                    # false: the arm follows the `arm:` trajectories
    initial:
      boom_angle_deg: 50.0              # or boom_angle (rad)
      stick_angle_deg: -130.0           # or stick_angle (rad)
      payload_mass: 5000.0              # kg at the stick tip
    commands:                           # spool commands in [-1, 1] (hydraulics: true)
      boom:  {interp: linear, points: [[0.0, 0.0], [1.0, -0.4]]}
      stick: {interp: step, points: [[0.0, 0.0], [1.0, 0.8]]}
    arm:                                # joint angle trajectories (hydraulics: false)
      boom:  {interp: smooth, points_deg: [[1.0, 50.0], [10.0, 0.0]]}
    payload:                            # time-triggered pick / drop
      - {t: 15.0, mass: 0.0}
    triggers:                           # state-triggered actions, each fires once
      - name: retract
        when: {base_tilt_deg: {above: 6.0}, t: {above: 5.0}}   # all must hold
        commands: {stick: {interp: step, points: [[0.0, -1.0]]}}  # times after firing
        arm: {stick: {to_deg: -90.0, duration: 1.5}}
        payload_mass: 0.0
        after: other_trigger            # optional: armed once that trigger has fired

Angles are radians unless the key ends in ``_deg`` (then degrees, converted on load).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import ConfigError
from ..paths import default_machine_file
from .yamlio import Source, join_key, load_yaml

if TYPE_CHECKING:
    from .params import Machine

CIRCUITS = ("boom", "stick")
#: the valves a scenario may command: the arm's circuits and the swing (the 3D model's)
VALVES = (*CIRCUITS, "swing")
INTERPS = ("step", "linear", "smooth")
_DEG = math.pi / 180.0

#: Signals a trigger condition may test, with their SI unit. ``<name>_deg`` is accepted for
#: the angle signals (degrees, or degrees per second for rates).
SIGNALS: dict[str, str] = {
    "t": "s",
    "base_tilt": "rad",
    "boom_angle": "rad",
    "stick_angle": "rad",
    "base_tilt_rate": "rad/s",
    "boom_rate": "rad/s",
    "stick_rate": "rad/s",
    "moment_front": "N m",
    "moment_rear": "N m",
}
_ANGULAR = {"base_tilt", "boom_angle", "stick_angle", "base_tilt_rate", "boom_rate",
            "stick_rate"}


# ----------------------------------------------------------------------------------------
# Schedules
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Schedule:
    """A piecewise function of time through the points ``(times[k], values[k])``.

    ``interp``: ``"step"`` holds each value until the next point (piecewise constant),
    ``"linear"`` ramps linearly between points, ``"smooth"`` blends with a quintic of zero
    velocity and acceleration at every point (for joint trajectories). Before the first point
    the first value holds, after the last point the last value. Units are those of the
    quantity scheduled (spool command: 1; joint angle: rad).
    """

    times: tuple[float, ...]
    values: tuple[float, ...]
    interp: str = "step"

    def __post_init__(self) -> None:
        if len(self.times) != len(self.values) or not self.times:
            raise ValueError("Schedule needs as many times as values, at least one")
        if any(b < a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("Schedule times must not decrease")
        if self.interp not in INTERPS:
            raise ValueError(f"Schedule interp must be one of {INTERPS}, got {self.interp!r}")

    @staticmethod
    def constant(value: float) -> Schedule:
        """The schedule holding ``value`` for all time."""
        return Schedule((0.0,), (float(value),), "step")

    def shifted(self, dt: float) -> Schedule:
        """The same schedule with every time moved by ``dt`` (s)."""
        return Schedule(tuple(t + dt for t in self.times), self.values, self.interp)

    def breakpoints(self) -> tuple[float, ...]:
        """Times where the schedule or a derivative the integrator sees is discontinuous."""
        return self.times

    def _segment(self, t: float) -> int:
        """Index k with times[k] <= t < times[k+1] (clipped to the ends)."""
        return bisect_right(self.times, t) - 1

    def value(self, t: float) -> float:
        """Scheduled value at time ``t`` (right-continuous at the points)."""
        k = self._segment(t)
        if k < 0:
            return self.values[0]
        if k >= len(self.times) - 1 or self.interp == "step":
            return self.values[k]
        t0, t1 = self.times[k], self.times[k + 1]
        v0, v1 = self.values[k], self.values[k + 1]
        if t1 <= t0:
            return v1
        s = (t - t0) / (t1 - t0)
        if self.interp == "linear":
            return v0 + (v1 - v0) * s
        return v0 + (v1 - v0) * s * s * s * (10.0 + s * (-15.0 + 6.0 * s))

    def derivatives(self, t: float) -> tuple[float, float, float]:
        """(value, first, second time derivative) at ``t``; units per s and per s^2."""
        k = self._segment(t)
        if k < 0 or k >= len(self.times) - 1 or self.interp == "step":
            return self.value(t), 0.0, 0.0
        t0, t1 = self.times[k], self.times[k + 1]
        v0, v1 = self.values[k], self.values[k + 1]
        h = t1 - t0
        if h <= 0.0:
            return v1, 0.0, 0.0
        s = (t - t0) / h
        dv = v1 - v0
        if self.interp == "linear":
            return v0 + dv * s, dv / h, 0.0
        p = s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
        dp = 30.0 * s * s * (1.0 - s) ** 2
        ddp = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s)
        return v0 + dv * p, dv * dp / h, dv * ddp / (h * h)


@dataclass(frozen=True)
class MoveTo:
    """A joint move decided when a trigger fires.

    From the current angle and rate to ``target`` (rad) at rest in ``duration`` (s), on a quintic
    (position, velocity and acceleration continuous at the start when the start acceleration is
    given).
    """

    target: float
    duration: float


@dataclass(frozen=True)
class Quintic:
    """A quintic polynomial in ``t - t0`` on ``[t0, t0 + duration]``; constant after.

    Built by :func:`quintic_move`. ``coeffs`` are c0..c5 (rad, rad/s, ...).
    """

    t0: float
    duration: float
    coeffs: tuple[float, float, float, float, float, float]

    def breakpoints(self) -> tuple[float, ...]:
        """Start and end of the move (s)."""
        return (self.t0, self.t0 + self.duration)

    def derivatives(self, t: float) -> tuple[float, float, float]:
        """(angle rad, rate rad/s, acceleration rad/s^2) at ``t``."""
        c0, c1, c2, c3, c4, c5 = self.coeffs
        tau = min(max(t - self.t0, 0.0), self.duration)
        q = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
        if t >= self.t0 + self.duration:
            return q, 0.0, 0.0
        if t < self.t0:
            return c0, 0.0, 0.0
        v = c1 + tau * (2 * c2 + tau * (3 * c3 + tau * (4 * c4 + tau * 5 * c5)))
        a = 2 * c2 + tau * (6 * c3 + tau * (12 * c4 + tau * 20 * c5))
        return q, v, a

    def value(self, t: float) -> float:
        """Angle (rad) at ``t``."""
        return self.derivatives(t)[0]


def quintic_move(t0: float, q0: float, v0: float, a0: float, target: float,
                 duration: float) -> Quintic:
    """Quintic from (q0, v0, a0) at ``t0`` to (target, 0, 0) at ``t0 + duration``."""
    T = duration
    h = target - q0
    c3 = (20.0 * h - 12.0 * v0 * T - 3.0 * a0 * T * T) / (2.0 * T ** 3)
    c4 = (-30.0 * h + 16.0 * v0 * T + 3.0 * a0 * T * T) / (2.0 * T ** 4)
    c5 = (12.0 * h - 6.0 * v0 * T - a0 * T * T) / (2.0 * T ** 5)
    return Quintic(t0, T, (q0, v0, a0 / 2.0, c3, c4, c5))


# ----------------------------------------------------------------------------------------
# Triggers
# ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Condition:
    """``signal`` is above (``op == "above"``) or below ``threshold`` (SI units)."""

    signal: str
    op: str
    threshold: float

    def margin(self, value: float) -> float:
        """Positive when the condition holds; zero on its boundary (SI units of the signal)."""
        return value - self.threshold if self.op == "above" else self.threshold - value


@dataclass(frozen=True)
class Trigger:
    """A once-only action fired when every condition holds.

    ``commands``: new spool schedules per circuit, times relative to the firing time.
    ``arm``: joint moves per joint (kinematic mode). ``payload_mass``: new payload (kg).
    ``after``: the name of a trigger that must have fired before this one is armed.
    """

    name: str
    conditions: tuple[Condition, ...]
    commands: Mapping[str, Schedule] = field(default_factory=dict)
    arm: Mapping[str, MoveTo] = field(default_factory=dict)
    payload_mass: float | None = None
    after: str | None = None

    def margin(self, signals: Mapping[str, float]) -> float:
        """Min over conditions of their margins: > 0 exactly when the trigger holds."""
        return min(c.margin(signals[c.signal]) for c in self.conditions)

    def signals(self) -> frozenset[str]:
        """The signal names the conditions test."""
        return frozenset(c.signal for c in self.conditions)


@dataclass(frozen=True)
class PayloadEvent:
    """At time ``t`` (s) the payload becomes ``mass`` (kg): a pick or a drop."""

    t: float
    mass: float


@dataclass(frozen=True)
class Scenario:
    """A validated scenario (SI units, radians)."""

    name: str
    description: str
    file: str | None
    machine_file: Path
    duration: float
    slope: float
    hydraulics: bool
    boom_angle: float
    stick_angle: float
    payload_mass: float
    commands: Mapping[str, Schedule]
    arm: Mapping[str, Schedule]
    payload_events: tuple[PayloadEvent, ...]
    triggers: tuple[Trigger, ...]
    #: where the initial angles were written: logical key -> (key as written, line)
    written: Mapping[str, tuple[str, int | None]] = field(default_factory=dict)
    #: the initial swing angle (rad, ``initial.swing`` / ``swing_deg``) and the slope across
    #: the tracks (rad, ``cross_slope`` / ``cross_slope_deg``, > 0 the left track higher)
    swing_angle: float = 0.0
    cross_slope: float = 0.0

    @property
    def spatial(self) -> bool:
        """True when the scenario needs the 3D model: it swings, or stands on a cross slope."""
        return (self.swing_angle != 0.0 or self.cross_slope != 0.0 or "swing" in self.commands
                or any("swing" in trig.commands for trig in self.triggers))


# ----------------------------------------------------------------------------------------
# Loading
# ----------------------------------------------------------------------------------------
_TOP_REQUIRED = ("duration", "initial")
_TOP_OPTIONAL = ("name", "description", "machine", "slope", "slope_deg", "cross_slope",
                 "cross_slope_deg", "hydraulics", "commands", "arm", "payload", "triggers")


def check_scenario_limits(scenario: Scenario, machine: Machine) -> None:
    """Check a scenario against the machine: a ConfigError (file, key, line) otherwise.

    The initial angles within the joint limits, every payload it sets at most
    ``payload.max_mass``; what the planar and the 3D runners check alike.
    """
    lim = machine.limits
    for name, value, (lo, hi) in (("boom_angle", scenario.boom_angle, lim.boom_angle),
                                  ("stick_angle", scenario.stick_angle, lim.stick_angle)):
        key, line = scenario.written.get(f"initial.{name}", (f"initial.{name}", None))
        check_in_limits(value, lo, hi, src_file=scenario.file, key=key, line=line)
    limit = machine.payload.max_mass
    masses = [("initial.payload_mass", scenario.payload_mass)]
    masses += [(f"payload[{i}].mass", e.mass) for i, e in enumerate(scenario.payload_events)]
    masses += [(f"triggers[{i}].payload_mass", tr.payload_mass)
               for i, tr in enumerate(scenario.triggers) if tr.payload_mass is not None]
    for key, m in masses:
        if m > limit:
            raise ConfigError(f"must be <= the machine's payload.max_mass {limit:g} kg, got "
                              f"{m:g}", file=scenario.file, key=key)


def planar_only(scenario: Scenario, what: str) -> None:
    """A ConfigError naming the key unless ``scenario`` is the planar model's (issue 20).

    ``what``: who refuses it (the planar simulator, a node). A scenario that swings or stands
    on a cross slope needs the 3D model (:mod:`loglo_ros.model.hybrid.spatial`), which
    ``loglo-ros scenario run`` uses for it; the live nodes do not swing yet.
    """
    if not scenario.spatial:
        return
    if scenario.cross_slope:
        key = "cross_slope"
    elif scenario.swing_angle:
        key = "initial.swing"
    elif "swing" in scenario.commands:
        key = "commands.swing"
    else:
        key = "triggers"
    raise ConfigError(f"{what} runs the planar model; this scenario swings or stands on a "
                      f"cross slope, which only the 3D model does (`loglo-ros scenario run` "
                      f"runs it there)", file=scenario.file, key=key)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raises :class:`ConfigError` (file, key, line).

    Any file gives either a scenario or a ConfigError: :func:`load_yaml` reports bytes that
    are not UTF-8, duplicate keys and nesting too deep for the YAML parser.
    """
    data, src = load_yaml(path)
    return scenario_from_mapping(data, src, base_dir=Path(path).resolve().parent,
                                 default_name=Path(path).stem)


def scenario_from_mapping(data: Any, src: Source, *, base_dir: Path | None = None,
                          default_name: str = "scenario") -> Scenario:
    """Validate parsed YAML ``data`` (with line info ``src``) into a :class:`Scenario`."""
    top = src.mapping(data, "")
    src.keys(top, "", required=_TOP_REQUIRED, optional=_TOP_OPTIONAL)
    name = src.string(top, "", "name", default=default_name)
    description = src.string(top, "", "description", default="")
    machine_file = _machine_file(top, src, base_dir)
    duration = src.number(top, "", "duration", positive=True, maximum=3600.0)
    slope = _angle(top, src, "", "slope", default=0.0, limit=math.radians(45.0))
    cross = _angle(top, src, "", "cross_slope", default=0.0, limit=math.radians(30.0))
    hydraulics = _boolean(top, src, "", "hydraulics", default=True)

    init = src.mapping(top["initial"], "initial")
    src.keys(init, "initial", optional=("boom_angle", "boom_angle_deg", "stick_angle",
                                        "stick_angle_deg", "swing", "swing_deg",
                                        "payload_mass"))
    boom = _angle(init, src, "initial", "boom_angle", default=None, limit=math.pi)
    stick = _angle(init, src, "initial", "stick_angle", default=None, limit=math.pi)
    swing = _angle(init, src, "initial", "swing", default=0.0, limit=math.pi)
    payload = src.number(init, "initial", "payload_mass", default=0.0, minimum=0.0,
                         maximum=1.0e5)

    written = {}
    for joint in ("boom_angle", "stick_angle"):
        k = f"initial.{joint}_deg" if f"{joint}_deg" in init else f"initial.{joint}"
        written[f"initial.{joint}"] = (k, src.line(k))
    commands = _schedules(top.get("commands"), src, "commands", kind="command")
    arm = _schedules(top.get("arm"), src, "arm", kind="angle")
    if hydraulics and arm:
        raise src.error("arm", "joint trajectories need hydraulics: false (with hydraulics "
                               "the valve commands drive the arm)")
    if not hydraulics and commands:
        raise src.error("commands", "valve commands need hydraulics: true (without "
                                    "hydraulics give joint trajectories under arm:)")
    events = _payload_events(top.get("payload"), src, duration)
    triggers = _triggers(top.get("triggers"), src, hydraulics)
    return Scenario(name=name, description=description, file=src.file,
                    machine_file=machine_file, duration=duration, slope=slope,
                    hydraulics=hydraulics, boom_angle=boom, stick_angle=stick,
                    payload_mass=payload, commands=commands, arm=arm,
                    payload_events=events, triggers=triggers, written=written,
                    swing_angle=swing, cross_slope=cross)


def _machine_file(top: Mapping[str, Any], src: Source, base_dir: Path | None) -> Path:
    name = src.string(top, "", "machine", default="default")
    if name == "default":
        return default_machine_file()
    p = Path(name)
    if not p.is_absolute() and base_dir is not None:
        p = base_dir / p
    if not p.is_file():
        raise src.error("machine", f"machine file not found: {p}")
    return p


def _boolean(data: Mapping[str, Any], src: Source, key: str, name: str, *,
             default: bool) -> bool:
    if name not in data:
        return default
    v = data[name]
    if not isinstance(v, bool):
        raise src.error(join_key(key, name), f"must be true or false, got {v!r}")
    return v


def _angle(data: Mapping[str, Any], src: Source, key: str, name: str, *,
           default: float | None, limit: float) -> float:
    """An angle given as ``name`` (rad) or ``name_deg`` (deg), not both; |angle| <= limit."""
    deg = name + "_deg"
    if name in data and deg in data:
        raise src.error(join_key(key, deg), f"give {name} (rad) or {deg} (deg), not both")
    if deg in data:
        v = src.number(data, key, deg) * _DEG
        full = join_key(key, deg)
    elif name in data:
        v = src.number(data, key, name)
        full = join_key(key, name)
    else:
        if default is None:
            raise src.error(join_key(key, name), f"missing required key ({name} in rad or "
                                              f"{deg} in deg)")
        return default
    if abs(v) > limit:
        raise src.error(full, f"must be within +-{math.degrees(limit):g} deg, got "
                              f"{math.degrees(v):g} deg")
    return v


def _schedules(data: Any, src: Source, key: str, *, kind: str) -> dict[str, Schedule]:
    if data is None:
        return {}
    m = src.mapping(data, key)
    names = VALVES if kind == "command" else CIRCUITS
    src.keys(m, key, optional=names)
    return {c: _schedule(m[c], src, f"{key}.{c}", kind=kind) for c in names if c in m}


def _schedule(data: Any, src: Source, key: str, *, kind: str) -> Schedule:
    """``{interp, points}`` (or ``points_deg`` for angles); a bare number is a constant."""
    if isinstance(data, (int, float)) and not isinstance(data, bool):
        value = float(data)
        if kind == "command" and abs(value) > 1.0:
            raise src.error(key, f"a spool command must be within [-1, 1], got {value:g}")
        return Schedule.constant(value)
    m = src.mapping(data, key)
    opt = ("interp", "points", "points_deg") if kind == "angle" else ("interp", "points")
    src.keys(m, key, optional=opt)
    interp = src.string(m, key, "interp", default="smooth" if kind == "angle" else "step",
                        choices=INTERPS)
    scale = 1.0
    pkey = "points"
    if kind == "angle" and "points_deg" in m:
        if "points" in m:
            raise src.error(f"{key}.points_deg", "give points (rad) or points_deg, not both")
        pkey, scale = "points_deg", _DEG
    if pkey not in m:
        raise src.error(f"{key}.points", "missing required key")
    pts = m[pkey]
    full = f"{key}.{pkey}"
    if not isinstance(pts, list) or not pts:
        raise src.error(full, "must be a non-empty list of [t, value] pairs")
    times: list[float] = []
    values: list[float] = []
    for i, p in enumerate(pts):
        pk = f"{full}[{i}]"
        if (not isinstance(p, list) or len(p) != 2
                or any(isinstance(x, bool) or not isinstance(x, (int, float))
                       or not math.isfinite(x) for x in p)):
            raise src.error(pk, f"must be a pair [t, value] of finite numbers, got {p!r}")
        t, v = float(p[0]), float(p[1]) * scale
        if t < 0.0:
            raise src.error(pk, f"time must be >= 0, got {t:g}")
        if times and t < times[-1]:
            raise src.error(pk, f"times must not decrease ({t:g} after {times[-1]:g})")
        if kind == "command" and abs(v) > 1.0:
            raise src.error(pk, f"a spool command must be within [-1, 1], got {v:g}")
        if kind == "angle" and abs(v) > math.pi:
            raise src.error(pk, f"a joint angle must be within +-180 deg, got {v:g} rad")
        times.append(t)
        values.append(v)
    return Schedule(tuple(times), tuple(values), interp)


def _payload_events(data: Any, src: Source, duration: float) -> tuple[PayloadEvent, ...]:
    if data is None:
        return ()
    if not isinstance(data, list):
        raise src.error("payload", "must be a list of {t, mass} items")
    out: list[PayloadEvent] = []
    for i, item in enumerate(data):
        k = f"payload[{i}]"
        m = src.mapping(item, k)
        src.keys(m, k, required=("t", "mass"))
        t = src.number(m, k, "t", minimum=0.0, maximum=duration)
        mass = src.number(m, k, "mass", minimum=0.0, maximum=1.0e5)
        if out and t < out[-1].t:
            raise src.error(f"{k}.t", f"times must not decrease ({t:g} after {out[-1].t:g})")
        out.append(PayloadEvent(t, mass))
    return tuple(out)


def _triggers(data: Any, src: Source, hydraulics: bool) -> tuple[Trigger, ...]:
    if data is None:
        return ()
    if not isinstance(data, list):
        raise src.error("triggers", "must be a list of trigger mappings")
    out: list[Trigger] = []
    names: set[str] = set()
    for i, item in enumerate(data):
        k = f"triggers[{i}]"
        m = src.mapping(item, k)
        src.keys(m, k, required=("when",), optional=("name", "commands", "arm",
                                                      "payload_mass", "after"))
        name = src.string(m, k, "name", default=f"trigger{i}")
        if name in names:
            raise src.error(f"{k}.name", f"duplicate trigger name {name!r}")
        names.add(name)
        conditions = _conditions(m["when"], src, f"{k}.when")
        commands = _schedules(m.get("commands"), src, f"{k}.commands", kind="command")
        arm = _moves(m.get("arm"), src, f"{k}.arm")
        if commands and not hydraulics:
            raise src.error(f"{k}.commands", "valve commands need hydraulics: true")
        if arm and hydraulics:
            raise src.error(f"{k}.arm", "joint moves need hydraulics: false")
        payload = None
        if "payload_mass" in m:
            payload = src.number(m, k, "payload_mass", minimum=0.0, maximum=1.0e5)
        if not commands and not arm and payload is None:
            raise src.error(k, "a trigger must do something (commands, arm or payload_mass)")
        after = None
        if "after" in m:
            after = src.string(m, k, "after")
            earlier = sorted(names - {name})
            if after not in earlier:
                raise src.error(f"{k}.after", f"must name an earlier trigger, got {after!r} "
                                              f"(earlier: {', '.join(earlier) or 'none'})")
        out.append(Trigger(name, conditions, commands, arm, payload, after))
    return tuple(out)


def _conditions(data: Any, src: Source, key: str) -> tuple[Condition, ...]:
    m = src.mapping(data, key)
    if not m:
        raise src.error(key, "needs at least one condition")
    allowed = list(SIGNALS) + [s + "_deg" for s in sorted(_ANGULAR)]
    src.keys(m, key, optional=allowed)
    out = []
    for sig, spec in m.items():
        ck = f"{key}.{sig}"
        cm = src.mapping(spec, ck)
        src.keys(cm, ck, optional=("above", "below"))
        if len(cm) != 1:
            raise src.error(ck, "give exactly one of above, below")
        op = next(iter(cm))
        v = src.number(cm, ck, op)
        base = sig[:-4] if sig.endswith("_deg") else sig
        if sig.endswith("_deg"):
            v *= _DEG
        out.append(Condition(base, op, v))
    return tuple(out)


def _moves(data: Any, src: Source, key: str) -> dict[str, MoveTo]:
    if data is None:
        return {}
    m = src.mapping(data, key)
    src.keys(m, key, optional=CIRCUITS)
    out = {}
    for joint in CIRCUITS:
        if joint not in m:
            continue
        jk = f"{key}.{joint}"
        mm = src.mapping(m[joint], jk)
        src.keys(mm, jk, required=("duration",), optional=("to", "to_deg"))
        target = _angle(mm, src, jk, "to", default=None, limit=math.pi)
        duration = src.number(mm, jk, "duration", positive=True, maximum=60.0)
        out[joint] = MoveTo(target, duration)
    return out


def check_in_limits(value: float, lo: float, hi: float, *, src_file: str | None,
                    key: str, line: int | None = None) -> None:
    """Raise a :class:`ConfigError` when an initial joint angle is outside the joint limits.

    Called by the runner, which knows the machine.
    """
    if not (lo <= value <= hi):
        raise ConfigError(f"must be within the joint limits [{math.degrees(lo):g}, "
                          f"{math.degrees(hi):g}] deg, got {math.degrees(value):g} deg",
                          file=src_file, key=key, line=line)


__all__: Sequence[str] = (
    "CIRCUITS", "Condition", "MoveTo", "PayloadEvent", "Quintic", "SIGNALS", "Scenario",
    "Schedule", "Trigger", "VALVES", "check_in_limits", "check_scenario_limits",
    "load_scenario", "planar_only",
    "quintic_move", "scenario_from_mapping",
)
