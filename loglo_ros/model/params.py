"""Machine parameters: geometry, links, limits, payload, impact tolerances (frozen dataclasses).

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

from .hydraulics import HydraulicParams, check_stroke_covers, hydraulics_from_mapping
from .yamlio import Source, load_yaml

__all__ = [
    "Edges",
    "Geometry",
    "ImpactParams",
    "Limits",
    "Link",
    "Machine",
    "Payload",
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
    src.keys(top, "", required=_TOP_REQUIRED, optional=("weighing",))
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
    return Machine(name=name, gravity=gravity, geometry=Geometry(d3, a4, a5, edges),
                   base=links["base"], boom=links["boom"], stick=links["stick"],
                   limits=limits, payload=payload, impact=impact, hydraulics=hydraulics,
                   source=src.file, weighing=weighing)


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
    src.keys(m, key, required=_LINK_KEYS)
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
