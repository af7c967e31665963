"""loglo_sim.launch.py foxglove:=true starts foxglove_node; with the guard its commands go
through the guard."""

from pathlib import Path

import pytest
from launch_stubs import SINGLE, by_exe, run_launch


def test_foxglove_true_starts_foxglove_node_with_its_params_file(stub_launch):
    assert "foxglove_node" not in by_exe(run_launch(SINGLE))
    (fox,) = by_exe(run_launch(SINGLE, {"foxglove": "true"}))["foxglove_node"]
    files, params = fox.kwargs["parameters"]
    assert files.endswith("msg_config/foxglove_node.yaml") and Path(files).exists()
    assert params == {"via_guard": False}


def test_with_the_guard_client_commands_go_to_the_operator_topics(stub_launch):
    nodes = by_exe(run_launch(SINGLE, {"foxglove": "true", "guard": "true"}))
    (fox,) = nodes["foxglove_node"]
    assert fox.kwargs["parameters"][1] == {"via_guard": True}
    assert "guard_node" in nodes


def test_foxglove_argument_must_be_a_bool(stub_launch):
    with pytest.raises(ValueError, match="foxglove"):
        run_launch(SINGLE, {"foxglove": "maybe"})
