"""``pip install .`` into a fresh virtualenv: commands on bin/, data files in share/loglo_ros,
and, where PyPI has ROS 2 Jazzy's wheels, the tf2_msgs it builds.

setup.py sends scripts to ``$base/lib/loglo_ros`` for ``ros2 run`` (colcon); a plain pip
install must still put ``loglo-ros`` on the venv's ``bin/`` and the data files under
``<venv>/share/loglo_ros``, where :func:`loglo_ros.paths.share_dir` finds them from outside
the checkout. The install is ``--no-deps`` (the dependencies are not what is tested, and
``.ci/run`` does the full install); pip still installs the build requirements (setuptools and,
on x86_64 Linux with CPython 3.10-3.13, the rosidl and ament wheels) into its isolated build
environment from the configured package index, and the install builds tf2_msgs into the wheel
(build_support/ros_deps.py), in a scratch directory outside the source tree.
"""

import platform
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from ros_underlay import clean_env

ROOT = Path(__file__).resolve().parents[2]
IGNORE = shutil.ignore_patterns(".git", "build", "install", "log", "out", "*.egg-info",
                                "__pycache__", ".pytest_cache", ".ruff_cache", ".hypothesis",
                                ".venv", "venv", "*.pyc")
SCRIPTS = ("loglo-ros", "sim_node", "monitor_node", "teleop_node", "scenario_player")


def _run(args, **kw):
    kw.setdefault("env", clean_env())  # not a sourced ROS shell's: pip's defaults are tested
    proc = subprocess.run(args, capture_output=True, text=True, timeout=600, **kw)
    assert proc.returncode == 0, f"{' '.join(map(str, args))} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def venv(tmp_path_factory):
    base = tmp_path_factory.mktemp("install")
    src = base / "src"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    env_dir = base / "venv"
    _run([sys.executable, "-m", "venv", str(env_dir)])
    before = _tree(src)
    _run([str(env_dir / "bin" / "python"), "-m", "pip", "install", "--no-deps", "-q", "."],
         cwd=src)
    _SOURCE_CHANGES[:] = sorted(_tree(src) ^ before)
    return env_dir


_SOURCE_CHANGES: list[str] = []


def _tree(root):
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def _site_packages(venv):
    (site,) = (venv / "lib").glob("python3.*/site-packages")
    return site


def _dist_info(venv):
    (info,) = _site_packages(venv).glob("loglo_ros-*.dist-info")
    return info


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
    spatial = {p.name for p in (ROOT / "scenarios" / "spatial").glob("*.yaml")}
    assert spatial and {p.name for p in (share / "scenarios" / "spatial").glob("*.yaml")} \
        == spatial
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


def test_the_install_leaves_nothing_in_the_source_tree(venv):
    assert venv.is_dir()
    assert not _SOURCE_CHANGES, f"pip install . left {_SOURCE_CHANGES[:10]} in the source tree"


def test_the_installed_metadata_pins_the_jazzy_wheels_with_the_platform_marker(venv):
    requires = [line.split(":", 1)[1].strip()
                for line in (_dist_info(venv) / "METADATA").read_text().splitlines()
                if line.startswith("Requires-Dist:")]
    ros = [r for r in requires if r.startswith("ros-")]
    marker = ('platform_system == "Linux" and platform_machine == "x86_64" and '
              'platform_python_implementation == "CPython" and python_version >= "3.10" and '
              'python_version < "3.14"')
    assert "ros-jazzy-rclpy[fastrtps]==7.1.6; " + marker in ros
    assert len(ros) == 9 and all(r.startswith("ros-jazzy-") and "==" in r for r in ros)
    assert all(r.endswith("; " + marker) for r in ros)
    assert "cyclonedds>=0.10.5" in requires  # the embedded runtime, everywhere


@pytest.mark.skipif(not (sys.platform.startswith("linux") and platform.machine() == "x86_64"
                         and (3, 10) <= sys.version_info[:2] < (3, 14)),
                    reason="PyPI has ROS 2 Jazzy's wheels only for x86_64 Linux, CPython 3.10-3.13")
def test_the_wheel_carries_tf2_msgs_into_site_packages_lib_and_share(venv):
    site = _site_packages(venv)
    assert (site / "tf2_msgs" / "__init__.py").is_file()
    assert (site / "tf2_msgs" / "msg" / "_tf_message.py").is_file()
    assert not list(site.glob("tf2_msgs*.egg-info"))
    for lib in ("generator_c", "generator_py", "typesupport_c", "typesupport_fastrtps_c",
                "typesupport_fastrtps_cpp", "typesupport_introspection_c"):
        assert (venv / "lib" / f"libtf2_msgs__rosidl_{lib}.so").is_file(), lib
    index = venv / "share" / "ament_index" / "resource_index"
    assert (index / "packages" / "tf2_msgs").is_file()
    assert "msg/TFMessage.msg" in (index / "rosidl_interfaces" / "tf2_msgs").read_text()
    share = venv / "share" / "tf2_msgs"
    for rel in ("package.xml", "msg/TFMessage.msg", "msg/TFMessage.idl", "msg/TFMessage.json",
                "cmake/tf2_msgsConfig.cmake"):
        assert (share / rel).is_file(), rel
    assert (share / "msg" / "TFMessage.msg").read_text() == (
        "geometry_msgs/TransformStamped[] transforms\n")
    record = (_dist_info(venv) / "RECORD").read_text()
    assert "tf2_msgs/__init__.py," in record and "libtf2_msgs__rosidl_generator_c.so," in record
    wheel = (_dist_info(venv) / "WHEEL").read_text()
    assert "Root-Is-Purelib: false" in wheel and "linux_x86_64" in wheel


def test_share_dir_follows_the_record_of_an_install_elsewhere(venv, tmp_path):
    """``pip install --prefix`` (or ``--user``): share/loglo_ros is where its RECORD says."""
    python = str(venv / "bin" / "python")
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=IGNORE)
    _run([python, "-m", "pip", "install", "-q", "setuptools>=70.1"])
    prefix = tmp_path / "prefix"
    _run([python, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
          "--prefix", str(prefix), "."], cwd=src, env=clean_env(LOGLO_ROS_ROS_WHEELS="0"))
    (site,) = prefix.glob("lib/python3.*/site-packages")
    out = _run([python, "-c", "import loglo_ros, loglo_ros.paths as p; "
                "print(loglo_ros.__file__); print(p.share_dir())"],
               cwd=tmp_path, env=clean_env(PYTHONPATH=str(site)))
    module, share = out.split()
    assert Path(module).is_relative_to(site)
    assert Path(share) == prefix / "share" / "loglo_ros"  # not the venv's own install
