"""The single exception family of the :mod:`rsm` package."""


class RsmError(ValueError):
    """Bad input or an impossible request anywhere in :mod:`rsm`.

    Messages name the offending file, row, column or parameter and say what
    would fix it, e.g. ``"factor 'tau': low (10) must be below high (0);
    swap the limits"``.
    """

    #: The CLI prints these as one-line messages instead of a traceback.
    user_facing = True


class BackTransformWarning(UserWarning):
    """A prediction's polynomial value lies outside the range its transform can produce.

    E.g. η < 0 under a ``sqrt`` transform: no response gives it, and the
    back-transform η² would turn it silently into a positive prediction.
    """
