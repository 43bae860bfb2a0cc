"""Command line: ``python -m ridelib summary --car DIR --out FILE``, ``report --car DIR --out
DIR2``, ``traces --car DIR --out DIR2`` and ``execute``.

``--car`` is a car folder (``data/cars/paper``, the paper's car, is what the workbook ships as
the reproduction; ``data/cars/mazda6_gg_18`` a second car; a copy of either, edited, is your
own). The summary and the report are computed for that car at the paper's operating point.
"""

from __future__ import annotations

import argparse
import sys
import time

from ._io import data_path

#: The car folder the commands use unless told another (the paper's car).
DEFAULT_CAR = data_path("cars", "paper")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m ridelib", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p_sum = sub.add_parser("summary", help="compute headline numbers into a JSON file")
    p_sum.add_argument("--car", default=str(DEFAULT_CAR),
                       help="car folder (default: the paper's car, data/cars/paper)")
    p_sum.add_argument("--variant", help="a value set of the car folder's variants/")
    p_sum.add_argument("--out", default="reports/summary.json", help="output JSON path")
    p_sum.add_argument("--section", action="append", help="only this section (repeatable)")
    p_rep = sub.add_parser("report", help="execute every notebook and export HTML reports")
    p_rep.add_argument("--car", default=str(DEFAULT_CAR),
                       help="car folder (default: the paper's car, data/cars/paper)")
    p_rep.add_argument("--out", default="reports", help="report folder")
    p_rep.add_argument("--force", action="store_true", help="rebuild unchanged notebooks too")
    p_rep.add_argument("--jobs", type=int, help="notebooks executed at once (default: one per "
                       "core)")
    p_rep.add_argument("--notebook-blas", metavar="CORETYPE",
                       help="the notebooks' kernels run OpenBLAS's CORETYPE kernel (make report: "
                       "make test's perturbation, so that make test compares these runs)")
    p_tr = sub.add_parser("traces", help="write a car's synthetic pressure files (its cycle "
                          "model at full fidelity) into a folder")
    p_tr.add_argument("--car", default=str(DEFAULT_CAR),
                      help="car folder (default: the paper's car, data/cars/paper)")
    p_tr.add_argument("--out", required=True, help="folder for pressure_<rpm>rpm.csv")
    p_tr.add_argument("--rpm", type=float, action="append", help="speed (repeatable; default "
                      "the paper's 1000, 2000, 3000)")
    p_tr.add_argument("--seed", type=int, default=None, help="seed of the cycle draws "
                      "(default the cycle model's)")
    p_chk = sub.add_parser("recheck", help="compare the notebooks' checked outputs with the "
                           "report's run of them (make test); print those left for nbval")
    p_chk.add_argument("notebooks", nargs="*", help="notebook paths (default: all)")
    p_chk.add_argument("--report", default="reports", help="report folder")
    p_chk.add_argument("--kernel", help="the OPENBLAS_CORETYPE the runs must have had "
                       "(default this process's)")
    p_exe = sub.add_parser("execute", help="re-execute notebooks in place (for committing)")
    p_exe.add_argument("notebooks", nargs="*", help="notebook paths (default: all)")
    args = parser.parse_args(argv)

    try:
        if args.command == "summary":
            from .car import Car, OperatingPoint
            from .reproduction import summary

            t0 = time.perf_counter()
            car = Car.load(args.car, args.variant)
            summary.write(args.out, car, OperatingPoint.paper(), args.section, verbose=True)
            print(f"wrote {args.out} ({car.name}) in {time.perf_counter() - t0:.2f} s")
        elif args.command == "report":
            from . import report

            report.build(args.car, args.out, force=args.force, jobs=args.jobs,
                         notebook_blas=args.notebook_blas)
        elif args.command == "recheck":
            from .report import recheck

            return recheck.main([*args.notebooks, "--report", args.report]
                                + ([] if args.kernel is None else ["--kernel", args.kernel]))
        elif args.command == "traces":
            from . import engine
            from .car import Car

            car = Car.load(args.car)
            if car.engine.cycle is None:
                raise ValueError(f"--car {args.car}: its engine has no cycle model "
                                 "(engine.toml [cycle]): no synthetic traces to write")
            for p in engine.write_synthetic_traces(args.out, car.engine.geometry,
                                                   car.engine.cycle,
                                                   args.rpm or engine.PAPER_RPM, args.seed):
                print(f"wrote {p}")
        elif args.command == "execute":
            from . import report

            report.execute_in_place(args.notebooks or None)
    except ValueError as exc:
        print(f"ridelib {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except report_error() as exc:  # pragma: no cover - formatting only
        print(f"ridelib {args.command}: error: {exc}", file=sys.stderr)
        return 1
    return 0


def report_error():
    try:
        from .report import NotebookError
    except ImportError:  # nbclient absent: no report errors can occur
        return ()
    return NotebookError


if __name__ == "__main__":
    sys.exit(main())
