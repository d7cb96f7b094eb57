"""The project's pages link only to what is there.

Every markdown link or image ``[text](target)`` in README.md and docs/results.md whose
target is a relative path names a file or folder of the repository, and a ``#fragment``
on a markdown page names one of that page's headings (GitHub's anchors). The README keeps
the test command CI runs (.ci/run) and points to the results page."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = ("README.md", "docs/results.md")
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)


def _text(page: Path) -> str:
    """The page without fenced code blocks and indented code lines (links there are not links)."""
    text = FENCE.sub("", page.read_text(encoding="utf-8"))
    return "\n".join(line for line in text.split("\n") if not line.startswith("    "))


def _anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text(encoding="utf-8"))
    return {_anchor(m.group(1)) for m in re.finditer(r"^#{1,6}\s+(.+?)\s*#*$", text, re.M)}


def _links(page: Path) -> list[str]:
    return LINK.findall(_text(page))


def test_the_link_pattern_finds_links_and_images():
    found = LINK.findall('see [a](x/y.md#z) and ![pic](p.png "title") and [web](https://e.org)')
    assert found == ["x/y.md#z", "p.png", "https://e.org"]
    assert _anchor('"paper" side by side with the published code') == "paper-side-by-side-with-the-published-code"
    assert _anchor("The paper's experiments") == "the-papers-experiments"


@pytest.mark.parametrize("name", PAGES)
def test_every_relative_link_resolves(name):
    page = ROOT / name
    links = _links(page)
    assert links, f"{name} has no links: the pattern is broken"
    broken = []
    for target in links:
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("//"):
            continue  # a URL (https:, mailto:): not checked here
        path, _, fragment = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            broken.append(f"{target}: no such file")
        elif fragment and dest.suffix == ".md" and fragment not in _anchors(dest):
            broken.append(f"{target}: no heading #{fragment} in {dest.relative_to(ROOT)}")
        elif ROOT not in dest.parents and dest != ROOT:
            broken.append(f"{target}: outside the repository")
    assert not broken, f"{name}: " + "; ".join(broken)


def test_readme_keeps_the_ci_test_command_and_points_to_the_results():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert "    bash scripts/test.sh\n" in readme and "\nbash scripts/test.sh" in ci
    assert "    bash scripts/demo.sh\n" in readme
    assert "](docs/results.md)" in readme
    assert "](docs/viewer.png)" in readme
