"""Generators of a two-level fraction: parsing, defining relation, resolution, aliases.

Pure term algebra over the factor names (no design is built here), so that
:class:`~rsm.design.design.Design` and :mod:`rsm.design.factorial` both use it
without importing each other.

>>> names = ("dmin", "tau", "kappa", "rho", "v")
>>> resolution("v=dmin*tau*kappa*rho", names)
5
>>> alias_list("v=dmin*tau*kappa*rho", names)[0]
'dmin = tau*kappa*rho*v'
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence

from rsm.errors import RsmError
from rsm.terms import parse_term, sort_terms, term_label

#: One generator: (generated factor index, sign, indices of the base factors it multiplies).
Generator = tuple[int, int, tuple[int, ...]]


def parse_generators(text: str, names: Sequence[str]) -> list[Generator]:
    """Parse ``"v=dmin*tau*kappa*rho"`` (comma/space separated) or pydoe words ``"a b c abc"``."""
    names = tuple(names)
    text = text.strip()
    if "=" in text:
        gens = []
        for item in re.split(r"[,;]\s*|\s+(?=[A-Za-z_]\w*\s*=)", text):
            target, _, rhs = item.partition("=")
            target, rhs = target.strip(), rhs.strip()
            sign = -1 if rhs.startswith("-") else 1
            term = parse_term(rhs.lstrip("+-"), names)
            if target not in names:
                raise RsmError(f"generator {item!r}: {target!r} is not a factor of {list(names)}")
            if max(term) > 1 or sum(term) < 2:
                raise RsmError(
                    f"generator {item!r}: the right side must multiply two or more distinct "
                    "factors, e.g. 'v=dmin*tau*kappa*rho'"
                )
            gens.append((names.index(target), sign, tuple(i for i, e in enumerate(term) if e)))
    else:
        gens = _parse_pydoe_words(text, names)
    _check_generators(gens, names)
    return gens


def _parse_pydoe_words(text: str, names: tuple[str, ...]) -> list[Generator]:
    words = text.split()
    if len(words) != len(names):
        raise RsmError(
            f"generators {text!r} have {len(words)} words for {len(names)} factors; write one "
            "word per factor ('a b c d abcd') or name the generated factors ('v=dmin*tau*kappa')"
        )
    base = [i for i, w in enumerate(words) if len(w.lstrip("+-")) == 1]
    letters = {words[i].lstrip("+-"): i for i in base}
    gens = []
    for i, word in enumerate(words):
        if i in base:
            continue
        sign = -1 if word.startswith("-") else 1
        try:
            members = tuple(sorted(letters[c] for c in word.lstrip("+-")))
        except KeyError as exc:
            raise RsmError(
                f"generator word {word!r}: letter {exc.args[0]!r} is not a base factor"
            ) from exc
        gens.append((i, sign, members))
    return gens


def _check_generators(gens: list[Generator], names: tuple[str, ...]) -> None:
    targets = [g[0] for g in gens]
    if len(set(targets)) != len(targets):
        raise RsmError("a factor is generated twice; give each generated factor one generator")
    for target, _, members in gens:
        used = set(members) & set(targets)
        if used:
            raise RsmError(
                f"generator for {names[target]!r} uses generated factor(s) "
                f"{[names[u] for u in sorted(used)]}; build generators from base factors only"
            )


def format_generators(gens: list[Generator], names: Sequence[str]) -> str:
    return ", ".join(
        f"{names[t]}={'-' if s < 0 else ''}{'*'.join(names[i] for i in m)}"
        for t, s, m in sorted(gens)
    )


def _defining_words(generators: str, names: Sequence[str]) -> list[tuple[int, int]]:
    """All (sign, factor bitmask) words of the defining relation except the identity."""
    words = [(s, (1 << t) | sum(1 << i for i in m)) for t, s, m in parse_generators(generators,
                                                                                  names)]
    group = {0: 1}
    for s, w in words:
        group.update({mask ^ w: sign * s for mask, sign in list(group.items())})
    return [(sign, mask) for mask, sign in group.items() if mask]


def resolution(generators: str, names: Sequence[str]) -> int:
    """Length of the shortest word in the defining relation."""
    return min(bin(mask).count("1") for _, mask in _defining_words(generators, names))


def alias_list(generators: str, names: Sequence[str]) -> list[str]:
    """Alias chains of the main effects and two-factor interactions, e.g. ``'A = B*C*D'``."""
    names = tuple(names)
    k = len(names)
    words = _defining_words(generators, names)

    def label(mask: int) -> str:
        return term_label(tuple((mask >> i) & 1 for i in range(k)), names)

    effects = [sum(1 << i for i in c) for r in (1, 2) for c in itertools.combinations(range(k), r)]
    shown: set[int] = set()
    chains = []
    for effect in effects:
        if effect in shown:
            continue
        partners = {effect ^ w: s for s, w in words}
        ordered = sort_terms([tuple((p >> i) & 1 for i in range(k)) for p in partners])
        masks = [sum(e << i for i, e in enumerate(t)) for t in ordered]
        shown.update(masks)
        rhs = " = ".join(("-" if partners[p] < 0 else "") + label(p) for p in masks)
        chains.append(f"{label(effect)} = {rhs}")
    return chains
