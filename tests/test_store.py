"""The on-disk store (ridelib.store) and the Monte Carlo through it (ridelib.reproduction.cached):
a stored run is the computed one bit for bit; a changed input -- a value of the car, a range,
the point, the sample count, the seed, the damping, a line of code -- names another entry (never
a stale one); an unreadable entry is computed again; the store can be turned off."""

import dataclasses

import numpy as np
import pytest

from ridelib import store
from ridelib._io import data_path
from ridelib.car import Car, OperatingPoint
from ridelib.reproduction import cached
from ridelib.studies import uncertainty

N = 12


@pytest.fixture
def tmp_store(tmp_path, monkeypatch):
    monkeypatch.setenv(store.ENV, str(tmp_path / "store"))
    return tmp_path / "store"


@pytest.fixture(scope="module")
def car():
    return Car.load(data_path("cars", "paper"), "estimated")


@pytest.fixture
def runs(monkeypatch):
    """Counts the runs computed (not read from the store)."""
    calls = []
    real = uncertainty.run

    def counting(*args, **kw):
        calls.append(args)
        return real(*args, **kw, workers=1)

    monkeypatch.setattr(uncertainty, "run", counting)
    return calls


def _same(a, b):
    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            np.testing.assert_array_equal(x, y)
        elif f.name == "space":
            assert x.keys == y.keys
            for k in ("nominal", "low", "high"):
                np.testing.assert_array_equal(getattr(x, k), getattr(y, k))
        else:
            assert x == y, f.name


def test_a_stored_run_is_the_computed_one(tmp_store, car, runs):
    op = OperatingPoint.paper()
    first = cached.monte_carlo(car, op, N)
    assert len(runs) == 1 and len(list(tmp_store.rglob("*.npz"))) == 1
    again = cached.monte_carlo(car, op, N)
    assert len(runs) == 1                      # read, not computed
    _same(first, again)
    assert again.robustness() == first.robustness() and repr(again) == repr(first)


def test_each_input_names_its_own_entry(tmp_store, car, runs):
    op = OperatingPoint.paper()
    cached.monte_carlo(car, op, N)
    changed = [
        (car.with_values({"driveline.J6": car.value("driveline.J6") * 1.01}), op, N, 14, None),
        (car, op.replace(rpm=op.rpm + 1e-6), N, 14, None),     # below any printed digit
        (car, op.replace(road="poor"), N, 14, None),
        (car, op, N + 1, 14, None),
        (car, op, N, 15, None),
        (car, op, N, 14, "physical"),
    ]
    for c, o, n, seed, damping in changed:
        cached.monte_carlo(c, o, n, seed, damping)
    assert len(runs) == 1 + len(changed)
    for c, o, n, seed, damping in changed:             # each now stored: nothing recomputed
        cached.monte_carlo(c, o, n, seed, damping)
    assert len(runs) == 1 + len(changed)
    assert len(list(tmp_store.rglob("*.npz"))) == 1 + len(changed)


def test_a_range_and_the_code_are_inputs_too(tmp_store, car, runs, monkeypatch):
    op = OperatingPoint.paper()
    cached.monte_carlo(car, op, N)
    # the same values, one range narrowed: another space, another entry
    p = car.parameter("driveline.J6")
    narrowed = dataclasses.replace(car, provenance={
        **car.provenance, "driveline.J6": dataclasses.replace(p, high=p.value * 1.05)})
    assert narrowed == car and narrowed.digest() == car.digest()
    cached.monte_carlo(narrowed, op, N)
    assert len(runs) == 2
    # a line of code changed: every entry is another
    real = store.code_digest()
    monkeypatch.setattr(store, "code_digest", lambda *a: real + "edited")
    cached.monte_carlo(car, op, N)
    assert len(runs) == 3


def test_an_unreadable_entry_is_computed_again(tmp_store, car, runs):
    op = OperatingPoint.paper()
    cached.monte_carlo(car, op, N)
    (path,) = tmp_store.rglob("*.npz")
    path.write_bytes(b"not a zip file")
    mc = cached.monte_carlo(car, op, N)
    assert len(runs) == 2 and mc.n == N
    cached.monte_carlo(car, op, N)
    assert len(runs) == 2                      # replaced by a good one


def test_the_store_can_be_off(monkeypatch, car, runs, tmp_path):
    monkeypatch.setenv(store.ENV, "off")
    assert store.root() is None
    op = OperatingPoint.paper()
    cached.monte_carlo(car, op, N)
    cached.monte_carlo(car, op, N)
    assert len(runs) == 2


def test_the_digest_is_of_the_values_and_the_same_in_another_process(car):
    import subprocess
    import sys

    # another process, the folder named by another path (a notebook's "../data/cars/paper")
    code = ("from ridelib.car import Car; "
            "print(Car.load('../data/cars/paper', 'estimated').digest())")
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, cwd=data_path("cars").parent.parent / "notebooks"
                           ).stdout.strip()
    assert other == car.digest()
    assert car.with_values({"body.sprung_mass_kg": 1300.0}).digest() != car.digest()
    assert Car.load(data_path("cars", "paper")).digest() != car.digest()


def _slow_entry(folder, log):
    """In another process: the store's entry 'x' of kind 'test', computed slowly (logged)."""
    import os
    import time

    os.environ[store.ENV] = str(folder)

    def compute():
        with open(log, "a") as fh:
            fh.write("computed\n")
        time.sleep(1.0)
        return 42.0

    value, _hit = store.cached("test", "x", compute, lambda v: ({"v": np.array([v])}, {}),
                               lambda arrays, doc: float(arrays["v"][0]))
    return value


def test_two_processes_asking_for_one_entry_compute_it_once(tmp_path):
    """The report's summary and a notebook's kernel ask for the same Monte Carlo at once: the
    second waits for the first and reads its entry instead of computing it again."""
    import multiprocessing as mp

    log = tmp_path / "log.txt"
    ctx = mp.get_context("spawn")
    with ctx.Pool(2) as pool:
        values = pool.starmap(_slow_entry, [(tmp_path / "store", log)] * 2)
    assert values == [42.0, 42.0]
    assert log.read_text().splitlines() == ["computed"]


def test_a_stored_runup_is_the_computed_one_and_each_input_names_its_entry(tmp_store, car,
                                                                            monkeypatch):
    """The run-up through the store (the summary, the run-up figure and notebook 11 read one):
    the stored one equals the computed one bit for bit; another gear, point or car value is
    computed again."""
    from ridelib.studies import runup

    calls = []
    real = runup.gear_runup
    monkeypatch.setattr(runup, "gear_runup", lambda *a: calls.append(a) or real(*a))
    op = OperatingPoint.paper()
    first = cached.runup(car, op, "3rd")
    again = cached.runup(car, op, "3rd")
    assert len(calls) == 1
    for f in dataclasses.fields(first):
        a, b = getattr(first, f.name), getattr(again, f.name)
        if isinstance(a, np.ndarray):
            assert a.dtype == b.dtype and np.array_equal(a, b), f.name
        else:
            assert a == b, f.name
    cached.runup(car, op, "4th")
    cached.runup(car, op.replace(damping="physical"), "3rd")
    cached.runup(car.with_values({"driveline.J6": car.driveline.values.J6 * 1.01}), op, "3rd")
    assert len(calls) == 4


def _seat_changed(car):
    """``car`` with every value of the seat and its occupant moved."""
    from ridelib.car.car import SEAT_PARTS

    return car.with_values({path: p.value * 1.1 if isinstance(p.value, float) else p.value
                            for path, p in car.parameters().items()
                            if path.split(".")[0] in SEAT_PARTS
                            and isinstance(p.value, float)})


def test_the_long_studies_read_no_seat_value_and_are_named_without_it(car):
    """The Monte Carlo's and the run-up's store entries are named by the parts the studies
    read -- all but the seat and its occupant: changing those leaves a sample's outputs and a
    run-up bit for bit as they were and the entries' names too; a body value renames them."""
    from ridelib.studies import runup, uncertainty

    op = OperatingPoint.paper()
    seat = _seat_changed(car)
    assert seat != car and seat.digest() != car.digest()
    route = uncertainty.engine_route(car, op)
    a, b = uncertainty.evaluate(car, op, route), uncertainty.evaluate(seat, op, route)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    r1, r2 = runup.gear_runup(car, op, "3rd"), runup.gear_runup(seat, op, "3rd")
    assert np.array_equal(r1.Z, r2.Z) and np.array_equal(r1.rpm, r2.rpm)
    assert cached.entry_name(seat, op, 10, 1, "paper") == cached.entry_name(car, op, 10, 1,
                                                                           "paper")
    body = car.with_values({"body.sprung_mass_kg": car.body.sprung_mass_kg * 1.01})
    assert cached.entry_name(body, op, 10, 1, "paper") != cached.entry_name(car, op, 10, 1,
                                                                           "paper")
    with pytest.raises(ValueError, match="no parts \\['seat'\\]"):
        car.digest(["body", "seat"])
