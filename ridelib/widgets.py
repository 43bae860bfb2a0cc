"""Slider front-ends for the notebooks (ipywidgets).

Every interactive figure is ``interactive_figure(draw, **sliders)``: ``draw(ax, **values)``
redraws one figure from ridelib results; the same ``draw`` makes the static figure and the
precomputed frames of the offline HTML report, so the three never disagree.
"""

from __future__ import annotations

import time


def interactive_figure(draw, *, figsize=(7.0, 4.0), ncols: int = 1, **sliders):
    """Show a figure with one ipywidgets slider per keyword argument.

    Parameters
    ----------
    draw : callable
        ``draw(axes, **values) -> str | None``: clears and redraws the axes; may return a
        one-line status (e.g. the ISO verdict) shown under the figure.
    **sliders : ipywidgets.ValueWidget
        Widgets whose ``value`` feeds ``draw``.

    Returns
    -------
    ipywidgets.VBox
        The sliders, the figure output and the status line.
    """
    import ipywidgets as W
    import matplotlib.pyplot as plt

    from .plotting import use_style

    use_style()
    out = W.Output()
    status = W.HTML()
    fig, axes = plt.subplots(1, ncols, figsize=figsize, layout="constrained")
    plt.close(fig)  # shown through `out` on every redraw, not by the inline backend

    def redraw(_change=None):
        t0 = time.perf_counter()
        values = {k: w.value for k, w in sliders.items()}
        for ax in fig.axes:
            ax.clear()
        msg = draw(axes, **values)
        with out:
            out.clear_output(wait=True)
            from IPython.display import display

            display(fig)
        status.value = (msg or "") + f" <small>({1e3 * (time.perf_counter() - t0):.0f} ms)</small>"

    for w in sliders.values():
        w.observe(redraw, names="value")
    redraw()
    return W.VBox([*sliders.values(), out, status])
