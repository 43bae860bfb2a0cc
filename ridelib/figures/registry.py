"""What a workbook figure is: its sliders, the physics it computes, how it is drawn.

One :class:`Figure` per interactive or registered figure, listed once in
:mod:`ridelib.figures.catalog`; the live notebook sliders (:mod:`ridelib.widgets`) and the
offline report's precomputed frames (:mod:`ridelib.report`) both read that list, so a
notebook, its slider and the report never disagree.
"""

from __future__ import annotations

import dataclasses
import itertools
from collections.abc import Callable, Sequence

from .. import paper

#: Where a slider figure's legends may go (see :class:`Figure`).
LEGEND_PLACES = ("right", "as drawn")


@dataclasses.dataclass(frozen=True)
class Slider:
    """A numeric slider: ``min``..``max`` by ``step``, starting at ``value``."""

    min: float
    max: float
    step: float
    value: float
    label: str

    def positions(self) -> list:
        """Every value the slider takes, ``min`` to ``max``, as the page's slider gives them
        (1.1, not 0.3 + 16 x 0.05 = 1.1000000000000003; whole numbers as int for an integer
        slider)."""
        n = int(round((self.max - self.min) / self.step))
        grid = [round(self.min + i * self.step, 10) for i in range(n + 1)]
        if all(float(v).is_integer() for v in (self.min, self.max, self.step, self.value)):
            grid = [int(g) for g in grid]
        return grid

    def snap(self, value):
        """``value`` as :meth:`positions` gives it when it is one of them up to rounding: the
        page's slider sends 1.2500000000000002 (its own steps' sums), and that missed the
        position computed and drawn ahead at 1.25. Any other value is returned as given."""
        try:
            k = round((float(value) - self.min) / self.step)
        except (TypeError, ValueError):
            return value
        grid = self.positions()
        if 0 <= k < len(grid) and abs(float(value) - grid[k]) <= 1e-9 * abs(self.step):
            return grid[k]
        return value


@dataclasses.dataclass(frozen=True)
class Choice:
    """A slider over named options (e.g. road classes), starting at ``value``.

    ``readouts`` (optional) maps an option to the text its slider shows (e.g. the gear
    ``"3rd"`` -> ``"3rd (1.46 : 1)"``); the option itself is what ``compute`` gets.
    """

    options: Sequence
    value: object
    label: str
    readouts: dict | None = None

    def positions(self) -> list:
        """The options, in the slider's order."""
        return list(self.options)

    def readout(self, option) -> str:
        """The slider's read-out of ``option``."""
        if self.readouts and option in self.readouts:
            return str(self.readouts[option])
        return str(option)


@dataclasses.dataclass(frozen=True)
class Figure:
    """A registered figure.

    Attributes
    ----------
    name : str
        Registry key (``"fig4b"``).
    paper_figure : str or None
        The paper's figure it reproduces (a key of :data:`ridelib.paper.FIGURES`), or None
        for a figure beyond the paper.
    notebook : str
        The notebook showing it (``"04_driveline_forced"``).
    compute : callable
        ``compute(**values) -> result``: the physics for one set of slider values (cached by
        the catalog where a slider revisits values).
    draw : callable
        ``draw(axes, result, **values) -> str | None``: draws the result on a list of Axes
        and returns a one-line status (e.g. the ISO verdict). Computes no physics.
    sliders, report_grid : dict
        Slider name -> :class:`Slider` / :class:`Choice`, and the values the offline report
        precomputes frames for (same keys).
    ncols, figsize
        Layout of the figure (one row of ``ncols`` axes).
    legend : {"right", "as drawn"}
        Where the legends of a slider figure go: ``"right"`` (default) outside each axes at
        its upper right corner, off the data and in the same place in every frame;
        ``"as drawn"`` leaves them where ``draw`` put them.

    A figure with sliders keeps its axis limits over the whole slider range
    (:mod:`ridelib.figures.scales`: the union of what ``draw`` shows at the ends and the
    middle of every slider), so two frames can be compared by eye; the live sliders update
    the drawn figure in place (:mod:`ridelib.figures.live`).
    """

    name: str
    paper_figure: str | None
    notebook: str
    compute: Callable
    draw: Callable
    sliders: dict = dataclasses.field(default_factory=dict)
    report_grid: dict = dataclasses.field(default_factory=dict)
    ncols: int = 1
    figsize: tuple = (7.0, 4.0)
    legend: str = "right"

    def __post_init__(self):
        if self.legend not in LEGEND_PLACES:
            raise ValueError(f"figure {self.name!r}: legend={self.legend!r}; allowed: "
                             f"{list(LEGEND_PLACES)}")
        differ = set(self.sliders) ^ set(self.report_grid)
        if differ:
            raise ValueError(f"figure {self.name!r}: sliders and report_grid differ in "
                             f"{sorted(differ)}")
        if self.paper_figure is not None and self.paper_figure not in paper.FIGURES:
            raise ValueError(f"figure {self.name!r}: paper_figure {self.paper_figure!r} is "
                             f"not one of the paper's figures {list(paper.FIGURES)}")
        object.__setattr__(self, "sliders", dict(self.sliders))
        object.__setattr__(self, "report_grid",
                           {k: list(v) for k, v in self.report_grid.items()})
        object.__setattr__(self, "figsize", tuple(self.figsize))

    def defaults(self) -> dict:
        """The start value of every slider."""
        return {k: s.value for k, s in self.sliders.items()}

    def values(self, **given) -> dict:
        """Slider values: the start values updated by ``given`` (``ValueError`` on an unknown
        slider name)."""
        unknown = set(given) - set(self.sliders)
        if unknown:
            raise ValueError(f"figure {self.name!r} has no slider {sorted(unknown)}; "
                             f"sliders: {list(self.sliders)}")
        given = {k: self.sliders[k].snap(v) if isinstance(self.sliders[k], Slider) else v
                 for k, v in given.items()}
        return {**self.defaults(), **given}

    def frames(self):
        """Every combination of the report grid, as dicts of slider values."""
        keys = list(self.report_grid)
        for combo in itertools.product(*(self.report_grid[k] for k in keys)):
            yield dict(zip(keys, combo, strict=True))
