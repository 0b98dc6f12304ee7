"""The published ζ model (paper Eq. 6) as the case study uses it: d_min in mm.

It comes from the bundled ``datasets/models/zeta_eq6.json`` (coefficients from
Galagedarage Don & Rideout 2022, signs confirmed against the authors' 20-sim
files; see datasets/README.md). That file declares d_min in **mm**: with
metres the eccentricity terms would change ζ by only ~0.01 percentage points
over the gap, contradicting the paper's emphasis on eccentricity. The
loader checks that unit, so a file that says otherwise is refused rather
than silently reinterpreted.

Examples
--------
>>> m = zeta_eq6_mm()
>>> m.factors[0].unit, m.response_unit
('mm', '%')
>>> round(float(m.predict({"dmin": [0.0], "tau": [0.0], "kappa": [0.0], "rho": [0.0],
...                        "v": [0.0]})[0]), 5)
12.54627
"""

from __future__ import annotations

from drillstring.casestudy.design import CASE_FACTORS
from rsm.datasets import path
from rsm.errors import RsmError
from rsm.model import ResponseModel


def _load_mm(name: str) -> ResponseModel:
    file = path(name)
    model = ResponseModel.load(file)
    names = [f.name for f in model.factors]
    expected = [f.name for f in CASE_FACTORS]
    if names != expected:
        raise RsmError(f"{file}: factors {names} differ from the case study's {expected}")
    if model.factors[0].unit != "mm":
        raise RsmError(f"{file}: d_min is declared in {model.factors[0].unit!r}; the case study "
                       "evaluates the published models with d_min in 'mm'")
    return model


def zeta_eq6_mm() -> ResponseModel:
    """Eq. 6: lateral damping ratio ζ in percent (24 terms), d_min in mm."""
    return _load_mm("models/zeta_eq6")
