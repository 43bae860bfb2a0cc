"""Slider figures: one registry feeds the live notebook sliders and the offline report.

A plotting module registers each interactive figure with :func:`slider_figure`::

    @slider_figure("fig4b", notebook="04_driveline_forced",
                   sliders={"rpm": Slider(800, 6000, 50, 3000, "engine speed (rpm)")},
                   report_grid={"rpm": range(1000, 3001, 250)})
    def draw_fig4b(axes, rpm):
        ...draw on axes (a list of Axes)...
        return "one-line status, e.g. the ISO verdict"   # or None

In a notebook, ``rl.widgets.show("fig4b")`` gives live ipywidgets sliders that call the same
function; ``ridelib.report`` renders it over ``report_grid`` into precomputed frames for the
offline HTML, so the notebook, its slider and the report never disagree.
"""

from __future__ import annotations

import dataclasses
import importlib
import itertools
import time
from collections.abc import Callable, Sequence

#: Modules holding registered slider figures (imported on first look-up).
FIGURE_MODULES = (
    "ridelib.plotting.engine",
    "ridelib.plotting.driveline",
    "ridelib.plotting.vehicle",
    "ridelib.plotting.ride",
    "ridelib.plotting.beyond",
)


@dataclasses.dataclass(frozen=True)
class Slider:
    """A numeric slider: ``min``..``max`` by ``step``, starting at ``value``."""

    min: float
    max: float
    step: float
    value: float
    label: str


@dataclasses.dataclass(frozen=True)
class Choice:
    """A slider over named options (e.g. road classes), starting at ``value``."""

    options: Sequence
    value: object
    label: str


@dataclasses.dataclass(frozen=True)
class SliderFigure:
    """A registered interactive figure (see the module docstring)."""

    name: str
    notebook: str
    draw: Callable
    sliders: dict
    report_grid: dict
    ncols: int = 1
    figsize: tuple = (7.0, 4.0)

    def defaults(self) -> dict:
        """The start value of every slider."""
        return {k: s.value for k, s in self.sliders.items()}

    def frames(self):
        """Every combination of the report grid, as dicts of slider values."""
        keys = list(self.report_grid)
        for combo in itertools.product(*(list(self.report_grid[k]) for k in keys)):
            yield dict(zip(keys, combo, strict=True))


_REGISTRY: dict[str, SliderFigure] = {}


def slider_figure(name, *, notebook, sliders, report_grid, ncols=1, figsize=(7.0, 4.0)):
    """Decorator registering ``draw(axes, **values) -> str | None`` as figure ``name``."""

    def register(draw):
        missing = set(sliders) ^ set(report_grid)
        if missing:
            raise ValueError(f"slider figure {name!r}: sliders and report_grid differ in {missing}")
        _REGISTRY[name] = SliderFigure(
            name, notebook, draw, dict(sliders), dict(report_grid), ncols, tuple(figsize)
        )
        return draw

    return register


def _load() -> None:
    for mod in FIGURE_MODULES:  # each registers itself on import
        importlib.import_module(mod)


def registry() -> dict[str, SliderFigure]:
    """All registered slider figures by name."""
    _load()
    return dict(_REGISTRY)


def get(name: str) -> SliderFigure:
    """The registered slider figure ``name`` (``ValueError`` listing the known ones)."""
    figs = registry()
    if name not in figs:
        raise ValueError(f"unknown slider figure {name!r}; known: {sorted(figs)}")
    return figs[name]


#: Axes positions (figure fractions, one per ``fig.axes``) of each figure as constrained
#: layout placed them on its first draw in this session. Later draws reuse them: the
#: constrained-layout solve (tick and text extents of every axis) is most of a redraw, and a
#: slider move changes numbers, not the figure's structure. Also keeps frames from jittering.
_LAYOUTS: dict[str, list] = {}


def _fix_layout(name: str, fig) -> None:
    """Place ``fig``'s axes at the layout cached for ``name``, computing it if needed.

    The first time (or when the draw made a different number of axes, e.g. a colorbar only
    at some values) constrained layout is run once and its positions cached; either way the
    figure leaves with no layout engine, so its own draws do not solve the layout again.
    """
    cached = _LAYOUTS.get(name)
    if cached is None or len(cached) != len(fig.axes):
        engine = fig.get_layout_engine()
        if engine is not None:
            engine.execute(fig)
        cached = [ax.get_position(original=True) for ax in fig.axes]
        _LAYOUTS[name] = cached
    else:
        for ax, pos in zip(fig.axes, cached, strict=True):
            ax.set_position(pos, which="both")
    fig.set_layout_engine("none")


def render(name: str, **values):
    """Draw figure ``name`` on a new figure; return (fig, status).

    Sliders not given in ``values`` take their start values. The axes positions come from
    constrained layout at this figure's first render and are then fixed (see ``_LAYOUTS``).
    """
    from .plotting import new_axes

    spec = get(name)
    unknown = set(values) - set(spec.sliders)
    if unknown:
        raise ValueError(f"figure {name!r} has no slider {sorted(unknown)}; "
                         f"sliders: {list(spec.sliders)}")
    values = {**spec.defaults(), **values}
    fig, axes = new_axes(1, spec.ncols, figsize=spec.figsize)
    axes = list(axes) if spec.ncols > 1 else [axes]
    status = spec.draw(axes, **values)
    _fix_layout(name, fig)
    _share_mathtext_cache(fig)
    return fig, status


_MATHTEXT_PARSERS: dict = {}


def _share_mathtext_cache(fig) -> None:
    """Give the Agg renderer of ``fig`` one session-wide mathtext parser.

    Every new Agg renderer makes its own ``MathTextParser``, whose parse cache is keyed on
    the parser, so each new figure re-parses every mathtext string (the log axes' tick
    labels ``10^k``, unit labels): ~20 % of a redraw of the log-scale figures. The parse
    depends only on the string, font and dpi (all in the cache key), so sharing is safe.
    Only the renderer at the figure's own dpi is affected (``savefig`` at another dpi makes
    a fresh one).
    """
    get = getattr(fig.canvas, "get_renderer", None)
    if get is None:
        return
    renderer = get()
    parser = getattr(renderer, "mathtext_parser", None)
    if parser is None:
        return
    key = (type(renderer), getattr(parser, "_output_type", None))
    renderer.mathtext_parser = _MATHTEXT_PARSERS.setdefault(key, parser)


def _make_widget(key, s):
    import ipywidgets as W

    style = {"description_width": "initial"}
    layout = W.Layout(width="60%")
    if isinstance(s, Choice):
        return W.SelectionSlider(options=list(s.options), value=s.value, description=s.label,
                                 continuous_update=True, style=style, layout=layout)
    is_int = all(float(v).is_integer() for v in (s.min, s.max, s.step, s.value))
    cls = W.IntSlider if is_int else W.FloatSlider
    conv = int if is_int else float
    return cls(min=conv(s.min), max=conv(s.max), step=conv(s.step), value=conv(s.value),
               description=s.label, continuous_update=True, style=style, layout=layout)


def show(name: str, **initial):
    """Live sliders for figure ``name`` (ipywidgets); keyword arguments set start values.

    Returns
    -------
    ipywidgets.VBox
        The sliders, the figure and a status line (the draw function's message and the time
        the redraw took).
    """
    import ipywidgets as W
    import matplotlib.pyplot as plt
    from IPython.display import display

    from .plotting import new_axes

    spec = get(name)
    widgets = {k: _make_widget(k, s) for k, s in spec.sliders.items()}
    for k, v in initial.items():
        if k not in widgets:
            raise ValueError(f"figure {name!r} has no slider {k!r}; sliders: {list(widgets)}")
        widgets[k].value = v
    out = W.Output()
    status = W.HTML()
    fig, axes = new_axes(1, spec.ncols, figsize=spec.figsize)
    plt.close(fig)  # displayed through `out` on every redraw, not by the inline backend
    state = {"axes": list(axes) if spec.ncols > 1 else [axes], "drawn": False}

    def redraw(_change=None):
        t0 = time.perf_counter()
        if state["drawn"]:
            # A clean figure each time (``ax.clear()`` would keep the colorbar axes a draw
            # adds, one more per move); the layout is the one fixed at the first draw.
            fig.clear()
            new = fig.subplots(1, spec.ncols)
            state["axes"] = list(new) if spec.ncols > 1 else [new]
        state["drawn"] = True
        msg = spec.draw(state["axes"], **{k: w.value for k, w in widgets.items()})
        _fix_layout(name, fig)
        with out:
            out.clear_output(wait=True)
            display(fig)
        ms = 1e3 * (time.perf_counter() - t0)
        status.value = f"{msg or ''} <small style='color:#888'>(redraw {ms:.0f} ms)</small>"

    for w in widgets.values():
        w.observe(redraw, names="value")
    redraw()
    box = W.VBox([*widgets.values(), out, status])
    box.figure = fig  # for tests and for saving the current view
    return box
