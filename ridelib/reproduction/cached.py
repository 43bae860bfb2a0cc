"""The long studies through the on-disk store: each run computed once per car, point and code.

:func:`monte_carlo` is :func:`ridelib.studies.uncertainty.run` read from the store
(:mod:`ridelib.store`) when an entry of the same inputs exists: the car's values
(:meth:`~ridelib.car.Car.digest` of the parts the study reads: all but the seat's) and name, the
sampled space (every value's range, which lives in the car's provenance, not in its values), the
operating point, the sample count, the seed, the damping option and the code. The summary,
notebook 07's claims table and notebook 12 read the same runs: ``make report`` samples each
once, and a warm ``python -m ridelib summary`` samples nothing. The result is the same object
either way (the arrays bit for bit: ``tests/test_store.py``). :func:`runup` does the same for a
gear's run-up (the summary, the run-up figure's frames and notebook 11 read one).
"""

from __future__ import annotations

import dataclasses
import hashlib
from pathlib import Path

import numpy as np

from .. import store
from ..car import Car, OperatingPoint
from ..studies import runup as runup_study
from ..studies import uncertainty

KIND = "uncertainty"
#: The array fields of :class:`~ridelib.studies.uncertainty.MonteCarlo`.
_ARRAYS = tuple(f.name for f in dataclasses.fields(uncertainty.MonteCarlo)
                if f.name not in ("car", "op", "engine_rpm", "seed", "damping", "space"))


def _space_digest(space: uncertainty.Space) -> str:
    h = hashlib.sha256("\0".join(space.keys).encode())
    for a in (space.nominal, space.low, space.high):
        h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    return h.hexdigest()


def entry_name(car: Car, op: OperatingPoint, n: int, seed: int, damping: str) -> str:
    """The store's name of the run of ``car`` at ``op`` (see the module docstring)."""
    space = uncertainty.parameter_space(car, damping)
    return store.key(KIND, car.digest(uncertainty.READ_PARTS), car.name, _space_digest(space),
                     dataclasses.astuple(op), int(n),
                     int(seed), damping)


def _encode(mc: uncertainty.MonteCarlo):
    arrays = {k: getattr(mc, k) for k in _ARRAYS}
    arrays.update(space_keys=np.array(mc.space.keys), space_nominal=mc.space.nominal,
                  space_low=mc.space.low, space_high=mc.space.high)
    doc = {"car": mc.car, "op": dataclasses.asdict(mc.op), "engine_rpm": mc.engine_rpm,
           "seed": mc.seed, "damping": mc.damping}
    return arrays, doc


def _decode(arrays: dict, doc: dict) -> uncertainty.MonteCarlo:
    space = uncertainty.Space(tuple(str(k) for k in arrays["space_keys"]),
                              arrays["space_nominal"], arrays["space_low"], arrays["space_high"])
    return uncertainty.MonteCarlo(
        doc["car"], OperatingPoint(**doc["op"]), float(doc["engine_rpm"]), int(doc["seed"]),
        str(doc["damping"]), space, **{k: arrays[k] for k in _ARRAYS})


def monte_carlo(car: Car, op: OperatingPoint, n: int = uncertainty.SAMPLES,
                seed: int = uncertainty.SEED, damping: str | None = None, *,
                progress=None) -> uncertainty.MonteCarlo:
    """:func:`ridelib.studies.uncertainty.run` ``(car, op, n, seed, damping)``, from the store
    when it holds the run (see the module docstring); ``progress(done, n)`` as that
    function's, when it runs."""
    damping = op.damping if damping is None else damping
    name = entry_name(car, op.replace(damping=damping), n, seed, damping)
    mc, _ = store.cached(KIND, name, lambda: uncertainty.run(car, op, n, seed, damping,
                                                             progress=progress),
                         _encode, _decode)
    return mc


def sampled_car(car: Car) -> Car:
    """The car the summary samples: its folder's ``estimated`` variant when it has one (the
    literature space of the paper's car, whose own values are a calibration to the paper),
    else the car itself."""
    if car.folder and (Path(car.folder) / "variants" / "estimated.toml").is_file():
        return Car.load(car.folder, "estimated")
    return car


#: The summary's runs kept in this process, by (car, point).
_KEPT: dict = {}


def summary_monte_carlo(car: Car, op: OperatingPoint, *, progress=None
                        ) -> uncertainty.MonteCarlo:
    """The Monte Carlo the summary reports (its ``uncertainty`` section and the claims'
    robustness; notebook 07's table): :func:`monte_carlo` of :func:`sampled_car` at ``op``,
    kept per car and point in this process too."""
    key = (car, op)
    if key not in _KEPT:
        if len(_KEPT) >= 4:
            _KEPT.pop(next(iter(_KEPT)))
        _KEPT[key] = monte_carlo(sampled_car(car), op, progress=progress)
    return _KEPT[key]


RUNUP_KIND = "runup"


def runup(car: Car, op: OperatingPoint, gear: str) -> runup_study.RunUp:
    """:func:`ridelib.studies.runup.gear_runup` ``(car, op, gear)``, from the store when it
    holds it (named by the car's values and name, the point, the gear and the code)."""
    name = store.key(RUNUP_KIND, car.digest(runup_study.READ_PARTS), car.name,
                     dataclasses.astuple(op), str(gear))

    def encode(r):
        return ({"rpm": r.rpm, "orders": r.orders, "freq_hz": r.freq_hz, "Z": r.Z},
                {"gear": r.gear, "ratio": r.ratio, "labels": list(r.labels),
                 "units": list(r.units)})

    def decode(arrays, doc):
        return runup_study.RunUp(str(doc["gear"]), float(doc["ratio"]), arrays["rpm"],
                                 arrays["orders"], arrays["freq_hz"], arrays["Z"],
                                 tuple(doc["labels"]), tuple(doc["units"]))

    r, _ = store.cached(RUNUP_KIND, name, lambda: runup_study.gear_runup(car, op, gear),
                        encode, decode)
    return r
