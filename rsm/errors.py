"""The single exception family of the :mod:`rsm` package."""


class RsmError(ValueError):
    """Bad input or an impossible request anywhere in :mod:`rsm`.

    Messages name the offending file, row, column or parameter and say what
    would fix it, e.g. ``"factor 'tau': low (10) must be below high (0);
    swap the limits"``.
    """

    #: The CLI prints these as one-line messages instead of a traceback.
    user_facing = True
