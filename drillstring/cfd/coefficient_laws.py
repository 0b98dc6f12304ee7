"""The CFD coefficient models in the simulator: a model folder's C_m and C_v as kernel laws.

A model folder of ``drillrsm cfd coefficients`` (:class:`drillstring.cfd.coefficients.
CoefficientModel`) gives C = C^N(log_gap, ε, log_stokes) · r(log_gap, ε, log_stokes,
plastic): the exact Newtonian coefficient, read from a table by cubic splines, times the
ratio the CFD measures, a response surface ``ln r = polynomial``. The simulator takes a
polynomial as arrays, but C^N is a table; here both become one compiled law
(:class:`drillstring.fluid_law.FluidLaw`) of the kernel's quantities ``log_gap``,
``eccentricity``, ``log_stokes`` and ``plastic`` (:data:`drillstring.layout.QUANTITIES`, fed
by the formulas of :mod:`drillstring.cfd.groups` at each element's section, fluid inputs,
coefficient frequency and ``models.coefficient_amplitude``):

* the table's interpolant is the tensor-product not-a-knot cubic spline that
  ``scipy.interpolate.RegularGridInterpolator(method="cubic")`` evaluates in
  :class:`~drillstring.cfd.newtonian_table.NewtonianTable`, its B-spline coefficients
  computed once (``scipy.interpolate.make_interp_spline`` along each axis, a separable
  linear solve) and evaluated in the law by the Cox–de Boor recursion (de Boor 1978,
  *A Practical Guide to Splines*, ch. X); beyond the table's range the inputs are held at
  its edge (the table's own reader refuses them; a run goes on and the range check warns),
  and a signed gap's eccentricity (``models.dmin = "signed"``, −1 to 1) enters as |ε|;
* the ratio is the fitted model's polynomial as the kernel evaluates any model
  (:func:`drillstring.fluid.model_arrays`, :func:`drillstring.kernel.fluid.poly_at` and
  ``back_transform``), so it is not a second printer of the polynomial;
* the law's data box is the ratio models' factor box: inputs outside it are reported by the
  simulator's range warning (element, time, factor).

Examples
--------
``models.added_mass = laws["c_m"]``, ``models.damping = "coefficient"`` with
``models.damping_model = laws["c_v"]`` for ``laws = coefficient_laws(folder)``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit

from drillstring.kernel.fluid import back_transform, poly_at

__all__ = ["coefficient_laws", "TableSpline", "INPUTS"]

#: The laws' inputs, in the order of :data:`drillstring.cfd.groups.FACTORS`.
INPUTS = ("log_gap", "eccentricity", "log_stokes", "plastic")
#: The cubic splines' degree (RegularGridInterpolator's ``cubic``).
DEGREE = 3


class TableSpline:
    """The tensor-product not-a-knot cubic spline of a Newtonian table's ln C over
    (log_gap, wall = −ln(1 − ε), log_stokes): knots ``tx``, ``ty``, ``tz`` and coefficients
    ``c`` per coefficient name."""

    def __init__(self, table) -> None:
        from scipy.interpolate import make_interp_spline

        self.axes = [np.asarray(a, dtype=float) for a in table.axes]
        self.knots = []
        self.coefficients = {}
        for name, values in table.values.items():
            c = np.asarray(values, dtype=float)
            knots = []
            for axis, x in enumerate(self.axes):
                spline = make_interp_spline(x, c, k=DEGREE, axis=axis)
                # a BSpline holds its coefficients with the interpolated axis first
                c, knots = np.moveaxis(spline.c, 0, axis), [*knots, spline.t]
            self.coefficients[name] = np.ascontiguousarray(c)
            self.knots = knots

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The table's lowest and highest (log_gap, wall, log_stokes)."""
        return (np.array([a[0] for a in self.axes]), np.array([a[-1] for a in self.axes]))

    def __call__(self, name: str, log_gap: float, eccentricity: float,
                 log_stokes: float) -> float:
        """C (not its log) at the groups, by the compiled evaluation the laws use."""
        tx, ty, tz = self.knots
        lo, hi = self.bounds()
        return _newtonian(tx, ty, tz, self.coefficients[name], lo, hi, log_gap, eccentricity,
                          log_stokes)


@njit(cache=True, inline="always", error_model="numpy")
def _basis(t, x: float):
    """(first index, the four non-zero cubic B-splines at ``x``) for knots ``t``: de Boor's
    BSPLVB triangle, unrolled (no array per call)."""
    n = t.shape[0] - DEGREE - 1
    i = DEGREE
    while i < n - 1 and t[i + 1] <= x:
        i += 1
    left1, left2, left3 = x - t[i], x - t[i - 1], x - t[i - 2]
    right1, right2, right3 = t[i + 1] - x, t[i + 2] - x, t[i + 3] - x
    temp = 1.0 / (right1 + left1)
    n0, n1 = right1 * temp, left1 * temp
    temp = n0 / (right1 + left2)
    m0, saved = right1 * temp, left2 * temp
    temp = n1 / (right2 + left1)
    m1, m2 = saved + right2 * temp, left1 * temp
    temp = m0 / (right1 + left3)
    p0, saved = right1 * temp, left3 * temp
    temp = m1 / (right2 + left2)
    p1, saved = saved + right2 * temp, left2 * temp
    temp = m2 / (right3 + left1)
    p2, p3 = saved + right3 * temp, left1 * temp
    return i - DEGREE, (p0, p1, p2, p3)


@njit(cache=True, error_model="numpy")
def _spline3(tx, ty, tz, c, lo, hi, x: float, y: float, z: float) -> float:
    """The tensor-product cubic spline at (x, y, z), each held inside [lo, hi]."""
    i0, bx = _basis(tx, min(max(x, lo[0]), hi[0]))
    j0, by = _basis(ty, min(max(y, lo[1]), hi[1]))
    k0, bz = _basis(tz, min(max(z, lo[2]), hi[2]))
    total = 0.0
    for i in range(DEGREE + 1):
        for j in range(DEGREE + 1):
            w = bx[i] * by[j]
            for k in range(DEGREE + 1):
                total += w * bz[k] * c[i0 + i, j0 + j, k0 + k]
    return total


@njit(cache=True, error_model="numpy")
def _newtonian(tx, ty, tz, c, lo, hi, log_gap: float, eccentricity: float,
               log_stokes: float) -> float:
    """C^N at the groups: the spline of ln C in (log_gap, −ln(1 − |ε|), log_stokes), each
    held inside the table (|ε|: a signed gap's offset to either side is one eccentricity)."""
    wall = -math.log1p(-min(abs(eccentricity), -math.expm1(-hi[1])))
    return math.exp(_spline3(tx, ty, tz, c, lo, hi, log_gap, wall, log_stokes))


def _law(spline: TableSpline, name: str, ratio, role: str):
    """The compiled C = C^N · r of coefficient ``name`` with the ratio model ``ratio``."""
    from drillstring.fluid import model_arrays

    exps, coefs, mpar = model_arrays(ratio, "declared", role)
    if [f.name for f in ratio.factors] != list(INPUTS):
        raise ValueError(f"ratio model of {name}: factors {ratio.factor_names} are not "
                         f"{list(INPUTS)} in that order")
    tx, ty, tz = spline.knots
    c = spline.coefficients[name]
    lo, hi = spline.bounds()

    @njit(error_model="numpy")
    def coefficient(log_gap, eccentricity, log_stokes, plastic):
        newtonian = _newtonian(tx, ty, tz, c, lo, hi, log_gap, eccentricity, log_stokes)
        w = poly_at(exps, coefs, log_gap, eccentricity, log_stokes, plastic, 0.0)
        return newtonian * back_transform(w, mpar)

    coefficient.__qualname__ = f"coefficient_laws.{name}"
    return coefficient


def coefficient_laws(folder: str | Path) -> dict:
    """``{"c_m": FluidLaw, "c_v": FluidLaw}`` of the coefficient model in ``folder``
    (``newtonian_table.csv``, ``ratio_c_m.json``, ``ratio_c_v.json``), each with the ratio
    models' factor box as its data range."""
    from drillstring.cfd.coefficients import CoefficientModel
    from drillstring.fluid_law import FluidLaw

    model = CoefficientModel.read(folder)
    spline = TableSpline(model.table)
    box = model.box()
    out = {}
    for name, role in (("c_m", "added_mass"), ("c_v", "damping_coefficient")):
        function = _law(spline, name, model.ratios[name], role)
        out[name] = FluidLaw(function, "1", inputs=INPUTS,
                             box={q: box[q] for q in INPUTS}, response=name.replace("c_", "C_"))
    return out
