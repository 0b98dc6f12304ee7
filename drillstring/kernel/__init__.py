"""numba kernels of the drill-string model (the MuJoCo "model/data" split).

Everything here is pure and compiled with ``cache=True``: flat parameter
arrays (built once by :mod:`drillstring.kernel.layout` from a
:class:`~drillstring.StringConfig`) plus a state vector in, derivatives (and
optionally the derived output signals) out, no Python objects and no
allocation per call.

Modules: ``layout`` (parameter indices, state and signal layout),
``kinematics`` (rotation matrix, Euler-angle rates, cross products),
``fluid`` (fluid inputs over time, polynomial response models),
``element`` (per-element kinematics and field forces), ``contact``
(wellbore contact), ``joints`` (element-to-element springs), ``topdrive``
(PID speed source), ``rhs`` (the assembled right-hand side), ``banded``
(band Jacobian by coloured differences and band LU); ``build`` is the
Python side that flattens a config into the arrays.

The small per-element functions (``kinematics``, ``element``, ``contact``,
``joints``, ``topdrive``, ``fluid``) are compiled with ``inline="always"``:
numba then inlines them into ``rhs`` at its IR level, where LLVM alone did
not, and a right-hand side takes 5.5 µs instead of 7.7 µs (22 elements).
Kernels and the integrator use ``error_model="numpy"``: a division by zero
gives inf/NaN, which the integrator reports as a non-finite state naming the
element and quantity, instead of a Python ZeroDivisionError check on every
division (the fast scheme's 30 s DM run: ~5–10 % faster, bit-identical).

Note: numba's cache is keyed on each function's own source file; after
editing a kernel module delete ``drillstring/kernel/__pycache__`` so callers
in other modules recompile.
"""
