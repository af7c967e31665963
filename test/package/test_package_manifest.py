"""package.xml, setup.py, setup.cfg and the ament resource marker (the ament_python layout)."""

import ast
import configparser
import re
import runpy
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import setuptools

import loglo_ros
from loglo_ros.nodes import node_module
from loglo_ros.nodes.common import topics

ROOT = Path(__file__).resolve().parents[2]
NODES = ROOT / "loglo_ros" / "nodes"
EXECUTABLES = ("sim_node", "monitor_node", "teleop_node", "scenario_player", "foxglove_node")
MESSAGE_PACKAGES = ("std_msgs", "sensor_msgs", "geometry_msgs", "diagnostic_msgs", "tf2_msgs",
                    "visualization_msgs", "rosgraph_msgs", "builtin_interfaces")


@pytest.fixture(scope="module")
def manifest():
    return ET.parse(ROOT / "package.xml").getroot()


@pytest.fixture(scope="module")
def setup_kwargs():
    """The keywords setup.py passes to setuptools.setup (run with setup() captured)."""
    captured = {}
    real = setuptools.setup
    mp = pytest.MonkeyPatch()
    try:
        mp.setattr(setuptools, "setup", lambda **kw: captured.update(kw))
        mp.chdir(ROOT)
        runpy.run_path(str(ROOT / "setup.py"), run_name="__main__")
    finally:
        mp.undo()
    assert setuptools.setup is real
    return captured


def _deps(manifest, tag):
    return [e.text.strip() for e in manifest.findall(tag)]


def test_manifest_is_format_3_with_name_version_license(manifest, setup_kwargs):
    assert manifest.tag == "package" and manifest.get("format") == "3"
    assert manifest.findtext("name") == "loglo_ros"
    assert manifest.findtext("version") == setup_kwargs["version"] == loglo_ros.__version__
    assert manifest.findtext("license") == "Apache-2.0" == setup_kwargs["license"]
    assert manifest.findtext("description").strip()
    m = manifest.find("maintainer")
    assert m is not None and m.get("email") and m.text.strip()


def test_manifest_build_type_is_ament_python(manifest):
    assert manifest.findtext("export/build_type") == "ament_python"


def test_manifest_has_no_duplicate_dependencies(manifest):
    for tag in ("exec_depend", "test_depend", "depend", "build_depend"):
        deps = _deps(manifest, tag)
        assert len(deps) == len(set(deps)), f"duplicate {tag}"


def test_manifest_declares_the_runtime_and_test_dependencies(manifest):
    exec_deps = set(_deps(manifest, "exec_depend"))
    for dep in ("rclpy", "launch", "launch_ros", "robot_state_publisher", "rviz2",
                "python3-numpy", "python3-scipy", "python3-yaml", *MESSAGE_PACKAGES):
        assert dep in exec_deps, f"package.xml lacks <exec_depend>{dep}</exec_depend>"
    test_deps = set(_deps(manifest, "test_depend"))
    for dep in ("python3-pytest", "launch_testing", "launch_testing_ros", "ament_copyright",
                "ament_flake8", "ament_pep257"):
        assert dep in test_deps, f"package.xml lacks <test_depend>{dep}</test_depend>"


def _message_packages_used_by_nodes():
    used = set()
    pattern = re.compile(r"\b([a-z0-9_]+_msgs|builtin_interfaces)\b")
    for path in NODES.rglob("*.py"):
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module in ("loglo_ros.ros", "ros"):
                used.update(a.name for a in node.names if pattern.fullmatch(a.name))
            elif isinstance(node, ast.Attribute) and pattern.fullmatch(node.attr):
                used.add(node.attr)
    used.update(t.type.split("/")[0] for t in topics.TOPICS)
    return used


def test_every_message_package_the_nodes_use_is_an_exec_depend(manifest):
    used = _message_packages_used_by_nodes()
    assert {"std_msgs", "sensor_msgs", "tf2_msgs"} <= used  # the scan itself works
    missing = used - set(_deps(manifest, "exec_depend"))
    assert not missing, f"package.xml lacks exec_depend for {sorted(missing)}"


def test_every_python_library_the_package_imports_is_an_exec_depend(manifest):
    rosdep = {"numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml",
              "matplotlib": "python3-matplotlib", "tqdm": "python3-tqdm",
              "numba": "python3-numba"}
    imported = set()
    for path in (ROOT / "loglo_ros").rglob("*.py"):
        if "runtime" in path.parts:  # the embedded runtime is not used on a ROS machine
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                imported.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                imported.add(node.module.split(".")[0])
    assert "numpy" in imported
    exec_deps = set(_deps(manifest, "exec_depend"))
    missing = {rosdep[m] for m in imported & set(rosdep)} - exec_deps
    assert not missing, f"package.xml lacks {sorted(missing)}"


def test_resource_marker_exists_and_is_installed_into_the_ament_index(setup_kwargs):
    marker = ROOT / "resource" / "loglo_ros"
    assert marker.is_file()
    assert marker.read_bytes() == b""
    data = dict(setup_kwargs["data_files"])
    assert data["share/ament_index/resource_index/packages"] == ["resource/loglo_ros"]
    assert data["share/loglo_ros"] == ["package.xml"]


@pytest.mark.parametrize("folder", ["launch", "msg_config", "msg_config/machines", "scenarios",
                                    "urdf", "rviz"])
def test_data_files_install_every_file_of(folder, setup_kwargs):
    data = {dest: set(files) for dest, files in setup_kwargs["data_files"]}
    dest = f"share/loglo_ros/{folder}"
    assert dest in data, f"setup.py data_files do not install {folder}/"
    on_disk = {str(p.relative_to(ROOT)) for p in (ROOT / folder).iterdir()
               if p.is_file() and not p.name.startswith(".")}
    if folder != "scenarios":  # scenarios/ is filled by the scenario author
        assert on_disk, f"{folder}/ is empty"
    assert on_disk == data[dest], f"{folder}/: on disk {sorted(on_disk)} vs installed " \
                                  f"{sorted(data[dest])}"


def _console_scripts(setup_kwargs):
    out = {}
    for line in setup_kwargs["entry_points"]["console_scripts"]:
        name, target = (s.strip() for s in line.split("=", 1))
        out[name] = target
    return out


def test_console_scripts_include_the_cli_and_one_entry_per_node(setup_kwargs):
    scripts = _console_scripts(setup_kwargs)
    assert scripts["loglo-ros"] == "loglo_ros.cli:main"
    for exe in EXECUTABLES:
        assert scripts[exe] == f"{node_module(exe)}:main"


@pytest.mark.parametrize("exe", EXECUTABLES)
def test_console_script_module_exists_and_defines_main(exe):
    path = ROOT / (node_module(exe).replace(".", "/") + ".py")
    assert path.is_file(), f"console script {exe} points at {path}, not written yet"
    tree = ast.parse(path.read_text())
    mains = [n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == "main"]
    assert mains, f"{path} has no top-level main()"
    assert [a.arg for a in mains[0].args.args] == ["args"], "main(args=None), as rclpy nodes"


def test_setup_cfg_sends_scripts_to_lib_for_ros2_run():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    assert cfg["develop"]["script_dir"] == "$base/lib/loglo_ros"
    assert cfg["install"]["install_scripts"] == "$base/lib/loglo_ros"


def test_ruff_config_is_in_pyproject_without_a_project_table():
    import tomllib

    data = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert data["tool"]["ruff"]["line-length"] == 100
    # setup.py is the build description (colcon runs it); a [project] table would override it
    assert "project" not in data
