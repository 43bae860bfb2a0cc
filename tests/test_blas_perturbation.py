"""``make test`` runs nbval under another BLAS kernel than the machine's own.

The committed notebook outputs were executed with the committing machine's kernel; nbval
re-executes them with ``OPENBLAS_CORETYPE`` forced to a generic kernel, so every compared
number must print the same under another round-off (as on a user's CPU). This test fails when
the Makefile no longer applies the perturbation or when it no longer reaches OpenBLAS (a numpy
built without runtime kernel selection would ignore the variable silently).
"""

from __future__ import annotations

import os
import platform
import re
import subprocess
import sys
from pathlib import Path

MAKEFILE = Path(__file__).resolve().parent.parent / "Makefile"
PROBE = ("import numpy, threadpoolctl; print([i.get('architecture') for i in "
         "threadpoolctl.threadpool_info() if i['internal_api'] == 'openblas'][0])")


def _kernel(env=None) -> str:
    return subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                          check=True, env=env).stdout.strip()


def test_make_test_runs_nbval_under_the_perturbation():
    text = MAKEFILE.read_text()
    assert re.search(r"^BLAS_PERTURBATION := OPENBLAS_CORETYPE=\$\(PERTURBED_KERNEL\)$", text,
                     re.M)
    assert re.search(r"^NBVAL := \$\(BLAS_PERTURBATION\) \$\(BIN\)/python -m pytest .*--nbval",
                     text, re.M), "make test runs nbval without the BLAS perturbation"
    # the report's runs, compared instead of nbval's, are made under it too
    assert re.search(r"^\t\$\(BIN\)/python -m ridelib report .*--notebook-blas "
                     r"\$\(PERTURBED_KERNEL\)$", text, re.M), \
        "make report runs the notebooks without the BLAS perturbation"
    assert re.search(r"\$\(BLAS_PERTURBATION\) \$\(BIN\)/python -m ridelib recheck", text), \
        "make test compares the report's runs without the perturbation"


def test_the_forced_kernel_reaches_openblas_and_differs_from_the_own():
    kernel = "ARMV8" if platform.machine() in ("aarch64", "arm64") else "Prescott"
    own = _kernel()
    forced = _kernel({**os.environ, "OPENBLAS_CORETYPE": kernel})
    # OpenBLAS names the kernel it runs (Prescott runs as "Katmai"): it must not be the own one
    assert forced and forced != own, (
        f"OPENBLAS_CORETYPE={kernel} runs {forced!r}, the machine's own kernel is {own!r}: "
        "the perturbation changes nothing")
