"""Running notebooks: each in a fresh ``python3`` kernel through :mod:`nbclient`.

:func:`execute` runs one notebook and turns any failure into a :class:`NotebookError` naming
the notebook and the cell; :func:`execute_in_place` re-runs notebooks for committing them;
:class:`Runner` runs the report's notebooks in worker threads, a kernel each (each kernel is
its own process, so the notebooks run side by side and the main thread draws slider frames
meanwhile).
"""

from __future__ import annotations

import datetime as _dt
import os
import re
import threading
import time
from pathlib import Path

from .._io import atomic_write_text
from . import paths

KERNEL_NAME = "python3"
#: Per-cell execution limit (s): the slowest cell of the workbook is well below this.
CELL_TIMEOUT_S = 300
#: Longest single wait on a kernel channel (s); see :func:`_slice_waits`.
POLL_SLICE_S = 0.5
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


class NotebookError(RuntimeError):
    """A notebook (or a slider figure) failed; the message names the notebook and the cell."""


def notebooks(notebooks_dir=None) -> list[Path]:
    """The notebooks of ``notebooks_dir`` (default ``notebooks/``) in file (= reading) order."""
    nb_dir = Path(notebooks_dir) if notebooks_dir is not None else paths.NOTEBOOK_DIR
    if not nb_dir.is_dir():
        raise ValueError(f"notebooks_dir={str(nb_dir)!r} is not a folder")
    return sorted(p for p in nb_dir.glob("*.ipynb") if not p.name.startswith("."))


#: The tag of a notebook's parameters cell and of the cell a run adds after it (papermill's
#: convention: a tool can run the notebooks for another car the same way).
PARAMETERS_TAG, INJECTED_TAG = "parameters", "injected-parameters"
#: The tag of the first and last cells a report run adds to record what the notebook read of
#: its car (:mod:`ridelib.car.reads`); they are taken out again after the run.
READS_TAG = "ridelib-reads"
#: Where :func:`execute` leaves that record (``nb.metadata``; the report takes it out).
READS_KEY = "ridelib_reads"


def inject_parameters(nb, parameters: dict) -> None:
    """Add a cell setting ``parameters`` (name -> value, as Python literals) after the cell
    tagged ``parameters`` (``ValueError`` if the notebook has none, or a name it does not
    set)."""
    import nbformat

    cells = [i for i, c in enumerate(nb.cells)
             if PARAMETERS_TAG in c.get("metadata", {}).get("tags", [])]
    if not cells:
        raise ValueError("the notebook has no cell tagged 'parameters' to set "
                         f"{sorted(parameters)} after")
    i = cells[0]
    src = nb.cells[i].source
    unknown = [k for k in parameters if not re.search(rf"^{re.escape(k)}\s*=", src, re.M)]
    if unknown:
        raise ValueError(f"the parameters cell sets no {unknown} (it reads: {src!r})")
    cell = nbformat.v4.new_code_cell(
        "# Parameters of this run\n" + "\n".join(f"{k} = {v!r}" for k, v in parameters.items()))
    cell.metadata["tags"] = [INJECTED_TAG]
    nb.cells.insert(i + 1, cell)


#: The environment of the report's kernels, each on its own core: one BLAS thread each. A
#: second thread only waits for a core the other kernels, the summary's Monte Carlo and the
#: frames hold (on 2 busy cores a 0.5 s cell of small products was seen taking 20 s).
ONE_THREAD_ENV = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


def _with_reads_recorded(nb, folder) -> None:
    """Add the cells recording what ``nb`` reads of the cars of ``folder``: a first one
    starting the record, a last one printing it."""
    import nbformat

    first = nbformat.v4.new_code_cell(
        "import ridelib.car.reads as _ridelib_reads\n"
        f"_ridelib_reads.start({str(Path(folder).resolve())!r})")
    last = nbformat.v4.new_code_cell("print(_ridelib_reads.report_json())")
    for cell in (first, last):
        cell.metadata["tags"] = [READS_TAG]
    nb.cells.insert(0, first)
    nb.cells.append(last)


def _take_reads(nb) -> dict | None:
    """Remove the cells of :func:`_with_reads_recorded`; return the record the last printed."""
    from ..car import reads

    record = None
    for cell in nb.cells:
        if READS_TAG in cell.get("metadata", {}).get("tags", []):
            for out in cell.get("outputs", []):
                record = reads.from_output(out.get("text", "")) or record
    nb.cells = [c for c in nb.cells if READS_TAG not in c.get("metadata", {}).get("tags", [])]
    return record


def _added(cell) -> bool:
    """A cell a run added (parameters, reads), not one of the notebook file."""
    return bool({INJECTED_TAG, READS_TAG} & set(cell.get("metadata", {}).get("tags", [])))


def execute(path, *, timeout: float = CELL_TIMEOUT_S, record_timing: bool = True,
            started=None, parameters: dict | None = None, env: dict | None = None,
            record_reads=None):
    """Execute notebook ``path`` top to bottom in a fresh kernel; return the notebook node.

    The kernel runs in the notebook's folder. ``parameters`` (e.g. ``{"car_folder":
    "/path/to/car"}``) are set in a cell after the notebook's parameters cell
    (:func:`inject_parameters`). Any failure (an exception in a cell, a cell timeout, a dead
    kernel) raises :class:`NotebookError` naming the notebook, the cell index (0-based, as in
    ``nb.cells``) and the exception's last line. ``started(kernel_manager)``, if given, is
    called once the kernel runs (the report uses it to stop a build early). ``env`` adds
    environment variables for the kernel (nbclient passes them to the kernel manager's
    ``start_kernel``). ``record_reads`` (a car folder): what the notebook read of the cars of
    that folder and which of its files it opened is left in ``nb.metadata[READS_KEY]``
    (:mod:`ridelib.car.reads`; None if not recorded).
    """
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"notebook {str(path)!r} does not exist")
    nb = nbformat.read(path, as_version=4)
    if parameters:
        try:
            inject_parameters(nb, parameters)
        except ValueError as exc:
            raise NotebookError(f"{path.name}: {exc}") from None
    if record_reads is not None:
        _with_reads_recorded(nb, record_reads)
    current = {"index": None}

    def on_cell_start(cell, cell_index):
        current["index"] = cell_index

    def on_notebook_start(notebook):
        _slice_waits(client.kc)
        if started is not None:
            started(client.km)

    client = NotebookClient(
        nb,
        timeout=timeout,
        store_widget_state=True,  # nb.metadata.widgets: the sliders show on opening
        kernel_name=KERNEL_NAME,
        resources={"metadata": {"path": str(path.parent.resolve())}},
        record_timing=record_timing,
        on_cell_start=on_cell_start,
        on_notebook_start=on_notebook_start,
        # the kernel's own log (e.g. "running over TCP without encryption" on every start) is
        # noise here: cell errors arrive as messages and are reported below
        extra_arguments=["--IPKernelApp.log_level=CRITICAL"],
    )
    try:
        client.execute(**({"env": {**os.environ, **env}} if env else {}))
    except CellExecutionError as exc:
        idx = current["index"]
        last = _last_line(exc.traceback) or f"{exc.ename}: {exc.evalue}"
        raise NotebookError(_cell_message(path, nb, idx, f"raised {last}")) from exc
    except Exception as exc:  # timeout, dead kernel, kernel that cannot start
        idx = current["index"]
        what = f"{type(exc).__name__}: {_last_line(str(exc))}"
        if idx is None:
            raise NotebookError(f"{path.name}: could not run ({what})") from exc
        raise NotebookError(_cell_message(path, nb, idx, f"failed with {what}")) from exc
    if record_reads is not None:
        nb.metadata[READS_KEY] = _take_reads(nb)
    return nb


def _slice_waits(kc, step_s: float = POLL_SLICE_S) -> None:
    """Make the kernel client wait for shell and IOPub messages in short slices.

    nbclient waits for a cell's reply with one poll lasting the whole cell timeout. We saw
    (rarely, on a busy machine) that poll miss its wake-up and return only at the timeout, with
    the reply waiting all along: a 4 s notebook took 305 s and no error. Polling in slices of
    ``step_s`` bounds the cost of a missed wake-up; the overall timeouts are unchanged.
    """
    from queue import Empty

    for channel in (kc.shell_channel, kc.iopub_channel):
        original = channel.get_msg

        async def get_msg(timeout=None, _original=original):
            deadline = None if timeout is None else time.monotonic() + timeout
            while True:
                left = step_s if deadline is None else deadline - time.monotonic()
                try:
                    return await _original(timeout=max(0.0, min(step_s, left)))
                except Empty:
                    if deadline is not None and time.monotonic() >= deadline:
                        raise

        channel.get_msg = get_msg


def _last_line(text) -> str:
    if isinstance(text, list | tuple):
        text = "\n".join(text)
    lines = [ln.strip() for ln in _ANSI.sub("", str(text or "")).splitlines() if ln.strip()]
    return lines[-1] if lines else ""


def _cell_message(path: Path, nb, idx: int, what: str) -> str:
    cell = nb.cells[idx]
    first = next((ln for ln in cell.source.splitlines() if ln.strip()), "").strip()
    # the cells a run added are not the file's: number as the file does
    added = sum(_added(c) for c in nb.cells[:idx])
    if INJECTED_TAG in cell.get("metadata", {}).get("tags", []):
        return f"{path.name}: the parameters set by the run {what}\n  ({first[:80]!r})"
    if READS_TAG in cell.get("metadata", {}).get("tags", []):
        return f"{path.name}: recording what it read of the car {what}\n  ({first[:80]!r})"
    n = idx - added
    return f"{path.name}: cell {n} {what}\n  (cell {n} starts with: {first[:80]!r})"


#: Notebook metadata key of what the workbook records in a notebook: ``{"execute_s": s}``, how
#: long it took when last executed in place (:func:`execute_in_place`).
METADATA_KEY = "ridelib"
#: :func:`execute_in_place` keeps the recorded time unless the new one is this factor and
#: :data:`EXPECTED_SLACK_S` off (a re-run of an unchanged notebook leaves the file as it was).
EXPECTED_BAND = 1.5
EXPECTED_SLACK_S = 2.0


def expected_seconds(nb) -> float | None:
    """How long notebook ``nb`` took when last executed in place (None: not recorded)."""
    t = nb.metadata.get(METADATA_KEY, {}).get("execute_s")
    return float(t) if isinstance(t, int | float) and t > 0 else None


def execute_in_place(paths=None, *, notebooks_dir=None) -> list[Path]:
    """Re-execute notebooks in place, in order (default: every notebook), for committing.

    Each notebook is written atomically only after it ran without error, without nbclient's
    timing metadata (re-running an unchanged notebook gives a small diff), with the time it took
    in ``metadata.ridelib.execute_s`` (whole seconds, kept while within a factor
    :data:`EXPECTED_BAND` or :data:`EXPECTED_SLACK_S`: the report starts the longest notebooks
    first) and **with** the ipywidgets state (``nb.metadata.widgets``, recorded by nbclient):
    JupyterLab then shows each slider cell's sliders and figure (ipympl's canvas keeps its last
    image in the state) when the notebook is opened, before it is run. Each slider cell's output
    also carries a static PNG of the figure at its start values (:func:`ridelib.widgets.show`)
    for viewers without the widget state. The offline report drops the state and uses
    precomputed frames.
    """
    import nbformat

    todo = [Path(p) for p in paths] if paths else notebooks(notebooks_dir)
    for p in todo:
        if p.suffix != ".ipynb" or not p.is_file():
            raise ValueError(f"notebook {str(p)!r} is not an existing .ipynb file")
    t_all = time.perf_counter()
    for i, p in enumerate(todo, 1):
        print(f"[{i}/{len(todo)}] executing {p.name} ...", flush=True)
        t0 = time.perf_counter()
        nb = execute(p, record_timing=False)
        took, recorded = time.perf_counter() - t0, expected_seconds(nb)
        if recorded is None or (abs(took - recorded) > EXPECTED_SLACK_S and not
                                recorded / EXPECTED_BAND <= took <= recorded * EXPECTED_BAND):
            nb.metadata[METADATA_KEY] = {"execute_s": max(1, round(took))}
        text = nbformat.writes(nb)
        atomic_write_text(p, text if text.endswith("\n") else text + "\n")  # as nbformat.write
        print(f"      {p.name} written in {time.perf_counter() - t0:.1f} s", flush=True)
    print(f"executed {len(todo)} notebook(s) in {time.perf_counter() - t_all:.1f} s")
    return todo


def slowest_cell(nb) -> tuple[int, float] | None:
    """(index, seconds) of the slowest cell, from nbclient's timing metadata; the index is the
    cell's in the notebook's file (0-based), not counting the cell a run added."""
    best = None
    cells = [c for c in nb.cells if INJECTED_TAG not in c.get("metadata", {}).get("tags", [])]
    for i, cell in enumerate(cells):
        t = cell.get("metadata", {}).get("execution", {})
        try:
            a = _dt.datetime.fromisoformat(t["iopub.execute_input"].replace("Z", "+00:00"))
            b = _dt.datetime.fromisoformat(t["shell.execute_reply"].replace("Z", "+00:00"))
        except (KeyError, ValueError, AttributeError):
            continue
        if best is None or (b - a).total_seconds() > best[1]:
            best = (i, (b - a).total_seconds())
    return best


def prepare_kernel_side() -> None:
    """Import, in the main thread, what the notebook worker threads would import lazily.

    A module that the worker is half-way through importing is already in ``sys.modules``;
    matplotlib peeks there for IPython and then calls ``IPython.get_ipython`` on a partially
    initialised module (seen: "partially initialized module 'IPython' has no attribute
    'get_ipython'"). Looking the kernel up here imports jupyter_client's lazy parts (which import
    IPython) and fails early, with a clear message, if the kernel is not installed.
    """
    import IPython  # noqa: F401  (ipykernel's dependency: always there with the kernel)
    import jupyter_client.provisioning  # noqa: F401
    import nbclient  # noqa: F401
    import nbclient.exceptions  # noqa: F401
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel

    try:
        import psutil  # noqa: F401  (jupyter_client imports it when it stops a kernel)
    except ImportError:
        pass

    try:
        KernelSpecManager().get_kernel_spec(KERNEL_NAME)
    except NoSuchKernel as exc:
        raise ValueError(f"no Jupyter kernel named {KERNEL_NAME!r}: install it with "
                         "`python -m ipykernel install --sys-prefix --name python3` "
                         "(`make` does this)") from exc


def default_workers() -> int:
    """Notebooks the report runs at once: one per core (the main thread's frames share them;
    a kernel waits on its cells' own work, so the cores stay busy)."""
    return max(1, os.cpu_count() or 1)


class Runner:
    """Executes notebooks in ``workers`` threads, each notebook in its own kernel.

    The kernels are separate processes: several notebooks run side by side, and the main
    thread draws slider frames meanwhile. :meth:`abort` stops a failed build quickly: it kills
    the running kernels (those this runner started) and cancels the notebooks still queued.
    """

    def __init__(self, parameters: dict | None = None, workers: int | None = None, *,
                 record_reads=None, env: dict | None = None):
        from concurrent.futures import ThreadPoolExecutor

        self.parameters = parameters
        self.record_reads = record_reads
        self.workers = default_workers() if workers is None else int(workers)
        # the kernels' environment: this one's, one BLAS thread each when side by side, ``env``
        self.env = {**(ONE_THREAD_ENV if self.workers > 1 else {}), **(env or {})}
        if self.workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers!r}")
        prepare_kernel_side()
        self._pool = ThreadPoolExecutor(max_workers=self.workers,
                                        thread_name_prefix="ridelib-notebook")
        self._kms = []
        self._lock = threading.Lock()
        self._stop = False

    def submit(self, label: str, path: Path, expected: str = ""):
        """Queue notebook ``path`` (``expected``: what to expect, printed as it starts, e.g.
        ``"last build: 12 s"``); the future gives ``(notebook node, seconds, reads)``, reads
        the record of what it read of the car (``record_reads``; None when not asked)."""
        return self._pool.submit(self._run, label, path, expected)

    def _run(self, label, path, expected=""):
        if self._stop:
            raise NotebookError(f"{path.name}: not run (build stopped)")
        print(f"{label} {path.name}: executing ...{f' ({expected})' if expected else ''}",
              flush=True)
        t0 = time.perf_counter()
        nb = execute(path, started=self._started, parameters=self.parameters,
                     env=self.env or None, record_reads=self.record_reads)
        return nb, time.perf_counter() - t0, nb.metadata.pop(READS_KEY, None)

    def _started(self, km):
        with self._lock:
            self._kms.append(km)
        if self._stop:
            raise NotebookError("build stopped")

    def abort(self):
        self._stop = True
        with self._lock:
            kms = list(self._kms)
        for km in kms:
            proc = getattr(getattr(km, "provisioner", None), "process", None)
            if proc is not None and proc.poll() is None:
                proc.kill()
        self._pool.shutdown(wait=True, cancel_futures=True)

    def close(self):
        self._pool.shutdown(wait=True)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.abort()
        self.close()
        return False
