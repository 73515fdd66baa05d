"""The test suite's own requirement: the ``test`` extra, whole.

NEST, pyNN, OpenCV, Dask and the other test dependencies are hard dependencies of the suite
(the README's test command installs them), so a missing one stops the run at once with the
command that installs it, instead of letting tests skip and a green run hide that they
compared nothing.
"""

from __future__ import annotations

import importlib.util

import pytest

TEST_EXTRA = ("nest", "pyNN", "cv2", "dask.distributed", "hypothesis", "jsonschema")
"""Modules the test extra installs that tests use directly."""


def pytest_sessionstart(session: pytest.Session) -> None:
    missing = [name for name in TEST_EXTRA if importlib.util.find_spec(name.split(".")[0]) is None]
    if missing:
        raise pytest.UsageError(
            f"the test extra is not installed ({', '.join(missing)} missing): "
            "pip install -e '.[test]'"
        )
