"""Results of functions of a frequency grid, kept: numpy arrays are not hashable.

A slider that moves the seat along the car, or the speed, asks the same half car and seat
for the same receptances on the same quadrature grid at every position: solving them was
half of a seat position's compute. :func:`on_grid` keeps the last few, keyed on the grid's
bytes and the other (hashable: frozen dataclasses, floats) arguments.
"""

from __future__ import annotations

import functools

import numpy as np


def on_grid(maxsize: int = 8):
    """Decorator: cache ``fn(freq_hz, *args) -> ndarray`` per grid and arguments.

    The grid is compared by value (its bytes, shape); ``args`` must be hashable, else the
    call is not cached. The kept result is read-only (it is shared); ``cache_clear`` clears.
    """
    def decorate(fn):
        @functools.lru_cache(maxsize=maxsize)
        def kept(key: bytes, shape: tuple, *args):
            out = fn(np.frombuffer(key, dtype=float).reshape(shape), *args)
            out.setflags(write=False)
            return out

        @functools.wraps(fn)
        def call(freq_hz, *args):
            f = np.asarray(freq_hz, dtype=float)
            try:
                hash(args)
            except TypeError:
                return fn(f, *args)
            return kept(f.tobytes(), f.shape, *args)

        call.cache_clear = kept.cache_clear
        call.cache_info = kept.cache_info
        return call
    return decorate
