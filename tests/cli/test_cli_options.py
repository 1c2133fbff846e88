"""Every typed option of every subcommand refuses a bad value before any work, with
argparse's one error line naming the option and the value (exit status 2), and every option
of the command line is listed here: a new option without a bad-value case fails
:func:`test_every_option_is_checked_here`."""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import pytest

from mountctl import cli
from mountctl._validate import MAX_HARMONICS, MAX_RPM

DATA = pathlib.Path(__file__).parents[2] / "analyses" / "data"
MOUNT, ENGINE = (str(DATA / f"yim2002_{n}.toml") for n in ("mount", "engine"))
SPEC = str(DATA / "sweep_spec.toml")

# the positional arguments and required options that let a command reach its options
HEAD = {
    "stiffness": ["stiffness", MOUNT],
    "engine": ["engine", MOUNT, ENGINE],
    "fit": ["fit", "data.csv", "--initial", MOUNT, "--free", "k_rubber", "--out", "o"],
    "tune": ["tune", SPEC, "--out", "o"],
    "sweep": ["sweep", SPEC, "--out", "o"],
    "reproduce": ["reproduce", "--out", "o"],
    "list": ["list"],
}

COUNTS = [
    ("stiffness", "--harmonics"),
    ("engine", "--harmonics"),
    ("fit", "--harmonics"),
    ("fit", "--max-iter"),
    ("tune", "--max-iter"),
    ("sweep", "--workers"),
    ("sweep", "--n"),
    ("sweep", "--chunk-size"),
]
"""Every count option: a whole number >= 1."""

# bad value -> what the error line says after "argument OPTION: "
BAD_NUMBERS = [
    ("stiffness", "--freq", "-1:50:10", "START = -1 Hz is negative: frequencies are >= 0 Hz"),
    ("stiffness", "--freq", "1:-5:10", "STOP = -5 Hz is negative"),
    ("stiffness", "--freq", "-.5", "-0.5 Hz is negative"),
    ("stiffness", "--freq", "1:50:2.5", "COUNT must be a whole number from 1 to"),
    ("stiffness", "--freq", "1:50:0", "COUNT must be a whole number from 1 to"),
    ("stiffness", "--freq", "1:inf:5", "STOP must be a finite number of Hz, got 'inf'"),
    ("stiffness", "--freq", "1:50", "is not START:STOP:COUNT"),
    ("stiffness", "--amplitude", "-1", "must be a zero-to-peak amplitude, finite and > 0"),
    ("stiffness", "--amplitude", "-1e-3", "finite and > 0"),
    ("stiffness", "--amplitude", "nan", "finite and > 0"),
    ("stiffness", "--amplitude", "0", "omit --amplitude for the linear (small-amplitude) answer"),
    ("stiffness", "--freq", "-5:50:5", "START = -5 Hz is negative: frequencies are >= 0 Hz"),
    ("stiffness", "--amplitude", "one", "finite and > 0"),
    ("engine", "--rpm", "-100:3000:10", "START = -100 rev/min is negative: engine speeds"),
    ("engine", "--rpm", "0:3000:10", "START = 0 rev/min is zero: engine speeds are > 0"),
    ("engine", "--rpm", "100:1e9:10", f"STOP = 1e+09 rev/min is over the limit of {MAX_RPM:g}"),
    ("engine", "--rpm", "100:3000:-3", "COUNT must be a whole number"),
]

CHOICES = [  # argparse's own check of a choice names the option and the value
    ("stiffness", "--unit", "cm"),
    ("engine", "--unit", "cm"),
    ("engine", "--force", "exactly"),
]

UNTYPED = {  # options taking any text (a path, a list of names: checked where they are read)
    ("stiffness", "--csv"), ("stiffness", "--plot"), ("engine", "--csv"), ("engine", "--plot"),
    ("fit", "--initial"), ("fit", "--free"), ("fit", "--out"), ("tune", "--out"),
    ("sweep", "--out"), ("sweep", "--scheduler"), ("reproduce", "--out"),
    ("reproduce", "--only"),
}  # fmt: skip
FLAGS = {"--quiet", "--quick", "--force", "--help", "--debug"}


def _error_line(argv, capsys) -> str:
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("usage:") and "Traceback" not in "\n".join(err)
    return err[-1]


@pytest.mark.parametrize("command, option", COUNTS)
@pytest.mark.parametrize("value", ["1.5", "0", "-2", "two", "1e3", ""])
def test_a_count_is_a_whole_number_from_one(command, option, value, capsys):
    line = _error_line([*HEAD[command], option, value], capsys)
    assert line.startswith(f"mountctl {command}: error: argument {option}: must be a whole")
    assert line.endswith(f"got {value!r}")


@pytest.mark.parametrize("command", ["stiffness", "engine", "fit"])
def test_harmonics_above_the_limit_are_refused(command, capsys):
    line = _error_line([*HEAD[command], "--harmonics", str(MAX_HARMONICS + 1)], capsys)
    assert f"from 1 to {MAX_HARMONICS} or auto, got '{MAX_HARMONICS + 1}'" in line


@pytest.mark.parametrize("command, option, value, message", BAD_NUMBERS)
@pytest.mark.parametrize("joined", [False, True])
def test_a_bad_grid_or_amplitude_is_one_line_naming_option_and_value(
    command, option, value, message, joined, capsys
):
    words = [f"{option}={value}"] if joined else [option, value]
    line = _error_line([*HEAD[command], *words], capsys)
    assert line.startswith(f"mountctl {command}: error: argument {option}: "), line
    assert message in line and repr(value) in line, line


@pytest.mark.parametrize("command, option, value", CHOICES)
def test_a_bad_choice_names_option_and_value(command, option, value, capsys):
    line = _error_line([*HEAD[command], option, value], capsys)
    assert f"argument {option}: invalid choice: {value!r}" in line


def test_negative_looking_values_reach_their_option():
    """``-1:50:10`` and ``-1e-3`` are values (argparse alone takes them for options)."""
    p = cli._parser(cli.commands())
    args = p.parse_args(["stiffness", MOUNT, "--freq", "0:50:11", "--amplitude", "0.5", "2"])
    np.testing.assert_array_equal(args.freq, np.linspace(0.0, 50.0, 11))  # numpy's linspace
    assert args.amplitude == [0.5, 2.0] and args.harmonics == 1


def test_every_option_is_checked_here():
    p = cli._parser(cli.commands())
    sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))
    checked = {*COUNTS, *((c, o) for c, o, *_ in BAD_NUMBERS), *((c, o) for c, o, _ in CHOICES)}
    assert set(sub.choices) == set(HEAD)
    for command, sp in sub.choices.items():
        for action in sp._actions:
            for option in action.option_strings:
                if option.startswith("--") and option not in FLAGS:
                    assert (command, option) in checked | UNTYPED, (command, option)
                    typed = action.type is not None or action.choices is not None
                    assert ((command, option) in UNTYPED) != typed, (command, option)
