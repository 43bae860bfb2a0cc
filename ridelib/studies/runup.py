"""Beyond the paper: a run-up of the vehicle, 800-6000 rpm, as exact order amplitudes.

At each engine speed the periodic part of the cylinder torques is a set of lines at the half
orders ``k / 2`` (``k rpm / 120`` Hz, :func:`ridelib.engine.harmonics.split_cycles`), and the
steady state of the linear model is exactly the sum of ``Z_k = G(i w_k) U_k`` (harmonic
balance, :func:`ridelib.lumped.line_response`): no window, no record length. Repeated over
the speed grid this is a run-up::

    car.engine at rpm --split_cycles--> lines U_k(rpm), f_k = k rpm / 120    (kept per rpm)
            |
            v      one G evaluation at every (rpm, k) line: 105 speeds x 8 orders
    Z_k(rpm) = G(i 2 pi f_k) U_k(rpm)   -> order cuts |Z_k| vs rpm, waterfall, peak rpm

The outputs are the wheel speed (the paper's state 28), a shaft torque (default the
half-shafts, ``k12 (theta12 - theta13) + c12 (...)'`` of the paper's chain: an element
output) and the body fore-aft acceleration, all from the car's vehicle model in the chosen
gear. A "steady run-up": every speed is a steady state (a slow sweep; the transient of a fast
one is not modelled).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _checks, lumped
from ..car import Car, OperatingPoint
from ..car import car as car_module
from ..engine import spec as engine_spec
from ..models import driveline, vehicle
from . import campbell

#: The speed grid of the run-up (rpm): 800-6000 rpm in 50 rpm steps (105 speeds).
RPM_GRID = tuple(float(r) for r in range(800, 6001, 50))
#: Lines per speed: k = 1..8, engine orders 0.5..4.
N_LINES = 8
#: The shaft whose torque the run-up reads by default: the chain's spring and dashpot
#: labelled so, the half-shafts (``k12``, ``c12`` of the paper's 14-DOF rear-drive chain,
#: ``k10``, ``c10`` of a four-cylinder front-drive one: :mod:`ridelib.car.layouts`).
SHAFT_LABEL = "half-shafts"
#: The outputs of :func:`gear_runup`, in order.
OUTPUTS = ("wheel speed", "half-shaft torque", "body acceleration")


def engine_lines(car: Car, rpm_grid=RPM_GRID) -> tuple[np.ndarray, np.ndarray]:
    """The car's engine lines at every speed: frequencies (S, K) Hz and coefficients
    (n_cyl, S, K) N m (cylinders 1..n on their throws), each speed's lines split once and
    kept (:func:`ridelib.engine.spec.lines`)."""
    rpm = np.atleast_1d(np.asarray(rpm_grid, dtype=float))
    lines = [engine_spec.lines(car.engine, float(r), N_LINES) for r in rpm]
    return (np.array([ln.freq_hz for ln in lines]),
            np.stack([ln.coefficients_nm for ln in lines], axis=1))


@dataclasses.dataclass(frozen=True)
class RunUp:
    """Exact order amplitudes over a speed grid (see :func:`runup`).

    Attributes
    ----------
    rpm : numpy.ndarray
        (S,) engine speeds.
    orders : numpy.ndarray
        (K,) engine orders of the lines (k / 2).
    freq_hz : numpy.ndarray
        (S, K) line frequencies ``order rpm / 60``.
    Z : numpy.ndarray
        (outputs, S, K) complex line amplitudes (output units).
    labels, units : tuple of str
        Name and unit of each output.
    """

    gear: str
    ratio: float
    rpm: np.ndarray
    orders: np.ndarray
    freq_hz: np.ndarray
    Z: np.ndarray
    labels: tuple
    units: tuple

    @property
    def amplitude(self) -> np.ndarray:
        """``|Z|`` (outputs, S, K)."""
        return np.abs(self.Z)

    def output_index(self, output) -> int:
        """Index of ``output`` (a label or an index)."""
        if isinstance(output, str):
            _checks.one_of("output", output, self.labels)
            return self.labels.index(output)
        return _checks.index("output", output, len(self.labels))

    def order_index(self, order: float) -> int:
        """Index of engine order ``order``."""
        i = int(np.argmin(np.abs(self.orders - order)))
        if not np.isclose(self.orders[i], order):
            raise ValueError(f"order must be one of {self.orders.tolist()}, got {order!r}")
        return i

    def cut(self, output, order: float) -> np.ndarray:
        """The order cut: amplitude of ``order`` against rpm (S,)."""
        return self.amplitude[self.output_index(output), :, self.order_index(order)]

    def peak_rpm(self, output, order: float) -> float:
        """Where ``order`` of ``output`` peaks: the grid speed of its largest local maximum
        inside the grid (rpm, 50 rpm resolution on :data:`RPM_GRID`); NaN when the cut only
        rises or falls (its largest value at an end of the grid is no peak)."""
        c = self.cut(output, order)
        inner = np.flatnonzero((c[1:-1] > c[:-2]) & (c[1:-1] >= c[2:])) + 1
        if inner.size == 0:
            return float("nan")
        return float(self.rpm[inner[np.argmax(c[inner])]])

    def peaks(self, output) -> dict[float, float]:
        """:meth:`peak_rpm` of every order, by order."""
        return {float(o): self.peak_rpm(output, o) for o in self.orders}


def runup(car: Car, model, outputs, rpm_grid=RPM_GRID, *, lines=None, gear: str = "",
          ratio: float = float("nan")) -> RunUp:
    """Harmonic balance of ``model`` under the car's engine lines at every speed of
    ``rpm_grid``.

    Parameters
    ----------
    car : Car
        Its engine's lines drive the model, its cylinders on their throws
        (:func:`ridelib.models.driveline.input_dofs`).
    model : LumpedModel
        The car's driveline or vehicle.
    outputs : dict
        Label -> state index or :class:`ridelib.lumped.Output`.
    lines : tuple, optional
        ``(freq_hz (S, K), coefficients (n_cyl, S, K))`` from :func:`engine_lines` (computed
        if not given).
    """
    rpm = np.atleast_1d(np.asarray(rpm_grid, dtype=float))
    f, U = engine_lines(car, rpm) if lines is None else lines
    S, K = f.shape
    inputs = driveline.input_dofs(car)
    if U.shape != (len(inputs), S, K):
        raise ValueError(f"lines: coefficients must have shape ({len(inputs)}, {S}, {K}), got "
                         f"{U.shape}")
    rows = list(outputs.values())
    z = lumped.line_response(model, inputs, f.ravel(), U.reshape(U.shape[0], -1), rows,
                             label=f"run-up {gear}")
    units = tuple(o.unit for o in lumped.outputs.as_outputs(model, rows))
    return RunUp(gear, float(ratio), rpm, np.arange(1, K + 1) / 2.0, f,
                 z.Z.reshape(len(rows), S, K), tuple(outputs), units)


def shaft_elements(model, label: str = SHAFT_LABEL) -> tuple[str, str]:
    """The names of the spring and the dashpot of ``model`` labelled ``label``."""
    names = tuple(next((e.name for e in model.elements[kind] if e.label == label), None)
                  for kind in ("springs", "dampers"))
    if None in names:
        raise ValueError(f"{model.name}: no spring and dashpot labelled {label!r}")
    return names


def vehicle_outputs(model, shaft=None) -> dict:
    """The run-up's outputs of the vehicle: wheel speed, ``shaft`` torque (spring and dashpot
    names; default the half-shafts, :func:`shaft_elements`), body acceleration."""
    shaft = shaft_elements(model) if shaft is None else shaft
    return {
        OUTPUTS[0]: model.state(driveline.wheel(model), "velocity"),
        OUTPUTS[1]: model.element_output(*shaft, label=OUTPUTS[1]),
        OUTPUTS[2]: model.motion_output(vehicle.BODY, "acceleration"),
    }


#: The car's parts a run-up reads: all but the seat and its occupant (its outputs are the
#: vehicle model's, tested); the store names a run by their values.
READ_PARTS = tuple(p for p in car_module.PARTS if p not in car_module.SEAT_PARTS)


def gear_runup(car: Car, op: OperatingPoint, gear: str) -> RunUp:
    """:func:`runup` of the car's vehicle model in ``gear`` over :data:`RPM_GRID`: the outputs
    of :func:`vehicle_outputs`."""
    model = campbell.gear_model(car, op, gear, "vehicle")
    return runup(car, model, vehicle_outputs(model), gear=gear,
                 ratio=car.driveline.gearbox.ratio(gear))
