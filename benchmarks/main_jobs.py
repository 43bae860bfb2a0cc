"""Benchmark: the README's main jobs as a user runs them, and where their time goes (issue 25).

Each job is a command in a fresh process, timed by the wall clock, with the load average
before and after:

* **report, cold** -- ``python -m ridelib report --force`` into a new folder with an empty
  store (``RIDELIB_CACHE`` a new folder): what a clean clone's ``make report`` costs once its
  venv is built (the venv, about 60 s, is not counted);
* **report, cold, --jobs 1** -- the same with the notebooks one after another (the build
  before the notebooks ran side by side);
* **report, warm** -- the same command again without ``--force``: nothing changed;
* **report, one value changed** -- a copy of the paper's car folder reported once, one value
  of its ``car.toml`` changed and reported again, twice: the sprung mass +1 % (every page
  shows the car's sprung mass: every notebook runs again) and then the seat cushion's
  stiffness +5 % (only the notebooks that read the cushion): what a user editing their car
  waits for;
* **summary** cold (empty store) and warm;
* with ``--test`` (about 10 min): ``make report`` then ``make test`` as CI runs them (the
  notebooks checked against the report's runs), and ``make test`` without a current report
  (nbval runs every notebook), each with an empty store.

The profile of the cold report: per notebook its execution time (the report's
``.build.json``), per slider figure its frames' time (the report's log), the summary's
sections. Speed is measured here, never asserted in tests.

Run: ``.venv/bin/python benchmarks/main_jobs.py [--test] [--no-write]`` (writes the
``main_jobs`` section of ``benchmarks/results.md``).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import _common as c  # noqa: E402

PY = sys.executable
PAPER = c.ROOT / "data" / "cars" / "paper"
#: The issue's targets (s).
TARGETS = {"report, cold": 90.0, "report, warm": 10.0, "summary, warm": 5.0,
           "make test (pytest + nbval)": 180.0}


def _run(args, env=None, cwd=c.ROOT) -> tuple[float, str, tuple, tuple]:
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    proc = subprocess.run(args, capture_output=True, text=True, cwd=cwd,
                          env={**os.environ, **(env or {})})
    dt = time.perf_counter() - t0
    out = proc.stdout + proc.stderr
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, args))} failed ({proc.returncode}):\n"
                           + out[-3000:])
    print(f"  {' '.join(map(str, args[2:] if args[0] == PY else args))}: {dt:.1f} s", flush=True)
    return dt, out, load0, os.getloadavg()


def _load(a, b) -> str:
    return f"{a[0]:.1f} -> {b[0]:.1f}"


def _frames(log: str) -> list[tuple[str, int, float]]:
    return [(m[1], int(m[2]), float(m[3]))
            for m in re.finditer(r"frames (\S+): (\d+) frames .*? in ([0-9.]+) s", log)]


def _sections(log: str) -> list[tuple[str, float]]:
    return [(m[1], float(m[2])) for m in re.finditer(r"summary section (\S+)\s+([0-9.]+) s",
                                                    log)]


def run(with_test: bool = False) -> str:
    stamp = c.stamp()  # the start: the jobs' loads are in the table
    print(stamp, flush=True)
    rows, notes = [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        env = {"RIDELIB_CACHE": str(tmp / "store"), "CI": "true"}
        rep = tmp / "reports"
        cold = _run([PY, "-m", "ridelib", "report", "--car", str(PAPER), "--out", str(rep),
                     "--force"], env)
        build = json.loads((rep / ".build.json").read_text())
        # the same cold build with the notebooks one after another (as before #25 item 3)
        serial = _run([PY, "-m", "ridelib", "report", "--car", str(PAPER), "--out",
                       str(tmp / "serial"), "--force", "--jobs", "1"],
                      {**env, "RIDELIB_CACHE": str(tmp / "store_serial")})
        size_mb = sum(p.stat().st_size for p in rep.rglob("*") if p.is_file()) / 1e6
        rows.append(["report, cold", cold[0], _load(cold[2], cold[3]),
                     f"{size_mb:.1f} MB; store empty, new folder"])
        rows.append(["report, cold, one notebook at a time (--jobs 1)", serial[0],
                     _load(serial[2], serial[3]), "store empty, new folder"])
        warm = _run([PY, "-m", "ridelib", "report", "--car", str(PAPER), "--out", str(rep)],
                    env)
        reused = warm[1].count("unchanged, skipped")
        rows.append(["report, warm", warm[0], _load(warm[2], warm[3]),
                     f"{reused} notebook page(s) reused"])
        car = tmp / "my_car"
        shutil.copytree(PAPER, car)
        rep2 = tmp / "my_report"
        _run([PY, "-m", "ridelib", "report", "--car", str(car), "--out", str(rep2)], env)
        for key, factor, what in (("sprung_mass_kg", 1.01, "sprung mass +1 %"),
                                  ("kc_n_per_m", 1.05, "seat cushion stiffness +5 %")):
            _scale_value(car / "car.toml", key, factor)
            one = _run([PY, "-m", "ridelib", "report", "--car", str(car), "--out", str(rep2)],
                       env)
            redone = re.findall(r"\] (\d\d)_\w+\.ipynb: executing \.\.\.", one[1])
            rows.append([f"report, one value changed ({what})", one[0], _load(one[2], one[3]),
                         f"{len(redone)} notebook(s) executed again"
                         + (f" ({', '.join(sorted(redone))})" if redone else "")])
        s_env = {"RIDELIB_CACHE": str(tmp / "store2")}
        s_cold = _run([PY, "-m", "ridelib", "summary", "--out", str(tmp / "s.json")], s_env)
        s_warm = _run([PY, "-m", "ridelib", "summary", "--out", str(tmp / "s.json")], s_env)
        rows.append(["summary, cold", s_cold[0], _load(s_cold[2], s_cold[3]), "store empty"])
        rows.append(["summary, warm", s_warm[0], _load(s_warm[2], s_warm[3]),
                     "the Monte Carlo read from the store"])
    if with_test:
        # the README's commands as CI runs them (.ci/run: make report, then make test), each
        # with its own empty store; then make test alone, as on a clean clone without a report
        # (nbval runs every notebook)
        with tempfile.TemporaryDirectory() as tmp:
            ci = {"RIDELIB_CACHE": str(Path(tmp) / "ci"), "CI": "true"}
            rep = _run(["make", "report"], ci)
            rows.append(["make report (CI: empty store, the previous reports/ replaced)",
                         rep[0], _load(rep[2], rep[3]), ""])
            t = _run(["make", "test"], ci)
            left = re.search(r"(\d+) left for nbval", t[1])
            rows.append(["make test (pytest + nbval)", t[0], _load(t[2], t[3]),
                         "after make report, as CI runs it (lint included): "
                         + (f"{left[1]} notebook(s) left for nbval" if left else "?")])
            alone = _run(["make", "test"], {"RIDELIB_CACHE": str(Path(tmp) / "none"),
                                            "CI": "true"})
            rows.append(["make test without a current report", alone[0],
                         _load(alone[2], alone[3]), "empty store: nbval runs every notebook"])
    table = [[name, f"{dt:.1f}", f"{TARGETS[name]:g}" if name in TARGETS else "-",
              ("yes" if dt <= TARGETS[name] else "**no**") if name in TARGETS else "-", load,
              note] for name, dt, load, note in rows]
    nb_rows = [[stem, f"{e['execute_s']:.1f}"] for stem, e in build["notebooks"].items()
               if "execute_s" in e]
    fr_rows = [[name, str(n), f"{dt:.1f}"] for name, n, dt in _frames(cold[1])]
    sec_rows = [[name, f"{dt:.2f}"] for name, dt in _sections(cold[1]) if dt >= 0.05]
    t_nb = sum(float(r[1]) for r in nb_rows)
    t_fr = sum(float(r[2]) for r in fr_rows)
    t_sec = sum(dt for _, dt in _sections(cold[1]))
    notes.append(f"Cold report: the notebooks' execution times add up to {t_nb:.1f} s (they "
                 f"run side by side, a kernel per core, the longest first); meanwhile a thread "
                 f"writes the summary ({t_sec:.1f} s, mostly waiting for its Monte Carlo's "
                 f"processes) and the main thread draws the slider frames ({t_fr:.1f} s) and "
                 f"the figure files and exports each page when its notebook ran.")
    return "\n".join([
        "## The main jobs (benchmarks/main_jobs.py)", "", stamp, "",
        c.md_table(["job", "wall s", "target s", "met", "load (1 min)", "note"], table), "",
        *notes, "",
        "Notebook execution in the cold report (s):", "",
        c.md_table(["notebook", "execute s"], nb_rows), "",
        "Slider frames in the cold report:", "",
        c.md_table(["figure", "frames", "s"], fr_rows), "",
        "Summary sections of the cold report taking 0.05 s or more:", "",
        c.md_table(["section", "s"], sec_rows)])


def _scale_value(toml: Path, key: str, factor: float) -> None:
    """Multiply the first ``key = { value = X`` of ``toml`` by ``factor``."""
    text = toml.read_text()
    new, n = re.subn(rf"({key} = \{{ value = )([0-9.eE+-]+)",
                     lambda m: f"{m[1]}{float(m[2]) * factor:.6g}", text, count=1)
    if n != 1:
        raise RuntimeError(f"{toml}: no {key} value to change")
    toml.write_text(new)


def main(argv=None) -> int:
    return c.cli("main_jobs", lambda a: run(a.test),
                 [(("--test",), {"action": "store_true", "help": "time make test's parts too"})],
                 argv)


if __name__ == "__main__":
    sys.exit(main())
