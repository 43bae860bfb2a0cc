"""Skip unchanged notebooks: ``<report>/.build.json`` records what each notebook's page was
made from.

A notebook's page depends on the notebook file, on the code and data it imports or reads --
``ridelib/**/*.py``, the report's templates, ``data/**`` (the car folder the report is for
excepted) -- and on what it read of that car folder. That last part is recorded while it runs
(:mod:`ridelib.car.reads`): the parts of the cars it read (``body``, ``cushion``, ... of the
folder and of each variant it loaded) and the files of the folder it opened itself. The page
is copied instead of run again when the notebook, the code and data, the names of the car
folder's files (a variant added or removed) and the current values of what it read are
unchanged (:func:`values_digest`); a change elsewhere in the car folder leaves it alone. The
figure files depend on ``ridelib``, ``data`` and the whole car. (``jupyter-cache`` keys on
the code cells alone and so would reuse an output after a change to ``ridelib`` or ``data``.)
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from . import paths

SCHEMA = "ridelib.report/2"
STATE_FILE = ".build.json"
#: What a notebook's output can depend on besides the notebook itself (globs below the root).
INPUTS = ("ridelib/**/*.py", "ridelib/report/templates/*", "data/**/*")


def _files_digest(h, root: Path, files) -> None:
    for p in sorted(files):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())


def _car_files(car_folder) -> list[Path]:
    car = Path(car_folder)
    return [q for q in car.rglob("*") if q.is_file()]


def code_and_data_digest(root=None, car_folder=None, *, car_listing_only: bool = False) -> str:
    """Digest of the :data:`INPUTS` files below ``root`` (the repository) and of every file of
    ``car_folder``: names and contents. ``car_listing_only``: of the car folder only the
    names of its files, and the :data:`INPUTS` without them (what a notebook read of the
    car is keyed by :func:`values_digest`)."""
    root = Path(root) if root is not None else paths.REPO
    files = {p for pattern in INPUTS for p in root.glob(pattern)
             if p.is_file() and "__pycache__" not in p.parts}
    h = hashlib.sha256()
    if car_folder is None:
        _files_digest(h, root, files)
        return h.hexdigest()
    car = Path(car_folder).resolve()
    own = _car_files(car)
    if car_listing_only:
        _files_digest(h, root, files - set(own))
        h.update(b"car files\0")
        for p in sorted(own):
            h.update(p.relative_to(car).as_posix().encode() + b"\0")
        return h.hexdigest()
    _files_digest(h, root, files)
    h.update(b"car\0")
    _files_digest(h, car, own)
    return h.hexdigest()


def input_hash(notebook, code_digest: str | None = None) -> str:
    """Hash of a notebook's inputs: the file and :func:`code_and_data_digest`."""
    code_digest = code_digest or code_and_data_digest()
    h = hashlib.sha256(Path(notebook).read_bytes())
    h.update(code_digest.encode())
    return h.hexdigest()


def values_digest(record) -> str | None:
    """Digest of the current values of what a notebook read (``record``, from
    :func:`ridelib.car.reads.report`): each part it read of each car folder and variant, as
    the folder says now, and the contents of each file it opened. None when no digest can be
    made (no record, a car made in code, a folder or variant gone): the page runs again."""
    from ..car import Car
    from ..car.car import _canonical
    from ..car.reads import ALL, PROVENANCE

    if not isinstance(record, dict):
        return None
    h = hashlib.sha256()
    by_car: dict = {}
    for folder, variant, part in record.get("parts", []):
        by_car.setdefault((folder, variant), set()).add(part)
    try:
        for (folder, variant), parts in sorted(by_car.items()):
            if not folder:
                return None
            car = Car.load(folder, variant or None)
            h.update(f"{folder}\0{variant}\0".encode())
            for part in sorted(parts):
                if part == ALL:
                    value = car.digest() + _canonical(dict(car.provenance)) + repr(
                        (car.name, car.is_paper_car))
                elif part.startswith(PROVENANCE):
                    group = part[len(PROVENANCE):] + "."
                    value = _canonical({k: v for k, v in car.provenance.items()
                                        if k.startswith(group)})
                else:
                    value = _canonical(getattr(car, part))
                h.update(f"{part}\0{value}\0".encode())
        for f in record.get("files", []):
            h.update(f.encode() + b"\0")
            h.update(hashlib.sha256(Path(f).read_bytes()).digest() if os.path.isfile(f)
                     else b"missing")
    except (OSError, ValueError, TypeError):
        return None
    return h.hexdigest()


class State:
    """The ``.build.json`` of this build, and what the previous one in ``out`` recorded.

    This build's record holds, per notebook, its input hash, page title and execution time,
    and the digest and names of the figure files. ``force`` ignores the previous record.
    """

    def __init__(self, out, digest: str, figure_names: list[str], *, force: bool = False,
                 page_digest: str | None = None):
        self.out, self.digest, self.figure_names = Path(out), digest, list(figure_names)
        # with a page digest (the car folder by its file names) pages are keyed by their reads
        self.page_digest, self.by_reads = page_digest or digest, page_digest is not None
        self.previous = {} if force else read_state(self.out)
        self.doc = {"schema": SCHEMA, "notebooks": {},
                    "figures": {"digest": digest, "names": self.figure_names}}

    def input_hash(self, notebook) -> str:
        return input_hash(notebook, self.page_digest)

    def reusable_page(self, stem: str, hash_: str) -> dict | None:
        """The previous entry of notebook ``stem`` if its inputs (and the values of what it
        read of the car, :func:`values_digest`) are unchanged and its page ``out/<stem>.html``
        and the style sheets it links exist."""
        from .pages import linked_styles

        prev = self.previous.get("notebooks", {}).get(stem, {})
        page = self.out / f"{stem}.html"
        ok = prev.get("hash") == hash_ and page.is_file() and all(
            (self.out / css).is_file() for css in linked_styles(page.read_text(encoding="utf-8")))
        if ok and self.by_reads:  # keyed by what it read of the car
            ok = prev.get("values") is not None and values_digest(prev.get("reads")) == \
                prev["values"]
        return prev if ok else None

    def reusable_figures(self) -> bool:
        """Whether the figure files in ``out/figures`` were drawn from the same code and data."""
        old = self.previous.get("figures", {})
        return (old.get("digest") == self.digest and old.get("names") == self.figure_names
                and all((self.out / "figures" / f"{n}.{ext}").is_file()
                        for n in self.figure_names for ext in ("png", "pdf")))

    def last_execute_s(self, stem: str) -> float | None:
        """How long notebook ``stem`` took to execute in the previous build (None: unknown)."""
        t = self.previous.get("notebooks", {}).get(stem, {}).get("execute_s")
        return float(t) if isinstance(t, int | float) else None

    def record(self, stem: str, entry: dict) -> None:
        self.doc["notebooks"][stem] = entry

    def note(self, **facts) -> None:
        """Facts of this build as a whole (its car folder, the BLAS kernel it ran under)."""
        self.doc.update(facts)

    def write(self, folder) -> None:
        (Path(folder) / STATE_FILE).write_text(json.dumps(self.doc, indent=2) + "\n")


def read_state(report_dir) -> dict:
    """The ``.build.json`` of the report in ``report_dir`` ({} if none, or of another schema)."""
    try:
        state = json.loads((Path(report_dir) / STATE_FILE).read_text())
    except (OSError, ValueError):
        return {}
    return state if state.get("schema") == SCHEMA else {}
