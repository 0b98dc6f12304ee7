"""Every quirk of spec drillstring-reference-model.md §12 is either fixed by a switch of
``presets.corrected`` or listed as kept, and the config fields the presets docstring names exist.
"""

from __future__ import annotations

import inspect
import re
from dataclasses import fields

from drillstring import StringConfig, presets

DOC = presets.__doc__ or ""


def _kept_items() -> set[int]:
    """§12 numbers in the first column of the "kept in both presets" table."""
    table = DOC.split("Kept in both presets", 1)[1].split("Examples", 1)[0]
    return {int(m) for m in re.findall(r"^(\d+) {2,}", table, flags=re.MULTILINE)}


def test_every_section_12_item_is_switched_or_kept():
    # spec §12 has items 1-21; the switch sentence names 1, 2, 3, 4, 5, 7, 9 and part of 13
    switched = re.search(r"§12 items ([\d, and]+) and the C_T part of 13", DOC)
    assert switched is not None
    fixed = {int(x) for x in re.findall(r"\d+", switched.group(1))}
    assert fixed == {1, 2, 3, 4, 5, 7, 9}
    assert _kept_items() == {6, 8, *range(10, 22)}
    assert fixed | _kept_items() == set(range(1, 22))


def test_every_switch_is_in_the_table_and_every_named_field_exists():
    switches = [name for name, p in inspect.signature(presets.corrected).parameters.items()
                if p.kind is inspect.Parameter.KEYWORD_ONLY]
    assert "nonnegative_damping" in switches
    for name in switches:
        assert f"``{name}``" in DOC, name
    cfg = StringConfig()
    sections = {f.name for f in fields(cfg)}
    named = set(re.findall(r"``([a-z_]+)\.([a-z_]+)``", DOC))
    assert ("models", "damping_floor") in named and ("unbalance", "mass") in named
    for section, name in named:
        if section in sections:
            assert hasattr(getattr(cfg, section), name), f"{section}.{name}"
