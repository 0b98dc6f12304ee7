"""Wellbore contact at an end point (spec §5), penalty spring without friction.

The displacement ``s`` is the point's inertial displacement from its initial
on-axis position. In contact (radial displacement δ ≥ clearance c_w) the
stored effort is k_w·(δ − c_w) times either the file's component-wise sign
vector ``[sgn s_x, sgn s_y, sgn s_z]`` (45° diagonals and a hidden axial
part, spec §12-1) or the radial unit vector ``[s_x/δ, s_y/δ, 0]``. The pipe
receives the negative of the effort.
"""

from __future__ import annotations

import math

from numba import njit

from drillstring.kernel.layout import CONTACT_RADIAL


@njit(cache=True)
def _sign(x: float) -> float:
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True)
def contact_effort(sx: float, sy: float, sz: float, kw: float, cw: float, law: int,
                   out, o: int) -> None:
    """Write the contact effort (N, inertial) for displacement ``s`` to ``out[o:o+3]``."""
    delta = math.sqrt(sx * sx + sy * sy)
    if delta < cw or delta == 0.0:
        out[o] = 0.0
        out[o + 1] = 0.0
        out[o + 2] = 0.0
        return
    f = kw * (delta - cw)
    if law == CONTACT_RADIAL:
        out[o] = f * sx / delta
        out[o + 1] = f * sy / delta
        out[o + 2] = 0.0
    else:
        out[o] = f * _sign(sx)
        out[o + 1] = f * _sign(sy)
        out[o + 2] = f * _sign(sz)
