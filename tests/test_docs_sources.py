"""The docs' sources: no literal TAB (a Python escape gone wrong), no asset from the web."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).parent.parent
PAGES = sorted([*ROOT.glob("docs/*.md"), ROOT / "README.md"])
NOTEBOOKS = sorted(ROOT.glob("notebooks/*.ipynb"))
#: An image, script or stylesheet fetched from the internet when a page is opened.
EXTERNAL_ASSET = re.compile(r"!\[[^\]]*\]\(https?://|<(?:img|script|link)[^>]+(?:src|href)="
                            r"[\"']https?://")


def _sources(path: Path) -> str:
    if path.suffix == ".ipynb":
        return "".join("".join(cell["source"]) for cell in json.loads(path.read_text())["cells"])
    return path.read_text()


@pytest.mark.parametrize("path", [*PAGES, *NOTEBOOKS], ids=lambda p: p.name)
def test_a_page_source_has_no_tab_and_no_external_asset(path: Path) -> None:
    text = _sources(path)
    line = text[:text.find("\t")].count("\n") + 1
    assert "\t" not in text, f"{path.name}: a literal TAB (line {line})"
    assert not EXTERNAL_ASSET.search(text), f"{path.name}: an asset from the internet"


def test_the_math_renderer_ships_with_the_docs() -> None:
    conf = (ROOT / "docs" / "conf.py").read_text()
    assert '"sphinx-mathjax-offline"' in conf
    assert not re.search(r"mathjax_path\s*=\s*[\"']https?://", conf)


def test_the_checks_catch_a_tab_and_a_remote_image() -> None:
    assert "\t" in "$|\theta|$"  # what a non-raw Python string makes of \theta
    assert EXTERNAL_ASSET.search("![logo](https://example.org/logo.png)")
    assert EXTERNAL_ASSET.search('<script src="https://cdn.example.org/x.js"></script>')
    assert not EXTERNAL_ASSET.search("[a link](https://example.org) is no asset")


def test_the_site_check_finds_a_heavy_page_and_a_remote_asset(tmp_path) -> None:
    import sys

    sys.path.insert(0, str(ROOT / "docs"))
    try:
        from check_pages import MAX_OUTPUT_LINES, MAX_PAGE_BYTES, main, problems
    finally:
        sys.path.remove(str(ROOT / "docs"))
    (tmp_path / "fine.html").write_text('<script src="_static/mathjax/tex-chtml.js"></script>')
    assert problems(tmp_path) == [] and main([str(tmp_path)]) == 0
    (tmp_path / "heavy.html").write_text("x" * (MAX_PAGE_BYTES + 1))
    (tmp_path / "remote.html").write_text('<link rel="stylesheet" href="https://cdn.example/x.css">')
    output = '<div class="cell_output docutils container"><div><pre>{}</pre></div></div>'
    (tmp_path / "short.html").write_text(output.format("line\n" * MAX_OUTPUT_LINES))
    (tmp_path / "long.html").write_text(output.format("line\n" * (MAX_OUTPUT_LINES + 1)))
    found = problems(tmp_path)
    assert len(found) == 3 and "heavy.html" in found[0] and "long.html" in found[1]
    assert "remote.html" in found[2] and f"{MAX_OUTPUT_LINES + 1} lines" in found[1]
    assert main([str(tmp_path)]) == 1
