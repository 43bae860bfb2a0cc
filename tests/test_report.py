"""The report builder on two synthetic notebooks (see conftest): pages, frames, failure, reuse;
and on one small notebook for a car folder: the folder injected after the parameters cell, the
summary's ``car`` section, a changed value in the car folder running the notebook again."""

from __future__ import annotations

import base64
import hashlib
import itertools
import json
import re
import shutil
import struct
from pathlib import Path

import nbformat
import pytest
from bs4 import BeautifulSoup
from conftest import (
    SYNTHETIC_FIGURE,
    _notebook,
    build_quiet,
    paper_car_folder,
    parameters_cell,
    write_synthetic_notebooks,
)

from ridelib import paper, report
from ridelib.report import cache, paths
from ridelib.reproduction import summary

NETWORK = re.compile(r"^\s*(https?:)?//", re.I)


def _png_size(path_or_bytes) -> tuple[int, int]:
    raw = path_or_bytes if isinstance(path_or_bytes, bytes) else Path(path_or_bytes).read_bytes()
    assert raw[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", raw[16:24])


def _snapshot(folder: Path) -> dict:
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def _frames_data(page: str) -> dict:
    soup = BeautifulSoup(page, "html.parser")
    (blob,) = soup.select(".rl-frames script.rl-frames-data")
    return json.loads(blob.string)


def test_report_files_and_log(synthetic_report):
    out, _, log = synthetic_report
    for name in ("index.html", "01_alpha.html", "02_beta.html", "summary.json", ".build.json",
                 f"figures/{SYNTHETIC_FIGURE}.png", f"figures/{SYNTHETIC_FIGURE}.pdf"):
        assert (out / name).is_file(), name
    assert re.search(r"01_alpha\.ipynb: executed in [\d.]+ s", log)
    assert re.search(r"02_beta\.ipynb: executed in [\d.]+ s", log)
    assert re.search(r"total [\d.]+ s", log)
    assert not list(out.parent.glob(".reports.*")), "scratch folders left behind"
    assert out.stat().st_mode & 0o777 == 0o755 and (out / "summary.json").stat().st_mode & 0o4
    total = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    assert total < 1e6  # two tiny notebooks: the lab CSS (~0.26 MB, once) dominates
    # the pages share one style sheet, nbconvert's lab style and ours, in static/
    (css,) = sorted((out / "static").iterdir())
    assert re.fullmatch(r"page-[0-9a-f]{16}\.css", css.name)
    assert "--jp-ui-font-size1" in css.read_text() and ".rl-frames" in css.read_text()
    for page in ("01_alpha.html", "02_beta.html"):
        text = (out / page).read_text(encoding="utf-8")
        head = text[:text.index("</head>")]
        assert f'<link rel="stylesheet" href="static/{css.name}">' in head
        assert "<style" not in head, f"{page}: a style sheet left inline"


@pytest.mark.parametrize("page", ["index.html", "01_alpha.html", "02_beta.html"])
def test_pages_load_nothing_from_a_network(synthetic_report, page):
    out, _, _ = synthetic_report
    text = (out / page).read_text(encoding="utf-8")
    soup = BeautifulSoup(text, "html.parser")
    for tag in soup.find_all(["script", "link", "img", "iframe", "source", "embed", "video"]):
        for attr in ("src", "href"):
            assert not NETWORK.match(tag.get(attr) or ""), str(tag)[:200]
    assert not soup.select("script[src]"), "every script must be inline"
    assert "application/vnd.jupyter.widget" not in text
    assert not re.search(r"import\(\s*['\"]https?:", text)
    assert report.external_references(text) == []


REPO_REPORT = Path(__file__).resolve().parent.parent / "reports"


@pytest.mark.skipif(not (REPO_REPORT / "index.html").is_file(), reason="no reports/ built yet")
def test_repo_report_size_and_offline():
    """The report of ``make report``: under the 10 MB budget, nothing from a network."""
    total = sum(p.stat().st_size for p in REPO_REPORT.rglob("*") if p.is_file()
                and "screenshots" not in p.parts)
    assert total < 10e6, f"reports/ holds {total / 1e6:.1f} MB"
    for page in REPO_REPORT.glob("*.html"):
        assert report.external_references(page.read_text(encoding="utf-8")) == [], page.name


def test_notebook_page_content(synthetic_report):
    out, nb_dir, _ = synthetic_report
    page = (out / "01_alpha.html").read_text(encoding="utf-8")
    soup = BeautifulSoup(page, "html.parser")
    nb = nbformat.read(nb_dir / "01_alpha.ipynb", as_version=4)
    n_code = sum(c.cell_type == "code" for c in nb.cells)
    # every input folded, the cell the run added after the parameters cell too
    assert len(soup.select("details.rl-code")) == n_code + 1
    assert soup.title.string == "Alpha: a synthetic wave"
    assert "alpha table: f = 2 Hz, T = 0.5 s" in page
    static = [i for i in soup.select(".jp-OutputArea-output img")
              if i["src"].startswith("data:image/png;base64,")]
    assert static, "the static figure is inline"
    for img in static:  # in a 256-colour palette (PNG colour type 3)
        raw = base64.b64decode(img["src"].split(",", 1)[1])
        assert raw[25] == 3, "an inline figure kept its full-colour PNG"
    # maths typeset into inline SVG, code spans untouched
    maths = soup.select("img.rl-math, img.rl-math-display")
    assert {m["alt"] for m in maths} >= {r"\omega t", r"\omega = 2\pi f", r"T = \frac{1}{f}."}
    assert all(m["src"].startswith("data:image/svg+xml;base64,") for m in maths)
    assert soup.find("code", string="a $b$ c") is not None
    (latex,) = soup.select(".jp-RenderedLatex img.rl-math")  # sympy-style LaTeX output
    assert latex["alt"] == r"\displaystyle y = x^{2}"
    # the dead widget output is replaced by the frames, placed in the slider cell
    (frames,) = soup.select(".rl-frames")
    cell = frames.find_parent(class_="jp-CodeCell")
    assert "rl.widgets.show" in cell.get_text()
    assert "precomputed" in frames.get_text()
    assert "VBox(" not in page
    nav = soup.select_one("nav.rl-nav")
    assert [a["href"] for a in nav.find_all("a")] == ["index.html", "02_beta.html"]
    car = soup.select_one("p.rl-car")   # every page names its car (the paper's: no warning)
    assert car.b.get_text() == json.loads((out / "summary.json").read_text())["car"]["name"]
    assert "not the paper's car" not in car.get_text()


def test_frames_cover_the_report_grid(synthetic_report, synthetic_figure):
    out, _, _ = synthetic_report
    data = _frames_data((out / "01_alpha.html").read_text(encoding="utf-8"))
    assert data["keys"] == ["freq_hz", "kind"]
    assert data["sizes"] == [5, 2]
    assert data["values"] == [["1", "2", "3", "4", "5"], ["sin", "cos"]]
    # status strings in itertools.product order (last key fastest), from the draw function
    expected = [f"period {1 / f:.3g} s ({k})" for f, k in
                itertools.product([1, 2, 3, 4, 5], ["sin", "cos"])]
    assert data["status"] == expected
    assert len(data["frame_image"]) == 10 and len(set(data["frame_image"])) == 10
    import base64

    png = base64.b64decode(data["images"][0].split(",", 1)[1])
    assert _png_size(png) == (7 * report.FRAME_DPI, 4 * report.FRAME_DPI)
    assert len(png) < 60_000  # palette PNG at moderate dpi


def test_figure_files_at_default_values(synthetic_report):
    out, _, _ = synthetic_report
    assert _png_size(out / "figures" / f"{SYNTHETIC_FIGURE}.png") == (7 * 200, 4 * 200)
    pdf = (out / "figures" / f"{SYNTHETIC_FIGURE}.pdf").read_bytes()
    assert pdf.startswith(b"%PDF") and b"/Subtype /Image" not in pdf  # vector, no raster inside


def test_index_page(synthetic_report):
    out, _, _ = synthetic_report
    soup = BeautifulSoup((out / "index.html").read_text(encoding="utf-8"), "html.parser")
    assert soup.h1.get_text() == paper.TITLE
    hrefs = [a["href"] for a in soup.find_all("a")]
    assert "01_alpha.html" in hrefs and "02_beta.html" in hrefs
    assert f"01_alpha.html#rl-frames-{SYNTHETIC_FIGURE}" in hrefs
    assert f"figures/{SYNTHETIC_FIGURE}.pdf" in hrefs
    row = soup.find("code", string=SYNTHETIC_FIGURE).find_parent("tr")
    assert "01_alpha" in row.get_text()
    car = json.loads((out / "summary.json").read_text())["car"]
    about = soup.select_one("p.car")      # the report says which car it is of
    assert car["name"] in about.get_text() and car["folder_sha256"][:12] in about.get_text()


def _pin_code(monkeypatch, empty: Path):
    """Take ridelib and data out of the digest (other work may edit ridelib meanwhile): the
    digest of an empty repository ``empty`` and of the car folder, as built."""
    real = cache.code_and_data_digest
    empty.mkdir(exist_ok=True)
    monkeypatch.setattr(cache, "code_and_data_digest",
                        lambda root=None, car_folder=None, **kw: real(empty, car_folder, **kw))
    return lambda car_folder, **kw: real(empty, car_folder, **kw)


def _pin_digest(monkeypatch, out: Path, nb_dir: Path) -> None:
    """Pin the ridelib/data digest and record the previous build in ``out`` as made with it
    from the notebooks in ``nb_dir`` (for the paper's car)."""
    pinned = _pin_code(monkeypatch, out.parent / "empty")
    digest = pinned(Path(paper_car_folder()))
    pages = pinned(Path(paper_car_folder()), car_listing_only=True)
    state = json.loads((out / ".build.json").read_text())
    for stem, entry in state["notebooks"].items():
        entry["hash"] = cache.input_hash(nb_dir / f"{stem}.ipynb", pages)
    state["figures"]["digest"] = digest
    (out / ".build.json").write_text(json.dumps(state))


def test_failing_notebook_leaves_old_report(report_copy, tmp_path, monkeypatch):
    out, nb_dir = report_copy
    _pin_digest(monkeypatch, out, nb_dir)  # 01_alpha is reused: only the failing one runs
    bad = write_synthetic_notebooks(tmp_path / "bad", fail_in="02_beta")
    (out / "bench.json").write_text("{}")
    before = _snapshot(out)
    with pytest.raises(report.NotebookError) as err:
        build_quiet(out, bad)
    msg = str(err.value)
    # cell 3 of the file (4 of the run, which added the parameters after cell 2)
    assert "02_beta.ipynb: cell 3 raised" in msg and "starts with: 'x = 1'" in msg
    assert "ZeroDivisionError: division by zero" in msg
    assert _snapshot(out) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad", "empty", "notebooks", "reports"]


def test_unchanged_notebooks_are_reused(report_copy, monkeypatch):
    out, nb_dir = report_copy
    _pin_digest(monkeypatch, out, nb_dir)
    (out / "bench.json").write_text('{"kept": true}')
    old_alpha = (out / "01_alpha.html").read_text(encoding="utf-8")

    log = build_quiet(out, nb_dir)
    assert "01_alpha.ipynb: unchanged, skipped" in log
    assert "02_beta.ipynb: unchanged, skipped" in log
    assert "executing" not in log
    assert "figure file(s)" in log and "(unchanged, reused)" in log
    assert (out / "01_alpha.html").read_text(encoding="utf-8") == old_alpha
    assert json.loads((out / "bench.json").read_text()) == {"kept": True}  # not ours: kept

    # a changed notebook runs again, the other is still reused; a removed one disappears
    beta = nbformat.read(nb_dir / "02_beta.ipynb", as_version=4)
    beta.cells[0].source = "# Beta, edited"
    nbformat.write(beta, nb_dir / "02_beta.ipynb")
    (nb_dir / "01_alpha.ipynb").unlink()
    log = build_quiet(out, nb_dir)
    assert "02_beta.ipynb: executing" in log and "alpha" not in log
    assert not (out / "01_alpha.html").exists()
    soup = BeautifulSoup((out / "02_beta.html").read_text(encoding="utf-8"), "html.parser")
    assert soup.title.string == "Beta, edited"
    assert [a["href"] for a in soup.select("nav.rl-nav a")] == ["index.html"]  # nav redone

    log = build_quiet(out, nb_dir, force=True)
    assert "02_beta.ipynb: executing" in log and "skipped" not in log
    assert "(unchanged, reused)" not in log  # --force redraws the figure files too


def test_the_longest_notebook_starts_first(tmp_path, synthetic_figure):
    """With one kernel at a time the notebook expected to take longest (the time recorded in
    it) runs first; the pages keep the notebook order."""
    nb_dir = write_synthetic_notebooks(tmp_path / "nb")
    for name, seconds in (("01_alpha", 2), ("02_beta", 50)):
        nb = nbformat.read(nb_dir / f"{name}.ipynb", as_version=4)
        nb.metadata["ridelib"] = {"execute_s": seconds}
        nbformat.write(nb, nb_dir / f"{name}.ipynb")
    log = build_quiet(tmp_path / "r", nb_dir, jobs=1)
    beta = log.index("02_beta.ipynb: executing ... (about 50 s when last committed)")
    assert beta < log.index("01_alpha.ipynb: executing ... (about 2 s when last committed)")
    soup = BeautifulSoup((tmp_path / "r" / "index.html").read_text(encoding="utf-8"),
                         "html.parser")
    links = [a["href"] for a in soup.find_all("a") if a["href"].endswith(".html")]
    assert links.index("01_alpha.html") < links.index("02_beta.html")


def test_report_kernels_run_one_blas_thread(tmp_path):
    """Side by side, each kernel of the report has one BLAS thread (the environment it is
    started with); a notebook executed alone keeps the environment it is given."""
    from ridelib.report import run

    path = tmp_path / "env.ipynb"
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(
        "import os\nprint(os.environ.get('OPENBLAS_NUM_THREADS', 'unset'),"
        " os.environ.get('OPENBLAS_CORETYPE', 'own'))")]
    nbformat.write(nb, path)
    with run.Runner(workers=2) as runner:
        done, _, _ = runner.submit("[1/1]", path).result()
    assert done.cells[0].outputs[0]["text"] == "1 own\n"
    with run.Runner(workers=2, env={"OPENBLAS_CORETYPE": "Prescott"}) as runner:
        done, _, _ = runner.submit("[1/1]", path).result()
    assert done.cells[0].outputs[0]["text"] == "1 Prescott\n"  # report --notebook-blas
    alone = run.execute(path, env={"OPENBLAS_NUM_THREADS": "3"})
    assert alone.cells[0].outputs[0]["text"] == "3 own\n"


def test_execute_in_place(tmp_path, capsys):
    nb_dir = write_synthetic_notebooks(tmp_path / "nb", fail_in="02_beta")
    beta = nb_dir / "02_beta.ipynb"
    nb = nbformat.read(beta, as_version=4)
    del nb.cells[3]  # drop the failing cell: this one must run
    nbformat.write(nb, beta)
    report.execute_in_place([beta])
    done = nbformat.read(beta, as_version=4)
    code = [c for c in done.cells if c.cell_type == "code"]
    assert [c.execution_count for c in code] == list(range(1, len(code) + 1))
    assert code[-1].outputs[0]["text"] == "beta says 42\n"
    assert not any("execution" in c.metadata for c in code)  # no timing churn in diffs
    assert "executing 02_beta.ipynb" in capsys.readouterr().out
    # the time it took, in whole seconds, kept while a re-run is within a factor 1.5 ...
    took = report.run.expected_seconds(done)
    assert took is not None and took >= 1 and float(took).is_integer()
    report.execute_in_place([beta])
    assert report.run.expected_seconds(nbformat.read(beta, as_version=4)) == took
    # ... and written anew when it is not
    done.metadata["ridelib"] = {"execute_s": 1000}
    nbformat.write(done, beta)
    report.execute_in_place([beta])
    assert report.run.expected_seconds(nbformat.read(beta, as_version=4)) < 1000

    failing = write_synthetic_notebooks(tmp_path / "nb2", fail_in="02_beta") / "02_beta.ipynb"
    before = failing.read_bytes()
    with pytest.raises(report.NotebookError, match=r"02_beta\.ipynb: cell 3 raised"):
        report.execute_in_place([failing])
    assert failing.read_bytes() == before


def test_bad_input(tmp_path, synthetic_figure):
    car = paper_car_folder()
    with pytest.raises(ValueError, match="notebooks_dir"):
        report.build(car, tmp_path / "r", notebooks_dir=tmp_path / "missing", sections=[])
    with pytest.raises(ValueError, match="unknown figure 'nope'"):
        report.build(car, tmp_path / "r", notebooks_dir=tmp_path, sections=[], figures=["nope"])
    with pytest.raises(ValueError, match="car folder .*nocar does not exist"):
        report.build(tmp_path / "nocar", tmp_path / "r", notebooks_dir=tmp_path, sections=[])
    with pytest.raises(ValueError, match="not an existing .ipynb"):
        report.execute_in_place([tmp_path / "x.txt"])
    (tmp_path / "file").write_text("")
    with pytest.raises(ValueError, match="not a folder"):
        report.build(car, tmp_path / "file", notebooks_dir=tmp_path, sections=[], figures=[])
    assert not (tmp_path / "r").exists()


def test_empty_notebook_folder_builds_an_index(tmp_path, synthetic_figure, capsys):
    (tmp_path / "nb").mkdir()
    report.build(paper_car_folder(), tmp_path / "r", notebooks_dir=tmp_path / "nb",
                 sections=[], figures=[])
    assert (tmp_path / "r" / "index.html").is_file()
    assert sorted(p.name for p in (tmp_path / "r").glob("*.html")) == ["index.html"]
    shutil.rmtree(tmp_path / "r")


def test_cli_exit_code_names_the_failing_notebook(tmp_path, monkeypatch, capsys):
    """``make report`` runs ``python -m ridelib report``: a failing notebook exits 1."""
    from ridelib.__main__ import main

    bad = write_synthetic_notebooks(tmp_path / "nb", fail_in="02_beta")
    (bad / "01_alpha.ipynb").unlink()
    monkeypatch.setattr(paths, "NOTEBOOK_DIR", bad)
    monkeypatch.setattr(summary, "compute", lambda car, op, names=None, verbose=False: {})
    assert main(["report", "--car", paper_car_folder(), "--out", str(tmp_path / "reports")]) == 1
    err = capsys.readouterr().err
    assert "02_beta.ipynb: cell 3 raised ZeroDivisionError" in err
    assert not (tmp_path / "reports").exists()
    assert main(["execute", str(tmp_path / "missing.ipynb")]) == 2


def test_failure_stops_the_queued_notebooks(tmp_path, synthetic_figure):
    """Notebooks run in a worker thread; after a failure the build stops within seconds."""
    import time

    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    nbformat.write(_notebook(["md:# fails", parameters_cell(),
                              "import ridelib as rl\nraise KeyError('boom')"]),
                   nb_dir / "01_fails.ipynb")
    nbformat.write(_notebook(["md:# slow", parameters_cell(), "import time\ntime.sleep(120)"]),
                   nb_dir / "02_slow.ipynb")
    t0 = time.perf_counter()
    with pytest.raises(report.NotebookError, match=r"01_fails\.ipynb: cell 2 raised KeyError"):
        build_quiet(tmp_path / "reports", nb_dir)
    assert time.perf_counter() - t0 < 30  # not the 120 s of the queued notebook
    assert sorted(p.name for p in tmp_path.iterdir()) == ["nb"]


def test_worker_thread_imports_nothing_new(synthetic_report):
    """After ``prepare_kernel_side`` running a notebook imports no further package.

    The worker thread must not import what the main thread may peek at half-initialised
    (matplotlib looks for IPython in ``sys.modules``), so the main thread imports it first.
    """
    import subprocess
    import sys

    _, nb_dir, _ = synthetic_report
    code = (
        "import sys, ridelib.report.run as r\n"
        "r.prepare_kernel_side()\n"
        "before = set(sys.modules)\n"
        f"r.execute({str(nb_dir / '02_beta.ipynb')!r})\n"
        "print(sorted(m for m in set(sys.modules) - before\n"
        "             if not m.startswith('encodings.') and m != 'resource'))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120, check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


# ------------------------------------------------------------------ the car of a report


CAR_NOTEBOOK = [
    "md:# The car", "import ridelib as rl", parameters_cell(),
    "car = rl.car.Car.load(car_folder)\n"
    "print('car:', car.name, '| sprung', car.body.sprung_mass_kg, '| from', car_folder)",
]


def test_a_report_is_of_the_car_folder_it_is_given(tmp_path, mazda, monkeypatch):
    """``report.build(car_folder, ...)`` runs the notebooks with that folder set after their
    parameters cell, writes its ``car`` section (name, folder, hash of its files) into the
    summary, names it on every page, and runs a notebook again when a value of the car folder
    changed (and only then)."""
    import shutil

    car = tmp_path / "car"
    shutil.copytree(mazda.folder, car)
    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    nbformat.write(_notebook(CAR_NOTEBOOK), nb_dir / "01_car.ipynb")
    _pin_code(monkeypatch, tmp_path / "empty")
    out = tmp_path / "reports"

    def build():
        log = build_quiet(out, nb_dir, car, figures=[])
        page = BeautifulSoup((out / "01_car.html").read_text(encoding="utf-8"), "html.parser")
        return log, page, json.loads((out / "summary.json").read_text())["car"]

    log, page, doc = build()
    assert "01_car.ipynb: executed in" in log
    assert f"car: {mazda.name} | sprung 1190.0 | from {car.resolve()}" in page.get_text()
    code = [c.get_text() for c in page.select("details.rl-code")]
    assert "car_folder = " in code[1] and f"car_folder = '{car.resolve()}'" in code[2]
    assert (doc["name"], doc["folder"], doc["is_paper_car"]) == (mazda.name,
                                                                  str(car.resolve()), False)
    assert doc["folder_sha256"] == summary.folder_hash(car)
    assert "This is not the paper's car" in page.select_one("p.rl-car").get_text()
    assert "not the paper's car" in (out / "index.html").read_text(encoding="utf-8")

    log, _, again = build()                          # nothing changed: the page is reused
    assert "01_car.ipynb: unchanged, skipped" in log and again == doc

    toml = car / "car.toml"
    text = toml.read_text()
    assert text.count("sprung_mass_kg = { value = 1190.0") == 1
    toml.write_text(text.replace("sprung_mass_kg = { value = 1190.0",
                                 "sprung_mass_kg = { value = 1200.0"))
    log, page, changed = build()                     # one value changed: executed again
    assert "01_car.ipynb: executing" in log and "skipped" not in log
    assert "| sprung 1200.0 |" in page.get_text()
    assert changed["folder_sha256"] == summary.folder_hash(car) != doc["folder_sha256"]


# ------------------------------------------------------------------ what a page depends on
READ_NOTEBOOKS = {
    "01_body": ["import ridelib as rl", parameters_cell(),
                "car = rl.car.Car.load(car_folder)\nprint('sprung', car.body.sprung_mass_kg)"],
    "02_cushion": ["import ridelib as rl", parameters_cell(),
                   "car = rl.car.Car.load(car_folder)\nprint('cushion', car.cushion.kc_n_per_m)"],
    "03_file": ["from pathlib import Path", parameters_cell(),
                "print(len((Path(car_folder) / 'car.toml').read_text()))"],
    "04_none": ["print(6 * 7)", parameters_cell()],
    "05_records": ["import ridelib as rl", parameters_cell(),
                   "car = rl.car.Car.load(car_folder)\n"
                   "print(car.parameter('cushion.kc_n_per_m').source[:30])"],
}


def test_a_changed_value_runs_again_exactly_the_notebooks_that_read_it(
        tmp_path, mazda, monkeypatch):
    """Pages are keyed by what their notebook read of the car: the part holding a changed
    value runs again the notebooks that read it (and one that opened the changed file
    itself), no other; a changed source text the one that printed its group's records; a file
    added to the car folder runs all."""
    import shutil

    car = tmp_path / "car"
    shutil.copytree(mazda.folder, car)
    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    for stem, cells in READ_NOTEBOOKS.items():
        nbformat.write(_notebook(cells), nb_dir / f"{stem}.ipynb")
    _pin_code(monkeypatch, tmp_path / "empty")
    out = tmp_path / "reports"

    def executed():
        log = build_quiet(out, nb_dir, car, figures=[])
        ran = {s for s in READ_NOTEBOOKS if f"{s}.ipynb: executing" in log}
        kept = {s for s in READ_NOTEBOOKS if f"{s}.ipynb: unchanged, skipped" in log}
        assert ran | kept == set(READ_NOTEBOOKS) and not ran & kept
        return ran

    assert executed() == set(READ_NOTEBOOKS)
    reads = json.loads((out / ".build.json").read_text())["notebooks"]
    assert [p for _f, _v, p in reads["01_body"]["reads"]["parts"]] == ["body"]
    assert reads["03_file"]["reads"]["files"] == [str((car / "car.toml").resolve())]
    assert reads["04_none"]["reads"] == {"parts": [], "files": []}
    assert executed() == set()

    def edit(old, new):
        toml = car / "car.toml"
        text = toml.read_text()
        assert text.count(old) == 1
        toml.write_text(text.replace(old, new))

    edit("kc_n_per_m = { value = 9.0e4", "kc_n_per_m = { value = 9.5e4")
    assert executed() == {"02_cushion", "03_file", "05_records"}
    edit('source = "dynamic stiffness of the loaded cushion;',
         'source = "the dynamic stiffness of the loaded cushion;')   # a record, not a value
    assert executed() == {"03_file", "05_records"}
    assert "cushion 95000.0" in (out / "02_cushion.html").read_text(encoding="utf-8")
    edit("sprung_mass_kg = { value = 1190.0", "sprung_mass_kg = { value = 1200.0")
    assert executed() == {"01_body", "03_file"}
    (car / "NOTES.txt").write_text("a new file in the car folder\n")
    assert executed() == set(READ_NOTEBOOKS)
