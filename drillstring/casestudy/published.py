"""The published ζ model (paper Eq. 6) as the case study uses it: d_min in millimetres.

The bundled ``datasets/models/zeta_eq6.json`` (written by the code-generation
stage from the paper and the authors' 20-sim files) is the source when it is
present. Without it the model is built from the coefficients listed in
``published-models.md`` (signs confirmed against the authors' 20-sim files),
so the virtual lab still runs in a tree where that file is not yet bundled.

Whatever unit the bundled file declares for d_min, the case study evaluates
Eq. 6 with d_min in **mm**: with metres the eccentricity terms change ζ by
only ~0.01 percentage points over the gap, which contradicts the paper's own
emphasis on eccentricity (see the "d_min unit question" in datasets/README.md).

Examples
--------
>>> m = zeta_eq6_mm()
>>> [f.unit for f in m.factors][0]
'mm'
>>> round(float(m.predict({"dmin": [0.0], "tau": [0.0], "kappa": [0.0], "rho": [0.0],
...                        "v": [0.0]})[0]), 5)
12.54627
"""

from __future__ import annotations

from drillstring.casestudy.design import CASE_FACTORS
from rsm.datasets import data_dir
from rsm.errors import RsmError
from rsm.model import ResponseModel

#: Galagedarage Don & Rideout (2022), MCMDS 28(1):197–228, Eq. 6 (ζ in percent),
#: signs from the authors' 20-sim model files (published-models.md).
EQ6_COEFFICIENTS = {
    "Intercept": 12.54627, "dmin": -0.693954, "tau": -0.084354, "kappa": 4.24983,
    "rho": -0.001892, "v": -2.20353,
    "dmin*tau": 0.042799, "dmin*kappa": 0.184160, "dmin*rho": 0.000276, "dmin*v": 0.157667,
    "tau*kappa": -0.115017, "tau*v": -0.357980, "kappa*rho": 0.000089, "kappa*v": -3.34267,
    "rho*v": 0.001447, "dmin^2": 0.006495, "tau^2": 0.109795,
    "dmin*tau*kappa": -0.007902, "dmin*tau*v": 0.014765, "dmin*kappa*rho": -0.000118,
    "dmin*kappa*v": -0.083163, "dmin*rho*v": -0.000127, "kappa*rho*v": 0.002956,
    "dmin*tau^2": -0.005616,
}

CITATION = (
    "Galagedarage Don & Rideout (2022). Mathematical and Computer Modelling of "
    "Dynamical Systems 28(1):197-228, doi:10.1080/13873954.2022.2143531, Eq. 6"
)


def zeta_eq6_mm() -> ResponseModel:
    """Eq. 6 over the case-study factors (d_min in mm), ζ in percent."""
    bundled = data_dir() / "models" / "zeta_eq6.json"
    coefficients = EQ6_COEFFICIENTS
    source = "published-models.md coefficients (bundled zeta_eq6.json not present)"
    if bundled.is_file():
        model = ResponseModel.load(bundled)
        names = {f.name for f in model.factors}
        expected = {f.name for f in CASE_FACTORS}
        if names != expected:
            raise RsmError(
                f"{bundled}: factors {sorted(names)} differ from the case study's "
                f"{sorted(expected)}; rename them in the file"
            )
        coefficients = dict(model.coefficients_actual)
        source = f"{bundled.name} (d_min reinterpreted in mm)"
    return ResponseModel(
        factors=CASE_FACTORS,
        response="zeta",
        response_unit="%",
        terms=tuple(coefficients),
        coefficients_actual=coefficients,
        provenance={"source": source},
        citation=CITATION,
        notes="Paper Eq. 6 evaluated with d_min in millimetres.",
    )
