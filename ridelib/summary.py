"""Headline numbers of the reproduction, computed straight from ridelib.

Each physics module registers a *section* with :func:`section`; ``python -m ridelib summary``
evaluates every section and writes one JSON document. Keys carry SI units in their names
(``_hz``, ``_m_s2``, ``_nm``); arrays become nested lists.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable

import numpy as np

from ._io import atomic_write_json

_SECTIONS: dict[str, Callable[[], dict]] = {}

#: Modules that register sections; imported on first use so ``import ridelib`` stays light.
SECTION_MODULES = (
    "ridelib.engine",
    "ridelib.driveline",
    "ridelib.vehicle",
    "ridelib.quarter_car",
    "ridelib.ride",
    "ridelib.claims",
    "ridelib.beyond",
)


def section(name: str):
    """Decorator: register ``func() -> dict`` as summary section ``name``."""

    def register(func):
        if name in _SECTIONS and _SECTIONS[name] is not func:
            raise ValueError(f"summary section {name!r} is registered twice")
        _SECTIONS[name] = func
        return func

    return register


def _load_sections() -> None:
    for mod in SECTION_MODULES:  # each registers itself on import
        importlib.import_module(mod)


def to_jsonable(obj):
    """Convert numpy scalars/arrays (and nested containers of them) to plain JSON types."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, float) and not np.isfinite(obj):
        return None
    return obj


def sections() -> list[str]:
    """Names of the registered sections, in registration order."""
    _load_sections()
    return list(_SECTIONS)


def compute(names: list[str] | None = None, *, verbose: bool = False) -> dict:
    """Evaluate the named sections (all by default) and return the summary document."""
    _load_sections()
    names = list(_SECTIONS) if names is None else names
    for n in names:
        if n not in _SECTIONS:
            raise ValueError(f"unknown summary section {n!r}; known: {list(_SECTIONS)}")
    doc: dict = {"schema": "ridelib.summary/1", "sections": names}
    for n in names:
        t0 = time.perf_counter()
        doc[n] = to_jsonable(_SECTIONS[n]())
        if verbose:
            print(f"  summary section {n:<14s} {time.perf_counter() - t0:6.2f} s", flush=True)
    return doc


def write(path, names: list[str] | None = None, *, verbose: bool = False) -> dict:
    """Compute the summary and write it atomically to ``path``; return the document."""
    doc = compute(names, verbose=verbose)
    atomic_write_json(path, doc)
    return doc
