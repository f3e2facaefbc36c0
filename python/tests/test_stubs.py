"""The type stubs (gyro/_gyro.pyi and gyro/_commands.pyi, nanobind's stubgen at build time) parse, declare every
public name of the extension and of the subcommands' module, and the subcommands' keyword arguments are the CLI's
long options ('-' -> '_'), every one but the CLI's files."""

import ast
import pathlib
import re
import subprocess

import pytest

import gyro
from gyro import _commands, _gyro

STUB = pathlib.Path(_gyro.__file__).with_name("_gyro.pyi")
COMMANDS_STUB = STUB.with_name("_commands.pyi")


@pytest.fixture(scope="module")
def stub():
    assert STUB.is_file() and STUB.with_name("py.typed").is_file()
    return ast.parse(STUB.read_text())


@pytest.fixture(scope="module")
def commands_stub():
    assert COMMANDS_STUB.is_file()
    return ast.parse(COMMANDS_STUB.read_text())


def declared(tree):
    return {n.name: n for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}


def test_stub_declares_every_public_name(stub):
    public = {n for n in dir(_gyro) if not n.startswith("_")}
    assert public <= set(declared(stub))
    for name in public:
        assert getattr(_gyro, name).__doc__, name  # a docstring each


def test_commands_stub_declares_every_function(commands_stub):
    assert set(_commands.__all__) <= set(declared(commands_stub))
    for name in _commands.__all__:
        assert getattr(_commands, name).__doc__, name


def test_package_exports_the_extension_the_commands_and_the_chart():
    assert set(gyro.__all__) == ({n for n in dir(_gyro) if not n.startswith("_")} | set(_commands.__all__)
                                 | {"stability_chart"})


# what only the CLI has: its files (the Result holds what they would), its help; an NMEA stream, a sweep's resume
CLI_ONLY = {"help", "out", "summary", "nmea", "nmea-rate", "resume"}


@pytest.mark.parametrize("sub, fn", [("cardan", "cardan"), ("horizon", "horizon"), ("gyrocompass", "gyrocompass"),
                                     ("fluid-top", "fluid_top"), ("sweep", "sweep")])
def test_keywords_are_the_cli_long_options(gyro_cli, commands_stub, sub, fn):
    help_text = subprocess.run([gyro_cli, sub, "--help"], check=True, capture_output=True, text=True).stdout
    help_text = help_text.split("Subcommands:")[0]  # sweep's merge has options of its own
    options = set(re.findall(r"--([A-Za-z][A-Za-z0-9-]*)", help_text)) - CLI_ONLY
    kwonly = {a.arg for a in declared(commands_stub)[fn].args.kwonlyargs}
    assert {o.replace("-", "_") for o in options} == kwonly
    if sub == "cardan":
        assert "marks" in kwonly  # a flag here: the marked points come back as .marks
