"""The drillrsm dispatcher: every subcommand is listed and has --help."""

import subprocess
import sys

import pytest

from rsm.cli.main import ORDER, main


def test_every_workflow_stage_is_a_subcommand():
    out = subprocess.run([sys.executable, "-m", "rsm.cli.main", "--help"],
                         capture_output=True, text=True, check=True).stdout
    for name in ORDER:
        assert name in out


@pytest.mark.parametrize("name", ORDER)
def test_each_subcommand_has_help(name, capsys):
    with pytest.raises(SystemExit) as exc:
        main([name, "--help"])
    assert exc.value.code == 0
    assert "usage: drillrsm " + name in capsys.readouterr().out


def test_no_command_prints_help_and_fails(capsys):
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().out
