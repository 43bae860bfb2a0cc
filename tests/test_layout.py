"""The house plan (ARCHITECTURE.md), checked: import direction, no cycles, module size, each
paper number written once, and the summary unchanged by the move to this layout."""

from __future__ import annotations

import ast
import json
import math
import re
from pathlib import Path

import pytest

from ridelib import paper

ROOT = Path(__file__).resolve().parent.parent
PKG = ROOT / "ridelib"

#: Rank of each part of ridelib: a module may import only modules of equal or lower rank.
#: Within the models the order is the data flow of the paper (engine -> driveline -> vehicle
#: -> verdict). Every module must be listed (a new one gets its place here and in
#: ARCHITECTURE.md).
RANKS = {
    # foundation
    "ridelib": 0, "ridelib._checks": 0, "ridelib._io": 0, "ridelib._memo": 0,
    "ridelib._lazy": 0, "ridelib.params": 0, "ridelib.units": 0, "ridelib.paper": 0,
    "ridelib.store": 0, "ridelib._blas": 0,
    "ridelib._generated": 0,
    # toolkit: lumped models, signal tools, calibration, the standards (the same for every car)
    "ridelib.lumped": 10, "ridelib.spectra": 10, "ridelib.calibration": 10,
    "ridelib.standards": 10,
    # the engine (geometry, cycle model, pressure files, torques) and the car
    "ridelib.engine": 20, "ridelib.car": 25,
    # models: the physical models of one car, in the order of the paper's data flow
    "ridelib.models": 30, "ridelib.models.engine_response": 31, "ridelib.models.vehicle": 32,
    # studies: assessments, sweeps, orders, sensitivity, uncertainty
    "ridelib.studies": 40, "ridelib.studies.runup": 41, "ridelib.studies.comfort": 41,
    "ridelib.studies.seat_ride": 42, "ridelib.studies.suspension": 42,
    "ridelib.studies.uncertainty": 43,
    # the reproduction
    "ridelib.reproduction": 50,
    # presentation
    "ridelib.plotting": 60,
    "ridelib.figures": 70,
    "ridelib.widgets": 80, "ridelib.report": 80,
    # the command line may call anything
    "ridelib.__main__": 90,
}
#: The sympy derivation: imports only the foundation; nothing numeric imports it (``import
#: ridelib`` needs no sympy: the numeric side uses the generated code).
DERIVE = "ridelib.symbolic"
#: Pairs (importer, imported) forbidden although the ranks allow them.
FORBIDDEN = {("ridelib.widgets", "ridelib.report"), ("ridelib.report", "ridelib.widgets")}
PHYSICS_MAX_RANK = 49
#: The one import that may run upward: a result's ``plot`` method draws itself through
#: ridelib.plotting (python-control's ``.plot()``), imported when the method is called.
PLOT_METHODS = ("plot",)
PRESENTATION = ("ridelib.reproduction", "ridelib.plotting", "ridelib.figures", "ridelib.widgets",
                "ridelib.report")


def _module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PKG.rglob("*.py") if "__pycache__" not in p.parts}


def _imports(name: str, path: Path, known: set[str], *, plot_methods: bool = False) -> set[str]:
    """ridelib modules imported anywhere in ``path`` (module level and inside functions; the
    imports of ridelib.plotting inside a ``plot`` method only with ``plot_methods``)."""
    is_pkg = path.name == "__init__.py"
    package = name if is_pkg else name.rpartition(".")[0]
    out = set()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    skip = set()
    if not plot_methods:
        for fn in ast.walk(tree):
            if isinstance(fn, ast.FunctionDef) and fn.name in PLOT_METHODS:
                skip |= {id(n) for n in ast.walk(fn) if isinstance(n, ast.ImportFrom | ast.Import)}
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.Import):
            for a in node.names:
                if a.name.split(".")[0] == "ridelib":
                    out.add(a.name)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            if mod.split(".")[0] != "ridelib":
                continue
            for a in node.names:
                sub = f"{mod}.{a.name}"
                out.add(sub if sub in known else mod)
    return out - {name}


def test_plot_methods_import_only_plotting():
    """The exemption is for drawing: a ``plot`` method imports ridelib.plotting and nothing
    else above its own layer."""
    mods = _modules()
    known = set(mods)
    for name, path in mods.items():
        extra = _imports(name, path, known, plot_methods=True) - _imports(name, path, known)
        assert all(d.startswith("ridelib.plotting") for d in extra), (name, extra)


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    known = set(mods)
    return {name: _imports(name, path, known) for name, path in mods.items()}


def _part(name: str) -> str:
    """The key of RANKS (or DERIVE) a module belongs to: its longest listed prefix."""
    best = None
    for key in (*RANKS, DERIVE):
        # "ridelib" itself is the package's __init__ only, not a prefix of every module
        inside = name == key or (key != "ridelib" and name.startswith(key + "."))
        if inside and (best is None or len(key) > len(best)):
            best = key
    if best is None:
        raise AssertionError(f"{name} is in no layer of tests/test_layout.py RANKS")
    return best


def test_every_module_has_a_layer():
    for name in _modules():
        _part(name)
    with pytest.raises(AssertionError, match="no layer"):
        _part("ridelib.not_listed")


def test_imports_run_downward_only():
    bad = []
    for name, deps in _graph().items():
        src = _part(name)
        for dep in deps:
            dst = _part(dep)
            if src == dst:
                continue
            if dst == DERIVE and src != DERIVE:
                bad.append(f"{name} -> {dep}: the numeric side never imports the derivation")
            elif src == DERIVE:
                if RANKS.get(dst, 99) > 0:
                    bad.append(f"{name} -> {dep}: the derivation imports only the foundation")
            elif (src, dst) in FORBIDDEN:
                bad.append(f"{name} -> {dep}: forbidden pair")
            elif RANKS[dst] > RANKS[src]:
                bad.append(f"{name} (rank {RANKS[src]}) -> {dep} (rank {RANKS[dst]}): upward")
    assert not bad, "\n".join(sorted(bad))


def test_physics_imports_no_presentation_or_reproduction():
    # The headline rule of the house plan, spelled out (implied by the ranks above).
    for name, deps in _graph().items():
        if _part(name) != DERIVE and RANKS.get(_part(name), 99) <= PHYSICS_MAX_RANK:
            assert not [d for d in deps if d.startswith(PRESENTATION)], name


def test_plotting_never_imports_widgets_figures_or_report():
    for name, deps in _graph().items():
        if name.startswith("ridelib.plotting"):
            assert not [d for d in deps if d.startswith(("ridelib.widgets", "ridelib.figures",
                                                         "ridelib.report"))], name


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_cycle_anywhere():
    assert _cycles(_graph()) == []


def test_cycle_finder_finds_a_cycle():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_relative_imports_resolve_to_submodules(tmp_path):
    known = {"ridelib.engine", "ridelib.engine.cycle", "ridelib.engine.geometry",
             "ridelib.paper"}
    f = tmp_path / "cycle.py"
    f.write_text("from . import geometry\nfrom .. import paper\nfrom ..engine import x\n")
    assert _imports("ridelib.engine.cycle", f, known) == {
        "ridelib.engine.geometry", "ridelib.paper", "ridelib.engine"}


MAX_LINES = 600


def test_no_module_over_600_lines():
    long = {name: n for name, p in _modules().items()
            if not name.startswith("ridelib._generated")
            and (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert not long, f"modules over {MAX_LINES} lines: {long}"


def _number_patterns() -> dict[float, re.Pattern]:
    out = {}
    for v in paper.DISTINCTIVE:
        forms = {f"{v:g}", repr(v)}
        if v < 1e-3:  # 64e-6 is also written 64e-6 / 64e-06 / 6.4e-05
            mant, exp = f"{v:e}".split("e")
            m = float(mant)
            forms |= {f"{m * 10:g}e{int(exp) - 1}", f"{m * 10:g}e{int(exp) - 1:03d}",
                      f"{m:g}e{int(exp)}", f"{m:g}e{int(exp):03d}"}
        alt = "|".join(re.escape(s) for s in sorted(forms))
        # Not inside a longer number or a format spec ("8.33", "18.3", "{x:8.3f}").
        out[v] = re.compile(rf"(?<![\w.:])(?:{alt})(?!\w)")
    return out


def _sources():
    """(label, text) of every ridelib module but paper.py and the generated code, and of
    every notebook cell's source (code and prose, not outputs)."""
    for name, p in _modules().items():
        if name in ("ridelib.paper",) or name.startswith("ridelib._generated"):
            continue
        yield str(p.relative_to(ROOT)), p.read_text(encoding="utf-8")
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for i, cell in enumerate(json.loads(nb.read_text(encoding="utf-8"))["cells"]):
            yield f"{nb.name} cell {i}", "".join(cell["source"])


def test_paper_numbers_are_typed_only_in_paper_py():
    pats = _number_patterns()
    hits = [f"{label}: {m.group(0)}" for label, text in _sources()
            for pat in pats.values() for m in pat.finditer(text)]
    assert not hits, "paper numbers typed outside ridelib/paper.py:\n" + "\n".join(hits)


def test_paper_number_patterns_find_what_they_should():
    pats = _number_patterns()
    text = "f = 50.76 Hz; 150.765; 64e-6; x50.76; 3.996; {t:8.3f}; 8.33"
    found = [m.group(0) for p in pats.values() for m in p.finditer(text)]
    assert sorted(found) == ["3.996", "50.76", "64e-6"]


REFERENCE = ROOT / "tests" / "reference" / "summary_before_car.json"
#: Keys of the summary before the car folders (issue 24) whose values changed on purpose, with
#: the reason; every other key of it must keep its value for the paper's car. (Path prefixes
#: of ``_compare``.)
CHANGED_ON_PURPOSE = {
    "/schema": "ridelib.summary/2: the document of a car (its car and operating_point sections)",
    "/driveline14_plausible/calibrated/k14": "the tyre-to-ground spring is the tyre's tread "
    "stiffness x R^2: the plausible fit's calibrated value is now "
    "tread_longitudinal_stiffness_n_per_m (300 000 N/m x 0.09 = the 27 000 N m/rad listed "
    "before, exactly)",
    "/uncertainty": "the Monte Carlo samples the car's own values by path (the tread "
    "stiffness, the axles' springs for the quarter car), through the model functions "
    "every other section uses",
    "/claims/driveline_frf_peaks/robustness": "from that Monte Carlo",
    "/claims/shuffle_in_2_8_hz/robustness": "from that Monte Carlo",
    "/claims/excitation_orders/robustness": "from that Monte Carlo",
    "/claims/resonance_amplifies_line/robustness": "from that Monte Carlo",
    "/claims/vehicle_body_modes/robustness": "from that Monte Carlo",
    "/claims/quarter_car_frequencies/robustness": "from that Monte Carlo",
    "/claims/vertical_above_iso/robustness": "from that Monte Carlo",
    "/claims/longitudinal_under_iso/robustness": "from that Monte Carlo",
    "/claims/eq10_rms/robustness": "from that Monte Carlo",
    "/claims/eq6_b_sign/robustness": "from that Monte Carlo",
}


#: A peak refined by a parabola through three dB values on a flat, weakly damped top (the
#: 108.6 Hz body mode, grid step 10 mHz) moves by a few 1e-9 with last-bit differences of
#: |G| between BLAS builds and thread counts (seen: 108.62942093 -> 108.62942125); such keys
#: are held to 1e-7 (11 uHz there), every other number to 1e-9.
PEAK_REL_TOL = 1e-7


def _compare(ref, new, path, out):
    if isinstance(ref, dict):
        for k, v in ref.items():
            if k not in new:
                out.append(f"{path}/{k}: missing")
            else:
                _compare(v, new[k], f"{path}/{k}", out)
    elif isinstance(ref, list):
        if not isinstance(new, list) or len(new) != len(ref):
            out.append(f"{path}: length {len(ref)} -> {len(new) if isinstance(new, list) else new}")
            return
        for i, (a, b) in enumerate(zip(ref, new, strict=True)):
            _compare(a, b, f"{path}[{i}]", out)
    elif isinstance(ref, float) and not isinstance(ref, bool):
        tol = PEAK_REL_TOL if "peaks_hz" in path else 1e-9
        if not isinstance(new, int | float) or not math.isclose(ref, new, rel_tol=tol,
                                                                 abs_tol=1e-300):
            out.append(f"{path}: {ref!r} -> {new!r}")
    elif ref != new:
        out.append(f"{path}: {ref!r} -> {new!r}")


@pytest.mark.slow
def test_summary_of_the_paper_car_unchanged_by_the_car_folders():
    """Every key the summary had before the move to car folders keeps its value for the
    paper's car (numbers to 1e-9); the new sections (car, operating_point) are additions."""
    from ridelib._io import data_path
    from ridelib.car import Car, OperatingPoint
    from ridelib.reproduction import summary

    ref = json.loads(REFERENCE.read_text(encoding="utf-8"))
    new = json.loads(json.dumps(summary.compute(Car.load(data_path("cars", "paper")),
                                                OperatingPoint.paper())))
    for doc in (ref, new):     # claims by id: new rows may come between old ones
        doc["claims"] = {c["id"]: c for c in doc["claims"]}
    ref["sections"] = [s for s in ref["sections"] if s in new["sections"]]
    new["sections"] = [s for s in new["sections"] if s in ref["sections"]]
    diffs: list[str] = []
    _compare(ref, new, "", diffs)
    diffs = [d for d in diffs if not d.startswith(tuple(CHANGED_ON_PURPOSE))]
    assert not diffs, "\n".join(diffs[:40])


def test_summary_comparison_detects_a_change():
    diffs: list[str] = []
    _compare({"a": [1.0, {"b": "x"}], "c": 2.0}, {"a": [1.0 + 1e-8, {"b": "y"}]}, "", diffs)
    assert diffs == ["/a[0]: 1.0 -> 1.00000001", "/a[1]/b: 'x' -> 'y'", "/c: missing"]
    diffs = []
    _compare({"f_peaks_hz": [100.0, 100.0]}, {"f_peaks_hz": [100.0 + 1e-6, 100.0 + 1e-4]}, "",
             diffs)
    assert diffs == ["/f_peaks_hz[1]: 100.0 -> 100.0001"]
