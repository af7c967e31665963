"""README.md: its topic, parameter and launch-argument tables equal the code and the files."""

import ast
import re
import subprocess
from pathlib import Path

import pytest
import yaml

from loglo_ros.nodes.common import topics

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def _block(marker):
    """The markdown table right after ``<!-- marker -->`` as a list of cell lists."""
    start = README.index(f"<!-- {marker} -->")
    rows = []
    for line in README[start:].splitlines()[1:]:
        if not line.startswith("|"):
            if rows:
                break
            continue
        rows.append([c.strip() for c in line.strip().strip("|").split("|")])
    assert len(rows) > 2, f"no table after <!-- {marker} -->"
    return rows[2:]  # drop the header and the rule


def _unquote(cell):
    return cell[1:-1] if cell.startswith("`") and cell.endswith("`") else cell


def test_topic_table_equals_the_topics_module():
    rows = _block("topic-table")
    expected = [[f"`{t.name}`", f"`{t.type}`", t.qos.value, ", ".join(t.publishers),
                 ", ".join(t.subscribers) or "-", t.description] for t in topics.TOPICS]
    assert rows == expected


@pytest.mark.parametrize("node", ["sim_node", "monitor_node", "teleop_node", "scenario_player",
                                  "guard_node", "foxglove_node"])
def test_parameter_table_equals_the_params_file(node):
    params = yaml.safe_load((ROOT / "msg_config" / f"{node}.yaml").read_text())["/**"][
        "ros__parameters"]
    rows = _block(f"params:{node}")
    table = {}
    for name, default, meaning in rows:
        assert meaning, f"{node}: {name} has no meaning in the README"
        table[_unquote(name)] = yaml.safe_load(_unquote(default))
    assert list(table) == list(params), f"{node}: README rows differ from {node}.yaml"
    for name, value in params.items():
        assert table[name] == value and type(table[name]) is type(value), (
            f"{node}.{name}: README says {table[name]!r}, the file {value!r}")


def test_launch_argument_table_lists_every_argument_with_its_default():
    tree = ast.parse((ROOT / "launch" / "loglo_sim.launch.py").read_text())
    (args,) = [ast.literal_eval(n.value) for n in tree.body
               if isinstance(n, ast.AnnAssign) and getattr(n.target, "id", "") == "ARGUMENTS"]
    for name, default, _ in args:
        shown = "''" if default == "" else default
        assert re.search(rf"^\| `{re.escape(name)}` \| `{re.escape(shown)}` \|", README,
                         re.MULTILINE), f"launch argument {name} (default {default!r}) missing"


def test_readme_holds_one_test_command_for_ci():
    after = README.split("<!-- test-command -->", 1)[1]
    block = re.match(r"\s*```[a-z]*\n(.*?)```", after, re.DOTALL)
    assert block, "a code block must follow <!-- test-command -->"
    lines = [ln for ln in block.group(1).splitlines() if ln.strip()]
    assert len(lines) == 1 and "pytest" in lines[0]
    proc = subprocess.run(["bash", str(ROOT / ".ci" / "run"), "--print-test-command"],
                          capture_output=True, text=True, timeout=30)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == lines[0].strip()


def test_readme_gives_the_two_set_up_commands():
    assert "python3 -m venv .venv && .venv/bin/pip install . && .venv/bin/loglo-ros demo" in README
    assert '.venv/bin/pip install ".[test]"' in README


def test_the_readme_scenario_example_is_a_valid_scenario(tmp_path):
    from loglo_ros.model.scenario import load_scenario

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = text.split("```yaml\n", 1)[1].split("```", 1)[0]
    f = tmp_path / "readme_example.yaml"
    f.write_text(block, encoding="utf-8")
    sc = load_scenario(f)
    assert sc.name == "my_case" and sc.duration == 20.0
    assert sc.payload_mass == 5000.0
