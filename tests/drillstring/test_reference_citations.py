"""Every section of the reference model the code cites is in drillstring/docs/reference-model.md.

Comments and docstrings cite the page as "reference model §Section" (or "ref. §Section",
"§Quirks N", "§Checks N"); a citation of a section that is not on the page, or of a
numbered item its table or list does not have, is a broken reference.
"""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "drillstring" / "docs" / "reference-model.md"
CITATION = re.compile(r"(?:reference model|ref\. model|ref\.) "
                      r"((?:§[^§]{0,40}?(?:, | to |-|$))*§[^§]{0,40})")


def test_cited_sections_exist():
    page = PAGE.read_text(encoding="utf-8")
    headings = sorted(set(re.findall(r"^#+ (.+)$", page, flags=re.M)), key=len, reverse=True)
    items = {"Quirks": set(re.findall(r"^\| (\d+) \|", page, flags=re.M)),
             "Checks": set(re.findall(r"^(\d+)\. ", page.split("## Checks")[1], flags=re.M))}
    cited = []
    for path in (ROOT / "drillstring").rglob("*.py"):
        text = re.sub(r"\s+", " ", path.read_text(encoding="utf-8"))
        for group in CITATION.findall(text):
            cited += [(path.name, c) for c in group.split("§")[1:]]
    assert len(cited) > 30  # the scan finds the citations
    for where, c in cited:
        name = next((h for h in headings if c.startswith(h)), None)
        assert name is not None, f"{where}: §{c[:30]}... is no section of {PAGE.name}"
        number = re.match(r" (\d+)", c[len(name):])
        if name in items and number:
            assert number[1] in items[name], f"{where}: §{name} {number[1]}: no such item"
