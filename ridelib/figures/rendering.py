"""Drawing a registered figure onto matplotlib axes.

:func:`render` makes a new figure (the report's frames, the notebooks' static figures);
:func:`draw_on` redraws an existing one; the live sliders update one in place
(:class:`ridelib.figures.live.LiveFigure`). All compute through the figure's ``compute``,
draw through its ``draw``, give a slider figure its fixed axis limits and legend place
(:mod:`ridelib.figures.scales`) and reuse the layout solved once per figure name.
"""

from __future__ import annotations

from ..plotting import new_axes
from . import scales
from .catalog import bind

#: Axes positions (figure fractions, one per ``fig.axes``) of each figure as constrained
#: layout placed them on its first draw in this session. Later draws reuse them: the
#: constrained-layout solve (tick and text extents of every axis) is most of a redraw, and a
#: slider move changes numbers, not the figure's structure. Also keeps frames from jittering.
_LAYOUTS: dict = {}
_MATHTEXT_PARSERS: dict = {}


def fix_layout(key, fig) -> None:
    """Place ``fig``'s axes at the layout cached for ``key`` (a bound figure's key: its name,
    car and point), computing it if needed.

    The first time (or when the draw made a different number of axes, e.g. a colorbar only
    at some values) constrained layout is run once and its positions cached; either way the
    figure leaves with no layout engine, so its own draws do not solve the layout again.
    """
    cached = _LAYOUTS.get(key)
    if cached is None or len(cached) != len(fig.axes):
        engine = fig.get_layout_engine()
        if engine is not None:
            engine.execute(fig)
        cached = [ax.get_position(original=True) for ax in fig.axes]
        _LAYOUTS[key] = cached
    else:
        for ax, pos in zip(fig.axes, cached, strict=True):
            ax.set_position(pos, which="both")
    fig.set_layout_engine("none")


_fix_layout = fix_layout


def _share_mathtext_cache(fig) -> None:
    """Give the Agg renderer of ``fig`` one session-wide mathtext parser.

    Every new Agg renderer makes its own ``MathTextParser``, whose parse cache is keyed on
    the parser, so each new figure re-parses every mathtext string (the log axes' tick
    labels ``10^k``, unit labels): ~20 % of a redraw of the log-scale figures. The parse
    depends only on the string, font and dpi (all in the cache key), so sharing is safe.
    Only the renderer at the figure's own dpi is affected (``savefig`` at another dpi makes
    a fresh one).
    """
    get_renderer = getattr(fig.canvas, "get_renderer", None)
    if get_renderer is None:
        return
    renderer = get_renderer()
    parser = getattr(renderer, "mathtext_parser", None)
    if parser is None:
        return
    key = (type(renderer), getattr(parser, "_output_type", None))
    renderer.mathtext_parser = _MATHTEXT_PARSERS.setdefault(key, parser)


def quantised_png(rgba) -> bytes:
    """PNG bytes of an RGBA picture (an array, or a canvas' ``buffer_rgba()``) quantised to
    256 colours: the pictures shown in notebooks and reports and the figure files.

    Pillow's octree quantiser at zlib level 8: about 15 ms for a 1000 x 500 px frame and a
    quarter of its full-colour size; colours move by a level or two (white comes out 254),
    invisible on a line plot or a colour map. (Median cut keeps a line plot's colours exactly
    but takes 4x the time and 30 % more bytes; zlib level 9 saves 2 % of the bytes for 3x the
    time of level 8, level 7 costs 8 % more bytes.)
    """
    import io

    import numpy as np
    from PIL import Image

    img = Image.fromarray(np.asarray(rgba)).convert("RGB")
    out = io.BytesIO()
    img.quantize(colors=256, method=Image.Quantize.FASTOCTREE).save(out, "PNG", compress_level=8)
    return out.getvalue()


def requantised_png(png: bytes) -> bytes:
    """``png`` (PNG bytes, e.g. a notebook's inline figure) as :func:`quantised_png` makes
    it, or ``png`` itself when that is no smaller (a picture already in a palette, a tiny one)."""
    import io

    from PIL import Image

    with Image.open(io.BytesIO(png)) as img:
        if img.mode == "P":
            return png
        smaller = quantised_png(img.convert("RGBA"))
    return smaller if len(smaller) < len(png) else png


def _axes_list(axes, ncols: int) -> list:
    return list(axes) if ncols > 1 else [axes]


def axes_for(spec, fig) -> list:
    """The main axes of ``fig`` for figure ``spec`` (made, one row of ``ncols``, if the
    figure has none yet)."""
    if not fig.axes:
        return _axes_list(fig.subplots(1, spec.ncols), spec.ncols)
    return list(fig.axes[:spec.ncols])


def new_figure(spec):
    """An empty figure laid out for (bound) figure ``spec``: (fig, list of axes)."""
    fig, axes = new_axes(1, spec.ncols, figsize=spec.figsize)
    return fig, _axes_list(axes, spec.ncols)


def draw_on(fig, spec, values: dict, *, clear: bool):
    """Draw bound figure ``spec`` (:func:`ridelib.figures.bind`) at slider ``values`` on
    ``fig``; return the status line.

    With ``clear`` the figure is cleared first and given new axes (``ax.clear()`` would
    keep a colorbar's axes, one more per slider move); the layout is the cached one.
    """
    values = spec.values(**values)
    if clear:
        fig.clear()
        axes = _axes_list(fig.subplots(1, spec.ncols), spec.ncols)
    else:
        axes = list(fig.axes)
    status = spec.draw(axes, spec.compute(**values), **values)
    scales.apply(spec, fig)
    fix_layout(spec.key, fig)
    return status


def render(name: str, car, op, **values):
    """Draw figure ``name`` of ``car`` at operating point ``op`` on a new figure; return
    ``(fig, status)``.

    Sliders not given in ``values`` take their start values (from the car and the point).
    The axes positions come from constrained layout at this figure's first render and are
    then fixed; a slider figure's axis limits are those of its whole slider range
    (:func:`scales.fixed_limits`).
    """
    spec = bind(name, car, op)
    values = spec.values(**values)
    fig, axes = new_figure(spec)
    status = spec.draw(axes, spec.compute(**values), **values)
    scales.apply(spec, fig)
    fix_layout(spec.key, fig)
    _share_mathtext_cache(fig)
    return fig, status
