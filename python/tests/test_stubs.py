"""The type stubs (gyro/_gyro.pyi, nanobind's stubgen at build time) parse, declare every public name of the
extension, and the run functions' keyword arguments are the CLI's long options ('-' -> '_')."""

import ast
import pathlib
import re
import subprocess

import pytest

import gyro
from gyro import _gyro

STUB = pathlib.Path(_gyro.__file__).with_name("_gyro.pyi")


@pytest.fixture(scope="module")
def stub():
    assert STUB.is_file() and STUB.with_name("py.typed").is_file()
    return ast.parse(STUB.read_text())


def declared(tree):
    return {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}


def test_stub_declares_every_public_name(stub):
    public = {n for n in dir(_gyro) if not n.startswith("_")}
    assert public <= set(declared(stub))
    for name in public:
        assert getattr(_gyro, name).__doc__, name  # a docstring each


def test_package_exports_the_extension_and_the_chart():
    assert set(gyro.__all__) == {n for n in dir(_gyro) if not n.startswith("_")} | {"stability_chart"}


# what only the CLI has: its files, config, help; and the options the package does not bind (yet)
CLI_ONLY = {"config", "help", "out", "summary", "marks", "nmea", "nmea-rate", "estimate-delta",
            # not yet in the package (docs/python.md): the ellipsoidal Earth, logged tracks and helm schedules
            "earth", "trajectory", "track-smoothing-s", "track-max-gap-s", "helm", "helm-smoothing-s"}


@pytest.mark.parametrize("sub, fn", [("cardan", "cardan"), ("horizon", "horizon"), ("gyrocompass", "gyrocompass"),
                                     ("fluid-top", "fluid_top")])
def test_keywords_are_the_cli_long_options(gyro_cli, stub, sub, fn):
    help_text = subprocess.run([gyro_cli, sub, "--help"], check=True, capture_output=True, text=True).stdout
    options = set(re.findall(r"--([A-Za-z][A-Za-z0-9-]*)", help_text)) - CLI_ONLY
    kwonly = {a.arg for a in declared(stub)[fn].args.kwonlyargs}
    assert {o.replace("-", "_") for o in options} <= kwonly
    if sub == "cardan":
        assert "marks" in kwonly  # a flag here: the marked points come back as .marks
