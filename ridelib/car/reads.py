"""What a process read of its cars: which of their parts, and which files of a car folder.

The offline report keys each notebook's page by what the notebook read
(:mod:`ridelib.report.cache`): a value changed in the car folder runs again only the notebooks
that read the part holding it. For that the report's kernel calls :func:`start` before the
notebook's first cell and prints :func:`report_json` after its last. Off otherwise: nothing
here runs in a user's kernel.

**Parts** are the fields of :class:`ridelib.car.Car` (``engine``, ``driveline``, ``body``,
``front_axle``, ..., ``cushion``, ``name``, ``is_paper_car``), recorded per car folder and
variant when a car's attribute is read. What reads every value records :data:`ALL`: the
provenance (every value's record) as a whole, :meth:`Car.digest` (the key of results stored on
disk, computed by another process; of some parts, those) and pickling (a process pool's worker
reads what it wants); :meth:`Car.parameters` of a group and :meth:`Car.parameter` record the
group's part and its records (:data:`PROVENANCE` + group). Comparing and hashing cars (a kept
result looked up), making one (:meth:`Car.load`, the checks of ``__post_init__``) and copying
one (:meth:`Car.with_values`) record nothing: the values a result is computed from are read when
it is computed. The driveline chain (``car.chain``, made from the driveline and the engine's
cylinders) records both.

**Files** are those a notebook opens itself below the car folder it runs for (an audit hook,
PEP 578, sees every ``open``), outside :meth:`Car.load`, whose reads are the parts'.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import json
import os
import sys
import threading

#: A read of every part.
ALL = "*"
#: The prefix of a read of one group's records (unit, status, source, range):
#: ``"provenance:driveline"`` (:meth:`Car.parameters` of a group, :meth:`Car.parameter`).
PROVENANCE = "provenance:"
#: The prefix of the line :func:`report_json` prints.
MARK = "ridelib-reads:"

_lock = threading.Lock()
_local = threading.local()
_state: dict | None = None      # {"folder": abs path, "parts": set, "files": set}


def start(folder) -> None:
    """Record from now on the parts of cars read and the files opened below ``folder``.
    Once per process (a second call with another folder is refused)."""
    global _state
    folder = os.path.abspath(os.fspath(folder))
    if _state is not None:
        if _state["folder"] != folder:
            raise ValueError(f"reads already recorded for {_state['folder']!r}, not {folder!r}")
        return
    from .car import Car

    _state = {"folder": folder, "parts": set(), "files": set()}
    _install(Car)
    sys.addaudithook(_audit)


def recording() -> bool:
    """Whether :func:`start` was called in this process."""
    return _state is not None


def report() -> dict:
    """What was read so far: ``{"parts": [[folder, variant, part], ...], "files": [path, ...]}``
    (sorted; folders and files absolute)."""
    if _state is None:
        raise ValueError("no reads recorded: ridelib.car.reads.start(folder) was not called")
    with _lock:
        return {"parts": sorted(list(p) for p in _state["parts"]),
                "files": sorted(_state["files"])}


def report_json() -> str:
    """:func:`report` as one line, ``MARK`` + JSON (what the report's last cell prints)."""
    return MARK + json.dumps(report(), separators=(",", ":"))


def from_output(text: str) -> dict | None:
    """The record in a cell's printed ``text`` (:func:`report_json`), or None."""
    for line in text.splitlines():
        if line.startswith(MARK):
            return json.loads(line[len(MARK):])
    return None


@contextlib.contextmanager
def _paused(kind: str):
    n = getattr(_local, kind, 0)
    setattr(_local, kind, n + 1)
    try:
        yield
    finally:
        setattr(_local, kind, n)


def _record(car, part: str) -> None:
    if getattr(_local, "parts", 0):
        return
    folder = object.__getattribute__(car, "folder")
    # a car made in code has no folder: recorded as "", which no key can be made of
    key = (os.path.abspath(folder) if folder else "", object.__getattribute__(car, "variant"),
           part)
    with _lock:
        _state["parts"].add(key)


def _install(Car) -> None:
    """The hooks on our own class: attribute reads recorded, key and copy methods not."""
    fields = {f.name for f in dataclasses.fields(Car)} - {"folder", "variant"}
    get = object.__getattribute__

    def __getattribute__(self, name):
        if name in fields:
            _record(self, ALL if name == "provenance" else name)
        elif name == "chain":       # made from the driveline and the engine's cylinders
            _record(self, "driveline")
            _record(self, "engine")
        return get(self, name)

    def field_of(group: str) -> str:
        from .car import _DRIVELINE_FIELDS, _ENGINE_FIELDS

        return ("engine" if group in _ENGINE_FIELDS else
                "driveline" if group in _DRIVELINE_FIELDS else group)

    def hooked(method, reads=None, pause=("parts",)):
        # ``method`` recording the parts ``reads(self, ...)`` names, then run with the
        # ``pause`` kinds of record off (what it reads inside is not the caller's read)
        @functools.wraps(method)
        def call(*args, **kw):
            for part in (reads(*args, **kw) if reads else ()):
                _record(args[0], part)
            with contextlib.ExitStack() as stack:
                for kind in pause:
                    stack.enter_context(_paused(kind))
                return method(*args, **kw)
        return call

    def of_group(group):  # a documented value with its record: its part and its group's
        return [ALL] if group is None else [field_of(group), PROVENANCE + group]

    Car.__getattribute__ = __getattribute__
    # __post_init__ only checks the parts' types (and makes the chain, recorded when read)
    for name in ("__eq__", "__hash__", "with_values", "__post_init__"):
        setattr(Car, name, hooked(Car.__dict__[name]))
    Car.parameters = hooked(Car.__dict__["parameters"],
                            lambda self, group=None: of_group(group))
    Car.parameter = hooked(Car.__dict__["parameter"],
                           lambda self, path: of_group(str(path).split(".")[0]))
    Car.digest = hooked(Car.__dict__["digest"],
                        lambda self, parts=None: [ALL] if parts is None else parts)
    Car.__getstate__ = hooked(Car.__dict__["__getstate__"], lambda self: [ALL])
    Car.load = classmethod(hooked(Car.__dict__["load"].__func__, pause=("parts", "files")))


def _audit(event: str, args) -> None:
    if event != "open" or _state is None or getattr(_local, "files", 0):
        return
    path = args[0] if args else None
    if isinstance(path, bytes | str | os.PathLike):
        p = os.path.abspath(os.fsdecode(path))
        if p.startswith(_state["folder"] + os.sep):
            with _lock:
                _state["files"].add(p)
