"""The figures' files: the PDF cropped with the PNG's box, fonts parsed ahead for the
figure jobs (the same bytes as parsed in the job), and the fall-backs."""

import io
import re

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from stickslip.paper import figure_files  # noqa: E402


def _figure(legend_outside=False, placed=False, colorbar=False):
    plt = figure_files._plt()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(5.0, 2.5))
    ax.semilogx([0.1, 1.0, 10.0], [0.0, 1.0, 0.5], "o-", label=r"$\eta = 1/3$, $a\Omega^2$")
    ax.set_xlabel(r"$\Omega = \omega_b/\omega$")
    ax.set_title("sticking (11) and sliding (17) — a title")
    mesh = bx.pcolormesh(np.arange(4.0), np.arange(3.0), np.arange(6.0).reshape(2, 3),
                         rasterized=True)
    if colorbar:  # with extensions, which its locator draws from its given position
        fig.colorbar(mesh, ax=bx, extend="both", label="duration")
    bx.set_ylabel(r"$x_0/x_s$")
    fig.tight_layout()
    if legend_outside:  # as Fig. 7-10 place theirs: outside the axes and the figure
        ax.legend(loc="upper left", bbox_to_anchor=(2.3, 1.0), frameon=False)
    if placed:  # an Axes a locator places at each drawing (as axes_grid1's dividers do)
        from matplotlib.transforms import Bbox

        cx = fig.add_axes([0.0, 0.0, 0.1, 0.1])
        cx.set_axes_locator(lambda a, renderer: Bbox([[0.4, 0.4], [0.6, 0.6]]))
    return plt, fig


def _pdf_size_in(data):
    box = re.search(rb"/MediaBox \[\s*([-\d.]+) ([-\d.]+) ([-\d.]+) ([-\d.]+)\s*\]", data)
    x0, y0, x1, y1 = (float(v) for v in box.groups())
    return (x1 - x0) / 72.0, (y1 - y0) / 72.0


def _png_size_in(path):
    from PIL import Image

    with Image.open(path) as im:
        w, h = im.size
    return w / figure_files.PNG_DPI, h / figure_files.PNG_DPI


def _ink_margin_px(path):
    """The fewest background pixels between anything drawn and an edge of the PNG."""
    from PIL import Image

    with Image.open(path) as im:
        rgb = np.asarray(im.convert("RGB")).astype(int)
    ink = np.nonzero((rgb < 250).any(axis=-1))
    h, w = rgb.shape[:2]
    return min(ink[0].min(), ink[1].min(), h - 1 - ink[0].max(), w - 1 - ink[1].max())


@pytest.mark.parametrize(("legend_outside", "colorbar"), [(False, False), (True, False),
                                                         (False, True)])
def test_each_file_is_drawn_once_and_keeps_everything_drawn(tmp_path, legend_outside,
                                                            colorbar, monkeypatch):
    from matplotlib.figure import Figure

    plt, fig = _figure(legend_outside, colorbar=colorbar)
    own = io.BytesIO()
    with figure_files._lean_font_subsets():
        fig.savefig(own, format="pdf")  # the PDF's own tight box, laid out again
    own_png = tmp_path / "own.png"
    fig.savefig(own_png, dpi=figure_files.PNG_DPI)  # and the PNG's
    draws = []
    real_draw = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, r: draws.append(r) or real_draw(self, r))
    figure_files.save(fig, tmp_path / "f")
    # the PNG's drawing and the PDF's, no dry run: the box was measured without drawing
    assert len(draws) == 2
    png = _png_size_in(tmp_path / "f.png")
    # measured at the figure's dpi, not the file's: to within ~0.02 in of savefig's own
    # box, and nothing drawn reaches into the pad (0.1 in: 20 px)
    assert png == pytest.approx(_png_size_in(own_png), abs=0.03)
    assert _ink_margin_px(tmp_path / "f.png") >= 12
    pdf = _pdf_size_in((tmp_path / "f.pdf").read_bytes())
    alone = _pdf_size_in(own.getvalue())
    # the PDF has the PNG's page, which is the PDF's own tight box to within how the two
    # renderers measure text (~0.02 in), well inside the 0.1 in pad
    assert pdf == pytest.approx(png, abs=1.5 / figure_files.PNG_DPI)
    assert pdf == pytest.approx(alone, abs=0.03)
    if legend_outside:  # the legend is inside the page, which reaches past the axes
        assert pdf[0] > 5.5


def test_a_figure_laid_out_at_drawing_is_measured_by_a_dry_run(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    plt = figure_files._plt()
    fig, ax = plt.subplots(figsize=(4.0, 3.0), layout="constrained")
    ax.plot([0.0, 1.0], [0.0, 2.0], label="a line")
    ax.set_xlabel(r"$\Omega$")
    ax.legend(loc="upper left", bbox_to_anchor=(1.05, 1.0))
    assert figure_files._box_from_layout(fig) is None  # constrained layout lays out at drawing
    own = tmp_path / "own.png"
    fig.savefig(own, dpi=figure_files.PNG_DPI)
    draws = []
    real_draw = Figure.draw
    monkeypatch.setattr(Figure, "draw", lambda self, r: draws.append(r) or real_draw(self, r))
    figure_files.save(fig, tmp_path / "c")
    assert len(draws) == 4  # the PNG's dry run and drawing, the PDF's dry run and drawing
    png = _png_size_in(tmp_path / "c.png")
    assert png == pytest.approx(_png_size_in(own), abs=1.5 / figure_files.PNG_DPI)
    pdf = _pdf_size_in((tmp_path / "c.pdf").read_bytes())
    assert pdf == pytest.approx(_png_size_in(own), abs=0.03)


def test_a_figure_with_an_axes_placed_by_a_locator_lays_its_pdf_out_itself(tmp_path):
    plt, fig = _figure(placed=True)
    assert figure_files._box_from_layout(fig) is None
    assert figure_files._save_keeping_box(fig, tmp_path / "g.png", dpi=100) == "tight"
    plt.close(fig)
    plt, fig = _figure()
    box = figure_files._save_keeping_box(fig, tmp_path / "h.png", dpi=100)
    assert box != "tight" and box.width > 4.0
    plt.close(fig)


def _pdf_bytes(fig):
    out = io.BytesIO()
    with figure_files._lean_font_subsets():
        fig.savefig(out, format="pdf", metadata={"CreationDate": None})
    return out.getvalue()


def test_fonts_parsed_ahead_give_the_pdf_a_fresh_parse_gives(monkeypatch):
    monkeypatch.setattr(figure_files, "_FONTS_AHEAD", {})
    plt, fig = _figure(legend_outside=True)
    fresh = _pdf_bytes(fig)
    figure_files.warm_matplotlib()
    ahead = dict(figure_files._FONTS_AHEAD)
    # the text font and the mathtext italic, each read from memory (a fork must not
    # share a file offset with the server it was forked from)
    assert {k[0].rsplit("/", 1)[-1] for k in ahead} >= {"DejaVuSans.ttf",
                                                        "DejaVuSans-Oblique.ttf"}
    assert all(isinstance(font.reader.file, io.BytesIO) for font, _ in ahead.values())
    with_ahead = _pdf_bytes(fig)
    assert figure_files._FONTS_AHEAD == {}  # each taken by the subset of its font
    again = _pdf_bytes(fig)  # and the next PDF parses the fonts itself
    plt.close(fig)
    assert with_ahead == fresh
    assert again == fresh


def test_the_server_runs_the_warm_up_a_step_at_a_time_to_the_same_end(monkeypatch):
    """The job server's figure stage: the warm-up comes as separate steps (a job that
    arrives waits for one, not for the whole warm-up), which leave what
    warm_matplotlib leaves: the same fonts parsed ahead, no figure open."""
    import matplotlib.pyplot as plt

    from stickslip.workflow import support

    monkeypatch.setattr(figure_files, "_FONTS_AHEAD", {})
    figure_files.warm_matplotlib()
    whole = {k: opts for k, (_, opts) in figure_files._FONTS_AHEAD.items()}
    monkeypatch.setattr(figure_files, "_FONTS_AHEAD", {})
    before = set(plt.get_fignums())
    steps = support._preload_steps(("stickslip.paper.plotting",))
    assert len(steps) == 2  # the import, then the warm-up, which adds its own steps
    ran = 0
    while steps:
        steps.pop(0)()
        ran += 1
    assert ran == 2 + len(figure_files.warm_matplotlib_steps()) == 5
    assert {k: opts for k, (_, opts) in figure_files._FONTS_AHEAD.items()} == whole
    assert whole and set(plt.get_fignums()) == before


def test_a_font_parsed_with_other_options_is_not_used(monkeypatch):
    monkeypatch.setattr(figure_files, "_FONTS_AHEAD", {})
    figure_files.warm_matplotlib()
    entries = dict(figure_files._FONTS_AHEAD)
    kept, other = [], []
    for key, (font, opts) in entries.items():
        if key[0].endswith("/DejaVuSans.ttf"):  # parsed as if with other options
            figure_files._FONTS_AHEAD[key] = (font, (opts[0], not opts[1], opts[2]))
            other.append(font)
        else:
            kept.append(font)
    full = {id(f): len(f.getGlyphOrder()) for f in kept + other}
    plt, fig = _figure()
    _pdf_bytes(fig)
    plt.close(fig)
    # the mismatched font was left whole (the PDF parsed its own); the other was subset
    assert other and all(len(f.getGlyphOrder()) == full[id(f)] for f in other)
    assert kept and all(len(f.getGlyphOrder()) < full[id(f)] for f in kept)



def test_a_pdf_embeds_each_font_once_and_parses_none_that_was_parsed_ahead(monkeypatch):
    import matplotlib

    monkeypatch.setattr(figure_files, "_FONTS_AHEAD", {})
    figure_files.warm_matplotlib()
    plt, fig = _figure(legend_outside=True)  # a minus sign and Greek: past code 255
    loaded = []
    before = matplotlib.rcParams["ps.fonttype"]
    out = io.BytesIO()
    with figure_files._lean_font_subsets(record=loaded):
        fig.savefig(out, format="pdf")
    plt.close(fig)
    # matplotlib sizes the subsets by ps.fonttype; at Type 3's 256 codes a subset, each
    # font was embedded (and parsed) twice
    assert out.getvalue().count(b"/FontFile2") == 2  # DejaVu Sans and its oblique
    assert loaded == []  # both fonts came parsed ahead
    assert matplotlib.rcParams["ps.fonttype"] == before
