"""Shared fixtures: the source tree, the CLI (when built) and the idealized ship."""

import os
import pathlib
import shutil

import pytest

SOURCE_DIR = pathlib.Path(
    os.environ.get("SHIPSTAB_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2])
)


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("SHIPSTAB_CLI") or shutil.which("shipstab")
    if not path or not os.path.exists(path):
        pytest.skip("the shipstab CLI is not built (SHIPSTAB_CLI)")
    return path


@pytest.fixture()
def ship():
    import shipstab

    return shipstab.Vessel()
