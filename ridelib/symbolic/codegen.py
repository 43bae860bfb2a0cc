"""Turn sympy expressions into a plain numpy module (no sympy needed to import it).

A symbolic module defines ``generated()`` returning a list of :class:`Function`; this module
renders them, with common-subexpression elimination, into ``ridelib/_generated/<name>.py``.
"""

from __future__ import annotations

import dataclasses
import importlib
from pathlib import Path

import sympy as sp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.precedence import PRECEDENCE

GENERATED_DIR = Path(__file__).resolve().parent.parent / "_generated"


@dataclasses.dataclass
class Function:
    """A numeric function to generate.

    Parameters
    ----------
    name : str
        Python name of the function.
    args : list of sympy.Symbol
        Positional arguments, in order.
    expr : sympy.Expr or sympy.Matrix or tuple of sympy.Expr
        What the function returns. A Matrix is returned as a nested numpy array, a tuple as
        a tuple.
    doc : str
        Docstring of the generated function (units!).
    """

    name: str
    args: list
    expr: object
    doc: str


class _Printer(NumPyPrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": False, "inline": True})

    def _print_Pow(self, expr, rational=False):
        # x**(3/2) is numpy's power(), some 10 x a multiply and a square root on the slider
        # crank's (cylinders, samples) arrays: print it as x*sqrt(x) (equal to rounding)
        base, exp = expr.as_base_exp()
        if exp.is_Rational and exp.q == 2 and abs(exp.p) == 3:
            b = self.parenthesize(base, PRECEDENCE["Mul"])
            prod = f"({b}*sqrt({self._print(base)}))"   # one operand, wherever it stands
            return prod if exp.p > 0 else f"(1/{prod})"
        return super()._print_Pow(expr, rational=rational)


def _render_function(fn: Function) -> str:
    printer = _Printer()
    if isinstance(fn.expr, sp.MatrixBase):
        exprs = list(fn.expr)
        shape = fn.expr.shape
        kind = "matrix"
    elif isinstance(fn.expr, tuple | list):
        exprs = list(fn.expr)
        kind = "tuple"
    else:
        exprs = [fn.expr]
        kind = "scalar"
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_x"), optimizations="basic")
    argnames = ", ".join(printer.doprint(a) for a in fn.args)
    lines = [f"def {fn.name}({argnames}):", f'    """{fn.doc}"""']
    for sym, e in subs:
        lines.append(f"    {printer.doprint(sym)} = {printer.doprint(e)}")
    # Broadcast every entry (constants too) to the common shape of the inputs; an entry
    # that holds every input (after the common subexpressions) has that shape already, and
    # the extra array operations were a fifth of a torque's cost
    defined, memo = dict(subs), {}

    def inputs(e):
        out = set()
        for sym in e.free_symbols:
            if sym not in defined:
                out.add(sym)
            else:
                if sym not in memo:
                    memo[sym] = inputs(defined[sym])
                out |= memo[sym]
        return out

    if kind == "matrix":  # small parameter matrices: every entry through the shared zero
        missing = [list(fn.args)] * len(reduced)
    else:
        missing = [[a for a in fn.args if a not in inputs(e)] for e in reduced]
    if any(len(m) == len(fn.args) > 0 for m in missing):   # constants: one shared zero
        lines.append("    _z = 0.0 * (" + " + ".join(printer.doprint(a) for a in fn.args) + ")")

    def broadcast(m):
        if not m:
            return ""
        if len(m) == len(fn.args):
            return " + _z"
        return " + 0.0 * " + "(" * (len(m) > 1) + " + ".join(printer.doprint(a) for a in m) \
            + ")" * (len(m) > 1)

    outs = [printer.doprint(e) + broadcast(m) for e, m in zip(reduced, missing, strict=True)]
    if kind == "scalar":
        lines.append(f"    return {outs[0]}")
    elif kind == "tuple":
        lines.append("    return (" + ", ".join(outs) + ",)")
    else:
        rows, cols = shape
        body = ",\n        ".join(
            "[" + ", ".join(outs[r * cols + c] for c in range(cols)) + "]" for r in range(rows)
        )
        lines.append(f"    return numpy.array([\n        {body}\n    ])")
    return "\n".join(lines) + "\n"


def render_module(name: str) -> str:
    """Source text of ``ridelib/_generated/<name>.py`` from ``ridelib.symbolic.<name>``."""
    mod = importlib.import_module(f"ridelib.symbolic.{name}")
    header = (
        f'"""Generated from ridelib/symbolic/{name}.py by `python -m ridelib.symbolic`.\n\n'
        "Do not edit: change the derivation and regenerate. tests/test_foundation.py checks\n"
        'that this file matches the derivation.\n"""\n\n'
        "import numpy\n"
        "from numpy import *  # noqa: F403 - printed expressions use bare numpy names\n\n"
    )
    funcs = [_render_function(fn) for fn in mod.generated()]
    return header + "\n\n".join(funcs)


def write_all(names=None) -> list[Path]:
    """Regenerate the named (default: all) generated modules; return the written paths."""
    from ridelib._io import atomic_write_text
    from ridelib.symbolic import GENERATED_MODULES

    out = []
    for name in names or GENERATED_MODULES:
        path = GENERATED_DIR / f"{name}.py"
        atomic_write_text(path, render_module(name))
        out.append(path)
    return out
