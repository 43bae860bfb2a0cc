"""File output that is never half-written and never touches ``data/``."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

#: Repository folder holding the immutable input data.
DATA_DIR = Path(__file__).resolve().parent.parent / "data"


def data_path(*parts: str) -> Path:
    """Path of a shipped input file below ``data/``."""
    return DATA_DIR.joinpath(*parts)


def _refuse_data_dir(path: Path, overwrite_data: bool) -> None:
    try:
        inside = path.resolve().is_relative_to(DATA_DIR)
    except OSError:
        inside = False
    if inside and path.exists() and not overwrite_data:
        raise ValueError(
            f"refusing to overwrite {path}: files under data/ are inputs and are never "
            "overwritten by a run; write elsewhere or delete the file by hand first"
        )


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write_bytes(path, payload: bytes, *, overwrite_data: bool = False) -> Path:
    """Write ``payload`` to ``path`` through a temporary file in the same folder and a rename.

    Raises
    ------
    ValueError
        If the folder cannot be created or written, or ``path`` is an existing file
        under ``data/``.
    """
    path = Path(path)
    _refuse_data_dir(path, overwrite_data)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as exc:
        raise ValueError(f"cannot write {path}: {exc.strerror or exc}") from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give what open() would
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path, text: str, **kw) -> Path:
    """Text version of :func:`atomic_write_bytes` (UTF-8, ``\\n`` line ends)."""
    return atomic_write_bytes(path, text.encode("utf-8"), **kw)


def atomic_write_json(path, obj, **kw) -> Path:
    """Write ``obj`` as indented JSON, atomically."""
    return atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=False) + "\n", **kw)
