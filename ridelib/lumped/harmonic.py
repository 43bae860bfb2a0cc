"""Exact steady states under periodic loads (harmonic balance) and response spectra under
random ones.

A periodic load is a set of lines ``u(t) = sum_k Re(U_k exp(i w_k t))``; the model's steady
state is then exactly ``y(t) = sum_k Re(Z_k exp(i w_k t))`` with ``Z_k = G(i w_k) U_k``
(:func:`line_response`): no window, no record length, no initial state. A stationary random
load is described by its one-sided cross-spectral density ``S_uu(f)``; the response has the
PSD ``S_yy = G S_uu G^H`` (:class:`RandomResponse`), evaluated wherever ``G`` is needed (a
lightly damped mode is much narrower than any record's bins).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _checks
from .frequency_response import kept_frf


def _frf(model, dofs, outputs, f) -> np.ndarray:
    # a free rigid body (the vehicle) has G infinite at 0 Hz only: lines and spectra are at
    # f > 0, so the model says whether it may have one
    return kept_frf(f, model, tuple(dofs), tuple(outputs), None)


@dataclasses.dataclass(frozen=True)
class LineResponse:
    """The exact steady-state lines of chosen states: ``y(t) = sum_k Re(Z[:, k] e^{i w_k t})``.

    ``Z`` is (outputs, lines) complex in state units (rad, m, rad/s, m/s); ``freq_hz`` the
    line frequencies; ``outputs`` the state indices of the rows.
    """

    label: str
    freq_hz: np.ndarray
    Z: np.ndarray
    outputs: tuple

    @property
    def amplitude(self) -> np.ndarray:
        """``|Z|``: the amplitude of each line (outputs, lines)."""
        return np.abs(self.Z)


def line_response(model, dofs, freq_hz, coefficients, outputs, *, label: str = "") \
        -> LineResponse:
    """Harmonic balance: ``Z_k = G(i 2 pi f_k) U_k`` for loads ``sum_k Re(U_k e^{i w_k t})``.

    Parameters
    ----------
    model : LumpedModel
    dofs : sequence of str
        The DOFs the loads act on (generalised forces), one per row of ``coefficients``.
    freq_hz : array_like, shape (K,)
        Line frequencies (Hz, > 0).
    coefficients : array_like, shape (len(dofs), K)
        Complex amplitudes ``U_k`` of the loads (N m or N).
    outputs : sequence of int
        State indices (``model.state(name, kind)``).
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    _checks.positive("freq_hz", f)
    U = np.asarray(coefficients, dtype=complex)
    if U.shape != (len(dofs), f.size):
        raise ValueError(f"coefficients must have shape ({len(dofs)}, {f.size}) (DOFs x lines), "
                         f"got {U.shape}")
    _checks.finite("coefficients", np.abs(U))
    G = _frf(model, dofs, outputs, f)                     # (K, p, m)
    return LineResponse(label, f, np.einsum("kpm,mk->pk", G, U), tuple(outputs))


@dataclasses.dataclass(frozen=True)
class RandomResponse:
    """The PSD of chosen states under a random load of cross-spectral density ``spectrum``.

    ``spectrum`` is any object with ``at(freq_hz) -> (N, m, m)``, the one-sided density
    ``E[U_i conj(U_j)]`` per Hz on the DOFs ``dofs`` (e.g.
    :class:`ridelib.engine.harmonics.CrossSpectrum`).
    """

    model: object
    dofs: tuple
    outputs: tuple
    spectrum: object
    label: str = ""

    def psd(self, freq_hz) -> np.ndarray:
        """``diag(G S_uu G^H)`` at ``freq_hz`` (> 0): (outputs, N), state units^2 / Hz."""
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        _checks.positive("freq_hz", f)
        G = _frf(self.model, self.dofs, self.outputs, f)    # (N, p, m)
        S = np.asarray(self.spectrum.at(f))                  # (N, m, m)
        return np.real(np.einsum("fpi,fij,fpj->pf", G, S, np.conj(G)))
