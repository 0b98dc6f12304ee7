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


HEAVY = ("numpy", "pandas", "scipy", "numba", "matplotlib", "sympy", "dask", "distributed",
         "pyarrow")


@pytest.mark.parametrize("argv", [["--version"], ["--help"], ["fit", "--help"],
                                  ["cfd", "cases", "--help"], ["simulate", "--help"]])
def test_version_and_help_do_not_import_the_heavy_stack(argv):
    # Issue 23: `drillrsm --version` took 2 s because `import rsm` pulled in scipy and
    # pandas. No timing assertion (the machine may be busy): the heavy modules must
    # simply not be imported for the parser, the version or any --help.
    code = (f"import sys\nfrom rsm.cli.main import main\ntry:\n    main({argv!r})\n"
            "except SystemExit:\n    pass\n"
            f"print(sorted(m for m in {HEAVY!r} if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_version_loads_no_plugin_and_no_numpy():
    code = ("import sys\nfrom rsm.cli.main import main\nmain(['--version'])\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'drillstring')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.splitlines()
    assert out[0].startswith("drillrsm ") and out[-1] == "[]"


def test_lazy_rsm_keeps_fit_the_function_after_its_subpackage_is_imported():
    code = ("import rsm.fit.result, rsm\nprint(callable(rsm.fit), rsm.fit.__module__, "
            "rsm.Factor.__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.split() == ["True", "rsm.fit.fitting", "Factor"]
