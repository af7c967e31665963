"""Machine parameters: geometry, links, limits, payload, impact tolerances (frozen dataclasses).

The optional ``footprint`` and ``swing`` sections (issue 20) add the track footprint, the swing
axis, the upper structure's mass properties, the swing drive and the arm links' inertia
tensors (``links.boom.inertia_tensor``, ``links.stick.inertia_tensor``) for the 3D support
polygon of :mod:`loglo_ros.model.footprint`. They come together or not at all; a machine file
without them loads as before, with :attr:`Machine.swing` ``None`` (then there are no side
edges: only the planar front and rear).

A machine file (``msg_config/machines/*.yaml``) is validated once, here, and every broken rule
raises :class:`~loglo_ros.errors.ConfigError` naming the file, the dotted key, the line and
the rule. Downstream code trusts a :class:`Machine` and never re-checks it.

Conventions (docs/architecture.md): SI units and radians; frame 3 at the boom pivot, x3 forward,
y3 up; boom and stick centres of gravity in their DH frames 4 and 5 (origin at the *distal*
end, x along the link, Table II). The hydraulic section is parsed by
:func:`loglo_ros.model.hydraulics.hydraulics_from_mapping` (owned by that module).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from .hydraulics import (
    HydraulicParams,
    MotorCircuitRec,
    MotorRec,
    ValveParams,
    check_stroke_covers,
    hydraulics_from_mapping,
    valve_from_mapping,
)
from .yamlio import Source, load_yaml

__all__ = [
    "Edges",
    "Footprint",
    "Geometry",
    "ImpactParams",
    "Limits",
    "Link",
    "Machine",
    "Payload",
    "Swing",
    "SwingDrive",
    "UpperStructure",
    "load_machine",
    "machine_from_mapping",
]


@dataclass(frozen=True)
class Link:
    """A rigid link of the planar model.

    mass: kg; inertia: kg m^2 about the centre of mass, about z; cg: (x, y) m of the centre of
    mass in the link's own frame (frame 3 for the base, DH frames 4 and 5 for boom and stick).
    """

    mass: float
    inertia: float
    cg: tuple[float, float]


@dataclass(frozen=True)
class Edges:
    """The two tipping edges in frame 3, (x3, y3) in m (NOTES.md reading B)."""

    front: tuple[float, float]
    rear: tuple[float, float]

    @property
    def l1(self) -> float:
        """Distance between the edges (m), l1 of eq. (7)."""
        return math.hypot(self.front[0] - self.rear[0], self.front[1] - self.rear[1])


@dataclass(frozen=True)
class Geometry:
    """Table I lengths (m) and the edges: d3 pivot height, a4 boom, a5 stick."""

    d3: float
    a4: float
    a5: float
    edges: Edges


@dataclass(frozen=True)
class Limits:
    """Joint ranges (rad) as (min, max): boom_angle = q4, stick_angle = q5."""

    boom_angle: tuple[float, float]
    stick_angle: tuple[float, float]


@dataclass(frozen=True)
class Payload:
    """Point mass at the stick tip (kg): the default carried and the maximum admitted."""

    default_mass: float
    max_mass: float


@dataclass(frozen=True)
class ImpactParams:
    """Impact handling (section 3.2, algorithm steps 4-5).

    rest_rate_tolerance: rad/s, a base rate after impact below this is "negligible" (step 5).
    tilt_epsilon: rad, the epsilon of step 4 (impact declared when |tilt| returns below it).
    """

    rest_rate_tolerance: float
    tilt_epsilon: float


@dataclass(frozen=True)
class Weighing:
    """Assumptions of the payload weighed from the boom pressures (``weighing`` section).

    Read by :mod:`loglo_ros.capacity.payload` (the model itself does not use them):
    ``pressure_sigma`` (Pa, one sigma per transducer), ``friction_fraction`` (of the modelled
    viscous friction force), ``acceleration_sigma`` (rad/s^2, unmodelled joint
    accelerations), ``max_rate`` (rad/s, the fastest "slow motion"), ``min_lever`` (m, the
    shortest load lever about the boom pivot that still weighs).
    """

    pressure_sigma: float
    friction_fraction: float
    acceleration_sigma: float
    max_rate: float
    min_lever: float


Tensor = tuple[tuple[float, float, float], tuple[float, float, float],
               tuple[float, float, float]]


@dataclass(frozen=True)
class Footprint:
    """The tracks' contact with the ground (``footprint`` section), m.

    track_length: along the tracks, between the front and rear tipping edges (equal to
    :attr:`Edges.l1`); gauge: between the track centre lines; shoe_width: of one track shoe.
    The side tipping edges are the outer edges of the shoes, ``half_width`` from the centre
    line between the tracks.
    """

    track_length: float
    gauge: float
    shoe_width: float

    @property
    def half_width(self) -> float:
        """Distance (m) from the centre line between the tracks to a side edge."""
        return 0.5 * (self.gauge + self.shoe_width)


@dataclass(frozen=True)
class UpperStructure:
    """The rotating upper structure (``swing.upper_structure``): a rigid body fixed in frame 3.

    mass: kg; cg: (x3, y3, z3) m of its centre of mass in frame 3; inertia: (3, 3) kg m^2,
    the inertia tensor about that centre in frame-3 axes (x3 forward, y3 up, z3 = x3 x y3,
    to the right).
    """

    mass: float
    cg: tuple[float, float, float]
    inertia: Tensor


@dataclass(frozen=True)
class SwingDrive:
    """The swing motor and its gear train (``swing.motor``).

    displacement: m^3 per motor revolution; gear_ratio: motor revolutions per revolution of
    the upper structure (the whole reduction, planetary and pinion on the slewing ring);
    brake_torque: N m, the holding torque of the spring-applied swing brake at the motor shaft;
    efficiency: the mechanical efficiency of motor and gears (-); line_volume: m^3 of oil on
    each side of the motor (motor and lines to the valve); leakage: m^3/(s Pa) across the motor.
    """

    displacement: float
    gear_ratio: float
    brake_torque: float
    efficiency: float
    line_volume: float
    leakage: float

    @property
    def displacement_at_axis(self) -> float:
        """m^3 of oil per radian of swing: ``displacement * gear_ratio / (2 pi)``."""
        return self.displacement * self.gear_ratio / (2.0 * math.pi)

    def record(self) -> MotorRec:
        """The :class:`~.hydraulics.MotorRec` of the drive, for the compiled equations."""
        return MotorRec(self.displacement_at_axis, self.efficiency, self.line_volume,
                        self.leakage)

    @property
    def brake_torque_at_axis(self) -> float:
        """The brake's holding torque about the swing axis (N m), losses neglected."""
        return self.brake_torque * self.gear_ratio


@dataclass(frozen=True)
class Swing:
    """The swing joint and what it carries (``swing`` section plus the arm's inertia tensors).

    axis: (x3, z3) m, where the vertical swing axis (parallel to y3) pierces the x3-z3 plane
    of frame 3; upper: the upper structure; drive: the swing motor; valve: the swing circuit's
    spool valve (``swing.valve``; the pump and reliefs are the hydraulics section's, one pump
    section per circuit as for boom and stick); boom_inertia,
    stick_inertia: (3, 3) kg m^2 tensors about the links' centres of mass in their DH frames
    4 and 5 (zz equal to the planar ``links.*.inertia``).

    The carriage (tracks and car body, not rotating) is what the upper structure leaves of the
    paper's base (Table II): carriage_mass = m_base - m_upper (kg), carriage_cg (x3, y3, z3)
    m in frame 3 at swing 0 such that both together have the base's mass and centre, and
    carriage_izz (kg m^2, about the carriage's centre, about z3) such that both together have
    the base's planar inertia about its centre. Derived once, at load. carriage_ixx,
    carriage_iyy: kg m^2 about the carriage's centre, about its x (along the tracks: the roll
    over a side edge) and y (vertical) axes (``swing.carriage``); the carriage is taken
    symmetric about its x-y plane and its principal axes along C's.
    """

    axis: tuple[float, float]
    upper: UpperStructure
    drive: SwingDrive
    boom_inertia: Tensor
    stick_inertia: Tensor
    carriage_mass: float
    carriage_cg: tuple[float, float, float]
    carriage_izz: float
    carriage_ixx: float
    carriage_iyy: float
    valve: ValveParams

    def circuit(self) -> MotorCircuitRec:
        """The swing circuit's record (motor and valve) for the compiled equations."""
        return MotorCircuitRec(self.drive.record(), self.valve.record())

    @property
    def carriage_inertia(self) -> Tensor:
        """The carriage's inertia tensor (kg m^2) about its centre, carriage-frame axes."""
        return ((self.carriage_ixx, 0.0, 0.0), (0.0, self.carriage_iyy, 0.0),
                (0.0, 0.0, self.carriage_izz))


@dataclass(frozen=True)
class Machine:
    """A whole machine description. Cheap to copy and vary with :func:`dataclasses.replace`."""

    name: str
    gravity: float
    geometry: Geometry
    base: Link
    boom: Link
    stick: Link
    limits: Limits
    payload: Payload
    impact: ImpactParams
    hydraulics: HydraulicParams | None = None
    source: str | None = None
    weighing: Weighing | None = None
    footprint: Footprint | None = None
    swing: Swing | None = None

    # Short-hands used everywhere in the model code.
    @property
    def edges(self) -> Edges:
        """The tipping edges (frame 3)."""
        return self.geometry.edges

    @property
    def d3(self) -> float:
        """Pivot height above the edge line (m)."""
        return self.geometry.d3

    @property
    def a4(self) -> float:
        """Boom length (m)."""
        return self.geometry.a4

    @property
    def a5(self) -> float:
        """Stick length (m)."""
        return self.geometry.a5

    def with_payload_limits(self, default_mass: float, max_mass: float) -> Machine:
        """A copy with other payload limits (tests, what-if studies)."""
        return replace(self, payload=Payload(float(default_mass), float(max_mass)))


_TOP_REQUIRED = ("name", "gravity", "geometry", "links", "limits", "payload", "impact",
                 "hydraulics")
_GEOMETRY_KEYS = ("d3", "a4", "a5", "front_edge", "rear_edge")
_LINK_NAMES = ("base", "boom", "stick")
_LINK_KEYS = ("mass", "inertia", "cg")


def load_machine(path: str | Path) -> Machine:
    """Read and validate a machine file; raises ConfigError naming file, key, line, rule."""
    data, src = load_yaml(path)
    return machine_from_mapping(data, src)


def machine_from_mapping(data: Any, src: Source | None = None) -> Machine:
    """Validate parsed machine data (see the shipped ``cat215b.yaml`` for the layout)."""
    src = src if src is not None else Source()
    top = src.mapping(data, "")
    src.keys(top, "", required=_TOP_REQUIRED, optional=("weighing", "footprint", "swing"))
    name = src.string(top, "", "name")
    gravity = src.number(top, "", "gravity", positive=True)

    geo = src.mapping(top["geometry"], "geometry")
    src.keys(geo, "geometry", required=_GEOMETRY_KEYS)
    d3 = src.number(geo, "geometry", "d3", positive=True)
    a4 = src.number(geo, "geometry", "a4", positive=True)
    a5 = src.number(geo, "geometry", "a5", positive=True)
    front = src.vector(geo, "geometry", "front_edge", 2)
    rear = src.vector(geo, "geometry", "rear_edge", 2)
    edges = Edges((front[0], front[1]), (rear[0], rear[1]))

    links_map = src.mapping(top["links"], "links")
    src.keys(links_map, "links", required=_LINK_NAMES)
    links = {n: _link(src, links_map[n], f"links.{n}") for n in _LINK_NAMES}
    tensors = {n: _arm_tensor(src, links_map[n], f"links.{n}", links[n])
               for n in ("boom", "stick")}

    _check_geometry(src, d3, edges, links["base"])

    lim = src.mapping(top["limits"], "limits")
    src.keys(lim, "limits", required=("boom_angle", "stick_angle"))
    limits = Limits(_range(src, lim, "limits", "boom_angle"),
                    _range(src, lim, "limits", "stick_angle"))

    pay = src.mapping(top["payload"], "payload")
    src.keys(pay, "payload", required=("default_mass", "max_mass"))
    max_mass = src.number(pay, "payload", "max_mass", minimum=0.0)
    default_mass = src.number(pay, "payload", "default_mass", minimum=0.0)
    if default_mass > max_mass:
        raise src.error("payload.default_mass",
                        f"must be <= payload.max_mass ({max_mass:g}), got {default_mass:g}")
    payload = Payload(default_mass, max_mass)

    imp = src.mapping(top["impact"], "impact")
    src.keys(imp, "impact", required=("rest_rate_tolerance", "tilt_epsilon"))
    impact = ImpactParams(
        src.number(imp, "impact", "rest_rate_tolerance", positive=True),
        src.number(imp, "impact", "tilt_epsilon", positive=True, maximum=0.01),
    )

    hydraulics = _hydraulics(top["hydraulics"], src, limits)
    weighing = _weighing(top["weighing"], src) if "weighing" in top else None
    footprint, swing = _three_d(top, src, d3, edges, links["base"], tensors)
    return Machine(name=name, gravity=gravity, geometry=Geometry(d3, a4, a5, edges),
                   base=links["base"], boom=links["boom"], stick=links["stick"],
                   limits=limits, payload=payload, impact=impact, hydraulics=hydraulics,
                   source=src.file, weighing=weighing, footprint=footprint, swing=swing)


_FOOTPRINT_KEYS = ("track_length", "gauge", "shoe_width")
_SWING_KEYS = ("axis", "upper_structure", "motor", "carriage", "valve")
_CARRIAGE_KEYS = ("inertia_xx", "inertia_yy")
_UPPER_KEYS = ("mass", "cg", "inertia")
_MOTOR_KEYS = ("displacement", "gear_ratio", "brake_torque", "efficiency", "line_volume",
               "leakage")


def _three_d(top: Mapping[str, Any], src: Source, d3: float, edges: Edges, base: Link,
             tensors: Mapping[str, Tensor | None]) -> tuple[Footprint | None, Swing | None]:
    """The optional ``footprint`` and ``swing`` sections (issue 20), both or neither.

    With them, ``links.boom.inertia_tensor`` and ``links.stick.inertia_tensor`` are required;
    without them, those keys are refused. Rules: the track length equals the distance between
    the planar edges (``geometry.front_edge``, ``geometry.rear_edge``), the swing axis lies
    inside the footprint, the carriage that the upper structure leaves of the base has a
    positive mass, a centre of mass inside the footprint and above the ground, and a positive
    planar inertia.
    """
    have = [k for k in ("footprint", "swing") if k in top]
    if not have:
        for n, t in tensors.items():
            if t is not None:
                raise src.error(f"links.{n}.inertia_tensor",
                                "only read with the footprint and swing sections")
        return None, None
    if len(have) == 1:
        other = "swing" if have[0] == "footprint" else "footprint"
        raise src.error(other, f"missing required key (the {have[0]} section needs it)")
    for n, t in tensors.items():
        if t is None:
            raise src.error(f"links.{n}.inertia_tensor",
                            "missing required key (the swing section needs it)")

    fp = src.mapping(top["footprint"], "footprint")
    src.keys(fp, "footprint", required=_FOOTPRINT_KEYS)
    length, gauge, shoe = (src.number(fp, "footprint", k, positive=True)
                           for k in _FOOTPRINT_KEYS)
    if abs(length - edges.l1) > 1e-9:
        raise src.error("footprint.track_length",
                        f"must equal the distance between geometry.front_edge and "
                        f"geometry.rear_edge ({edges.l1:g} m), got {length:g}")
    if not shoe < gauge:
        raise src.error("footprint.shoe_width",
                        f"must be < footprint.gauge ({gauge:g} m), got {shoe:g}")
    footprint = Footprint(length, gauge, shoe)

    sw = src.mapping(top["swing"], "swing")
    src.keys(sw, "swing", required=_SWING_KEYS)
    ax, az = src.vector(sw, "swing", "axis", 2)
    if not edges.rear[0] < ax < edges.front[0]:
        raise src.error("swing.axis", f"the swing axis must lie between the rear and front "
                                      f"edges (x3 {edges.rear[0]:g} .. {edges.front[0]:g}), "
                                      f"got x3 = {ax:g}")
    if not abs(az) < footprint.half_width:
        raise src.error("swing.axis", f"the swing axis must lie between the side edges "
                                      f"(|z3| < {footprint.half_width:g}), got z3 = {az:g}")

    up = src.mapping(sw["upper_structure"], "swing.upper_structure")
    key = "swing.upper_structure"
    src.keys(up, key, required=_UPPER_KEYS)
    m_u = src.number(up, key, "mass", positive=True)
    cg = src.vector(up, key, "cg", 3)
    upper = UpperStructure(m_u, (cg[0], cg[1], cg[2]), _tensor(src, up, key, "inertia"))

    mo = src.mapping(sw["motor"], "swing.motor")
    src.keys(mo, "swing.motor", required=_MOTOR_KEYS)
    mk = "swing.motor"
    drive = SwingDrive(src.number(mo, mk, "displacement", positive=True),
                       src.number(mo, mk, "gear_ratio", positive=True),
                       src.number(mo, mk, "brake_torque", positive=True),
                       src.number(mo, mk, "efficiency", positive=True),
                       src.number(mo, mk, "line_volume", positive=True),
                       src.number(mo, mk, "leakage", minimum=0.0))
    if drive.efficiency > 1.0:
        raise src.error("swing.motor.efficiency", f"must be in (0, 1], got {drive.efficiency:g}")

    m_c = base.mass - m_u
    if not m_c > 0.0:
        raise src.error(f"{key}.mass", f"must be < links.base.mass ({base.mass:g} kg: the "
                                       f"carriage is the rest), got {m_u:g}")
    bx, by = base.cg
    cc = ((base.mass * bx - m_u * cg[0]) / m_c, (base.mass * by - m_u * cg[1]) / m_c,
          (0.0 - m_u * cg[2]) / m_c)
    if not (edges.rear[0] < cc[0] < edges.front[0] and -d3 < cc[1]
            and abs(cc[2] - az) < footprint.half_width):
        raise src.error(f"{key}.cg", f"leaves the carriage (the rest of links.base) its centre "
                                     f"of mass at ({cc[0]:.4g}, {cc[1]:.4g}, {cc[2]:.4g}) m in "
                                     f"frame 3, outside the footprint or below the ground")
    u_off = (cg[0] - bx) ** 2 + (cg[1] - by) ** 2
    c_off = (cc[0] - bx) ** 2 + (cc[1] - by) ** 2
    izz = base.inertia - upper.inertia[2][2] - m_u * u_off - m_c * c_off
    if not izz > 0.0:
        raise src.error(f"{key}.inertia", f"leaves the carriage a planar inertia of {izz:.4g} "
                                          f"kg m^2 (links.base.inertia is the whole base's)")
    ca = src.mapping(sw["carriage"], "swing.carriage")
    src.keys(ca, "swing.carriage", required=_CARRIAGE_KEYS)
    ixx, iyy = (src.number(ca, "swing.carriage", k, positive=True) for k in _CARRIAGE_KEYS)
    moments = sorted((ixx, iyy, izz))
    if moments[2] > moments[0] + moments[1]:
        raise src.error("swing.carriage", f"the carriage's principal inertias (x {ixx:g}, y "
                                          f"{iyy:g}, z {izz:.6g} kg m^2, z derived from "
                                          f"links.base) are no rigid body's: the largest is "
                                          f"more than the sum of the other two")
    boom_t, stick_t = tensors["boom"], tensors["stick"]
    assert boom_t is not None and stick_t is not None   # checked above
    valve = valve_from_mapping(sw["valve"], src, "swing.valve")
    return footprint, Swing((ax, az), upper, drive, boom_t, stick_t, m_c, cc, izz, ixx, iyy,
                            valve)


def _tensor(src: Source, data: Mapping[str, Any], key: str, name: str) -> Tensor:
    """An inertia tensor: 3 rows of 3 finite numbers, symmetric, positive definite.

    Physically realisable too: each principal moment at most the sum of the other two.
    """
    full = f"{key}.{name}"
    if name not in data:
        raise src.error(full, "missing required key")
    rows = data[name]
    if not isinstance(rows, (list, tuple)) or len(rows) != 3:
        raise src.error(full, f"must be 3 rows of 3 numbers, got {rows!r}")
    vals: list[list[float]] = []
    for i, r in enumerate(rows):
        if not isinstance(r, (list, tuple)) or len(r) != 3:
            raise src.error(f"{full}[{i}]", f"must be a list of 3 numbers, got {r!r}")
        for j, x in enumerate(r):
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise src.error(f"{full}[{i}][{j}]", f"must be a finite number, got {x!r}")
        vals.append([float(x) for x in r])
    t: Tensor = ((vals[0][0], vals[0][1], vals[0][2]), (vals[1][0], vals[1][1], vals[1][2]),
                 (vals[2][0], vals[2][1], vals[2][2]))
    scale = max(abs(x) for r in t for x in r)
    for i, j in ((0, 1), (0, 2), (1, 2)):
        if abs(t[i][j] - t[j][i]) > 1e-9 * scale:
            raise src.error(full, f"must be symmetric, got [{i}][{j}] = {t[i][j]:g} and "
                                  f"[{j}][{i}] = {t[j][i]:g}")
    # principal moments of the symmetric 3x3 (closed form, no numpy here)
    p = _principal_moments(t)
    if not min(p) > 0.0:
        raise src.error(full, f"must be positive definite, principal moments {p}")
    a, b, c = sorted(p)
    if c > a + b + 1e-9 * scale:
        raise src.error(full, f"is not a rigid body's: principal moment {c:g} exceeds the sum "
                              f"of the other two ({a:g} + {b:g})")
    return t


def _principal_moments(t: Tensor) -> tuple[float, float, float]:
    """Eigenvalues of a symmetric 3x3 matrix, ascending (the trigonometric closed form)."""
    p1 = t[0][1] ** 2 + t[0][2] ** 2 + t[1][2] ** 2
    q = (t[0][0] + t[1][1] + t[2][2]) / 3.0
    if p1 == 0.0:
        d = sorted((t[0][0], t[1][1], t[2][2]))
        return (d[0], d[1], d[2])
    p2 = (t[0][0] - q) ** 2 + (t[1][1] - q) ** 2 + (t[2][2] - q) ** 2 + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    b = [[(t[i][j] - (q if i == j else 0.0)) / p for j in range(3)] for i in range(3)]
    det = (b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
           - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
           + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]))
    phi = math.acos(max(-1.0, min(1.0, det / 2.0))) / 3.0
    e1 = q + 2.0 * p * math.cos(phi)
    e3 = q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
    e2 = 3.0 * q - e1 - e3
    return (e3, e2, e1)


def _arm_tensor(src: Source, data: Any, key: str, link: Link) -> Tensor | None:
    """The optional ``inertia_tensor`` of an arm link, or None.

    About its centre of mass in its DH frame; its zz must be the planar ``inertia`` (the
    planar model sees only that).
    """
    m = src.mapping(data, key)
    if "inertia_tensor" not in m:
        return None
    t = _tensor(src, m, key, "inertia_tensor")
    if abs(t[2][2] - link.inertia) > 1e-9 * link.inertia:
        raise src.error(f"{key}.inertia_tensor", f"[2][2] must equal {key}.inertia "
                                                 f"({link.inertia:g}), got {t[2][2]:g}")
    return t


_WEIGHING_KEYS = ("pressure_sigma", "friction_fraction", "acceleration_sigma", "max_rate",
                  "min_lever")


def _weighing(data: Any, src: Source) -> Weighing:
    """The optional ``weighing`` section: every key required, each finite and >= 0."""
    w = src.mapping(data, "weighing")
    src.keys(w, "weighing", required=_WEIGHING_KEYS)
    vals = [src.number(w, "weighing", k, minimum=0.0) for k in _WEIGHING_KEYS]
    return Weighing(*vals)


def _link(src: Source, data: Any, key: str) -> Link:
    m = src.mapping(data, key)
    arm = key in ("links.boom", "links.stick")
    src.keys(m, key, required=_LINK_KEYS, optional=("inertia_tensor",) if arm else ())
    mass = src.number(m, key, "mass", positive=True)
    inertia = src.number(m, key, "inertia", positive=True)
    cg = src.vector(m, key, "cg", 2)
    return Link(mass, inertia, (cg[0], cg[1]))


def _range(src: Source, data: Mapping[str, Any], key: str, name: str) -> tuple[float, float]:
    lo, hi = src.vector(data, key, name, 2)
    if not lo < hi:
        raise src.error(f"{key}.{name}", f"must be [min, max] with min < max, got [{lo:g}, {hi:g}]")
    if lo < -math.pi or hi > math.pi:
        raise src.error(f"{key}.{name}", f"must lie within [-pi, pi] rad, got [{lo:g}, {hi:g}]")
    return (lo, hi)


def _check_geometry(src: Source, d3: float, edges: Edges, base: Link) -> None:
    """Rules the planar models rely on (each names the key it blames)."""
    xf, yf = edges.front
    xr, yr = edges.rear
    for key, y in (("geometry.front_edge", yf), ("geometry.rear_edge", yr)):
        if y >= 0.0:
            raise src.error(key, f"edge must lie below the boom pivot (y3 < 0), got y3 = {y:g}")
        if abs(y + d3) > 1e-9:
            raise src.error(key, f"edge must lie on the ground line d3 = {d3:g} m below the "
                                 f"pivot (y3 = {-d3:g}, Table I), got y3 = {y:g}")
    if not xf > xr:
        raise src.error("geometry.front_edge",
                        f"front edge must be ahead of the rear edge (x3 {xf:g} > {xr:g})")
    xcg, ycg = base.cg
    if not xf > xcg:
        raise src.error("geometry.front_edge",
                        f"front edge must be ahead of the base centre of gravity "
                        f"(x3 {xf:g} > {xcg:g})")
    if not xr < xcg:
        raise src.error("geometry.rear_edge",
                        f"rear edge must be behind the base centre of gravity "
                        f"(x3 {xr:g} < {xcg:g})")
    if not ycg > yf:
        raise src.error("links.base.cg",
                        f"base centre of gravity must lie above the ground line "
                        f"(y3 {ycg:g} > {yf:g})")


def _hydraulics(data: Any, src: Source, limits: Limits) -> HydraulicParams | None:
    """Parse the ``hydraulics:`` mapping with :func:`.hydraulics.hydraulics_from_mapping`.

    Then each cylinder's stroke must cover its joint's range (``check_stroke_covers`` of
    hydraulics.py, when present): the boom circuit over ``limits.boom_angle``, the stick over
    ``limits.stick_angle``.
    """
    mapping = src.mapping(data, "hydraulics")
    if not mapping:
        return None
    params = hydraulics_from_mapping(mapping, src, key="hydraulics")
    for name, (lo, hi) in (("boom", limits.boom_angle), ("stick", limits.stick_angle)):
        check_stroke_covers(getattr(params, name), lo, hi, src=src, key="hydraulics")
    return params
