"""Skip unchanged notebooks: ``<report>/.build.json`` records a hash of each notebook's inputs.

A notebook's page depends on the notebook file and on everything it imports or reads:
``ridelib/**/*.py``, the report's templates, ``data/**`` and the car folder it runs for (which
may live outside ``data/``). The previous build's hash of those, per notebook, says whether its
page can be copied instead of executing it again; the figure files depend on ``ridelib``,
``data`` and the car only. (``jupyter-cache`` keys on the code
cells alone and so would reuse an output after a change to ``ridelib`` or ``data``.)
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

from . import paths

SCHEMA = "ridelib.report/1"
STATE_FILE = ".build.json"
#: What a notebook's output can depend on besides the notebook itself (globs below the root).
INPUTS = ("ridelib/**/*.py", "ridelib/report/templates/*", "data/**/*")


def code_and_data_digest(root=None, car_folder=None) -> str:
    """Digest of the :data:`INPUTS` files below ``root`` (the repository) and of every file of
    ``car_folder``: names and contents."""
    root = Path(root) if root is not None else paths.REPO
    files = {p for pattern in INPUTS for p in root.glob(pattern)
             if p.is_file() and "__pycache__" not in p.parts}
    h = hashlib.sha256()
    for p in sorted(files):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(hashlib.sha256(p.read_bytes()).digest())
    if car_folder is not None:
        car = Path(car_folder)
        h.update(b"car\0")
        for p in sorted(q for q in car.rglob("*") if q.is_file()):
            h.update(p.relative_to(car).as_posix().encode())
            h.update(b"\0")
            h.update(hashlib.sha256(p.read_bytes()).digest())
    return h.hexdigest()


def input_hash(notebook, code_digest: str | None = None) -> str:
    """Hash of a notebook's inputs: the file and :func:`code_and_data_digest`."""
    code_digest = code_digest or code_and_data_digest()
    h = hashlib.sha256(Path(notebook).read_bytes())
    h.update(code_digest.encode())
    return h.hexdigest()


class State:
    """The ``.build.json`` of this build, and what the previous one in ``out`` recorded.

    This build's record holds, per notebook, its input hash, page title and execution time,
    and the digest and names of the figure files. ``force`` ignores the previous record.
    """

    def __init__(self, out, digest: str, figure_names: list[str], *, force: bool = False):
        self.out, self.digest, self.figure_names = Path(out), digest, list(figure_names)
        self.previous = {} if force else _read(self.out / STATE_FILE)
        self.doc = {"schema": SCHEMA, "notebooks": {},
                    "figures": {"digest": digest, "names": self.figure_names}}

    def input_hash(self, notebook) -> str:
        return input_hash(notebook, self.digest)

    def reusable_page(self, stem: str, hash_: str) -> dict | None:
        """The previous entry of notebook ``stem`` if its inputs are unchanged and its page
        ``out/<stem>.html`` and the style sheets it links exist."""
        from .pages import linked_styles

        prev = self.previous.get("notebooks", {}).get(stem, {})
        page = self.out / f"{stem}.html"
        ok = prev.get("hash") == hash_ and page.is_file() and all(
            (self.out / css).is_file() for css in linked_styles(page.read_text(encoding="utf-8")))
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

    def write(self, folder) -> None:
        (Path(folder) / STATE_FILE).write_text(json.dumps(self.doc, indent=2) + "\n")


def _read(path: Path) -> dict:
    try:
        state = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return state if state.get("schema") == SCHEMA else {}
