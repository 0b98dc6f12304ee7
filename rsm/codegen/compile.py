"""``compile(model)``: the model as a numba dispatcher, ready for other njit code.

The generated module (:func:`rsm.codegen.python_module`) is written once per
model into a cache folder, named by the model's hash, and imported from there;
its ``predict_scalar`` is returned. Writing a real file is what lets numba's
``cache=True`` keep the machine code between processes (functions made by
``exec`` cannot be cached). The folder is ``$DRILLRSM_CACHE_DIR``, else
``$XDG_CACHE_HOME/drillrsm/codegen`` (``~/.cache/drillrsm/codegen``), else a
folder in the system temporary directory.
"""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
import types
from pathlib import Path
from typing import TYPE_CHECKING

from rsm.codegen.expression import ModelSource, as_model
from rsm.codegen.python_target import python_module
from rsm.errors import RsmError
from rsm.fileio import write_text_atomic

if TYPE_CHECKING:
    from numba.core.dispatcher import Dispatcher

_LOADED: dict[tuple[str, str], types.ModuleType] = {}


def cache_dir() -> Path:
    """Folder for compiled model modules (see the module docstring)."""
    env = os.environ.get("DRILLRSM_CACHE_DIR")
    if env:
        return Path(env)
    xdg = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(xdg) / "drillrsm" / "codegen"


def load_module(path: str | os.PathLike, name: str | None = None) -> types.ModuleType:
    """Import a generated module from its file (it need not be on ``sys.path``)."""
    p = Path(path)
    mod_name = name or p.stem
    spec = importlib.util.spec_from_file_location(mod_name, p)
    if spec is None or spec.loader is None:
        raise RsmError(f"{p}: cannot be imported as a Python module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = module
    spec.loader.exec_module(module)
    return module


def compiled_module(model: ModelSource,
                    folder: str | os.PathLike | None = None) -> types.ModuleType:
    """The generated module of ``model``, written to and imported from ``folder``.

    ``folder`` defaults to :func:`cache_dir`.
    """
    m = as_model(model)
    digest = m.data_hash()[:20]
    name = f"drillrsm_model_{digest}"
    folder = Path(folder) if folder is not None else cache_dir()
    key = (str(folder), name)
    if key in _LOADED:
        return _LOADED[key]
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        folder = Path(tempfile.gettempdir()) / "drillrsm-codegen"
        folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.py"
    # Same hash, same equations: an existing file is reused so that numba's
    # on-disk cache (keyed by the file's timestamp) stays valid.
    if not path.exists():
        try:
            write_text_atomic(path, python_module(m, name))
        except RsmError:
            pass  # another process (a sweep worker) wrote the same model first
    module = load_module(path, name)
    _LOADED[key] = module
    return module


def compile(model: ModelSource, folder: str | os.PathLike | None = None) -> Dispatcher:
    """An in-memory numba dispatcher ``f(x1, …, xk) -> float`` for ``model``.

    Positional float64 arguments in factor order, actual units, back-transformed
    response; the same function as the generated module's ``predict_scalar``,
    callable from other ``@njit`` code. ``folder`` overrides :func:`cache_dir`.

    Examples
    --------
    >>> from rsm.factors import Factor
    >>> from rsm.model import ResponseModel
    >>> m = ResponseModel(factors=(Factor("x", 0, 1),), response="y",
    ...     terms=("Intercept", "x"), coefficients_actual={"Intercept": 1.0, "x": 2.0})
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = compile(m, folder=tmp)
    ...     print(f(0.25))  # y = 1 + 2x
    1.5
    """
    return compiled_module(model, folder).predict_scalar
