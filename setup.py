"""ament_python package loglo_ros; also installs with plain ``pip install .``.

With pip, on x86_64 Linux and CPython 3.10-3.13, the install also requires ROS 2 Jazzy's
rclpy and message wheels from PyPI and builds tf2_msgs into the wheel
(build_support/ros_deps.py says when and how; colcon's build and a sourced ROS 2 environment
use their own rclpy and tf2_msgs).
"""

import atexit
import importlib.util
import shutil
import sys
import tempfile
from glob import glob
from pathlib import Path

from setuptools import Distribution, find_packages, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.egg_info import egg_info

try:
    from setuptools.command.build import build
except ImportError:  # setuptools < 62.4 (a colcon build on an older system)
    from distutils.command.build import build

package_name = "loglo_ros"
_ROOT = Path(__file__).resolve().parent


def _load_ros_deps():
    spec = importlib.util.spec_from_file_location("loglo_ros_build_support",
                                                  _ROOT / "build_support" / "ros_deps.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


ros_deps = _load_ros_deps()
ROS_REQUIREMENTS = ros_deps.ros_requirements()
BUILD_TF2_MSGS, _TF2_WHY = ros_deps.tf2_plan(ROS_REQUIREMENTS)


def _data(pattern: str) -> list[str]:
    return sorted(p for p in glob(pattern, recursive=True) if not p.endswith("/"))


_scratch: list[str] = []


def _scratch_dir() -> str:
    """A build directory outside the checkout for pip's wheel builds, removed at exit."""
    if not _scratch:
        _scratch.append(tempfile.mkdtemp(prefix="loglo_ros-build-"))
        atexit.register(shutil.rmtree, _scratch[0], True)
    return _scratch[0]


def _pep517(command, option: str) -> bool:
    """Whether ``command`` runs under a PEP 517 front end without ``option`` given.

    Then (``pip install .``, ``python -m build``) the option's default would be a directory
    in the checkout.
    """
    return ("setuptools.build_meta" in sys.modules
            and option not in command.distribution.get_option_dict(command.get_command_name()))


class Build(build):
    """``build``: pip's builds go to a scratch directory, not ``build/`` in the checkout."""

    def finalize_options(self):  # noqa: D102
        if self.build_base == "build" and _pep517(self, "build_base"):
            self.build_base = str(Path(_scratch_dir()) / "build")
        super().finalize_options()

    def run(self):  # noqa: D102
        if BUILD_TF2_MSGS:  # what the tf2_msgs build lacks, said before anything is built
            ros_deps.preflight()
        super().run()


class EggInfo(egg_info):
    """``egg_info``: pip's builds write ``loglo_ros.egg-info`` to the scratch directory."""

    def finalize_options(self):  # noqa: D102
        if self.egg_base is None and _pep517(self, "egg_base"):
            self.egg_base = _scratch_dir()
        super().finalize_options()


class BuildTf2Msgs(build_ext):
    """``build_ext``: builds tf2_msgs (build_support/ros_deps.py) into the wheel when planned."""

    def run(self):  # noqa: D102
        super().run()
        if not BUILD_TF2_MSGS:
            return
        work = Path(self.build_temp).resolve() / "tf2_msgs"
        package, data_files = ros_deps.wheel_layout(ros_deps.build_tf2_msgs(work))
        if getattr(self, "editable_mode", False):
            # `pip install -e .`: setuptools' editable wheel takes neither build_lib nor
            # data_files, so tf2_msgs goes straight into the tree the wheel is made from
            install = self.get_finalized_command("install")
            lib, data = Path(install.install_lib), Path(install.install_data)
        else:
            lib, data = Path(self.build_lib), None
        target = lib / "tf2_msgs"
        shutil.rmtree(target, ignore_errors=True)
        shutil.copytree(package, target, ignore=shutil.ignore_patterns("__pycache__"))
        if data is None:
            # install_data reads this same list later (as ros-python-wheels' builds do)
            self.distribution.data_files.extend(data_files)
            return
        for dest, files in data_files:
            (data / dest).mkdir(parents=True, exist_ok=True)
            for f in files:
                shutil.copy2(f, data / dest)


class LogloDistribution(Distribution):
    """Platform-specific (a platform wheel) when it carries the compiled tf2_msgs."""

    def has_ext_modules(self):  # noqa: D102
        return BUILD_TF2_MSGS or super().has_ext_modules()


ros_deps.log(_TF2_WHY)

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*", "benchmarks", "build_support", "tools",
                                    "tools.*"]),
    package_data={package_name: ["py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/msg_config", _data("msg_config/*.yaml")),
        ("share/" + package_name + "/msg_config/machines", _data("msg_config/machines/*.yaml")),
        ("share/" + package_name + "/scenarios", _data("scenarios/*.yaml")),
        ("share/" + package_name + "/scenarios/spatial", _data("scenarios/spatial/*.yaml")),
        ("share/" + package_name + "/scenarios/corpus",
         _data("scenarios/corpus/*.yaml") + _data("scenarios/corpus/*.json")),
        ("share/" + package_name + "/launch", _data("launch/*.py")),
        ("share/" + package_name + "/urdf", _data("urdf/*")),
        ("share/" + package_name + "/rviz", _data("rviz/*")),
        ("share/" + package_name + "/foxglove", _data("foxglove/*.json")),
    ],
    python_requires=">=3.10",
    install_requires=[
        "setuptools",
        "numpy>=1.24",
        "scipy>=1.10",
        "numba>=0.58",
        "PyYAML>=6",
        "matplotlib>=3.6",
        "tqdm>=4.60",
        "rosbags>=0.10",
        "mcap>=1.1",
        "mcap-ros2-support>=0.5",
        "cyclonedds>=0.10.5",
        # foxglove_node's WebSocket server (tested with 0.30.3; its subprotocol is
        # foxglove.sdk.v1, README "Live in Foxglove")
        "foxglove-sdk>=0.30.3,<0.31",
        *ROS_REQUIREMENTS,
    ],
    extras_require={
        "test": ["pytest>=7", "hypothesis>=6", "ruff>=0.5", "mypy>=1.10",
                 # test_capacity_sweep runs charts on a real dask scheduler and workers
                 "dask[distributed]>=2023.1",
                 # test_benchmarks_mujoco_peer checks the benchmarks' MuJoCo peer
                 "mujoco>=3.1",
                 # the Foxglove WebSocket client of test/nodes/foxglove and the benchmark
                 "websockets>=12"],
        # benchmarks/mujoco_peer.py: the MuJoCo peer of the real-time benchmark (optional)
        "bench": ["mujoco>=3.1"],
        # loglo-ros chart / envelope --scheduler tcp://HOST:PORT (docs/capacity.md)
        "cluster": ["dask[distributed]>=2023.1"],
    },
    zip_safe=not BUILD_TF2_MSGS,
    distclass=LogloDistribution,
    cmdclass={"build": Build, "egg_info": EggInfo, "build_ext": BuildTf2Msgs},
    maintainer="loglo_ros developers",
    maintainer_email="loglo_ros@example.invalid",
    description="Live tip-over monitoring of hydraulic mobile manipulators (ROS 2 Jazzy)",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "loglo-ros = loglo_ros.cli:main",
            "sim_node = loglo_ros.nodes.sim.node:main",
            "monitor_node = loglo_ros.nodes.monitor.node:main",
            "teleop_node = loglo_ros.nodes.teleop.node:main",
            "scenario_player = loglo_ros.nodes.player.node:main",
            "guard_node = loglo_ros.nodes.guard.node:main",
            "foxglove_node = loglo_ros.nodes.foxglove.node:main",
        ],
    },
)
