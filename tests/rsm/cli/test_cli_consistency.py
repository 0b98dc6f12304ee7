"""What a user notices across ``drillrsm`` subcommands: every --help has examples (that parse)
and no reST markup, progress bars follow one rule, the damping option has one name."""

from __future__ import annotations

import argparse
import re
import shlex

import pytest

from rsm.cli.main import build_parser
from rsm.cli.options import show_progress

#: Subcommands that do long work and so draw progress bars.
LONG_RUNNING = ("decay", "simulate", "casestudy", "sweep")


def _subparsers(parser: argparse.ArgumentParser, path=()):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield (*path, name), sub
                yield from _subparsers(sub, (*path, name))


COMMANDS = dict(_subparsers(build_parser()))


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=" ".join)
def test_every_help_has_examples_that_parse_and_no_rest_markup(path):
    text = COMMANDS[path].format_help()
    assert "examples:" in text
    assert not re.search(r"``|:class:|:func:|:meth:", text)
    block = text.split("examples:", 1)[1]
    commands = re.sub(r"\\\n\s*", " ", block).strip().splitlines()
    mine = [c for c in commands if c.strip().startswith(f"drillrsm {' '.join(path)}")]
    assert mine, f"no example of drillrsm {' '.join(path)}"
    for line in mine:
        build_parser().parse_args(shlex.split(line)[1:])  # raises SystemExit if it does not parse


@pytest.mark.parametrize("name", LONG_RUNNING)
def test_progress_bars_only_on_a_terminal_unless_asked(name, monkeypatch):
    parser = COMMANDS[(name,)]
    options = {o for a in parser._actions for o in a.option_strings}
    assert {"--progress", "--no-progress"} <= options
    assert parser.get_default("progress") is None  # the default defers to the terminal test
    default = argparse.Namespace(progress=None)
    monkeypatch.setattr("sys.stderr.isatty", lambda: False)
    assert show_progress(default) is False
    assert show_progress(argparse.Namespace(progress=True)) is True
    monkeypatch.setattr("sys.stderr.isatty", lambda: True)
    assert show_progress(default) is True
    assert show_progress(argparse.Namespace(progress=False)) is False


def test_sweep_takes_the_damping_option_of_simulate_and_the_old_name_warns(capsys):
    sweep, simulate = COMMANDS[("sweep",)], COMMANDS[("simulate",)]
    new = sweep.parse_args(["--damping", "zeta.json", "--drag", "eq7", "-o", "s"])
    assert capsys.readouterr().err == ""
    old = sweep.parse_args(["--damping-model", "zeta.json", "--drag-model", "d.json", "-o", "s"])
    err = capsys.readouterr().err
    assert "--damping-model is deprecated; use --damping" in err
    assert "--drag-model is deprecated; use --drag" in err
    assert new.damping == old.damping == "zeta.json" and old.drag == "d.json"
    assert simulate.parse_args(["--damping", "zeta.json", "-o", "x.csv"]).damping == "zeta.json"


def test_sweep_damping_spec_sets_the_base_configuration_as_simulate_does():
    from drillstring import presets
    from drillstring.cli.simulate import model_source
    from drillstring.cli.sweep import _base_config

    config = _base_config("reference-2022", {}, {"damping": model_source("fixed:10000"),
                                                  "drag": model_source("none")})
    expected = presets.reference_2022(damping="fixed:10000", drag=None)
    assert config.models == expected.models
    assert (config.models.damping, config.models.damping_value) == ("fixed", 10000.0)
