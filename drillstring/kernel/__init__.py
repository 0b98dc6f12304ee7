"""numba kernels of the drill-string model (the MuJoCo "model/data" split).

Only compiled code lives here, every function ``cache=True``: an immutable
:class:`~drillstring.layout.Model` (read-only arrays, built once outside the
kernel by :func:`drillstring.build.build_model`) and a state vector in;
derivatives, derived signals, scratch, contact totals and counters out, all
written into a :class:`~drillstring.layout.Data`. No Python objects, no
globals besides the constants of :mod:`drillstring.layout`, no allocation per
call.

Modules: ``kinematics`` (rotation matrix, Euler-angle rates, cross products),
``fluid`` (fluid inputs over time, polynomial response models),
``element`` (per-element kinematics and field forces), ``contact``
(wellbore contact), ``joints`` (element-to-element springs), ``topdrive``
(PID speed source), ``rhs`` (the assembled right-hand side), ``banded``
(band Jacobian by coloured differences and band LU), ``rosw`` (the
Rosenbrock-W stepper and the output signals).

The small per-element functions (``kinematics``, ``element``, ``contact``,
``joints``, ``topdrive``, ``fluid``) are compiled with ``inline="always"``:
numba then inlines them into ``rhs`` at its IR level, where LLVM alone did
not (measured: ``drillstring/docs/benchmarks.md``). Kernels and the integrator
use ``error_model="numpy"``: a division by zero gives inf/NaN, which the
integrator reports as a non-finite state naming the element and quantity,
instead of a Python ZeroDivisionError check on every division (faster and
bit-identical, same page).

Note: numba's cache is keyed on each function's own source file; after
editing a kernel module or the constants of ``drillstring/layout.py`` delete
``drillstring/kernel/__pycache__`` so callers in other modules recompile.
"""
