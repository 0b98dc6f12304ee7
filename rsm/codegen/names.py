"""Identifiers and text for generated code: untrusted names can never inject code.

Factor, response and module names come from model files that anyone can
write. Every name that becomes an identifier goes through :func:`identifier`
(ASCII letters, digits and ``_``; never a keyword of any target language; never
one of the names the generated code itself uses), and every piece of free text
(units, citation, notes) goes into comments or string literals only through the
escaping helpers here.

Examples
--------
>>> identifier("lambda")
'lambda_'
>>> identifier("F axial (N)")
'F_axial_N'
>>> identifier("2nd")
'x_2nd'
>>> block_comment_text("ends */ here")
'ends * / here'
"""

from __future__ import annotations

import keyword
import os
import re
import unicodedata
from collections.abc import Iterable, Sequence
from pathlib import Path

from rsm.errors import RsmError

#: Reserved words of Python, C99, Modelica and 20-sim (SIDOPS), plus names the
#: generated code defines or imports: a factor called ``np`` or ``exp`` must not
#: shadow them inside a generated function.
RESERVED = frozenset(
    set(keyword.kwlist)
    | set(keyword.softkwlist)
    | {
        # C99
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double",
        "else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long",
        "register", "restrict", "return", "short", "signed", "sizeof", "static", "struct",
        "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Bool",
        "_Complex", "_Imaginary", "NAN", "INFINITY",
        # <math.h> functions (a C function named y0 would clash with the Bessel function)
        "acos", "acosh", "asin", "asinh", "atan", "atan2", "atanh", "cbrt", "ceil", "copysign",
        "cosh", "erf", "erfc", "exp2", "expm1", "fabs", "fdim", "floor", "fma", "fmax", "fmin",
        "fmod", "frexp", "gamma", "hypot", "ilogb", "isfinite", "isinf", "isnan", "j0", "j1",
        "jn", "ldexp", "lgamma", "llrint", "llround", "log1p", "log2", "logb", "lrint", "lround",
        "modf", "nan", "nearbyint", "nextafter", "remainder", "rint", "round", "scalbn",
        "signbit", "sinh", "tanh", "tgamma", "trunc", "y0", "y1", "yn",
        # <math.h> object-like macros: an argument of that name would be expanded away
        "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "FP_INFINITE", "FP_NAN", "FP_NORMAL",
        "FP_SUBNORMAL", "FP_ZERO", "FP_ILOGB0", "FP_ILOGBNAN", "FP_FAST_FMA", "FP_FAST_FMAF",
        "FP_FAST_FMAL", "MATH_ERRNO", "MATH_ERREXCEPT", "math_errhandling", "M_E", "M_LOG2E",
        "M_LOG10E", "M_LN2", "M_LN10", "M_PI", "M_PI_2", "M_PI_4", "M_1_PI", "M_2_PI",
        "M_2_SQRTPI", "M_SQRT2", "M_SQRT1_2",
        # Modelica
        "algorithm", "and", "annotation", "block", "connect", "connector", "constant",
        "constrainedby", "der", "discrete", "each", "elseif", "elsewhen",
        "encapsulated", "end", "enumeration", "equation", "expandable", "extends", "external",
        "false", "final", "flow", "function", "import", "impure", "in", "initial",
        "inner", "input", "loop", "model", "not", "operator", "or", "outer", "output",
        "package", "parameter", "partial", "protected", "public", "pure", "record",
        "redeclare", "replaceable", "stream", "then", "true", "type", "when",
        "within", "Real", "Integer", "Boolean", "String", "time",
        # 20-sim SIDOPS
        "parameters", "variables", "equations", "initialequations", "finalequations",
        "constants", "externals", "interface", "implementation", "real", "integer",
        "boolean", "string", "hidden", "global", "effort", "state", "sqrt", "exp", "log",
        "log10", "abs", "pow", "min", "max", "sin", "cos", "tan", "sign", "random", "pi",
        "e",
        # names the generated Python/C code itself uses
        "np", "numpy", "numba", "njit", "math", "warnings", "eta", "out", "args", "kwargs",
        "policy", "predict", "predict_scalar", "check_domain", "linear_predictor",
        "linear_predictor_scalar",
        "FACTORS", "RESPONSE", "TRANSFORM", "TERMS", "COEFFICIENTS", "DOMAIN", "AUDIT", "MODEL",
        "DomainError", "DomainWarning", "POLICIES", "i", "cols", "shape", "problems", "factor",
        "len", "range", "dict", "tuple",
    }
)

_NON_IDENT = re.compile(r"[^A-Za-z0-9_]+")


def identifier(name: str, what: str = "name") -> str:
    """A safe identifier for ``name`` in every target language.

    Non-ASCII letters are transliterated where possible (``τ`` is dropped,
    ``é`` becomes ``e``), any other character run becomes ``_``, a leading
    digit gets an ``x_`` prefix and a reserved word gets a trailing ``_``.
    Raises :class:`RsmError` when nothing usable is left.
    """
    if not isinstance(name, str):
        raise RsmError(f"{what} must be a string, got {name!r}")
    ascii_text = unicodedata.normalize("NFKD", name).encode("ascii", "ignore").decode()
    text = _NON_IDENT.sub("_", ascii_text).strip("_")
    if not text:
        raise RsmError(
            f"{what} {name!r} has no letters or digits to build an identifier from; "
            "rename it (e.g. 'zeta', 'F_axial')"
        )
    if text[0].isdigit():
        text = f"x_{text}"
    while text in RESERVED or text.startswith("__"):
        text = f"{text}_"
    return text


#: Modules a generated Python module imports: a file of that name would import itself.
PYTHON_IMPORTS = frozenset({"numpy", "numba", "math", "warnings"})


def module_name(path: str | os.PathLike) -> str:
    """The name a generated Python module file imports as: its stem, checked.

    Raises :class:`RsmError` naming a usable file name when ``import <stem>`` would
    fail (not an ASCII identifier, a Python keyword) or would find another module
    (a stem such as ``numpy`` shadows what the generated code imports).

    >>> module_name("out/drag_eq7.py")
    'drag_eq7'
    >>> module_name("bad-name.py")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    rsm.errors.RsmError: bad-name.py: 'bad-name' cannot be imported ...; name the file bad_name.py
    """
    p = Path(path)
    stem = p.stem
    if not (stem.isascii() and stem.isidentifier()):
        why = "it is not an ASCII identifier"
    elif keyword.iskeyword(stem):
        why = "it is a Python keyword"
    elif stem in PYTHON_IMPORTS:
        why = "the generated code imports a module of that name"
    else:
        return stem
    try:
        suggestion = identifier(stem, "module name")
    except RsmError:  # nothing usable in the stem (e.g. "-" or "ζ")
        suggestion = "model"
    raise RsmError(
        f"{path}: {stem!r} cannot be imported as a module name ({why}); "
        f"name the file {suggestion}{p.suffix or '.py'}"
    )


def unique_identifiers(names: Sequence[str], what: str = "factor") -> tuple[str, ...]:
    """:func:`identifier` for each name, made distinct (``a_``, ``a_2`` …) when they collide.

    >>> unique_identifiers(["a b", "a_b"])
    ('a_b', 'a_b_2')
    """
    out: list[str] = []
    for name in names:
        out.append(distinct(identifier(name, what), out))
    return tuple(out)


def plain_text(text: object) -> str:
    """Printable text only: control characters (except newlines) become spaces."""
    s = "" if text is None else str(text)
    return "".join(
        ch if ch == "\n" or unicodedata.category(ch)[0] != "C" else " " for ch in s
    )


def docstring_text(text: object) -> str:
    """Text safe inside a ``\"\"\"…\"\"\"`` literal: backslashes and every quote escaped."""
    return plain_text(text).replace("\\", "\\\\").replace('"', '\\"')


def block_comment_text(text: object) -> str:
    """Text safe inside a C or Modelica ``/* … */`` comment (no ``*/``, no ``/*``)."""
    s = plain_text(text)
    while "*/" in s or "/*" in s:
        s = s.replace("*/", "* /").replace("/*", "/ *")
    return s


def line_comments(text: object, prefix: str) -> list[str]:
    """Each line of ``text`` as a line comment (``//`` for 20-sim); newlines cannot escape.

    >>> line_comments("a\\nb", "//")
    ['// a', '// b']
    """
    return [f"{prefix} {line}".rstrip() for line in plain_text(text).split("\n")]


def quoted_string(text: object) -> str:
    """A double-quoted Modelica/C string literal of ``text`` (one line).

    >>> quoted_string('say "hi"')
    '"say \\\\"hi\\\\""'
    """
    s = plain_text(text).replace("\n", " ").replace("\\", "\\\\").replace('"', '\\"')
    return f'"{s}"'


def ascii_lines(lines: Iterable[str]) -> str:
    """Join lines; generated C/Modelica/20-sim files are kept ASCII (``?`` for the rest)."""
    return "\n".join(lines).encode("ascii", "replace").decode() + "\n"


def distinct(name: str, taken: Sequence[str]) -> str:
    """``name``, or ``name_2``, ``name_3`` … when it is already ``taken`` (e.g. by an argument).

    >>> distinct("x", ("x", "x_2"))
    'x_3'
    """
    candidate, n = name, 2
    while candidate in taken:
        candidate = f"{name}_{n}"
        n += 1
    return candidate
