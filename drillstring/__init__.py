"""drillstring — a 3D lumped-segment drill-string simulator with fluid damping and drag.

Reproduces the 2022 reference 20-sim bond-graph model (preset
``reference-2022``) and a corrected variant (preset ``corrected``). The core
takes plain callables / compiled closures for the fluid damping and drag
models, with declared input units, so a model from any source plugs in.
"""

from __future__ import annotations

from drillstring.errors import SimulationError
from rsm.lazy import lazy_getattr

_LAZY = {
    "StringConfig": "drillstring.config",
    "SimulationResult": "drillstring.result",
    "load_result": "drillstring.result",
}
_SUBMODULES = ("presets", "config", "fluid", "casestudy")

__all__ = ["SimulationError", "simulate", "sweep", *_LAZY, *_SUBMODULES]

__getattr__ = lazy_getattr("drillstring", globals(), _LAZY, _SUBMODULES)


# Eager, so that `drillstring.sweep` is the function even after a submodule such as
# `drillstring.sweep.store` is imported (importing a submodule binds the package here).
# The package's own import is light: pandas, Dask and the simulator load when a sweep runs.
from drillstring.run import simulate  # noqa: E402, F401
from drillstring.sweep import sweep  # noqa: E402, F401
