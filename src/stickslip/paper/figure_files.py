"""matplotlib's set-up for the figures and the writing of their PNG and PDF files.

Nothing here draws a figure of the paper (that is :mod:`stickslip.paper.plotting`); it
holds what every figure shares: the style, :func:`save`, and the warm-up that the
pipeline's job server runs once before it forks the figure jobs.
"""

from __future__ import annotations

import numpy as np

__all__ = ["STYLE", "LAYOUT_TABLES", "save", "warm_matplotlib", "warm_matplotlib_steps"]

STYLE = {
    "font.size": 9, "axes.labelsize": 10, "axes.titlesize": 10, "legend.fontsize": 8,
    "xtick.direction": "in", "ytick.direction": "in", "figure.dpi": 150,
    "savefig.bbox": "tight", "pdf.fonttype": 42,
}
#: the PNG's resolution
PNG_DPI = 200


def _plt():
    from stickslip.model.extras import require

    (matplotlib,) = require("plot", "matplotlib", what="drawing figures")
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    plt.rcParams.update(STYLE)
    return plt


def save(fig, stem, formats=("png", "pdf")):
    """Write ``stem.png`` and/or ``stem.pdf`` (``formats``), then close the figure.

    The PNG is drawn at 200 dpi.  Both files are cropped to the figure's tight bounding
    box plus :rc:`savefig.pad_inches`, and each is drawn once: the box is measured with
    the renderer that ``tight_layout()`` measured the figure with
    (:func:`_box_from_layout`), not by ``savefig``'s dry run of the whole drawing.
    Where only a dry run can measure it (a layout engine that lays out at drawing, an
    Axes placed by a locator), the PNG has it and the PDF reuses the PNG's box.  The
    renderers measure text to within ~0.02 in, well inside the 0.1 in pad.  The PDF
    embeds each font as one Type 42 (TrueType) subset, without the OpenType layout
    tables (:data:`LAYOUT_TABLES`): a PDF viewer draws each glyph where the PDF puts it
    and never reads them.

    Raises
    ------
    ValueError
        If ``formats`` is empty or names a format other than png and pdf.
    """
    from pathlib import Path

    unknown = sorted(set(formats) - {"png", "pdf"})
    if unknown or not formats:
        raise ValueError(f"formats must be a non-empty subset of png, pdf; got {formats!r}")
    plt = _plt()
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    box = _box_from_layout(fig)
    if "png" in formats:
        png = stem.with_suffix(".png")
        if box is None:
            box = _save_keeping_box(fig, png, dpi=PNG_DPI)
        else:
            with _no_dry_run(fig, box):
                fig.savefig(png, dpi=PNG_DPI, bbox_inches=box)
    if "pdf" in formats:
        box = "tight" if box is None else box  # a PDF alone measures its own
        with _lean_font_subsets(), _no_dry_run(fig, box):
            fig.savefig(stem.with_suffix(".pdf"), bbox_inches=box)
    plt.close(fig)


def _box_from_layout(fig):
    """The box (inches, padded) that ``savefig`` crops ``fig`` to, measured with the
    renderer of the figure's canvas; None where a dry run of the drawing must measure it.

    ``tight_layout()`` measures every text of the figure with that renderer (at the
    figure's dpi), which keeps what it measured: measuring the box with it again costs
    little, where ``savefig`` lays the whole figure out once more at the file's dpi
    (a dry run) before it measures.  The two measure text to within ~0.01 in.  None
    where :rc:`savefig.bbox` is not tight, the figure has a layout engine that lays it
    out at drawing (constrained layout), an Axes is placed by a locator that measures
    at drawing, or the canvas has no renderer of its own.
    """
    import matplotlib
    from matplotlib.layout_engine import PlaceHolderLayoutEngine

    engine = fig.get_layout_engine()
    renderer = getattr(fig.canvas, "get_renderer", None)
    if (matplotlib.rcParams["savefig.bbox"] != "tight" or renderer is None
            or not (engine is None or isinstance(engine, PlaceHolderLayoutEngine))
            or any(_placed_at_drawing(ax) for ax in fig.axes)):
        return None
    return fig.get_tightbbox(renderer()).padded(matplotlib.rcParams["savefig.pad_inches"])


class _no_dry_run:
    """While active, ``savefig`` with a given box draws the figure once, not twice.

    matplotlib's ``savefig`` draws a figure without rendering first (a dry run) where
    the box is ``"tight"`` or the figure has a layout engine, and ``tight_layout()``
    leaves a placeholder engine that lays nothing out.  With a box given and only that
    placeholder, the figure is already laid out: the placeholder is set aside for the
    one save.  A figure with a real engine (constrained layout) keeps its dry run.
    """

    def __init__(self, fig, box):
        self.fig, self.box = fig, box

    def __enter__(self):
        import matplotlib
        from matplotlib.layout_engine import PlaceHolderLayoutEngine

        self.engine = self.fig.get_layout_engine()
        rc = matplotlib.rcParams  # where these are on, None would pick an engine
        self.swap = (not isinstance(self.box, str)
                     and isinstance(self.engine, PlaceHolderLayoutEngine)
                     and not rc["figure.autolayout"] and not rc["figure.constrained_layout.use"])
        if self.swap:
            self.fig.set_layout_engine(None)
        return self

    def __exit__(self, *exc):
        if self.swap:
            self.fig.set_layout_engine(self.engine)
        return False


def _save_keeping_box(fig, path, **kwargs):
    """``fig.savefig(path, **kwargs)``; returns the box (inches, padded) it was cropped
    to, for the next format, or ``"tight"`` where that box cannot be reused.

    matplotlib computes the box in ``savefig`` and does not return it: the figure's
    ``get_tightbbox`` is wrapped for the one call.  An Axes placed by a locator (an
    inset) is laid out by the dry run that a reused box skips, so there the next format
    computes its own.
    """
    import matplotlib

    boxes = []
    measure = fig.get_tightbbox

    def keep(*args, **kw):
        boxes.append(measure(*args, **kw))
        return boxes[-1]

    fig.get_tightbbox = keep  # an instance attribute, shadowing the method for one call
    try:
        fig.savefig(path, **kwargs)
    finally:
        del fig.get_tightbbox
    if (len(boxes) != 1 or matplotlib.rcParams["savefig.bbox"] != "tight"
            or any(_placed_at_drawing(ax) for ax in fig.axes)):
        return "tight"
    return boxes[0].padded(matplotlib.rcParams["savefig.pad_inches"])


def _placed_at_drawing(ax):
    """Whether a locator places ``ax`` from what a drawing measures (a renderer).

    A colorbar's own locator only shortens the bar for its extensions, from the
    position it was given; any other locator (axes_grid1's dividers) may measure.
    """
    locator = ax.get_axes_locator()
    if locator is None:
        return False
    return not (type(locator).__name__ == "_ColorbarAxesLocator"
                and getattr(locator, "_orig_locator", True) is None)


#: tables of an embedded font subset that only text layout reads (matplotlib lays the
#: text out itself, from the full font; the PDF holds the positioned glyphs)
LAYOUT_TABLES = ("GSUB", "GPOS", "GDEF", "BASE", "JSTF", "MATH", "kern")

#: fonts parsed ahead (:func:`_parse_fonts_ahead`): (path, face) -> (the font, the load
#: options it was parsed with); each is taken by the subset of its font (one a PDF)
_FONTS_AHEAD = {}


def _load_options(options):
    return (options.font_number, options.recalc_bounds, options.recalc_timestamp)


class _lean_font_subsets:
    """While active, matplotlib's PDF embeds each font as one subset, without
    :data:`LAYOUT_TABLES`, and the subset of a font parsed ahead
    (:func:`_parse_fonts_ahead`) starts from it.

    matplotlib (3.11) sizes a PDF's font subsets by :rc:`ps.fonttype`, not
    :rc:`pdf.fonttype`: with PostScript's default Type 3 (256 glyphs a subset), a
    Type 42 font whose text reaches past its first 256 character codes (a minus sign,
    a Greek letter) was embedded as two subsets, each parsing and subsetting the whole
    font again.  :rc:`ps.fonttype` is set to :rc:`pdf.fonttype` while active.

    matplotlib subsets the fonts through ``fontTools.subset`` as imported by
    ``matplotlib.backends._backend_pdf_ps``; that name is swapped for a view of the
    module whose ``Options`` drops those tables too and whose ``load_font`` hands out
    the fonts parsed ahead.  Where matplotlib does not subset that way (another
    version), the module is left alone.
    """

    def __init__(self, record=None):
        # record: a list that gets (path, face, font, options) of every font loaded
        self.record = record

    def __enter__(self):
        import importlib
        import types

        import matplotlib

        rc = matplotlib.rcParams
        self.ps_fonttype = rc["ps.fonttype"]
        rc["ps.fonttype"] = rc["pdf.fonttype"]
        try:
            self.mod = importlib.import_module("matplotlib.backends._backend_pdf_ps")
        except ImportError:
            self.mod = None
        real = getattr(self.mod, "subset", None)
        self.real = real
        if real is None or not hasattr(real, "Options") or not hasattr(real, "load_font"):
            self.real = None
            return self

        class Options(real.Options):
            def __init__(self, **kwargs):
                super().__init__(**kwargs)
                self.drop_tables = [*self.drop_tables, *LAYOUT_TABLES]

        record = self.record

        def load_font(font_file, options, **kwargs):
            key = (str(font_file), options.font_number)
            ahead = _FONTS_AHEAD.pop(key, None)
            if ahead is not None and not kwargs and ahead[1] == _load_options(options):
                return ahead[0]
            font = real.load_font(font_file, options, **kwargs)
            if record is not None:
                record.append((key, font, options))
            return font

        view = types.ModuleType(real.__name__)
        view.__dict__.update(real.__dict__)
        view.Options = Options
        view.load_font = load_font
        self.mod.subset = view
        return self

    def __exit__(self, *exc):
        import matplotlib

        matplotlib.rcParams["ps.fonttype"] = self.ps_fonttype
        if self.real is not None:
            self.mod.subset = self.real
        return False


def _parse_fonts_ahead(loaded):
    """Parse once more each font of ``loaded`` (``(key, font, options)`` of fonts that a
    PDF's subsetting read), with the tables that subsetting read already decompiled.

    Each is read from memory, never from a file a forked process would share the offset
    of.  A figure job forked afterwards subsets these without parsing them: the glyph,
    metrics and name tables of DejaVu Sans are most of a small PDF's time (~0.1 s each).
    """
    import io

    from fontTools import subset

    for key, used, options in loaded:
        with open(key[0], "rb") as fh:
            data = fh.read()
        font = subset.load_font(io.BytesIO(data), options)
        for tag in list(used.tables):
            if tag in font:
                font[tag]  # noqa: B018 -- decompiles the table now
        _FONTS_AHEAD[key] = (font, _load_options(options))


def warm_matplotlib():
    """Draw and save (to memory) one small figure with what the figures use, then parse
    ahead the fonts its PDF embedded.

    The pipeline's job server calls it once before it forks the jobs: the fonts'
    FreeType objects, the mathtext parser (pyparsing builds its grammar on first use)
    and the PDF writer's font subsetting are then set up in every job's fork, and the
    first PDF of each job subsets fonts already parsed.  Nothing is written to disk; no
    figure stays open.  The same as running :func:`warm_matplotlib_steps` in order.
    """
    for step in warm_matplotlib_steps():
        step()


def warm_matplotlib_steps():
    """:func:`warm_matplotlib` as three steps of ~0.3-0.5 s: draw the figure and its PNG,
    write its PDF, parse its fonts ahead.

    The job server runs one step at a time while no job waits, so a job that arrives
    waits for one step at most, not for the whole warm-up (~1.2 s).
    """
    import io

    state = {}

    def draw():
        plt = _plt()
        fig, (ax_m, ax_l) = plt.subplots(1, 2, figsize=(4.0, 2.0))
        mesh = ax_m.pcolormesh(np.arange(4.0), np.arange(3.0), np.ones((2, 3)),
                               rasterized=True)
        fig.colorbar(mesh, ax=ax_m, label="duration")
        ax_l.semilogx([0.1, 1.0, 10.0], [0.0, 1.0, 0.5], "o-", color="#1f5fbf",
                      label=r"$\eta = 1/3$")
        ax_l.set_xlabel(r"$\Omega$")
        ax_l.set_title(r"$a = 10$, $\Omega\tau_0 = 0$")
        ax_l.legend()
        state["fig"] = fig
        fig.savefig(io.BytesIO(), format="png", dpi=PNG_DPI)

    def pdf():
        fig, loaded = state.pop("fig"), []
        try:
            with _lean_font_subsets(record=loaded):
                fig.savefig(io.BytesIO(), format="pdf")
        finally:
            _plt().close(fig)
        state["loaded"] = loaded

    def fonts():
        _parse_fonts_ahead(state.pop("loaded"))

    return [draw, pdf, fonts]
