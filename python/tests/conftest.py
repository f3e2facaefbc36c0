"""pytest setup: the CLI to compare against is $GYRO_CLI or --gyro-cli PATH (ctest passes the one it built)."""

import os
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).parent))  # models.py


def pytest_addoption(parser):
    parser.addoption("--gyro-cli", default=os.environ.get("GYRO_CLI", ""),
                     help="the gyro executable whose CSV the package must reproduce (default: $GYRO_CLI)")


@pytest.fixture(scope="session")
def gyro_cli(request):
    path = request.config.getoption("--gyro-cli")
    if not path:
        pytest.skip("no CLI given: set GYRO_CLI or pass --gyro-cli build/apps/gyro (ctest does)")
    p = pathlib.Path(path)
    if not (p.is_file() and os.access(p, os.X_OK)):
        raise pytest.UsageError(f"--gyro-cli / GYRO_CLI: expected an executable file, got '{path}'")
    return str(p.resolve())


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: long runs (the full figure set), only in ctest's slow-labelled test")
