"""Where the package's data files (msg_config/, scenarios/, urdf/, launch/) are found.

Looked up in this order: a source checkout (the repository root beside this package), the
``share/loglo_ros`` that the RECORD of the installed distribution this module came from names
(``pip install .`` into a venv, ``--user`` or ``--prefix``), ``<sys.prefix>/share/loglo_ros``,
and last the ament index (colcon's install space). The ament index comes last because ROS 2
Jazzy's rclpy wheels from PyPI bring ``ament_index_python`` but set no ``AMENT_PREFIX_PATH``:
in a plain venv its look-ups fail, so ours must not depend on it.
"""

from __future__ import annotations

import sys
from pathlib import Path

PACKAGE = "loglo_ros"
_DATA_DIRS = ("msg_config", "scenarios", "urdf", "launch", "rviz")


def share_dir() -> Path:
    """Return the directory holding ``msg_config/``, ``scenarios/`` and the rest."""
    here = Path(__file__).resolve().parent.parent
    if (here / "msg_config").is_dir() and (here / "package.xml").is_file():
        return here
    recorded = _recorded_share_dir()
    if recorded is not None:
        return recorded
    candidate = Path(sys.prefix) / "share" / PACKAGE
    if (candidate / "msg_config").is_dir():
        return candidate
    try:  # pragma: no cover - only on a ROS machine
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory(PACKAGE))
    except Exception:  # noqa: BLE001 - any failure means "not found here"
        pass
    raise FileNotFoundError(
        f"cannot find the {PACKAGE} data files (msg_config/, scenarios/): looked in {here} "
        f"and {candidate}"
    )


def _recorded_share_dir() -> Path | None:
    """``share/loglo_ros`` as the installed distribution's RECORD names it, or None.

    Only the distribution that installed this very module counts, not another install of
    loglo_ros elsewhere on the path.
    """
    # importlib.metadata (about 10 ms) only when the data files are not beside the package
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        files = distribution(PACKAGE).files or []
    except PackageNotFoundError:
        return None
    this = Path(__file__).resolve()
    if not any(f.parts[-2:] == (PACKAGE, "paths.py") and Path(str(f.locate())).resolve() == this
               for f in files):
        return None
    for f in files:
        if f.parts[-3:] == ("share", PACKAGE, "package.xml"):
            share = Path(str(f.locate())).resolve().parent
            if (share / "msg_config").is_dir():
                return share
    return None


def data_path(*parts: str) -> Path:
    """Return ``share_dir()/parts...`` (the file need not exist)."""
    return share_dir().joinpath(*parts)


def default_machine_file() -> Path:
    """The Caterpillar 215B machine description shipped with the package."""
    return data_path("msg_config", "machines", "cat215b.yaml")


def scenario_file(name: str) -> Path:
    """Resolve a scenario given as a path or as a shipped name (with or without .yaml)."""
    p = Path(name)
    if p.is_file():
        return p
    stem = name if name.endswith(".yaml") else name + ".yaml"
    planar = data_path("scenarios", stem)
    if not planar.is_file():
        spatial = data_path("scenarios", "spatial", stem)   # the 3D model's (issue 20)
        if spatial.is_file():
            return spatial
    return planar
