"""Every figure of the fit, case-study, sweep and uncertainty reports keeps its text inside.

Issue 23 found titles cut at the figure's edge ("_percent (dmin = …", a perturbation title
ending "v = 0"). Every report renders its figures through :func:`rsm.fileio.figure_png`
(``FigureWriter``, ``figure_html``, ``write_figure``); this test wraps it, draws each figure
and checks that the extent of every visible text — titles, axis labels, tick labels shown,
legends, colour-bar labels — lies inside the figure box (1 px tolerance). Tick labels of ticks
outside the view limits are not drawn and are skipped.
"""

import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text

import rsm
import rsm.fileio
import rsm.report_blocks
from rsm.cli.main import main

pytestmark = pytest.mark.slow


def text_outside(fig) -> list[str]:
    """The visible texts of ``fig`` whose drawn extent leaves the figure box."""
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    hidden = set()
    for ax in fig.axes:
        for axis in (getattr(ax, a) for a in ("xaxis", "yaxis", "zaxis") if hasattr(ax, a)):
            lo, hi = sorted(axis.get_view_interval())
            eps = 1e-9 * max(1.0, abs(hi - lo))
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not lo - eps <= tick.get_loc() <= hi + eps:
                    hidden.update({id(tick.label1), id(tick.label2)})
    box = fig.bbox
    out = []
    for t in fig.findobj(Text):
        if id(t) in hidden or not t.get_visible() or not t.get_text().strip():
            continue
        bb = t.get_window_extent(renderer)
        if bb.x0 < box.x0 - 1 or bb.x1 > box.x1 + 1 or bb.y0 < box.y0 - 1 or bb.y1 > box.y1 + 1:
            out.append(t.get_text())
    return out


@pytest.fixture
def rendered(monkeypatch):
    """Figures rendered while the fixture is active: ``(title, clipped texts)`` each."""
    seen = []
    original = rsm.fileio.figure_png

    def checked(fig, *args, **kwargs):
        title = fig._suptitle.get_text() if fig._suptitle else (
            fig.axes[0].get_title() if fig.axes else "")
        seen.append((title, text_outside(fig)))
        return original(fig, *args, **kwargs)

    monkeypatch.setattr(rsm.fileio, "figure_png", checked)
    monkeypatch.setattr(rsm.report_blocks, "figure_png", checked)
    return seen


def test_text_outside_finds_a_clipped_title():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(3, 2), layout="constrained")
    fig.add_subplot().set_title("a title far too long for a three-inch figure, cut at both ends")
    assert text_outside(fig)
    fig.axes[0].set_title("fits")
    assert text_outside(fig) == []


def test_every_report_figure_keeps_its_text_inside(tmp_path, rendered):
    # the case study (its report draws the design, decays, fit, simulations and findings)
    case = tmp_path / "cs"
    assert main(["casestudy", "-o", str(case), "--quick", "--source", "virtual"]) == 0
    n_case = len(rendered)
    # the fit report of the README tour's model (5 factors, reduced cubic) and of ChemReact
    # with every section (blocks, canonical, prediction, confirmation, optimisation)
    assert main(["fit", str(case / "responses.csv"), "--response", "zeta_percent",
                 "--response-unit", "%", "--design", str(case / "design.design.json"),
                 "--model", "reduced-cubic", "--select", "backward", "-o",
                 str(tmp_path / "zeta.json"), "--report", str(tmp_path / "fit.html")]) == 0
    assert main(["fit", str(rsm.datasets.path("chemreact")), "--response", "Yield",
                 "--response-unit", "%", "--factor", "Time:80:90:min", "--factor",
                 "Temp:170:180:degF", "--block", "Block", "--at", "Time=85,Temp=175",
                 "--goal", "Yield:maximize", "--report", str(tmp_path / "chem.html")]) == 0
    n_fit = len(rendered) - n_case
    # a sweep over two parameters and an uncertainty run of the tour's fitted model
    assert main(["sweep", "--grid", "rpm=30,60", "--grid", "rho=1000,1200", "--t-end", "1",
                 "--scheduler", "serial", "-o", str(tmp_path / "store"), "--report",
                 str(tmp_path / "sweep.html")]) == 0
    assert main(["sweep", "--grid", "rpm=30,60", "--t-end", "1", "--draws", "3",
                 "--damping", str(tmp_path / "zeta.json"), "--scheduler", "serial", "-o",
                 str(tmp_path / "store-uq"), "--report", str(tmp_path / "uq.html")]) == 0
    n_sweep = len(rendered) - n_case - n_fit
    assert n_case >= 5 and n_fit >= 20 and n_sweep == 10, (n_case, n_fit, n_sweep)
    clipped = [(title, texts) for title, texts in rendered if texts]
    assert clipped == [], pd.DataFrame(clipped).to_string()
