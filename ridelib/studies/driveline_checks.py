"""The paper's time-domain argument for the driveline, checked (Sec. 2.3, notebook 04).

The paper computes the forced response in the frequency domain (Eq. 7) and argues that a
Runge-Kutta integration of Eq. (5) from rest gives the same spectrum. Here:

* :func:`time_domain_check` -- Runge-Kutta from rest (fixed-step RK4 as Simulink's ``ode4``,
  or solve_ivp DOP853) against Eq. (7) at the engine lines, with the exact periodic steady
  state alongside;
* :func:`initial_state_cost` -- what a wrong initial state costs a 2 s record, from the
  exact transient ``exp(A t) (y0 - y_ss(0))``;
* :func:`decay_time_constant_s` -- the decay of that transient, read off its peaks.

The tools are the general ones of :mod:`ridelib.lumped` (:func:`~ridelib.lumped.simulate_rk4`,
:func:`~ridelib.lumped.simulate`, :func:`~ridelib.lumped.periodic_steady_state`,
:func:`~ridelib.lumped.free_response`, :func:`~ridelib.lumped.forced_response`) under
:func:`ridelib.models.driveline.engine_loading`.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from .. import _checks, lumped, paper, spectra
from ..car import Car
from ..engine import spec as engine_spec
from ..lumped import LumpedModel
from ..models import driveline


@dataclasses.dataclass(frozen=True)
class TimeDomainCheck:
    """Result of :func:`time_domain_check` (all spectra amplitude-scaled, flattop).

    ``time_s``, ``simulated`` and ``steady`` are the full state histories (2n, N) of the
    Runge-Kutta run from rest (``method``) and of the periodic steady state; ``lines_hz``
    the bins compared; there, ``frequency_domain`` is |Z| of Eq. (7) (``G`` times the
    windowed input), ``time_domain`` the |FFT| of the last record of the simulation and
    ``steady_windowed`` that of the same record of the exact periodic steady state (the
    windowed *output*);
    ``run_time_s`` is the wall time of the integration.
    """

    rpm: float
    fs_hz: float
    output: int
    time_s: np.ndarray
    simulated: np.ndarray
    steady: np.ndarray
    rtol: float
    method: str
    run_time_s: float
    lines_hz: np.ndarray
    frequency_domain: np.ndarray
    time_domain: np.ndarray
    steady_windowed: np.ndarray

    @property
    def relative_difference(self) -> np.ndarray:
        """(time-domain - Eq. 7) / Eq. 7 at each line."""
        return self.time_domain / self.frequency_domain - 1.0

    @property
    def transient_residue(self) -> np.ndarray:
        """(time-domain - windowed steady state) / windowed steady state at each line."""
        return self.time_domain / self.steady_windowed - 1.0


def time_domain_check(car: Car, model: LumpedModel, rpm: float, *,
                      n_tiles: int = 3, n_lines: int = 4, rtol: float = 1e-4,
                      output: int | None = None, method: str = "rk4") -> TimeDomainCheck:
    """The paper's argument, checked: Runge-Kutta from rest vs Eq. (7), at the lines.

    The 2 s torque record at ``rpm`` is repeated ``n_tiles`` times and integrated from rest:
    ``method="rk4"`` by the fixed-step classical Runge-Kutta at the record's sample time
    (:func:`ridelib.lumped.simulate_rk4`, Simulink's ``ode4``; ``rtol`` is not used),
    ``"dop853"`` by :func:`ridelib.lumped.simulate` (solve_ivp DOP853, ``rtol``,
    ``atol = 1e-6 rtol``; about 3 s of CPU per simulated second). The
    flattop spectrum of the last record of ``output`` is compared with Eq. (7)
    (:func:`ridelib.lumped.forced_response`) at the first ``n_lines`` engine lines
    (:func:`ridelib.models.driveline.excitation_lines_hz`). The periodic steady state is returned
    too, so the transient ``simulated - steady`` can be examined.

    Parameters
    ----------
    car : Car
        Its engine drives the model.
    model : LumpedModel
        The car's driveline (or vehicle).
    rpm : float
        Engine speed (the torques of :func:`ridelib.engine.excitation`).
    n_tiles : int
        Records simulated in a row (2..20); the last one is compared.
    n_lines : int
        Engine lines compared.
    rtol : float
        solve_ivp relative tolerance.
    output : int, optional
        State index; default the wheel speed (the paper's state 28).
    method : {"rk4", "dop853"}
        The integrator.
    """
    _checks.in_range("n_tiles", n_tiles, 2, 20)
    _checks.one_of("method", method, ("rk4", "dop853"))
    output = _output(model, output)
    exc = engine_spec.excitation(car.engine, rpm)
    record = driveline.engine_loading(car, exc)
    n_rec = record.n_samples
    run = record.repeated(n_tiles)
    t0 = time.perf_counter()
    y = (lumped.simulate_rk4(model, run) if method == "rk4"
         else lumped.simulate(model, run, rtol=rtol, atol=1e-6 * rtol))
    run_time_s = time.perf_counter() - t0
    y_ss = np.tile(lumped.periodic_steady_state(model, record), (1, n_tiles))
    resp = lumped.forced_response(model, record, [output], window=paper.WINDOW)
    freq, X, _ = spectra.windowed_fft(y[output, -n_rec:], exc.fs_hz, paper.WINDOW)
    _, Xs, _ = spectra.windowed_fft(y_ss[output, -n_rec:], exc.fs_hz, paper.WINDOW)
    if not np.allclose(freq[:resp.freq_hz.size], resp.freq_hz):
        raise RuntimeError("time- and frequency-domain spectra have different bins")
    bins = driveline.line_bins(resp.freq_hz, driveline.excitation_lines_hz(rpm)[:n_lines])
    return TimeDomainCheck(
        float(rpm), exc.fs_hz, output, run.time_s, y, y_ss, rtol, method, run_time_s,
        resp.freq_hz[bins], np.abs(resp.Z[0, bins]), np.abs(X[bins]), np.abs(Xs[bins]),
    )


def _output(model: LumpedModel, output: int | None) -> int:
    """The state to compare: default the wheel speed (the paper's state 28)."""
    if output is None:
        return model.state(driveline.wheel(model), "velocity")
    return _checks.index("output", output, 2 * model.n_dof)


@dataclasses.dataclass(frozen=True)
class InitialStateCost:
    """Result of :func:`initial_state_cost`: errors of records starting at ``window_starts_s``.

    ``line_error`` (windows x lines) is ``|X_w| / |X_w,ss| - 1`` at ``lines_hz`` (flattop
    spectra of the record and of the steady state over the same record); ``rms_error``
    (windows,) the RMS of the transient over the record relative to the steady RMS.
    """

    window_starts_s: np.ndarray
    lines_hz: np.ndarray
    line_error: np.ndarray
    rms_error: np.ndarray


def initial_state_cost(car: Car, model: LumpedModel, rpm: float, y0, window_starts_s, *,
                       n_lines: int = 4, output: int | None = None) -> InitialStateCost:
    """What an initial state costs: the error of a 2 s record starting at each time.

    The exact solution from ``y0`` under the repeated torque record is ``y_ss(t) +
    exp(A t) (y0 - y_ss(0))`` (:func:`ridelib.lumped.periodic_steady_state`,
    :func:`ridelib.lumped.free_response`); the transient is the second term. For each window
    start ``t_w`` the record ``[t_w, t_w + 2 s]`` of ``output`` is compared with the steady
    state over the same record: in its flattop spectrum at the first ``n_lines`` engine
    lines, and in RMS.

    Parameters
    ----------
    car : Car
    model : LumpedModel
        The car's driveline.
    rpm : float
        Engine speed.
    y0 : array_like
        Initial state (2n,).
    window_starts_s : array_like
        Start times (s, >= 0) of the records examined.
    n_lines : int
        Engine lines compared.
    output : int, optional
        State index; default the wheel speed (the paper's state 28).
    """
    output = _output(model, output)
    exc = engine_spec.excitation(car.engine, rpm)
    record = driveline.engine_loading(car, exc)
    n_rec = record.n_samples
    y_ss = lumped.periodic_steady_state(model, record)
    y0 = np.asarray(y0, dtype=float)
    starts = np.atleast_1d(np.asarray(window_starts_s, dtype=float))
    _checks.non_negative("window_starts_s", starts)
    freq = np.fft.rfftfreq(n_rec, 1.0 / exc.fs_hz)
    bins = driveline.line_bins(freq, driveline.excitation_lines_hz(rpm)[:n_lines])
    line_err = np.empty((starts.size, bins.size))
    rms_err = np.empty(starts.size)
    for i, tw in enumerate(starts):
        idx = np.arange(n_rec) + int(round(tw * exc.fs_hz))
        steady = y_ss[output, idx % n_rec]
        trans = lumped.free_response(model, idx / exc.fs_hz, y0 - y_ss[:, 0], [output])[0]
        _, X, _ = spectra.windowed_fft(steady + trans, exc.fs_hz, paper.WINDOW)
        _, Xs, _ = spectra.windowed_fft(steady, exc.fs_hz, paper.WINDOW)
        line_err[i] = np.abs(X[bins]) / np.abs(Xs[bins]) - 1.0
        rms_err[i] = np.sqrt(np.mean(trans**2) / np.mean((steady - steady.mean()) ** 2))
    return InitialStateCost(starts, freq[bins], line_err, rms_err)


def decay_time_constant_s(time_s, x, t_start_s: float = 0.0) -> float:
    """Time constant of an exponentially decaying oscillation, from its peaks.

    Fits ``log |x|`` at the local maxima of ``|x|`` after ``t_start_s`` by a straight line;
    returns ``-1 / slope``. Used on the transient ``simulated - steady`` of the wheel
    rotation, where the lightly damped shuffle dominates once the faster modes have died.
    """
    t = np.asarray(time_s, dtype=float)
    a = np.abs(np.asarray(x, dtype=float))
    keep = t >= t_start_s
    t, a = t[keep], a[keep]
    pk = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    if pk.size < 3:
        raise ValueError("decay_time_constant_s: fewer than 3 peaks after t_start_s")
    slope = np.polyfit(t[pk], np.log(a[pk]), 1)[0]
    if slope >= 0:
        raise ValueError("decay_time_constant_s: the peaks do not decay")
    return -1.0 / slope
