"""Shared pytest configuration: the opt-in flag for long soak and load runs."""

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--run-soak",
        action="store_true",
        default=False,
        help="run the long soak and load tests (minutes each; not part of the default run)",
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--run-soak"):
        return
    skip = pytest.mark.skip(reason="soak/load run: pass --run-soak to run it")
    for item in items:
        if "soak" in item.keywords:
            item.add_marker(skip)
