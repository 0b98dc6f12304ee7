"""statsmodels (and every other ``test`` extra, e.g. fmpy) is test-time only: nothing the
package runs imports it.

They are listed under the ``test`` extra of pyproject.toml, not in the runtime
dependencies, so an installation without them must be able to import and run
every module of ``rsm`` and ``drillstring``.
"""

from __future__ import annotations

import ast
import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
#: Import names of distributions whose import name is not their distribution name.
_IMPORT_NAME = {"scikit_sundae": "sksundae"}
#: Import names of the test extras ("fmpy>=0.3.20" -> "fmpy").
TEST_ONLY = tuple(_IMPORT_NAME.get(n, n) for n in (
    re.split(r"[<>=!~\[ ;]", d, maxsplit=1)[0].replace("-", "_").lower()
    for d in _PROJECT["optional-dependencies"]["test"]))


def _imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            names.add(node.module.split(".")[0])
    return names


def test_no_package_module_imports_a_test_only_dependency():
    offenders = [str(p.relative_to(ROOT)) for pkg in ("rsm", "drillstring")
                 for p in sorted((ROOT / pkg).rglob("*.py"))
                 if _imported_modules(p) & set(TEST_ONLY)]
    assert offenders == []


def test_statsmodels_is_a_test_extra_not_a_runtime_dependency():
    runtime = " ".join(_PROJECT["dependencies"])
    assert "statsmodels" not in runtime
    assert "statsmodels" in TEST_ONLY and "fmpy" in TEST_ONLY
    assert "sksundae" in TEST_ONLY and "sundae" not in runtime


def test_fitting_and_reporting_run_with_statsmodels_blocked(tmp_path):
    # A meta-path hook makes `import statsmodels` fail, as on a machine without it.
    code = f"""
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {TEST_ONLY!r}:
            raise ImportError('blocked: ' + name)
sys.meta_path.insert(0, Block())
import rsm, rsm.report, rsm.plots, rsm.model_graphs, rsm.effect_graphs, drillstring
import rsm.cli.main, rsm.cli.fit
data = rsm.datasets.load('montgomery_11_2')
factors = [rsm.Factor('Time', 80, 90, 'min'), rsm.Factor('Temp', 170, 180, 'degF')]
res = rsm.fit(data, 'Yield', factors)
rsm.report.html(res, {str(tmp_path / 'r.html')!r}, plots=False)
rsm.fileio.figure_png(rsm.model_graphs.perturbation(res), dpi=50)
print('ok')
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, timeout=300)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().endswith("ok")
