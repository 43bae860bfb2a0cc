"""The notebooks' checked outputs against the report's own run of them: nbval's check without
running the notebooks a second time.

``make test`` compares, for every cell marked ``# NBVAL_CHECK_OUTPUT``, the outputs stored in
the notebook file with a fresh run under another BLAS kernel (nbval ``--nbval-lax``, see the
Makefile). ``make report`` has just run every notebook fresh: when it ran them under that
same kernel (``OPENBLAS_CORETYPE``, recorded in ``.build.json``) and they are still current
(the notebook, the code and data and the values it read of the car unchanged,
:meth:`ridelib.report.cache.State.reusable_page`), the report's run is compared instead
(:func:`check`), by nbval's rules (:func:`comparable`); the notebooks without a current run
are left to nbval. The report keeps its runs in the store (:mod:`ridelib.store`'s folder,
``executed/``), outside the report folder.
"""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from . import paths

#: The marker of a compared cell (nbval's, in a comment line of the cell).
MARK = "NBVAL_CHECK_OUTPUT"
#: What nbval leaves out of a comparison (its ``skip_compare`` without ``--nbdime``).
SKIPPED = frozenset({"metadata", "traceback", "prompt_number", "output_type", "name",
                     "execution_count", "application/vnd.jupyter.widget-view+json",
                     "image/png", "image/jpeg"})
#: The car the notebooks run for by default (their parameters cell): a report of another car
#: prints other numbers, and is not compared.
DEFAULT_CAR = (paths.REPO / "data" / "cars" / "paper").resolve()
#: A line overwritten after a carriage return (what nbval drops from a stream; its backspace
#: rule never applies: its loop starts with the lengths equal).
_CARRIAGE_RETURN = re.compile(r"^.*\r(?=[^\n])", re.M)


def coretype() -> str:
    """The OpenBLAS kernel this process was told to use (``OPENBLAS_CORETYPE``; "" = its own)."""
    return os.environ.get("OPENBLAS_CORETYPE", "")


def executed_path(stem: str, input_hash: str) -> Path | None:
    """Where the report keeps its run of notebook ``stem`` with inputs ``input_hash`` (None:
    the store is off)."""
    from .. import store

    folder = store.root()
    return None if folder is None else folder / "executed" / f"{stem}-{input_hash[:24]}.ipynb"


def keep(nb, stem: str, input_hash: str) -> str | None:
    """Keep the report's run ``nb`` of notebook ``stem`` (its cells as in the file: the cell
    the run added after the parameters cell taken out), in place of an older run of it;
    return where, or None."""
    import nbformat

    from .._io import atomic_write_text
    from .run import INJECTED_TAG

    path = executed_path(stem, input_hash)
    if path is None:
        return None
    copy = nbformat.from_dict(nb)
    copy.cells = [c for c in copy.cells
                  if INJECTED_TAG not in c.get("metadata", {}).get("tags", [])]
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, nbformat.writes(copy))
    for old in path.parent.glob(f"{stem}-*.ipynb"):   # one run a notebook: the store stays small
        if old != path:
            old.unlink(missing_ok=True)
    return str(path)


def checked(cell) -> bool:
    """Whether nbval compares ``cell``'s outputs under ``--nbval-lax`` (a comment line
    ``# NBVAL_CHECK_OUTPUT``)."""
    return cell.cell_type == "code" and any(
        ln.strip().startswith("#") and ln.strip().lstrip("#").strip() == MARK
        for ln in cell.source.splitlines())


def comparable(outputs) -> dict:
    """A cell's outputs as nbval compares them: the streams of one name joined (a line
    overwritten after a carriage return dropped), then every key of every output -- a MIME
    type's data by its type -- except :data:`SKIPPED`, as the list of its values in order."""
    streams: dict = {}
    flat: dict = {}
    for out in outputs:
        if out.get("output_type") == "stream":
            name = out.get("name", "stdout")
            if name in streams:
                streams[name]["text"] += out.get("text", "")
                continue
            streams[name] = entry = {"stream": name, "text": out.get("text", "")}
            flat.setdefault(f"stream:{name}", []).append(entry)
            continue
        for key, value in out.items():
            if key in SKIPPED:
                continue
            items = value.items() if key == "data" else [(key, value)]
            for k, v in items:
                if k not in SKIPPED:
                    flat.setdefault(k, []).append(v)
    for entry in streams.values():
        entry["text"] = _CARRIAGE_RETURN.sub("", entry["text"])
    return {k: [v["text"] if isinstance(v, dict) and "stream" in v else v for v in vals]
            for k, vals in flat.items()}


def differences(reference, run) -> list[str]:
    """Where notebook ``run`` (executed) differs from ``reference`` (the file) in its compared
    cells: one line per cell (its index, the first differing key), empty when they agree."""
    ref_cells, run_cells = list(reference.cells), list(run.cells)
    if [c.source for c in ref_cells] != [c.source for c in run_cells]:
        return ["the run's cells are not the notebook's"]
    found = []
    for i, (a, b) in enumerate(zip(ref_cells, run_cells, strict=True)):
        if b.cell_type == "code" and any(o.get("output_type") == "error"
                                         for o in b.get("outputs", [])):
            found.append(f"cell {i}: raised in the run")
        if not checked(a):
            continue
        x, y = comparable(a.get("outputs", [])), comparable(b.get("outputs", []))
        if x != y:
            key = next((k for k in sorted(set(x) | set(y)) if x.get(k) != y.get(k)), "?")
            found.append(f"cell {i}: {key}: file {x.get(key)!r} != run {y.get(key)!r}")
    return found


def check(report_dir, notebooks, *, kernel: str) -> tuple[list[Path], list[str]]:
    """Compare each of ``notebooks`` with the report's run of it in ``report_dir``.

    Returns ``(unchecked, failures)``: the notebooks with no current run of the notebooks'
    own car (:data:`DEFAULT_CAR`) made under ``OPENBLAS_CORETYPE=kernel`` (for nbval to run),
    and one line per difference found.
    """
    import nbformat

    from . import cache

    report_dir = Path(report_dir)
    doc = cache.read_state(report_dir)
    unchecked, failures = [], []
    # the notebooks' own car (their parameters cell's default), under the same BLAS kernel
    if doc.get("coretype") != kernel or doc.get("car_folder") != str(DEFAULT_CAR):
        return [Path(p) for p in notebooks], failures
    state = cache.State(report_dir, "", [], page_digest=cache.code_and_data_digest(
        car_folder=doc["car_folder"], car_listing_only=True))
    for p in map(Path, notebooks):
        entry = state.reusable_page(p.stem, state.input_hash(p))
        run = Path(entry["executed"]) if entry and entry.get("executed") else None
        if run is None or not run.is_file() or sha256(run) != entry.get("executed_sha256"):
            unchecked.append(p)
            continue
        for line in differences(nbformat.read(p, as_version=4), nbformat.read(run, 4)):
            failures.append(f"{p.name}: {line}")
    return unchecked, failures


def sha256(path: Path) -> str:
    """The SHA-256 of a file (a kept run is compared only if unchanged)."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def main(argv=None) -> int:
    """``python -m ridelib recheck [--report DIR] [--kernel K] NOTEBOOK ...``: print the
    notebooks left for nbval (space-separated) on stdout, the differences on stderr; exit 1
    when there are differences."""
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m ridelib recheck",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("notebooks", nargs="*", help="default: every notebook")
    ap.add_argument("--report", default=str(paths.REPO / "reports"), help="report folder")
    ap.add_argument("--kernel", default=coretype(),
                    help="the OPENBLAS_CORETYPE the run must have had (default this one's)")
    args = ap.parse_args(argv)
    from .run import notebooks as all_notebooks

    nbs = [Path(p) for p in args.notebooks] or all_notebooks()
    unchecked, failures = check(args.report, nbs, kernel=args.kernel)
    done = len(nbs) - len(unchecked)
    for line in failures:
        print(line, file=sys.stderr)
    print(f"== {done} notebook(s) checked against the report's run of them "
          f"({len(failures)} difference(s)), {len(unchecked)} left for nbval", file=sys.stderr)
    print(" ".join(str(p) for p in unchecked))
    return 1 if failures else 0

