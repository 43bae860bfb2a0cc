"""The BLAS's threads, limited where more of them only wait (threadpoolctl).

With a process or kernel per core, or products too small to split, a second BLAS thread waits
for a descheduled one: on the busy 2-core machine small products took 10x longer with two,
and a 0.5 s notebook cell took 20 s. :func:`threads` is the one way ridelib limits them: the
frequency response's widest products, the Monte Carlo's worker processes, the report's build.
"""

from __future__ import annotations

import contextlib

_CONTROLLER = {}


def threads(n: int | None):
    """Context limiting the BLAS to ``n`` threads, or doing nothing when ``n`` is None or
    threadpoolctl is not installed (the controller is made once)."""
    if n is None:
        return contextlib.nullcontext()
    if "controller" not in _CONTROLLER:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:                                   # pragma: no cover
            _CONTROLLER["controller"] = None
        else:
            _CONTROLLER["controller"] = ThreadpoolController()
    ctl = _CONTROLLER["controller"]
    return contextlib.nullcontext() if ctl is None else ctl.limit(limits=n, user_api="blas")
