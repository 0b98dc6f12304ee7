"""The simulator's user interface: CLI argument checks, result files, plots and summaries.

Sources: issue 6 (CLI contract, saved columns in SI units) and
drillstring-reference-model.md ("spec") §10.3 (the file's plots), §13.2-2.
"""

from __future__ import annotations

import argparse

import pytest

from drillstring.cli.simulate import parse_fluid


def test_fluid_option_names_the_bad_value():
    assert parse_fluid("rho=1200, v=1") == {"rho": 1200.0, "v": 1.0}
    with pytest.raises(argparse.ArgumentTypeError, match="'abc' is not a number; give rho in "
                                                         "kg/m\\^3, e.g. rho=1000"):
        parse_fluid("rho=abc")
    with pytest.raises(argparse.ArgumentTypeError, match="NAME one of"):
        parse_fluid("density=1000")
