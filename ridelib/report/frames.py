"""Slider figures for the offline report: precomputed frames and stand-alone figure files.

A notebook's ``rl.widgets.show("name")`` cell leaves a dead ipywidgets output in the executed
notebook. :class:`SliderFramesPreprocessor` (an nbconvert preprocessor) replaces it by the
frames of that figure over its ``report_grid``, drawn by the registered draw function
(:func:`ridelib.figures.render`), with a small inline slider (``templates/frames.html.j2``,
``slider.js``) that swaps them. :func:`write_figure_files` draws ``figures/<name>.png`` and
``.pdf`` at the default slider values.
"""

from __future__ import annotations

import base64
import hashlib
import io
import json
import re
import time
from pathlib import Path

import nbformat
from nbconvert.preprocessors import Preprocessor
from traitlets import Any, Unicode

from . import paths
from .run import NotebookError

#: Resolution of the precomputed slider frames: the inline static figures' 100 dpi, so a frame
#: looks like the figure above it; a 7 x 4 in frame is 700 x 400 px, about 25-50 kB as a
#: 256-colour PNG, so ~40 frames cost 1-2 MB per figure.
FRAME_DPI = 100
#: Resolution of the stand-alone figure files ``figures/<name>.png``.
FIGURE_DPI = 200
_SHOW_CALL = re.compile(r"""widgets\s*\.\s*show\(\s*["']([^"']+)["']""")
_WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"


def registry() -> dict:
    """The registered figures by name (:func:`ridelib.figures.registry`)."""
    from .. import figures

    return figures.registry()


def get(name: str):
    """The registered figure ``name`` (``ValueError`` listing the known ones)."""
    from .. import figures

    return figures.get(name)


def bind(name: str, car, op):
    """Figure ``name`` of ``car`` at ``op`` (:func:`ridelib.figures.bind`)."""
    from .. import figures

    return figures.bind(name, car, op)


def shown_figures(source: str) -> list[str]:
    """Names in ``rl.widgets.show("name")`` calls of a code cell (commented lines ignored)."""
    code = "\n".join(ln.split("#", 1)[0] for ln in source.splitlines())
    return _SHOW_CALL.findall(code)


def page_figures(nb, stem: str, known: dict) -> tuple[list[str], list[str]]:
    """``(shown, appended)`` slider figures of the page of notebook ``nb`` (file stem
    ``stem``): those its cells show, and those registered for it with sliders that no cell
    shows (they go at the end of its page)."""
    shown = [n for c in nb.cells if c.cell_type == "code" for n in shown_figures(c.source)
             if n in known]
    shown = list(dict.fromkeys(shown))
    appended = [n for n, spec in known.items()
                if spec.notebook == stem and spec.sliders and n not in shown]
    return shown, appended


def _draw(name: str, car, op, values: dict):
    from .. import figures

    try:
        fig, status = figures.render(name, car, op, **values)
    except Exception as exc:
        raise NotebookError(f"slider figure {name!r} failed to draw at {values}: "
                            f"{type(exc).__name__}: {exc}") from exc
    return fig, status


def _close(fig) -> None:
    import matplotlib.pyplot as plt

    plt.close(fig)


def _png(fig) -> bytes:
    """PNG bytes (256 colours) of the picture on ``fig``'s Agg canvas. Read from the
    canvas' pixels: ``savefig`` would draw the figure again (twice: a figure whose layout
    :func:`ridelib.figures.rendering.fix_layout` fixed keeps a placeholder layout engine, and
    ``print_figure`` draws once more for any engine)."""
    from ..figures.rendering import quantised_png

    return quantised_png(fig.canvas.buffer_rgba())


def frame_pictures(name: str, car, op, *, dpi: int = FRAME_DPI):
    """Yield ``(values, png, status)`` for every frame of slider figure ``name`` of ``car``
    at ``op`` over its report grid (``spec.frames()`` order).

    The frames are drawn as the notebook's live figure draws them: one figure, moved from
    frame to frame by :class:`ridelib.figures.LiveFigure` (the figure's own compute and draw;
    what did not change between frames -- axes, ticks, labels, most legends -- is not drawn
    again). That is 2-8x faster than a new figure per frame, whose log axes alone make
    hundreds of tick objects; the pictures match a fresh render (tested: under 1 % of the
    pixels differ, where a moved artist covers a grid line that a fresh render draws over it).
    """
    import matplotlib.pyplot as plt

    from .. import figures
    from ..figures import rendering

    spec = bind(name, car, op)
    fig, _axes = rendering.new_figure(spec)
    live = values = None
    try:
        if fig.dpi != dpi:
            fig.set_dpi(dpi)
        for values in spec.frames():
            if live is None:
                live = figures.LiveFigure(spec, fig, values)
                live.render()  # a full draw onto the Agg canvas
                status = live.status
            else:
                status = live.update(**values)
            yield values, _png(fig), status
    except Exception as exc:
        raise NotebookError(f"slider figure {name!r} failed to draw at {values}: "
                            f"{type(exc).__name__}: {exc}") from exc
    finally:
        plt.close(fig)


def write_figure_files(names, folder, car, op) -> list[Path]:
    """``folder/<name>.png`` (200 dpi, a 256-colour palette) and ``.pdf`` of each figure of
    ``car`` at ``op`` (its sliders at their start values)."""
    from ..figures.rendering import requantised_png

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name in names:
        fig, _status = _draw(name, car, op, bind(name, car, op).defaults())
        try:
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=FIGURE_DPI, metadata={"Software": None})
            (folder / f"{name}.png").write_bytes(requantised_png(buf.getvalue()))
            fig.savefig(folder / f"{name}.pdf", metadata={"Creator": None, "Producer": None,
                                                          "CreationDate": None})
        finally:
            _close(fig)
        written += [folder / f"{name}.png", folder / f"{name}.pdf"]
    return written


def _fmt_value(v) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


def _readout(slider, v) -> str:
    """What the slider shows at ``v`` (a choice's read-out, e.g. ``"3rd (1.46 : 1)"``)."""
    readout = getattr(slider, "readout", None)
    return readout(v) if callable(readout) else _fmt_value(v)


def _start_index(grid: list, start) -> int:
    """Index of the grid value equal (or, for numbers, nearest) to the slider's start."""
    if start in grid:
        return grid.index(start)
    try:
        return min(range(len(grid)), key=lambda i: abs(float(grid[i]) - float(start)))
    except (TypeError, ValueError):
        return 0


def frames_html(name: str, car, op, *, dpi: int = FRAME_DPI) -> str:
    """HTML (no external resources) showing slider figure ``name`` of ``car`` at ``op`` over
    its report grid.

    Every frame of ``spec.frames()`` is drawn by the registered draw function and stored as an
    inline PNG (identical frames once); one range input per slider key picks the frame (the
    grid is walked in ``itertools.product`` order, last key fastest) and shows the values and
    the draw function's status line. The page opens at the sliders' start values.
    """
    spec = bind(name, car, op)
    keys = list(spec.report_grid)
    grids = [list(spec.report_grid[k]) for k in keys]
    if any(not g for g in grids):  # no keys at all is fine: one frame, no slider
        raise ValueError(f"slider figure {name!r} has an empty report_grid: {spec.report_grid}")
    t0 = time.perf_counter()
    images: list[str] = []
    seen: dict[bytes, int] = {}
    frame_image, frame_status = [], []
    for _values, png, status in frame_pictures(name, car, op, dpi=dpi):
        digest = hashlib.sha256(png).digest()
        if digest not in seen:
            seen[digest] = len(images)
            images.append("data:image/png;base64," + base64.b64encode(png).decode("ascii"))
        frame_image.append(seen[digest])
        frame_status.append("" if status is None else str(status))
    start = [_start_index(g, spec.sliders[k].value) for k, g in zip(keys, grids, strict=True)]
    flat = 0
    for i, g in zip(start, grids, strict=True):
        flat = flat * len(g) + i
    values = [[_readout(spec.sliders[k], v) for v in g] for k, g in zip(keys, grids, strict=True)]
    payload = {"name": name, "keys": keys, "sizes": [len(g) for g in grids], "values": values,
               "images": images, "frame_image": frame_image, "status": frame_status}
    rows = [{"key": k, "label": spec.sliders[k].label or k, "max": len(g) - 1, "start": s,
             "value": v[s]} for k, g, s, v in zip(keys, grids, start, values, strict=True)]
    print(f"      frames {name}: {len(frame_image)} frames ({len(images)} distinct) in "
          f"{time.perf_counter() - t0:.1f} s, {sum(map(len, images)) / 1e6:.2f} MB", flush=True)
    return paths.render(
        "frames.html.j2", name=name, n_frames=len(frame_image), rows=rows,
        image=images[frame_image[flat]], status=frame_status[flat],
        payload=json.dumps(payload, separators=(",", ":")).replace("</", "<\\/"))


class Frames:
    """Frames HTML per figure of ``car`` at ``op``, drawn on first use (the report draws them
    while kernels run)."""

    def __init__(self, car, op):
        self.car, self.op = car, op
        self._html: dict[str, str] = {}

    def __contains__(self, name: str) -> bool:
        return name in self._html

    def __getitem__(self, name: str) -> str:
        if name not in self._html:
            self._html[name] = frames_html(name, self.car, self.op)
        return self._html[name]


class SliderFramesPreprocessor(Preprocessor):
    """Put precomputed frames where a notebook's slider widgets were.

    In each cell calling ``rl.widgets.show("name")`` the dead widget outputs (and the
    ``VBox(...)`` repr) are replaced by the frames of ``name``; the slider figures registered
    for ``notebook`` that no cell shows go to ``resources["rl_appendix"]`` (the end of the
    page). The notebook's widget state is dropped: it would pull the widget manager from a CDN.
    """

    frames = Any(help="mapping figure name -> frames HTML (a Frames)")
    notebook = Unicode(help="file stem of the notebook (its registered figures are appended)")

    def preprocess(self, nb, resources):
        nb.metadata.pop("widgets", None)
        known = registry()
        _shown, appended = page_figures(nb, self.notebook, known)
        for cell in nb.cells:
            names = [n for n in shown_figures(cell.source) if n in known]
            if cell.cell_type != "code" or not names:
                continue
            kept = [o for o in cell.get("outputs", [])
                    if o.get("output_type") != "execute_result"
                    and _WIDGET_VIEW not in o.get("data", {})]
            kept += [nbformat.v4.new_output("display_data", data={"text/html": self.frames[n]})
                     for n in names]
            cell.outputs = kept
        resources["rl_appendix"] = paths.render(
            "appendix.html.j2", figures=[(n, self.frames[n]) for n in appended])
        return nb, resources
