"""The figure registry: every figure renders from its compute and draw, sliders redraw on a
fixed layout, and the fast paths of the slider redraws give the slow ones' results."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from ridelib import figures, paper, suspension  # noqa: E402
from ridelib.figures import rendering as render_mod  # noqa: E402


def test_every_registered_figure_renders_with_a_status():
    for name, spec in figures.registry().items():
        fig, status = figures.render(name)
        assert fig.axes, name
        assert status is None or isinstance(status, str)
        assert spec.notebook and (spec.paper_figure is None or spec.paper_figure in paper.FIGURES)
        plt.close(fig)


def test_every_paper_figure_is_registered():
    shown = {spec.paper_figure for spec in figures.registry().values()}
    assert set(paper.FIGURES) <= shown


def test_registry_rejects_bad_figures_and_slider_names():
    spec = figures.get("fig4b")
    with pytest.raises(ValueError, match="has no slider"):
        figures.render("fig4b", speed_kmh=80)
    with pytest.raises(ValueError, match="unknown figure"):
        figures.get("fig99")
    with pytest.raises(ValueError, match="differ"):
        figures.Figure("x", None, "nb", spec.compute, spec.draw, {"rpm": spec.sliders["rpm"]}, {})
    with pytest.raises(ValueError, match="not one of the paper"):
        figures.Figure("x", "9", "nb", spec.compute, spec.draw)
    with pytest.raises(ValueError, match="already registered"):
        figures.register(figures.Figure("fig4b", None, "nb", spec.compute, spec.draw))
    with pytest.raises(ValueError, match="workbook's own"):
        figures.unregister("fig4b")


def test_draw_uses_the_computed_result_only():
    """The draw step gets what compute returned: a figure can be drawn from a stored result."""
    spec = figures.get("fig7b")
    values = spec.defaults()
    result = spec.compute(**values)
    fig, axes = figures.new_figure("fig7b")
    assert spec.draw(axes, result, **values).startswith(result["assessment"].verdict)
    plt.close(fig)


@pytest.mark.parametrize("seed", range(6))
def test_pareto_mask_2d_equals_the_all_pairs_test(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 400))
    pts = rng.integers(0, 12, size=(n, 2)).astype(float)  # many ties and duplicates
    if seed % 2:
        pts = rng.standard_normal((n, 2))
    np.testing.assert_array_equal(suspension.pareto_mask_2d(pts), suspension.pareto_mask(pts))


def test_pareto_mask_2d_edge_cases():
    assert suspension.pareto_mask_2d(np.zeros((0, 2))).shape == (0,)
    np.testing.assert_array_equal(suspension.pareto_mask_2d([[1, 1], [1, 1], [2, 0], [2, 2]]),
                                  [True, True, True, False])
    with pytest.raises(ValueError, match="points"):
        suspension.pareto_mask_2d(np.zeros((3, 3)))


def test_fixed_layout_reuses_the_first_positions():
    render_mod._LAYOUTS.pop("fig3a", None)
    fig, _ = figures.render("fig3a", rpm=2000)
    first = [ax.get_position().bounds for ax in fig.axes]
    plt.close(fig)
    fig, _ = figures.render("fig3a", rpm=950)
    assert [ax.get_position().bounds for ax in fig.axes] == first
    fig.canvas.draw()  # no layout engine runs on the draw: positions stay
    assert [ax.get_position().bounds for ax in fig.axes] == first
    plt.close(fig)


def test_sweep_gain_cache_gives_the_uncached_numbers(monkeypatch):
    ks, cs = np.geomspace(1e4, 1e5, 5), np.geomspace(3e2, 5e3, 4)
    for c_sky in (0.0, 1500.0):
        cached = suspension.sweep(ks, cs, 100, "good", c_sky_ns_per_m=c_sky, chunk=2)
        with monkeypatch.context() as m:
            m.setattr(suspension, "_GAIN_CACHE_MAX_DESIGNS", 0)
            direct = suspension.sweep(ks, cs, 100, "good", c_sky_ns_per_m=c_sky, chunk=2)
        for key in ("a_w_m_s2", "fdp_ratio", "tyre_load_ratio", "travel_rms_m"):
            np.testing.assert_array_equal(getattr(cached, key), getattr(direct, key))
    # another speed and road re-weight the same cached gains
    assert suspension.sweep(ks, cs, 60, "poor", chunk=2).a_w_m_s2.shape == (5, 4)
    assert suspension._sweep_gains.cache_info().hits >= 1


def test_renders_share_one_mathtext_parser_and_draw_the_same(monkeypatch):
    fig1, _ = figures.render("fig4a_gear", gear="5th")
    fig1.canvas.draw()
    fig2, _ = figures.render("fig4a_gear", gear="5th")
    fig2.canvas.draw()
    assert fig1.canvas.get_renderer().mathtext_parser is fig2.canvas.get_renderer().mathtext_parser
    shared = np.asarray(fig2.canvas.buffer_rgba()).copy()
    monkeypatch.setattr(render_mod, "_share_mathtext_cache", lambda fig: None)
    fig3, _ = figures.render("fig4a_gear", gear="5th")
    fig3.canvas.draw()
    np.testing.assert_array_equal(np.asarray(fig3.canvas.buffer_rgba()), shared)
    for f in (fig1, fig2, fig3):
        plt.close(f)


def _agg_figure(spec):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=spec.figsize, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _ends_and_middle(spec):
    """Each slider alone at its two ends and its middle (the others at their start)."""
    out = []
    for key, s in spec.sliders.items():
        if isinstance(s, figures.Choice):
            opts = list(s.options)
            picks = [opts[0], opts[len(opts) // 2], opts[-1]]
        else:
            n = round((s.max - s.min) / s.step)
            picks = [s.min, s.min + round(n / 2) * s.step, s.max]
            if all(float(v).is_integer() for v in (s.min, s.max, s.step)):
                picks = [int(v) for v in picks]
        out += [{key: v} for v in picks]
    return out


SLIDER_FIGURES = [n for n, s in figures.registry().items() if s.sliders]


@pytest.mark.parametrize("name", SLIDER_FIGURES)
def test_slider_figure_axes_are_the_same_over_the_slider_range(name):
    """The ends and the middle of every slider give the same axis limits (and scales), so
    frames can be compared by eye; legends sit outside the axes, off the data."""
    spec = figures.get(name)
    seen = []
    for values in _ends_and_middle(spec):
        fig, _ = figures.render(name, **values)
        axes = fig.axes[:spec.ncols]
        seen.append([(ax.get_xscale(), ax.get_yscale(), *ax.get_xlim(), *ax.get_ylim())
                     for ax in axes])
        if spec.legend == "right":
            fig.canvas.draw()
            for ax in axes:
                leg = ax.get_legend()
                if leg is not None:
                    box = leg.get_window_extent()
                    assert box.x0 >= ax.get_window_extent().x1 - 1, (name, values)
        plt.close(fig)
    first = seen[0]
    for other in seen[1:]:
        for a, b in zip(first, other, strict=True):
            assert a[:2] == b[:2]
            np.testing.assert_allclose(a[2:], b[2:], rtol=1e-12, err_msg=name)


def test_fixed_limits_cover_every_sample_and_follow_a_new_registration():
    lim = figures.fixed_limits("fig3b")
    assert len(lim) == 1 and lim[0][0] == "linear"
    assert figures.fixed_limits("fig1") == []
    spec = figures.get("fig3b")
    figures.register(figures.Figure(
        "_limits_probe", None, "nb", spec.compute, spec.draw, spec.sliders, spec.report_grid))
    try:
        assert figures.fixed_limits("_limits_probe") == lim
    finally:
        figures.unregister("_limits_probe")


# Each sequence goes back to a position drawn before (shown from its kept frame) and then on
# to a new one (drawn against the artists of the last drawn position).
@pytest.mark.parametrize("name, moves", [
    ("fig3b", [{"rpm": 2050}, {"rpm": 2100}, {"rpm": 2050}, {"rpm": 5950}, {"rpm": 800},
               {"rpm": 2100}, {"rpm": 2150}]),
    ("fig7b", [{"speed_kmh": 90}, {"road": "poor"}, {"road": "average"}, {"exposure": "1 h"},
               {"speed_kmh": 160}]),
    ("tradeoff", [{"speed_kmh": 100}, {"road": "very poor"}, {"road": "average"},
                  {"road": "good"}]),
    ("fig4a_gear", [{"gear": "4th"}, {"gear": "1st"}, {"gear": "4th"}, {"gear": "5th"}]),
])
def test_live_figure_updates_in_place_and_matches_a_fresh_render(name, moves):
    spec = figures.get(name)
    fig = _agg_figure(spec)
    live = figures.LiveFigure(name, fig)
    live.render()

    def same_as_fresh(status, values):
        ref, ref_status = figures.render(name, **live.values)
        ref.canvas.draw()
        assert status == ref_status
        a = np.asarray(fig.canvas.buffer_rgba()).astype(int)
        b = np.asarray(ref.canvas.buffer_rgba()).astype(int)
        assert a.shape == b.shape
        assert (np.abs(a - b).max(axis=-1) > 60).mean() < 0.01, (name, values)
        plt.close(ref)

    for values in moves:
        same_as_fresh(live.update(**values), values)
    assert live.frames_reused >= 1
    assert live.full_draws <= 1 + len(moves)
    if name == "tradeoff":  # the road's first move changed the background: made again from
        assert live.composed >= 1 and live.full_draws == 1  # the frame's picture, no render
    # a full render by the backend (a resize, the page's refresh) while a kept frame shows
    back = next(v for v in moves[:-1] if live.spec.values(**{**live.values, **v}) != live.values)
    reused = live.frames_reused
    live.update(**back)
    assert live.frames_reused == reused + 1      # shown from its kept frame
    fig.canvas.draw()
    same_as_fresh(live.status, back)



@pytest.mark.parametrize("name, ahead, then", [
    ("fig7b", [{"speed_kmh": 90}, {"road": "poor"}, {"exposure": "8 h"}],
     [{"road": "poor"}, {"speed_kmh": 100}, {"exposure": "8 h"}]),
    ("fig4a_gear", [{"gear": "2nd"}, {"gear": "4th"}], [{"gear": "4th"}, {"gear": "5th"}]),
])
def test_prerendered_frames_show_what_a_direct_move_shows(name, ahead, then):
    """Positions drawn ahead (LiveFigure.prerender) leave the picture on the canvas as it
    was, and a move to one shows exactly the picture a move straight there draws; moves on
    from there (drawn against the artists of the last position drawn ahead) match a fresh
    render."""
    from ridelib import plotting

    plotting.use_style()  # as widgets.show does: both figures made under the same style
    spec = figures.get(name)
    fig_a, fig_b = _agg_figure(spec), _agg_figure(spec)
    a, b = figures.LiveFigure(name, fig_a), figures.LiveFigure(name, fig_b)
    a.render()
    b.render()

    def picture(fig):
        return np.asarray(fig.canvas.buffer_rgba()).copy()

    before = picture(fig_a)
    for values in ahead:
        assert a.prerender(**values)
        assert np.array_equal(picture(fig_a), before)  # still the picture shown
    assert not a.prerender(**ahead[0])  # kept already: nothing drawn
    assert a.frames_ahead == len(ahead)
    fig_a.canvas.draw()  # a backend's full render now keeps the picture shown too
    assert np.array_equal(picture(fig_a), before)
    first = then[0]
    status = a.update(**first)
    assert a.frames_reused == 1 and status == b.update(**first)
    assert np.array_equal(picture(fig_a), picture(fig_b))
    for values in then[1:]:
        a.update(**values)
        ref, _ = figures.render(name, **a.values)
        ref.canvas.draw()
        x, y = picture(fig_a).astype(int), np.asarray(ref.canvas.buffer_rgba()).astype(int)
        assert (np.abs(x - y).max(axis=-1) > 60).mean() < 0.01, (name, values)
        plt.close(ref)

def test_live_update_redraws_only_the_changed_artists():
    fig = _agg_figure(figures.get("fig3b"))
    live = figures.LiveFigure("fig3b", fig)
    live.render()
    for rpm in (2050, 2100, 2150):
        live.update(rpm=rpm)
    assert live.full_draws == 1  # the frame, legend, axis labels stay in the background
    animated = [a for a in fig.axes[0].get_children() if a.get_animated()]
    assert {type(a).__name__ for a in animated} <= {"Line2D", "Text"}


def test_controls_gear_by_name_exposure_short_to_long():
    gear = figures.get("fig4a_gear").sliders["gear"]
    assert list(gear.options) == ["1st", "2nd", "3rd", "4th", "5th"]
    assert gear.readout("3rd") == "3rd (1.46 : 1)"
    exposure = figures.get("fig7b").sliders["exposure"]
    assert exposure.options[0] == "1 min" and exposure.options[-1] == "24 h"


def test_fig2_has_one_data_source_and_colour_over_the_range():
    looks = set()
    for rpm in (1950, 2000, 2050, 3000):
        fig, status = figures.render("fig2", rpm=rpm)
        (line,) = fig.axes[0].lines
        looks.add((line.get_color(), fig.axes[0].get_title().split("(")[-1]))
        assert "cycle model" in status
        plt.close(fig)
    assert len(looks) == 1
