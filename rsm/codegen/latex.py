r"""LaTeX of the model equation on the transformed scale, in actual units.

Greek factor names become Greek letters (``tau`` → ``\tau``), ``d_min``
becomes ``d_{\mathrm{min}}``, other multi-letter names are set upright-italic
(``\mathit{dmin}``). Names are first made identifiers (:mod:`rsm.codegen.names`)
and unit text is escaped, so a model file cannot inject LaTeX commands.

Examples
--------
>>> from rsm.factors import Factor
>>> from rsm.model import ResponseModel
>>> from rsm.transform import Transform
>>> m = ResponseModel(factors=(Factor("tau", 0, 10, "Pa"),), response="F",
...     terms=("Intercept", "tau"), coefficients_actual={"Intercept": 0.5, "tau": -2e-06},
...     transform=Transform("inverse-sqrt", k=6))
>>> print(latex(m).splitlines()[1])
\frac{1}{\sqrt{F + 6}} ={}& 0.5 - 2 \times 10^{-6}\,\tau
"""

from __future__ import annotations

from rsm.codegen.expression import ModelSource, as_model, number
from rsm.codegen.names import identifier, plain_text
from rsm.terms import parse_term

GREEK = {
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
    "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
    "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
    "Psi", "Omega",
}
_SPECIAL = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "$": r"\$", "&": r"\&",
            "#": r"\#", "^": r"\^{}", "_": r"\_", "%": r"\%", "~": r"\~{}"}


def escape(text: object) -> str:
    """Text safe inside ``\\text{…}``: every LaTeX special character escaped."""
    return "".join(_SPECIAL.get(ch, ch) for ch in plain_text(text).replace("\n", " "))


def symbol(name: str) -> str:
    r"""LaTeX symbol of a factor or response name (``d_min`` → ``d_{\mathrm{min}}``)."""
    ident = identifier(name).rstrip("_")
    base, _, sub = ident.partition("_")

    def one(word: str) -> str:
        if word in GREEK:
            return f"\\{word}"
        return word if len(word) == 1 else f"\\mathit{{{word}}}"

    return f"{one(base)}_{{\\mathrm{{{sub.replace('_', ',')}}}}}" if sub else one(base)


#: Significant digits of a fitted model's coefficients: those of the fit's printed equation
#: (:meth:`rsm.FitResult.equation`, Design-Expert's); the model file and the code targets
#: keep every digit.
DIGITS = 6
#: A model given in actual units only (a published equation) keeps the digits it was written
#: with; this many significant digits drop only the float noise of a unit conversion.
WRITTEN_DIGITS = 12


def _number(value: float, digits: int | None = None) -> str:
    text = number(value) if digits is None else f"{value:.{digits}g}"
    mantissa, _, exp = text.partition("e")
    mantissa = mantissa.removesuffix(".0")
    return f"{mantissa} \\times 10^{{{int(exp)}}}" if exp else mantissa


def _lhs(model) -> str:
    t, y = model.transform, symbol(model.response)
    inner = y if t.k == 0 else f"{y} {'+' if t.k > 0 else '-'} {_number(abs(t.k))}"
    wrapped = f"({inner})" if t.k != 0 else inner
    return {
        "none": inner,
        "sqrt": f"\\sqrt{{{inner}}}",
        "ln": f"\\ln({inner})",
        "log10": f"\\log_{{10}}({inner})",
        "inverse-sqrt": f"\\frac{{1}}{{\\sqrt{{{inner}}}}}",
        "inverse": f"\\frac{{1}}{{{inner}}}",
        "power": f"{wrapped}^{{{_number(t.lam)}}}",
    }[t.kind]


def latex(model: ModelSource, terms_per_line: int = 4, digits: int | None = None) -> str:
    r"""``align*`` environment with the equation; units listed after it.

    Coefficients are set to ``digits`` significant digits; by default :data:`DIGITS` for a
    fitted model (coded coefficients: an actual-unit coefficient converted from them prints
    0.005, not 0.00500000000000061) and the digits as written for a model given in actual
    units only (a published equation, :data:`WRITTEN_DIGITS` at most).

    Examples
    --------
    >>> from rsm.factors import Factor
    >>> from rsm.model import ResponseModel
    >>> m = ResponseModel(factors=(Factor("tau", 0, 10, "Pa"),), response="zeta",
    ...     terms=("Intercept", "tau"), coefficients_actual={"Intercept": 2.5, "tau": 0.125})
    >>> print(latex(m).splitlines()[1])
    \zeta ={}& 2.5 + 0.125\,\tau
    >>> m = ResponseModel(factors=(Factor("tau", 0, 10, "Pa"),), response="zeta",
    ...     terms=("Intercept", "tau"),
    ...     coefficients_coded={"Intercept": 2.55, "tau": 0.02500000000000305})  # a fit's
    >>> dict(m.coefficients_actual)  # the exact conversion keeps the fit's last bits
    {'Intercept': 2.524999999999997, 'tau': 0.00500000000000061}
    >>> print(latex(m).splitlines()[1])
    \zeta ={}& 2.525 + 0.005\,\tau
    """
    m = as_model(model)
    if digits is None:
        digits = DIGITS if m.coefficients_coded is not None else WRITTEN_DIGITS
    names = m.factor_names
    syms = [symbol(n) for n in names]
    pieces = []
    for label, c in m.coefficients_actual.items():
        term = parse_term(label, names)
        mono = r"\,".join(
            s if e == 1 else f"{s}^{{{e}}}" for s, e in zip(syms, term, strict=True) if e
        )
        mag = _number(abs(c), digits)
        pieces.append((c < 0, f"{mag}\\,{mono}" if mono else mag))
    rows, row = [], ""
    for i, (negative, body) in enumerate(pieces):
        if i == 0:
            row = f"-{body}" if negative else body
            continue
        if i % terms_per_line == 0:
            rows.append(row)
            row = f"&{'-' if negative else '+'} {body}"
        else:
            row += f" {'-' if negative else '+'} {body}"
    rows.append(row)
    units = ", ".join(
        f"{s}\\ [\\text{{{escape(f.unit or 'no unit')}}}]" for s, f in zip(syms, m.factors,
                                                                         strict=True)
    )
    resp_unit = escape(m.response_unit or "no unit")
    body = f"{_lhs(m)} ={{}}& " + " \\\\\n".join(rows)
    return (
        "\\begin{align*}\n"
        f"{body}\n"
        "\\end{align*}\n"
        f"% {symbol(m.response)} in [{resp_unit}]; factors in actual units: {units}\n"
    )
