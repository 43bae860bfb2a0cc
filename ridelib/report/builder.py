"""The build of the report folder: summary, notebooks, pages, index, figure files.

Everything is written into a scratch folder next to ``out`` that replaces it only when every
step succeeded (:func:`_swap`); entries of the old folder that the build does not own (e.g.
benchmark output) are carried over. Notebooks run side by side, one kernel per core
(:class:`ridelib.report.run.Runner`), while the main thread draws the slider frames and figure
files (:class:`_Drawing`) and a thread writes the summary.
"""

from __future__ import annotations

import re
import shutil
import tempfile
import time
from collections import deque
from pathlib import Path
from typing import NamedTuple

from .. import _blas
from . import cache, frames, index, pages, recheck, run

#: Above this total size (bytes) the build warns: frames are too many or too large.
SIZE_WARN_BYTES = 10_000_000
#: Top-level entries of the report folder the build owns; anything else found in the previous
#: report folder (e.g. benchmark output) is carried over into the new one.
_OWNED = re.compile(
    r"^(index\.html|summary\.json|\.build\.json|figures|screenshots|static|.*\.html)$")


def build(car_folder, out="reports", force: bool = False, *, notebooks_dir=None,
          sections=None, figures=None, jobs: int | None = None,
          notebook_blas: str | None = None) -> Path:
    """Build the offline report of the car of ``car_folder`` into ``out`` (see
    :mod:`ridelib.report`); return ``out``.

    Parameters
    ----------
    car_folder : path
        The car (``data/cars/paper``, a copy of it, a user's own): the notebooks run with it
        (their ``parameters`` cell's ``car_folder``), the summary and the slider frames are
        of it, at the paper's operating point.
    out : path
        Report folder. It is replaced only after a complete, successful build.
    force : bool
        Execute every notebook even if its inputs are unchanged since the last build.
    notebooks_dir : path, optional
        Folder of the notebooks (default ``notebooks/`` of the repository).
    sections : list of str, optional
        Summary sections to compute (default all; ``[]`` for none).
    figures : list of str, optional
        Slider figures written to ``figures/`` (default every registered one).
    jobs : int, optional
        Notebooks executed at once (default one per core, :func:`run.default_workers`).
    notebook_blas : str, optional
        ``OPENBLAS_CORETYPE`` of the notebooks' kernels (default this process's): ``make
        report`` gives make test's perturbation, so that make test can compare the report's
        runs instead of running the notebooks again (:mod:`ridelib.report.recheck`); the
        build's own summary and frames keep the machine's kernel.

    Raises
    ------
    NotebookError
        A notebook (named, with the cell index) or a slider figure failed; ``out`` is untouched.
    """
    from ..car import Car, OperatingPoint
    from ..reproduction import summary

    t_all = time.perf_counter()
    car_folder = Path(car_folder).resolve()
    car, op = Car.load(car_folder), OperatingPoint.paper()
    out = Path(out)
    nb_paths = run.notebooks(notebooks_dir)
    known = frames.registry()
    fig_names = sorted(known) if figures is None else list(figures)
    for name in fig_names:
        frames.get(name)  # ValueError naming the known figures
    if out.exists() and not out.is_dir():
        raise ValueError(f"out={str(out)!r} exists and is not a folder")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}.build-", dir=out.parent))
    tmp.chmod(0o755)  # mkdtemp's 0700 would make the published folder private
    try:
        print(f"== car {car.name} ({car_folder})", flush=True)
        written = {}

        def write_summary():  # in a thread while the notebooks run
            print(f"== summary -> {out / 'summary.json'}", flush=True)
            written["doc"] = summary.write(tmp / "summary.json", car, op, sections,
                                           verbose=True)
            (tmp / "summary.json").chmod(0o644)

        state = cache.State(
            out, cache.code_and_data_digest(car_folder=car_folder), fig_names, force=force,
            page_digest=cache.code_and_data_digest(car_folder=car_folder, car_listing_only=True))
        kernel_env = {} if notebook_blas is None else {"OPENBLAS_CORETYPE": notebook_blas}
        state.note(car_folder=str(car_folder),
                   coretype=kernel_env.get("OPENBLAS_CORETYPE", recheck.coretype()))
        drawing = _Drawing(tmp / "figures", car, op)
        reuse_figs = state.reusable_figures()
        if reuse_figs:  # they depend on ridelib and data only
            for f in fig_names:
                for ext in ("png", "pdf"):
                    shutil.copy2(out / "figures" / f"{f}.{ext}", tmp / "figures")
        else:
            drawing.add_files(fig_names)
        made, built = _notebook_pages(nb_paths, tmp, state, known, drawing,
                                      {"car_folder": str(car_folder)}, jobs, write_summary,
                                      record_reads=car_folder, kernel_env=kernel_env)
        doc = written["doc"]
        print(f"== {len(fig_names)} figure file(s) in {out / 'figures'} "
              + ("(unchanged, reused)" if reuse_figs else f"({drawing.t_files:.1f} s)"),
              flush=True)

        titles = [(f, t) for f, t, _ in made]
        for j, (page_name, _t, _s) in enumerate(made):
            p = tmp / page_name
            p.write_text(pages.with_nav(p.read_text(encoding="utf-8"), titles, j,
                                        doc.get("car")), encoding="utf-8")
        fig_specs = {n: known[n] for n in fig_names}
        (tmp / "index.html").write_text(index.index_page(made, fig_specs, doc, built),
                                        encoding="utf-8")
        state.write(tmp)
        for page in tmp.glob("*.html"):
            bad = pages.external_references(page.read_text(encoding="utf-8"))
            if bad:
                raise run.NotebookError(f"{page.name} would load from a network: {bad[:3]}")
        _carry_over(out, tmp)
        size = sum(p.stat().st_size for p in tmp.rglob("*") if p.is_file())
        _swap(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    warn = "  WARNING: above the 10 MB budget" if size > SIZE_WARN_BYTES else ""
    print(f"== report {out}/index.html: {size / 1e6:.1f} MB{warn}; "
          f"total {time.perf_counter() - t_all:.1f} s", flush=True)
    return out


def _notebook_pages(nb_paths, tmp, state, known, drawing, parameters, jobs=None,
                    meanwhile=None, record_reads=None, kernel_env=None):
    """Write one page per notebook into ``tmp``: copied from the previous build if its inputs
    are unchanged, else executed with ``parameters`` (``jobs`` at once) and exported, while a
    thread calls ``meanwhile()`` (the summary: mostly waiting for its Monte Carlo's worker
    processes) and the main thread's ``drawing`` draws the frames the pages need and then its
    other work. A failure of either stops the build. Return ``(pages, built)``: ``[(file,
    title, stem)]`` in notebook order and stem -> what was done."""
    from concurrent.futures import ThreadPoolExecutor

    import nbformat

    n = len(nb_paths)
    print(f"== {n} notebook(s) from {nb_paths[0].parent if nb_paths else '-'}", flush=True)
    plan = []
    for i, path in enumerate(nb_paths, 1):
        h = state.input_hash(path)
        plan.append(_Item(f"[{i}/{n}]", path, h, state.reusable_page(path.stem, h)))
    todo = [it for it in plan if it.reuse is None]
    expected = {it.path.stem: _expected(state, it.path) for it in todo}
    known_s = [t for t, _ in expected.values() if t is not None]
    if known_s:
        print(f"== {len(todo)} to execute, {len(plan) - len(todo)} unchanged; expected "
              f"{sum(known_s):.0f} s of execution for {len(known_s)} of them", flush=True)
    # the longest first: the last to start are short, so no core idles at the end
    order = sorted(todo, key=lambda it: -(expected[it.path.stem][0] or 0.0))
    built = {}
    with run.Runner(parameters, jobs, record_reads=record_reads, env=kernel_env) as runner, \
            ThreadPoolExecutor(1, thread_name_prefix="ridelib-summary") as aside, \
            _blas.threads(1 if runner.workers > 1 else None):  # as in each kernel
        futures = {it.path.stem: runner.submit(it.label, it.path, expected[it.path.stem][1])
                   for it in order}
        watched = list(futures.values())
        if meanwhile is not None:
            watched.append(aside.submit(meanwhile))
        needed = {}  # the slider figures of each page, drawn in page order
        for it in todo:
            shown, appended = frames.page_figures(nbformat.read(it.path, as_version=4),
                                                  it.path.stem, known)
            needed[it.path.stem] = shown + appended
        drawing.add_frames(f for fs in needed.values() for f in fs)
        entries = {}  # stem -> (file, title, stem), put in notebook order at the end
        for label, path, _h, reuse in plan:
            stem, page_name = path.stem, f"{path.stem}.html"
            if reuse is not None:
                shutil.copy2(state.out / page_name, tmp / page_name)
                for css in pages.linked_styles((tmp / page_name).read_text(encoding="utf-8")):
                    (tmp / css).parent.mkdir(exist_ok=True)
                    shutil.copy2(state.out / css, tmp / css)
                state.record(stem, reuse)
                built[stem] = "reused (unchanged)"
                entries[stem] = (page_name, reuse.get("title", stem), stem)
                print(f"{label} {path.name}: unchanged, skipped (reusing {page_name})",
                      flush=True)
        # each page is exported as soon as its notebook ran and its frames are drawn, in
        # whatever order the notebooks finish
        waiting = {it.path.stem: (futures[it.path.stem], needed[it.path.stem]) for it in todo}
        by_stem = {it.path.stem: it for it in todo}
        while waiting:
            stem = drawing.next_ready(waiting, watched)
            del waiting[stem]
            it, page_name = by_stem[stem], f"{stem}.html"
            nb, t_exec, reads = futures[stem].result()
            t0 = time.perf_counter()
            pages.write_page(tmp, page_name, pages.export_page(nb, stem, frames=drawing.frames))
            title = pages.title(nb, stem)
            kept = recheck.keep(nb, stem, it.hash)  # for make test (nbval's check)
            state.record(stem, {"hash": it.hash, "title": title, "execute_s": round(t_exec, 2),
                                "reads": reads, "values": cache.values_digest(reads),
                                "executed": kept,
                                "executed_sha256": kept and recheck.sha256(Path(kept))})
            built[stem] = f"executed in {t_exec:.1f} s"
            entries[stem] = (page_name, title, stem)
            slow = run.slowest_cell(nb)
            slow = f" (slowest: cell {slow[0]}, {slow[1]:.1f} s)" if slow else ""
            print(f"      {it.path.name}: executed in {t_exec:.1f} s{slow}; page "
                  f"{(tmp / page_name).stat().st_size / 1e6:.2f} MB, exported in "
                  f"{time.perf_counter() - t0:.1f} s", flush=True)
        made = [entries[it.path.stem] for it in plan]
        drawing.finish()
        for f in watched:
            f.result()  # the summary's failure, if it came after the last page
    return made, built


def _expected(state, path: Path) -> tuple[float | None, str]:
    """``(seconds, text)`` notebook ``path`` is expected to take: the last build's time, else
    the one recorded in the notebook when it was last executed in place."""
    import nbformat

    t = state.last_execute_s(path.stem)
    if t is not None:
        return t, f"last build: {t:.0f} s"
    t = run.expected_seconds(nbformat.read(path, as_version=4))
    return t, ("" if t is None else f"about {t:.0f} s when last committed")


class _Item(NamedTuple):
    label: str  # "[i/n]"
    path: Path
    hash: str
    reuse: dict | None  # the previous build's entry if the page can be copied


class _Drawing:
    """The main thread's drawing work, done while the kernels run: slider frames first (in
    the order the pages need them), then the figure files ``folder/<name>.png``, ``.pdf``."""

    def __init__(self, folder: Path, car, op):
        self.frames = frames.Frames(car, op)
        self.car, self.op = car, op
        self.folder = Path(folder)
        self.folder.mkdir()
        self.t_files = 0.0
        self._frames_todo: deque = deque()
        self._files_todo: deque = deque()

    def add_frames(self, names) -> None:
        self._frames_todo.extend(names)

    def add_files(self, names) -> None:
        self._files_todo.extend(names)

    def _pending(self) -> bool:
        return bool(self._frames_todo or self._files_todo)

    def _step(self) -> None:
        if self._frames_todo:
            self.frames[self._frames_todo.popleft()]  # noqa: B018  (drawn on first look-up)
            return
        t0 = time.perf_counter()
        frames.write_figure_files([self._files_todo.popleft()], self.folder, self.car, self.op)
        self.t_files += time.perf_counter() - t0

    def next_ready(self, waiting: dict, watched) -> str:
        """The first page of ``waiting`` (stem -> (notebook future, frame names)) whose
        notebook ran and whose frames are drawn; drawing meanwhile (its frames first), else
        waiting for a notebook. Raises the first failure of ``watched`` as soon as it
        happens."""
        from concurrent.futures import FIRST_COMPLETED, wait

        while True:
            for f in watched:
                if f.done() and not f.cancelled() and f.exception() is not None:
                    raise f.exception()
            for stem, (fut, names) in waiting.items():
                if fut.done() and all(n in self.frames for n in names):
                    return stem
            ran = [n for fut, names in waiting.values() if fut.done() for n in names
                   if n not in self.frames]
            if ran:  # a notebook that ran waits for these frames: draw them next
                self.frames[ran[0]]  # noqa: B018  (drawn on first look-up)
            elif self._pending():
                self._step()
            else:
                wait([f for f in watched if not f.done()], timeout=1.0,
                     return_when=FIRST_COMPLETED)

    def finish(self) -> None:
        while self._pending():
            self._step()


def _carry_over(out: Path, tmp: Path) -> None:
    """Copy entries of the old report folder the build does not own (e.g. benchmark output)."""
    if not out.is_dir():
        return
    for p in out.iterdir():
        if _OWNED.match(p.name) or (tmp / p.name).exists():
            continue
        if p.is_dir():
            shutil.copytree(p, tmp / p.name, symlinks=True)
        else:
            shutil.copy2(p, tmp / p.name)
        print(f"      kept {p} (not produced by the report)", flush=True)


def _swap(tmp: Path, out: Path) -> None:
    """Put the finished build in place of ``out``; restore ``out`` if the rename fails."""
    if not out.exists():
        tmp.rename(out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    old.rmdir()
    out.rename(old)
    try:
        tmp.rename(out)
    except BaseException:
        old.rename(out)
        raise
    shutil.rmtree(old, ignore_errors=True)
