"""The single exception family of the :mod:`drillstring` package."""

from __future__ import annotations


class SimulationError(RuntimeError):
    """A simulation could not be set up or did not complete.

    The message names the time, element and quantity (for a blow-up) or the
    parameter and what would fix it (for a bad configuration). When a run
    stops part-way, ``partial`` holds the :class:`~drillstring.SimulationResult`
    computed up to that point.
    """

    #: The CLI prints these as one-line messages instead of a traceback.
    user_facing = True

    def __init__(self, message: str, partial: object | None = None):
        super().__init__(message)
        self.partial = partial


class AccuracyWarning(UserWarning):
    """A result was computed outside the regime where its method was validated.

    Issued by :func:`drillstring.simulate` when the fixed-step fast scheme runs with
    frequent wall contact (its metrics then drift from the error-controlled reference).
    """


class ModelRangeWarning(UserWarning):
    """A fitted model's output left the range a fixed value of the same quantity may take.

    Issued by :func:`drillstring.simulate` naming the element and the time (e.g. a damping
    model predicting ζ above 100 % of critical, or a non-finite R).
    """
