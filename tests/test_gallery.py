"""The gallery writes every figure it lists as valid SVG and PNG; the findings command fills every section."""

import xml.etree.ElementTree as ET

import pytest

import circlecut
from circlecut.paper.gallery import FIGURES, write_gallery

pytest.importorskip("matplotlib")
PAPER_FIGURES = ["fig01", "fig05", "fig07", "fig10", "fig11", "fig12", "fig13", "fig14", "fig15", "fig16", "fig17"]


@pytest.fixture(scope="module")
def gallery(tmp_path_factory):
    out = tmp_path_factory.mktemp("gallery")
    return out, write_gallery(str(out), editor="../editor/index.html")


def test_every_figure_of_the_paper_is_listed():
    names = [f.name for f in FIGURES]
    assert names[: len(PAPER_FIGURES)] == PAPER_FIGURES and "lian4_vs_sabin_dodgson" in names
    assert all(f.caption.startswith("Fig.") for f in FIGURES if f.name in PAPER_FIGURES)


def test_every_figure_is_a_valid_svg_and_png(gallery):
    out, paths = gallery
    import matplotlib.image

    for name in [f.name for f in FIGURES] + ["curvature", "lian4_vs_incircle_spline"]:
        svg, png = out / f"{name}.svg", out / f"{name}.png"
        root = ET.parse(svg).getroot()
        assert root.tag.endswith("svg") and len(list(root.iter())) > 20, name
        data = png.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name
        image = matplotlib.image.imread(png)
        assert min(image.shape[:2]) > 50 and image.shape[0] * image.shape[1] > 40_000 and image.std() > 0.01, name
    assert len(paths) == 2 * (len(FIGURES) + 2) + 1


def test_index_shows_every_figure_with_its_caption(gallery):
    out, _ = gallery
    index = (out / "index.html").read_text()
    for figure in FIGURES:
        assert f'src="{figure.name}.svg"' in index and figure.caption[:40].replace("'", "&#x27;") in index
    assert 'href="../editor/index.html"' in index and 'src="curvature.svg"' in index
    assert 'src="lian4_vs_incircle_spline.svg"' in index


def test_findings_fill_every_section(tmp_path):
    from circlecut.paper.findings import EVIDENCE, write_findings

    text = (tmp_path / "f.md").read_text() if write_findings(str(tmp_path / "f.md")) else ""
    for heading in (
        "## Circles",
        "## Smoothness and curvature",
        "## lian4 against incircle_spline",
        "## The paper's claims",
        "## Caveats, measured",
        "## What surprised us",
    ):
        assert heading in text
    caveats = text.split("## Caveats, measured")[1].split("## What surprised us")[0]
    for info in circlecut.schemes():
        for caveat in info["caveats"]:
            assert f"| {info['name']} | {caveat} | " in caveats, (info["name"], caveat)
    assert "nan" not in text.lower().replace("nasri", "")
    assert {e for info in circlecut.schemes() for e in info["evidence"]} <= set(EVIDENCE)
    # three tables of figures, one caveat and the three shapes beside incircle_spline
    assert text.count("| lian4 |") == 7
