"""msg_config/<node>.yaml: the ROS 2 params-file layout, and agreement with the node's schema.

rclpy rejects a parameter whose type differs from the declared default (an integer for a
double, for instance) and silently ignores names the node never declares, so each file is
checked against the node's schema (:mod:`loglo_ros.nodes.catalog`), and each node is
checked to declare exactly its schema (a live node, in-process).
"""

import ast
from pathlib import Path

import pytest
import yaml
from domains import held_domain

from loglo_ros.nodes import node_module
from loglo_ros.nodes.catalog import SCHEMAS as ALL_SCHEMAS
from loglo_ros.nodes.common.schema import When

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "msg_config"
NODES = ROOT / "loglo_ros" / "nodes"
NODE_FILES = ("sim_node", "monitor_node", "teleop_node", "scenario_player", "guard_node",
              "foxglove_node")
SCHEMAS = {s.node: s for s in ALL_SCHEMAS}


def _params(node):
    data = yaml.safe_load((CONFIG / f"{node}.yaml").read_text())
    assert isinstance(data, dict) and list(data) == ["/**"], \
        f"{node}.yaml: expected a single '/**' section"
    section = data["/**"]
    assert list(section) == ["ros__parameters"], f"{node}.yaml: expected ros__parameters"
    params = section["ros__parameters"]
    assert isinstance(params, dict) and params
    return params


def _kind(v):
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, list):
        return "list of " + (_kind(v[0]) if v else "?")
    return type(v).__name__


# msg_config/ also holds the diagnostic_aggregator analyzers (test_ecosystem_files.py)
NOT_NODE_FILES = {"diagnostic_aggregator"}


def test_every_node_has_a_params_file_and_a_schema_and_no_stray_files():
    files = {p.stem for p in CONFIG.glob("*.yaml")} - NOT_NODE_FILES
    assert files == set(NODE_FILES) == set(SCHEMAS)


@pytest.mark.parametrize("node", NODE_FILES)
def test_params_file_has_the_ros2_layout(node):
    params = _params(node)
    for name, value in params.items():
        assert isinstance(name, str) and name.isidentifier(), f"{node}: bad name {name!r}"
        assert value is not None, f"{node}.yaml: {name} has no value"


@pytest.mark.parametrize("node", NODE_FILES)
def test_params_file_names_types_and_values_are_the_schema_defaults(node):
    params = _params(node)
    schema = SCHEMAS[node]
    unknown = set(params) - set(schema.names)
    assert not unknown, f"{node}.yaml sets parameters the schema lacks: {sorted(unknown)}"
    in_file = [p.name for p in schema.params if p.in_file]
    assert list(params) == in_file
    for name, value in params.items():
        default = schema[name].default
        assert _kind(value) == _kind(default), (
            f"{node}.yaml: {name} is {_kind(value)} {value!r} but the schema declares "
            f"{_kind(default)} {default!r} (rclpy rejects the mismatch)")
        assert value == default


@pytest.mark.parametrize("node", NODE_FILES)
def test_node_files_declare_no_parameter_of_their_own(node):
    """A parameter is written once, in the schema: no declare_parameter in the node file."""
    tree = ast.parse((ROOT / (node_module(node).replace(".", "/") + ".py")).read_text())
    calls = [c for c in ast.walk(tree) if isinstance(c, ast.Call)
             and getattr(c.func, "attr", getattr(c.func, "id", "")) == "declare_parameter"]
    assert not calls, f"{node}.py declares parameters itself (lines " \
                      f"{[c.lineno for c in calls]}); add them to its params.py"


@pytest.mark.parametrize(("node", "names"), [
    ("sim_node", {"machine_file", "publish_rate_hz", "real_time_factor", "slope",
                  "initial_boom_angle", "initial_stick_angle", "initial_payload_mass",
                  "command_timeout", "frame_prefix", "world_frame", "base_frame", "origin"}),
    ("monitor_node", {"machine_file", "slope", "warning_margin_front", "warning_margin_rear",
                      "hysteresis", "stale_periods", "expected_rate_hz", "hardware_id",
                      "diagnostic_period", "boom_joint", "stick_joint", "tilt_source"}),
    ("teleop_node", {"key_timeout", "rate_hz", "boom_scale", "stick_scale", "payload_mass"}),
    ("scenario_player", {"scenario", "speed", "use_sim_time"}),
])
def test_params_files_carry_the_documented_names(node, names):
    assert names <= set(_params(node))


def _live(node, request):
    from loglo_ros import ros

    ros.init(args=[], domain_id=held_domain(request.node.name))
    import importlib

    cls = {"sim_node": "SimNode", "monitor_node": "MonitorNode", "teleop_node": "TeleopNode",
           "scenario_player": "ScenarioPlayer", "guard_node": "GuardNode",
           "foxglove_node": "FoxgloveNode"}[node]
    return ros, getattr(importlib.import_module(node_module(node)), cls)()


@pytest.mark.parametrize("node", NODE_FILES)
def test_a_live_node_declares_its_schema_with_descriptors(node, request):
    ros, n = _live(node, request)
    try:
        schema = SCHEMAS[node]
        for p in schema.params:
            assert n.has_parameter(p.name), f"{node} does not declare {p.name}"
            d = n.describe_parameter(p.name)
            if not p.builtin:
                assert d.description == p.description
                assert (p.check is None) or p.check.text in d.additional_constraints
                if p.when is not When.NOW:
                    assert p.when.value in d.additional_constraints
            c = p.check
            if c is not None and c.lo is not None and isinstance(p.default, float):
                [rng] = d.floating_point_range
                assert (rng.from_value, rng.to_value) == (c.lo, c.hi)
            elif c is not None and c.lo is not None and type(p.default) is int:
                [rng] = d.integer_range
                assert rng.from_value == c.lo
        assert n.params == {p.name: n.get_parameter(p.name).value for p in schema.params}
    finally:
        n.destroy_node()
        ros.try_shutdown()
