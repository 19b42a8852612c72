"""The docs' links: every relative link names a file of the repo, and every ``#anchor`` a heading of its file."""

import re
from pathlib import Path

import pytest

from conftest import ROOT

DOCS = [Path(ROOT) / "README.md", *sorted((Path(ROOT) / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)\s]+)\)")


def anchors(path: Path) -> set[str]:
    """GitHub's anchors for the headings of ``path``: lower case, punctuation dropped, spaces as hyphens."""
    headings, fenced = [], False
    for line in path.read_text().splitlines():
        fenced ^= line.startswith("```")  # a shell comment in a code block is no heading
        if line.startswith("#") and not fenced:
            headings.append(line.lstrip("#").strip())
    return {re.sub(r"[^\w\- ]", "", h.lower()).replace(" ", "-") for h in headings}


def test_the_anchor_rule_matches_githubs_on_a_heading_with_code_and_punctuation(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("## Research: `dig_to_trees` drawn anew, the paper's (pre-registered)\n```\n# a comment\n```\n")
    assert anchors(page) == {"research-dig_to_trees-drawn-anew-the-papers-pre-registered"}


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_relative_link_resolves(doc):
    for target in LINK.findall(doc.read_text()):
        if target.startswith(("http://", "https://", "mailto:")):
            continue
        file, _, anchor = target.partition("#")
        path = (doc.parent / file).resolve() if file else doc
        assert path.exists(), f"{doc.name}: {target} names no file"
        if anchor and path.suffix == ".md":
            assert anchor in anchors(path), f"{doc.name}: {target} names no heading"
