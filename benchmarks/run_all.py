"""Run every benchmark and write benchmarks/results.md (``make bench``).

The header (machine, BLAS, versions, date, load caveat) is rewritten; each benchmark
script replaces its own section (see ``_common.write_section``).

Run: ``.venv/bin/python benchmarks/run_all.py [--quick]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _common as c  # noqa: E402
import frequency_response  # noqa: E402
import latency  # noqa: E402


def header(elapsed_s: float | None = None) -> str:
    info = c.machine()
    rows = [[k, v] for k, v in info.items()]
    lines = [
        "# ridelib benchmarks",
        "",
        "Written by `benchmarks/run_all.py` (`make bench`); each section by its own script "
        "(`benchmarks/frequency_response.py`, `benchmarks/latency.py`). Speed is measured "
        "here, never asserted in tests; accuracy is also tested in "
        "`tests/test_frequency_response_accuracy.py`.",
        "",
        "**Load caveat:** the machine is shared (other engineers run notebooks, tests and "
        "calibrations on the same 2 cores while these run): every time is a median of "
        "repeated runs, the load average is given per section, and numbers can move by 2x "
        "between runs. With two OpenBLAS threads on two busy cores a thread that loses its "
        "core stalls a product (4-18 ms calls instead of 0.03-0.4 ms were seen), which is "
        "why ridelib's evaluator uses one BLAS thread (see the frequency-response notes); "
        "it is also timed with the BLAS threads left alone.",
        "",
        c.md_table(["machine", ""], rows),
    ]
    if elapsed_s is not None:
        lines += ["", f"All benchmarks took {elapsed_s:.0f} s."]
    return "\n".join(lines)


def headline() -> str:
    """The targets of the issue, each with what this run measured."""
    fr, lat = frequency_response.MEASURED, latency.MEASURED
    lines = ["## Headline (this run)", ""]
    for label, (route, defl, econd, cond) in fr["route"].items():
        big = [N for (lb, N, _m) in fr["timing"] if lb == label and N >= 10_000]
        parts = []
        for N in sorted(set(big)):
            d = fr["timing"][label, N, "ridelib"]
            free = fr["timing"][label, N, frequency_response.THREADS_FREE]
            ctn = fr["timing"][label, N, "python-control (numpy)"][0]
            cts = fr["timing"].get((label, N, "python-control + slycot"), (float("nan"),))[0]
            parts.append(
                f"N = {N:,}: **{d[0]:.2f} us/freq** (min {d[1]:.2f}; {free[0]:.2f} with the "
                f"BLAS threads left alone); python-control {ctn:.1f} us (numpy) / "
                f"{cts:.1f} us (slycot) -> **x{ctn / d[0]:.0f}** / x{cts / d[0]:.0f}")
        acc = fr["accuracy"].get((label, "ridelib"))
        tb, tw, tc = fr["fixed"][label]
        lines.append(
            f"- **{label}**: route {route}" + (f" ({defl} poles deflated)" if defl else "")
            + f", eigenvector condition {econd:.2g} -> transform condition {cond:.2g}. "
            + "; ".join(parts)
            + f". Fixed cost: {tc * 1e6:.0f} us per call, construction {tb * 1e3:.1f} ms "
            f"(fresh model) / {tw * 1e3:.2f} ms (cached decomposition). "
            + (f"Accuracy vs mpmath: max {acc[0]:.1e} (at {acc[1]:g} Hz), max {acc[2]:.1e} "
               f"over {frequency_response.FMIN_HZ}-200 Hz." if acc else ""))
    if lat:
        lines.append(
            f"- **Latency**: {lat['figures']} slider figures timed; `import ridelib` "
            f"{lat['import_s'] * 1e3:.0f} ms, with every submodule "
            f"{lat['import_all_s'] * 1e3:.0f} ms, sympy imported: {lat['sympy']}; "
            f"`python -m ridelib summary` {lat['summary_s']:.1f} s. Missed: "
            + ("; ".join(lat["misses"]) if lat["misses"] else "none") + ".")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="smaller N, fewer moves")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    c.write_section("header", header())
    c.write_section("frequency_response", frequency_response.run(args.quick))
    c.write_section("latency", latency.run(6 if args.quick else 20))
    c.write_section("header", header(time.perf_counter() - t0) + "\n\n" + headline())
    print(f"wrote {c.RESULTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
