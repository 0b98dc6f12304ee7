"""drillstring — a 3D lumped-segment drill-string simulator with fluid damping and drag.

Reproduces the 2022 reference 20-sim bond-graph model (preset
``reference-2022``) and a corrected variant (preset ``corrected``). The core
takes plain callables / compiled closures for the fluid damping and drag
models, with declared input units, so a model from any source plugs in.
"""

from __future__ import annotations

import importlib

from drillstring.errors import SimulationError

_LAZY = {
    "StringConfig": "drillstring.config",
    "simulate": "drillstring.simulate",
    "SimulationResult": "drillstring.outputs",
    "load_result": "drillstring.outputs",
    "sweep": "drillstring.sweep",
}
_SUBMODULES = ("presets", "config", "fluid", "casestudy")

__all__ = ["SimulationError", *_LAZY, *_SUBMODULES]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"drillstring.{name}")
    else:
        raise AttributeError(f"module 'drillstring' has no attribute {name!r}")
    # Bind it: the modules `simulate` and `sweep` share their function's name.
    globals()[name] = value
    return value


# Eager, so that `drillstring.sweep` is the function even after a submodule such as
# `drillstring.sweep.store` is imported (importing a submodule binds the package here).
# The package's own import is light: pandas, Dask and the simulator load when a sweep runs.
# Likewise `simulate`: the module drillstring.simulate shares the function's name.
from drillstring.simulate import simulate  # noqa: E402, F401
from drillstring.sweep import sweep  # noqa: E402, F401
