"""Numerical optimisation of fitted responses with Derringer–Suich desirability.

:func:`optimize` (also ``rsm.optimize``) searches for the settings of greatest overall
desirability; goals are :class:`Goal` objects (``rsm.optimization.goals``); the result is an
:class:`OptimizationResult`; ``rsm.optimization.plots`` draws the desirability contour and
the overlay ("sweet spot") plot.
"""

from rsm.optimization.goals import Goal
from rsm.optimization.result import OptimizationResult
from rsm.optimization.search import optimize

__all__ = ["Goal", "OptimizationResult", "optimize"]
