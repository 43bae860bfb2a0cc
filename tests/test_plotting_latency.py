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
