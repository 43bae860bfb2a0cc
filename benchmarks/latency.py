"""Benchmark: interactive latency of every registered slider figure, import and summary time.

For each figure in ``ridelib.widgets.registry()`` that has sliders, 20 slider moves (each
changes one slider to a value not visited before in that phase, cycling through the
sliders), timing per move:

(a) data: the figure's ``draw(axes, **values)`` with stub axes (:class:`NullAxes`, or
    ``unittest.mock.MagicMock`` where a draw needs more) -- everything the draw computes
    (physics calls, caches, array work), no matplotlib artists. The stub calls are counted
    and their small overhead is included, so this is an upper bound. Target <= 20 ms.
(b) data + redraw: ``ridelib.widgets.render(name, **values)`` (new Agg figure, draw) plus
    ``fig.canvas.draw()``. Target <= 150 ms.

Every ``functools.lru_cache`` in ridelib is cleared before each phase and one warm-up draw
at the starting values is not timed (the figure's first display), so per-value caches
filled in (a) do not flatter (b). Also: ``import ridelib`` in a fresh interpreter (target
<= 0.5 s, sympy must not be imported) and ``python -m ridelib summary`` (target <= 10 s).

Run: ``.venv/bin/python benchmarks/latency.py [--moves 20] [--no-write]``.
"""

from __future__ import annotations

import argparse
import functools
import itertools
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from unittest import mock

import matplotlib

matplotlib.use("Agg")

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _common as c  # noqa: E402

#: Filled by run(): for run_all's headline section.
MEASURED: dict = {}
DATA_TARGET_MS = 20.0
REDRAW_TARGET_MS = 150.0
IMPORT_TARGET_S = 0.5
SUMMARY_TARGET_S = 10.0


def clear_ridelib_caches() -> int:
    """cache_clear() every lru_cache-wrapped function of the loaded ridelib modules."""
    n = 0
    for name, mod in list(sys.modules.items()):
        if not name.startswith("ridelib") or mod is None:
            continue
        for obj in list(vars(mod).values()):
            if isinstance(obj, functools._lru_cache_wrapper):
                obj.cache_clear()
                n += 1
    return n


def slider_values(s, start):
    """Values of one slider in visiting order: spread over its range, the start excluded."""
    from ridelib.widgets import Choice

    if isinstance(s, Choice):
        opts = [o for o in s.options if o != start]
        return itertools.cycle(opts)
    n = int(round((s.max - s.min) / s.step)) + 1
    grid = [s.min + i * s.step for i in range(n)]
    grid = [type(s.value)(g) if isinstance(s.value, int) and float(g).is_integer() else g
            for g in grid if g != start]
    # A stride coprime with the grid size visits values spread over the whole range.
    stride = next(k for k in range(max(1, n // 7), n + 1) if _gcd(k, len(grid)) == 1)
    order = [grid[(i * stride) % len(grid)] for i in range(len(grid))]
    return itertools.cycle(order)


def _gcd(a, b):
    while b:
        a, b = b, a % b
    return a


def moves(spec, count, offset):
    """``count`` dicts of slider values, one slider changed per move; ``offset`` skips
    the first values of each slider's order (so two phases use different values)."""
    current = {k: s.value for k, s in spec.sliders.items()}
    iters = {k: slider_values(s, s.value) for k, s in spec.sliders.items()}
    for it in iters.values():
        for _ in range(offset):
            next(it)
    keys = list(spec.sliders)
    out = []
    for i in range(count):
        k = keys[i % len(keys)]
        current = dict(current, **{k: next(iters[k])})
        out.append(current)
    return out


class NullAxes:
    """A do-nothing stand-in for a matplotlib Axes: every attribute is callable and returns
    the same object, so a draw function runs its computations and no artist is made.

    Much cheaper than ``unittest.mock.MagicMock`` (whose child mocks cost ~0.1 ms each);
    ``calls`` counts the calls made on it."""

    def __init__(self):
        self.calls = 0

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return self

    def __call__(self, *args, **kwargs):
        self.calls += 1
        return self

    def __iter__(self):
        return iter(())

    def __getitem__(self, key):
        return self

    def __len__(self):
        return 0


def stub_axes(spec):
    """NullAxes if the draw accepts them, else MagicMock axes; (factory, name)."""
    start = {k: s.value for k, s in spec.sliders.items()}
    try:
        spec.draw([NullAxes() for _ in range(spec.ncols)], **start)
        return (lambda: [NullAxes() for _ in range(spec.ncols)]), "NullAxes"
    except Exception:  # noqa: BLE001 - any failure means the draw needs a richer stub
        return (lambda: [mock.MagicMock() for _ in range(spec.ncols)]), "MagicMock"


def _ncalls(axes):
    return sum(a.calls if isinstance(a, NullAxes) else len(a.mock_calls) for a in axes)


def time_data(spec, values_list):
    """Per-move times (s) of draw() on mock axes, the number of mock calls per draw, and
    whether each move's combination of values was new in this phase."""
    clear_ridelib_caches()
    make, kind = stub_axes(spec)                                           # also warms up
    start = {k: s.value for k, s in spec.sliders.items()}
    seen = {tuple(start.items())}
    times, calls, new = [], [], []
    for values in values_list:
        axes = make()
        t0 = time.perf_counter()
        spec.draw(axes, **values)
        times.append(time.perf_counter() - t0)
        calls.append(_ncalls(axes))
        key = tuple(values.items())
        new.append(key not in seen)
        seen.add(key)
    return times, calls, new, kind


def dominant_call(spec, values):
    """The ridelib function (outside the draw and ridelib.plotting) with the largest
    cumulative time in one draw on mock axes at values not drawn before (caches warm from
    the earlier phases, as for a user's next move), and its share of that draw."""
    import cProfile
    import pstats

    axes = stub_axes(spec)[0]()
    prof = cProfile.Profile()
    prof.runcall(spec.draw, axes, **values)
    st = pstats.Stats(prof)
    total = max(v[3] for v in st.stats.values())
    best = None
    for (file, _line, func), v in st.stats.items():
        if "/ridelib/" not in file or "/plotting/" in file or "/ridelib/_" in file:
            continue
        if func.startswith("<") or func in ("__call__",):
            continue
        if best is None or v[3] > best[1]:
            mod = file.split("/ridelib/", 1)[1].removesuffix(".py").replace("/", ".")
            best = (f"ridelib.{mod}.{func}", v[3])
    if best is None or total <= 0:
        return "-"
    return f"`{best[0]}` ({100 * best[1] / total:.0f} %)"


def time_redraw(name, spec, values_list):
    import matplotlib.pyplot as plt

    from ridelib import widgets

    clear_ridelib_caches()
    fig, _ = widgets.render(name, **{k: s.value for k, s in spec.sliders.items()})
    fig.canvas.draw()
    plt.close(fig)
    times = []
    for values in values_list:
        t0 = time.perf_counter()
        fig, _ = widgets.render(name, **values)
        fig.canvas.draw()
        times.append(time.perf_counter() - t0)
        plt.close(fig)
    return times


def import_time(repeat=5):
    """Median wall time of ``import ridelib`` in a fresh interpreter; sympy imported?"""
    code = ("import time, sys; t = time.perf_counter(); import ridelib; "
            "dt = time.perf_counter() - t; print(dt, 'sympy' in sys.modules, "
            "len([m for m in sys.modules if m.startswith('ridelib')]))")
    runs = []
    for _ in range(repeat):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, cwd=c.ROOT).stdout.split()
        runs.append((float(out[0]), out[1] == "True", int(out[2])))
    # -X importtime: the heaviest imports below ridelib (cumulative microseconds).
    err = subprocess.run([sys.executable, "-X", "importtime", "-c", "import ridelib"],
                         capture_output=True, text=True, check=True, cwd=c.ROOT).stderr
    rows = []
    for line in err.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            rows.append((int(parts[1]), parts[2].rstrip()))
    heavy = sorted(rows, reverse=True)[:5]
    return (statistics.median(r[0] for r in runs), any(r[1] for r in runs), runs[0][2], heavy)


def import_all_time(repeat=3):
    """``import ridelib`` then every submodule it lists (fresh interpreter): time, sympy?"""
    code = (
        "import importlib, sys, time\n"
        "t = time.perf_counter()\n"
        "import ridelib\n"
        "done = []\n"
        "for m in ridelib._SUBMODULES:\n"
        "    try:\n"
        "        importlib.import_module('ridelib.' + m); done.append(m)\n"
        "    except ModuleNotFoundError as e:\n"
        "        if e.name != 'ridelib.' + m: raise\n"
        "print(time.perf_counter() - t, 'sympy' in sys.modules, ','.join(done))\n"
    )
    runs = []
    for _ in range(repeat):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             check=True, cwd=c.ROOT).stdout.split()
        runs.append((float(out[0]), out[1] == "True", out[2]))
    return statistics.median(r[0] for r in runs), any(r[1] for r in runs), runs[0][2]


def summary_time():
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "summary.json"
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "ridelib", "summary", "--out", str(out)],
                              capture_output=True, text=True, cwd=c.ROOT)
        dt = time.perf_counter() - t0
        ok = proc.returncode == 0 and out.exists()
    tail = (proc.stdout + proc.stderr).strip().splitlines()[-12:]
    return dt, ok, proc.returncode, tail


def run(n_moves: int = 20) -> str:
    from ridelib import widgets

    print(c.stamp(), flush=True)
    rows, static, misses = [], [], []
    for name, spec in sorted(widgets.registry().items()):
        if not spec.sliders:
            static.append(name)
            continue
        try:
            a, calls, new, kind = time_data(spec, moves(spec, n_moves, 0))
            b = time_redraw(name, spec, moves(spec, n_moves, n_moves))
        except Exception as exc:  # noqa: BLE001 - figures are being written while we run
            msg = f"draw failed: {type(exc).__name__}: {exc}"[:120]
            misses.append(f"{name} {msg}")
            rows.append([name, spec.notebook, ", ".join(spec.sliders), msg] + ["-"] * 8)
            print(c.md_table(HEADER, rows[-1:]), flush=True)
            continue
        a_new = [t for t, nw in zip(a, new, strict=True) if nw]
        ma, mb = 1e3 * statistics.median(a), 1e3 * statistics.median(b)
        dom = dominant_call(spec, moves(spec, 2 * n_moves + 1, 0)[-1])
        # The data verdict uses the moves to values not drawn before (a Choice's later
        # moves are cache hits): the cost of a user's first visit to a value.
        ma_new = 1e3 * statistics.median(a_new) if a_new else ma
        ok_a, ok_b = ma_new <= DATA_TARGET_MS, mb <= REDRAW_TARGET_MS
        if not ok_a:
            misses.append(f"{name} data {ma_new:.1f} ms > {DATA_TARGET_MS:g} ms")
        if not ok_b:
            misses.append(f"{name} data+redraw {mb:.0f} ms > {REDRAW_TARGET_MS:g} ms")
        rows.append([name, spec.notebook, ", ".join(spec.sliders), f"{ma:.1f}",
                     f"{1e3 * statistics.median(a_new):.1f} ({len(a_new)})" if a_new else "-",
                     f"{1e3 * max(a):.1f}", "yes" if ok_a else "**no**", f"{mb:.0f}",
                     f"{1e3 * max(b):.0f}", "yes" if ok_b else "**no**",
                     f"{statistics.median(calls):.0f} ({kind})", dom])
        print(c.md_table(HEADER, rows[-1:]), flush=True)
    t_imp, sympy_loaded, n_mods, heavy = import_time()
    t_all, sympy_all, mods_all = import_all_time()
    t_sum, sum_ok, rc, tail = summary_time()
    print(f"import ridelib {t_imp:.3f} s, sympy imported: {sympy_loaded}; summary {t_sum:.1f} s "
          f"(rc {rc})", flush=True)
    if t_imp > IMPORT_TARGET_S or sympy_loaded:
        misses.append(f"import ridelib {t_imp:.3f} s, sympy imported: {sympy_loaded}")
    if sympy_all:
        misses.append("importing the ridelib submodules imports sympy")
    if t_sum > SUMMARY_TARGET_S or not sum_ok:
        misses.append(f"python -m ridelib summary {t_sum:.1f} s (exit code {rc})")
    MEASURED.update(misses=misses, figures=len(rows), static=static, import_s=t_imp,
                    sympy=sympy_loaded or sympy_all, import_all_s=t_all, summary_s=t_sum,
                    summary_ok=sum_ok)
    heavy_md = "\n".join(f"  - {us / 1e3:.1f} ms cumulative: `{mod.strip()}`" for us, mod in heavy)
    text = "\n".join([
        "## Interactive latency (benchmarks/latency.py)", "", c.stamp(), "",
        f"{n_moves} slider moves per figure, one slider changed per move (cycling through a "
        "figure's sliders); a numeric slider's values are spread over its range and not "
        "revisited within a phase, a Choice cycles through its options (so its later moves "
        "may hit ridelib's per-value caches, as they would for a user: the 'new values' "
        "column is the median over moves to a combination not drawn before); ridelib's "
        "lru_caches cleared and one untimed warm-up draw at the start values before each "
        "phase; (a) and (b) use different values. The last column profiles one more move to "
        "new values (cProfile, caches as left by the phases) and names the ridelib function "
        "outside ridelib.plotting with the largest cumulative time.", "",
        "- **(a) data** = the figure's `draw(axes, **values)` on stub axes (`NullAxes`: every "
        "attribute a no-op returning itself, ~1 us a call; `unittest.mock.MagicMock` where a "
        "draw needs more): all the computation the draw does (physics, caches, array work), "
        "no matplotlib artists. The stub's own calls are included (`stub calls` column), so "
        f"it is a slight upper bound. Target <= {DATA_TARGET_MS:g} ms.",
        "- **(b) data + redraw** = `ridelib.widgets.render(name, **values)` (new figure on the "
        f"Agg backend) + `fig.canvas.draw()`. Target <= {REDRAW_TARGET_MS:g} ms.", "",
        c.md_table(HEADER, rows), "",
        f"Registered figures without sliders (not timed): {', '.join(static) or 'none'}.", "",
        f"- `import ridelib` in a fresh interpreter: median {t_imp * 1e3:.0f} ms over 5 runs "
        f"(target <= {IMPORT_TARGET_S * 1e3:.0f} ms); sympy imported: **{sympy_loaded}**; "
        f"{n_mods} ridelib module(s) loaded. Heaviest imports (`-X importtime`):",
        heavy_md,
        f"- `import ridelib` plus every submodule in `ridelib._SUBMODULES` that exists "
        f"({mods_all.replace(',', ', ')}): median {t_all * 1e3:.0f} ms over 3 runs "
        f"(numpy, scipy, matplotlib included); sympy imported: **{sympy_all}**.",
        f"- `python -m ridelib summary --out <tmp>`: {t_sum:.1f} s, exit code {rc} "
        f"(target <= {SUMMARY_TARGET_S:g} s).", "",
        "**Missed targets:** " + ("; ".join(misses) if misses else "none") + ".",
    ])
    if not sum_ok:
        text += "\n\nsummary output (last lines):\n\n```\n" + "\n".join(tail) + "\n```"
    return text


HEADER = ["figure", "notebook", "sliders", "(a) data median ms", "(a) new values: median (n)",
          "(a) max ms", "new values <= 20 ms", "(b) +redraw median ms", "(b) max ms", "<= 150 ms",
          "stub calls", "dominant ridelib call on a move (share)"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--moves", type=int, default=20)
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args(argv)
    text = run(args.moves)
    print(text)
    if not args.no_write:
        c.write_section("latency", text)
        print(f"wrote {c.RESULTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
