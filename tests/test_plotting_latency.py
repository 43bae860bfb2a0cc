"""The fast paths of the slider redraws: same results as the slow ones."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from ridelib import beyond, widgets  # noqa: E402
from ridelib.plotting import beyond as pb  # noqa: E402


@pytest.mark.parametrize("seed", range(6))
def test_pareto_mask_2d_equals_the_all_pairs_test(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    pts = rng.integers(0, 12, size=(n, 2)).astype(float)  # many ties and duplicates
    if seed % 2:
        pts = rng.standard_normal((n, 2))
    np.testing.assert_array_equal(pb.pareto_mask_2d(pts), beyond.pareto_mask(pts))


def test_pareto_mask_2d_edge_cases():
    assert pb.pareto_mask_2d(np.zeros((0, 2))).shape == (0,)
    np.testing.assert_array_equal(pb.pareto_mask_2d([[1, 1], [1, 1], [2, 0], [2, 2]]),
                                  [True, True, True, False])
    with pytest.raises(ValueError, match="points"):
        pb.pareto_mask_2d(np.zeros((3, 3)))


def test_fixed_layout_reuses_the_first_positions():
    widgets._LAYOUTS.pop("fig3a", None)
    fig, _ = widgets.render("fig3a", rpm=2000)
    first = [ax.get_position().bounds for ax in fig.axes]
    plt.close(fig)
    fig, _ = widgets.render("fig3a", rpm=950)
    assert [ax.get_position().bounds for ax in fig.axes] == first
    fig.canvas.draw()  # no layout engine runs on the draw: positions stay
    assert [ax.get_position().bounds for ax in fig.axes] == first
    plt.close(fig)


def test_sweep_gain_cache_gives_the_uncached_numbers(monkeypatch):
    ks, cs = np.geomspace(1e4, 1e5, 5), np.geomspace(3e2, 5e3, 4)
    for c_sky in (0.0, 1500.0):
        cached = beyond.sweep(ks, cs, 100, "good", c_sky_ns_per_m=c_sky, chunk=2)
        with monkeypatch.context() as m:
            m.setattr(beyond, "_GAIN_CACHE_MAX_DESIGNS", 0)
            direct = beyond.sweep(ks, cs, 100, "good", c_sky_ns_per_m=c_sky, chunk=2)
        for key in ("a_w_m_s2", "fdp_ratio", "tyre_load_ratio", "travel_rms_m"):
            np.testing.assert_array_equal(getattr(cached, key), getattr(direct, key))
    # another speed and road re-weight the same cached gains
    assert beyond.sweep(ks, cs, 60, "poor", chunk=2).a_w_m_s2.shape == (5, 4)
    assert beyond._sweep_gains.cache_info().hits >= 1


def test_renders_share_one_mathtext_parser_and_draw_the_same(monkeypatch):
    fig1, _ = widgets.render("fig4a_gear", gear_ratio=0.8)
    fig1.canvas.draw()
    fig2, _ = widgets.render("fig4a_gear", gear_ratio=0.8)
    fig2.canvas.draw()
    assert fig1.canvas.get_renderer().mathtext_parser is fig2.canvas.get_renderer().mathtext_parser
    shared = np.asarray(fig2.canvas.buffer_rgba()).copy()
    monkeypatch.setattr(widgets, "_share_mathtext_cache", lambda fig: None)
    fig3, _ = widgets.render("fig4a_gear", gear_ratio=0.8)
    fig3.canvas.draw()
    np.testing.assert_array_equal(np.asarray(fig3.canvas.buffer_rgba()), shared)
    for f in (fig1, fig2, fig3):
        plt.close(f)


def test_show_redraws_on_a_clean_figure_with_the_fixed_layout():
    pytest.importorskip("ipywidgets")
    box = widgets.show("tradeoff")
    fig = box.figure
    n_axes = len(fig.axes)  # carpet, front, colorbar
    first = [ax.get_position().bounds for ax in fig.axes]
    speed = next(w for w in box.children if getattr(w, "description", "") == "speed (km/h)")
    for v in (100, 120, 60):
        speed.value = v
        assert len(fig.axes) == n_axes
        assert [ax.get_position().bounds for ax in fig.axes] == first
    assert "redraw" in box.children[-1].value
    plt.close(fig)
