"""``pip install .`` into a fresh virtualenv: commands on bin/, data files in share/loglo_ros.

setup.cfg sends scripts to ``$base/lib/loglo_ros`` for ``ros2 run`` (colcon); a plain pip
install must still put ``loglo-ros`` on the venv's ``bin/`` and the data files under
``<venv>/share/loglo_ros``, where :func:`loglo_ros.paths.share_dir` finds them from outside
the checkout. The install is ``--no-deps`` (the dependencies are not what is tested, and
``.ci/run`` does the full install); pip still fetches setuptools for the isolated build from
the configured package index.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
IGNORE = shutil.ignore_patterns(".git", "build", "install", "log", "out", "*.egg-info",
                                "__pycache__", ".pytest_cache", ".ruff_cache", ".hypothesis",
                                ".venv", "venv", "*.pyc")
SCRIPTS = ("loglo-ros", "sim_node", "monitor_node", "teleop_node", "scenario_player")


def _run(args, **kw):
    proc = subprocess.run(args, capture_output=True, text=True, timeout=300, **kw)
    assert proc.returncode == 0, f"{' '.join(map(str, args))} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    base = tmp_path_factory.mktemp("install")
    src = base / "src"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    env_dir = base / "venv"
    _run([sys.executable, "-m", "venv", str(env_dir)])
    _run([str(env_dir / "bin" / "python"), "-m", "pip", "install", "--no-deps", "-q", "."],
         cwd=src)
    return env_dir


def test_console_scripts_land_on_the_venv_bin_despite_setup_cfg(venv):
    for name in SCRIPTS:
        script = venv / "bin" / name
        assert script.is_file(), f"{name} is not on {venv / 'bin'}"
        text = script.read_text()
        assert text.startswith(f"#!{venv / 'bin' / 'python'}")
    assert "from loglo_ros.cli import main" in (venv / "bin" / "loglo-ros").read_text()
    assert not (venv / "lib" / "loglo_ros").exists()


def test_data_files_land_in_share_loglo_ros(venv):
    share = venv / "share" / "loglo_ros"
    for rel in ("package.xml", "msg_config/machines/cat215b.yaml", "urdf/loglo_loader.urdf",
                "rviz/loglo.rviz", "launch/loglo_sim.launch.py", "launch/two_machines.launch.py",
                "msg_config/sim_node.yaml", "msg_config/monitor_node.yaml",
                "msg_config/teleop_node.yaml", "msg_config/scenario_player.yaml"):
        assert (share / rel).is_file(), f"{rel} is not installed under {share}"
    shipped = {p.name for p in (ROOT / "scenarios").glob("*.yaml")}
    assert {p.name for p in (share / "scenarios").glob("*.yaml")} == shipped
    assert (venv / "share" / "ament_index" / "resource_index" / "packages" / "loglo_ros").is_file()


def test_share_dir_is_found_from_outside_the_checkout(venv, tmp_path):
    out = _run([str(venv / "bin" / "python"), "-c",
                "import loglo_ros, loglo_ros.paths as p; "
                "print(loglo_ros.__file__); print(p.share_dir()); "
                "print(p.default_machine_file().is_file())"], cwd=tmp_path)
    module, share, machine = out.split()
    assert Path(module).is_relative_to(venv) and not Path(module).is_relative_to(ROOT)
    assert Path(share) == venv / "share" / "loglo_ros"
    assert machine == "True"
