"""ridelib.car.reads: what a process read of its cars (each case in its own process: the
record, once started, stays on for the process)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ridelib._io import data_path

PAPER = str(data_path("cars", "paper"))


def _run(code: str) -> list:
    """Run ``code`` after ``start(PAPER)``; each ``show()`` appends the record so far."""
    prelude = (
        "import json, pickle, sys\n"
        "import ridelib as rl\n"
        "from ridelib.car import reads\n"
        f"PAPER = {PAPER!r}\n"
        "reads.start(PAPER)\n"
        "shown = []\n"
        "def show():\n"
        "    r = reads.report()\n"
        "    shown.append([sorted({(v, p) for _f, v, p in r['parts']}), r['files']])\n"
    )
    out = subprocess.run([sys.executable, "-c", prelude + code + "\nprint(json.dumps(shown))"],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def test_parts_read_are_recorded_and_keys_and_copies_are_not():
    shown = _run(
        "car = rl.car.Car.load(PAPER)\n"
        "show()\n"                                   # loading reads nothing
        "hash(car); car == rl.car.Car.load(PAPER)\n"
        "other = car.with_values({'body.sprung_mass_kg': 1300.0})\n"
        "show()\n"                                   # keys and copies: nothing
        "car.cushion.kc_n_per_m; other.body\n"
        "show()\n"
        "car.chain\n"
        "show()\n"
        "plausible = rl.car.Car.load(PAPER, 'plausible'); plausible.tyre\n"
        "show()\n")
    assert shown[0] == [[], []] and shown[1] == [[], []]
    assert shown[2][0] == [["", "body"], ["", "cushion"]]
    assert shown[3][0] == [["", "body"], ["", "cushion"], ["", "driveline"], ["", "engine"]]
    assert ["plausible", "tyre"] in shown[4][0]


@pytest.mark.parametrize("what", ["car.digest()", "pickle.dumps(car)", "car.parameters()",
                                  "repr(car)"])
def test_what_reads_every_value_says_so(what):
    (shown,) = _run(f"car = rl.car.Car.load(PAPER)\n{what}\nshow()\n")
    parts = {p for _v, p in shown[0]}
    if what == "repr(car)":   # the repr shows the engine, the body, the tyre, the gears
        assert {"engine", "body", "tyre", "driveline"} <= parts and "*" not in parts
    else:
        assert "*" in parts


def test_files_opened_below_the_car_folder_are_recorded(tmp_path):
    outside = tmp_path / "x.txt"
    outside.write_text("x")
    (shown,) = _run(
        "rl.car.Car.load(PAPER)\n"                    # its own opens: not recorded
        f"open({str(outside)!r}).read()\n"
        "open(PAPER + '/engine.toml').read()\n"
        "show()\n")
    assert shown[1] == [PAPER + "/engine.toml"]


def test_bad_use():
    code = ("import ridelib.car.reads as reads\n"
            "try:\n    reads.report()\nexcept ValueError as e:\n    print('E1', e)\n"
            f"reads.start({PAPER!r})\nreads.start({PAPER!r})\n"
            "try:\n    reads.start('/tmp')\nexcept ValueError as e:\n    print('E2', e)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True).stdout
    assert "E1 no reads recorded" in out and "E2 reads already recorded" in out


def test_a_groups_records_and_a_digest_of_some_parts_record_just_those():
    (shown,) = _run(
        "car = rl.car.Car.load(PAPER)\n"
        "car.parameters('driveline'); car.parameter('body.sprung_mass_kg')\n"
        "car.digest(['tyre', 'aero'])\n"
        "show()\n")
    assert shown[0] == [["", "aero"], ["", "body"], ["", "driveline"], ["", "provenance:body"],
                        ["", "provenance:driveline"], ["", "tyre"]]
