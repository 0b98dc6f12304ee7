"""The published models (paper Eq. 6 and Eq. 7) as the case study uses them: d_min in mm.

Both come from the bundled ``datasets/models/*.json`` (coefficients from
Galagedarage Don & Rideout 2022, signs confirmed against the authors' 20-sim
files; see datasets/README.md). Those files declare d_min in **mm**: with
metres the eccentricity terms would change ζ by only ~0.01 percentage points
over the gap, contradicting the paper's emphasis on eccentricity. The
loaders check that unit, so a file that says otherwise is refused rather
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


def drag_eq7_mm() -> ResponseModel:
    """Eq. 7: axial drag force per element in N (inverse square root, k = 6), d_min in mm."""
    return _load_mm("models/drag_eq7")
