"""Names and file suffixes of the code-generation targets (light: no generator imported).

The generators live in :mod:`rsm.codegen` (``rsm.codegen.TARGETS``, which loads sympy
and numba); the CLI and the case study read the suffixes from here.

>>> SUFFIX["c"]
'.h'
"""

#: The text targets of ``drillrsm codegen --target`` and their file suffixes; ``fmu`` (a
#: binary archive) comes on top.
SUFFIX = {"python": ".py", "c": ".h", "modelica": ".mo", "sidops": ".txt", "latex": ".tex"}
