"""Model updating: fit lumped-model parameters so chosen peaks sit at target frequencies.

One routine serves the driveline (five |G| peaks) and the vehicle (the body-velocity modes):
bounded least squares on log-parameters with a weak prior towards the estimated values,
then an outer loop that moves the eigenvalue targets by the offset between each |G| peak and
its damped natural frequency, so the transfer-function peaks themselves end on target.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
from scipy import optimize

from . import _checks


@dataclasses.dataclass(frozen=True)
class FitResult:
    """Outcome of :func:`fit_peaks`: fitted values, targets, achieved peaks, residuals."""

    values: dict
    targets_hz: np.ndarray
    achieved_hz: np.ndarray
    relative_error: np.ndarray
    free: tuple
    bounds: dict
    start: dict
    message: str


def match_nearest(found_hz, targets_hz) -> np.ndarray:
    """For each target the nearest (in log frequency) of ``found_hz``; NaN if none."""
    found = np.asarray(found_hz, dtype=float)
    if found.size == 0:
        return np.full(np.shape(targets_hz), np.nan)
    return np.array([found[np.argmin(np.abs(np.log(found / t)))] for t in targets_hz])


def fit_peaks(build: Callable, start: dict, bounds: dict, targets_hz, *,
              peaks: Callable, match: str = "lowest", prior_weight: float = 0.02,
              peak_iterations: int = 4) -> FitResult:
    """Fit the free parameters of ``build(values) -> LumpedModel`` to target peaks.

    Parameters
    ----------
    build : callable
        ``build(values: dict) -> LumpedModel`` for a full parameter dict.
    start : dict
        Starting (estimated) values of every parameter ``build`` needs.
    bounds : dict
        ``{name: (lo, hi)}`` of the free parameters, physically plausible ranges.
    targets_hz : sequence of float
        Target frequencies, strictly ascending.
    peaks : callable
        ``peaks(model) -> array`` of the measured peak frequencies (e.g. of |G|).
    match : {"lowest", "nearest"}
        How eigenvalues are assigned to targets: the lowest ``len(targets)`` damped
        natural frequencies in order, or the one nearest each target.
    prior_weight : float
        Weight of the pull ``prior_weight * log(value / start)`` on each free parameter; it
        picks, among the many parameter sets that fit, one close to the estimated values.
    """
    targets = np.asarray(targets_hz, dtype=float)
    _checks.positive("targets_hz", targets)
    if np.any(np.diff(targets) <= 0):
        raise ValueError(f"targets_hz must be strictly ascending, got {targets.tolist()}")
    _checks.one_of("match", match, ("lowest", "nearest"))
    names = tuple(bounds)
    for nm in names:
        if nm not in start:
            raise ValueError(f"bounds: {nm!r} is not a parameter; known: {sorted(start)}")
        lo_, hi_ = bounds[nm]
        if not 0 < lo_ < hi_:
            raise ValueError(f"bounds[{nm!r}] must satisfy 0 < lo < hi, got {bounds[nm]}")
    lo = np.log([bounds[nm][0] for nm in names])
    hi = np.log([bounds[nm][1] for nm in names])
    x0 = np.clip(np.log([start[nm] for nm in names]), lo, hi)
    m = targets.size
    eig_targets = targets.copy()

    def values_of(x):
        v = dict(start)
        v.update({nm: float(np.exp(xi)) for nm, xi in zip(names, x, strict=True)})
        return v

    def eigen(model):
        f = model.modes().freq_hz
        if match == "lowest":
            return f[:m] if f.size >= m else None
        return match_nearest(f, eig_targets)

    def residuals(x):
        f = eigen(build(values_of(x)))
        if f is None:
            return np.full(m + x.size, 10.0)
        return np.concatenate([np.log(f / eig_targets), prior_weight * (x - x0)])

    x = x0
    sol = None
    for _ in range(max(1, peak_iterations)):
        sol = optimize.least_squares(residuals, x, bounds=(lo, hi), xtol=1e-12, ftol=1e-12,
                                     gtol=1e-12, max_nfev=400)
        x = sol.x
        model = build(values_of(x))
        found = match_nearest(peaks(model), targets)
        if np.any(~np.isfinite(found)):
            break
        eig_targets = targets * eigen(model) / found
    model = build(values_of(x))
    achieved = match_nearest(peaks(model), targets)
    return FitResult(values_of(x), targets, achieved, achieved / targets - 1, names,
                     dict(bounds), dict(start), sol.message)
