"""make test's check of the notebooks against the report's own run of them
(ridelib.report.recheck): nbval's rules, and a run compared only while it is current."""

from __future__ import annotations

from pathlib import Path

import nbformat
import pytest
from conftest import _notebook, build_quiet, parameters_cell

from ridelib.report import recheck, run


def _out(kind, **kw):
    return nbformat.from_dict({"output_type": kind, **kw})


def test_outputs_compare_as_nbval_compares_them():
    a = [_out("stream", name="stdout", text="x = 1\n"), _out("stream", name="stdout", text="y\n"),
         _out("display_data", data={"text/plain": "<Figure>", "image/png": "AAAA"}, metadata={})]
    b = [_out("stream", name="stdout", text="x = 1\ny\n"),
         _out("display_data", data={"text/plain": "<Figure>", "image/png": "BBBB"},
              metadata={"w": 1})]
    assert recheck.comparable(a) == recheck.comparable(b)   # streams joined, pictures skipped
    assert recheck.comparable([_out("stream", name="stdout", text="10 %\r100 %\n")]) == \
        recheck.comparable([_out("stream", name="stdout", text="100 %\n")])
    c = [_out("stream", name="stdout", text="x = 2\ny\n")] + b[1:]
    assert recheck.comparable(a) != recheck.comparable(c)
    assert recheck.comparable([_out("stream", name="stderr", text="x = 1\ny\n")] + b[1:]) != \
        recheck.comparable(b)


def _checked_notebook(path: Path, value: str) -> None:
    nb = _notebook(["import ridelib as rl", parameters_cell(),
                    f"# {recheck.MARK}\nprint('checked', {value})",
                    "print('not compared', 2 ** 0.5)"])
    nbformat.write(nb, path)


def test_the_reports_run_is_compared_while_current(tmp_path, monkeypatch):
    monkeypatch.setenv("RIDELIB_CACHE", str(tmp_path / "store"))
    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    path = nb_dir / "01_checked.ipynb"
    _checked_notebook(path, "6 * 7")
    nbformat.write(run.execute(path), path)       # its outputs stored, as make notebooks does
    out = tmp_path / "reports"
    kernel = recheck.coretype()
    build_quiet(out, nb_dir, figures=[])
    assert recheck.check(out, [path], kernel=kernel) == ([], [])

    # a stored output the run does not give is found, in the compared cell only
    stale = nbformat.read(path, as_version=4)
    stale.cells[2].outputs[0]["text"] = "checked 41\n"
    stale.cells[3].outputs[0]["text"] = "anything\n"
    nbformat.write(stale, path)
    assert recheck.check(out, [path], kernel=kernel) == ([path], [])  # not the file it ran
    build_quiet(out, nb_dir, figures=[])
    assert len(list((tmp_path / "store" / "executed").iterdir())) == 1   # the older run gone
    left, (found,) = recheck.check(out, [path], kernel=kernel)
    assert left == [] and found.startswith(
        "01_checked.ipynb: cell 2: stream:stdout: file ['checked 41\\n'] != run ['checked 42")
    # another BLAS kernel, a changed notebook, a kept run gone: left to nbval
    assert recheck.check(out, [path], kernel=kernel + "x") == ([path], [])
    for kept in (tmp_path / "store" / "executed").iterdir():
        kept.unlink()
    assert recheck.check(out, [path], kernel=kernel) == ([path], [])


def test_a_run_of_another_car_is_left_to_nbval(tmp_path, monkeypatch, mazda):
    monkeypatch.setenv("RIDELIB_CACHE", str(tmp_path / "store"))
    nb_dir = tmp_path / "nb"
    nb_dir.mkdir()
    path = nb_dir / "01_checked.ipynb"
    _checked_notebook(path, "6 * 7")
    out = tmp_path / "reports"
    build_quiet(out, nb_dir, mazda.folder, figures=[])
    assert recheck.check(out, [path], kernel=recheck.coretype()) == ([path], [])


def test_the_command_prints_what_is_left_for_nbval(tmp_path, capsys):
    path = tmp_path / "01_x.ipynb"
    _checked_notebook(path, "1")
    assert recheck.main(["--report", str(tmp_path / "none"), str(path)]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip() == str(path)
    assert "0 notebook(s) checked" in captured.err and "1 left for nbval" in captured.err


@pytest.mark.parametrize("source, marked", [("# NBVAL_CHECK_OUTPUT\nx", True),
                                            ("x  # NBVAL_CHECK_OUTPUT", False),
                                            ("#NBVAL_CHECK_OUTPUT", True), ("x", False)])
def test_the_marker_as_nbval_reads_it(source, marked):
    assert recheck.checked(nbformat.v4.new_code_cell(source)) is marked
