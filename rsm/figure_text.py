"""Figure titles that fit their figure: a head line, then details wrapped to the width.

A title such as ``zeta_percent (dmin = 18.25 mm, rho = 1150 kg/m^3, v = 0.75 m/s)`` on one
line is wider than a 5.5-inch figure and gets cut at both edges. :func:`set_title` puts the
head on its own line and breaks the details at their ``", "`` separators into lines that fit
the figure's width, as a figure title (centred on the figure, so an axes off-centre because
of a colour bar does not push it over an edge; the constrained layout makes room for it).

Examples
--------
>>> wrap(["dmin = 18.25 mm", "rho = 1150 kg/m^3", "v = 0.75 m/s"], width_in=2.0, fontsize=9)
['dmin = 18.25 mm,', 'rho = 1150 kg/m^3,', 'v = 0.75 m/s']
>>> wrap(["a = 1", "b = 2"], width_in=5.0, fontsize=9)
['a = 1, b = 2']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: Advance of an average title character in em (DejaVu Sans: lower case ≈ 0.55, digits 0.64,
#: "=" 0.84, capitals up to 0.78); a little wide on purpose, so a line never overflows.
CHAR_EM = 0.64
#: Width kept free at the figure's edges, inches.
MARGIN_IN = 0.25


def wrap(parts: Sequence[str], width_in: float, fontsize: float, sep: str = ", ") -> list[str]:
    """``parts`` joined by ``sep`` into lines of at most ``width_in`` inches at ``fontsize`` pt.

    A part is never split; one longer than a line gets a line of its own.
    """
    per_line = max(int(width_in * 72 / (CHAR_EM * fontsize)), 8)
    lines: list[str] = []
    for part in parts:
        if lines and len(lines[-1]) + len(sep) + len(part) <= per_line:
            lines[-1] += sep + part
        else:
            if lines:
                lines[-1] += sep.rstrip()
            lines.append(part)
    return lines


def set_title(fig: Figure, head: str, details: Sequence[str] = (), fontsize: float = 9) -> None:
    """The figure's title: ``head`` on the first line, ``details`` wrapped below it."""
    width = fig.get_figwidth() - 2 * MARGIN_IN
    lines = wrap([head], width, fontsize) + wrap(list(details), width, fontsize)
    fig.suptitle("\n".join(lines), fontsize=fontsize)
