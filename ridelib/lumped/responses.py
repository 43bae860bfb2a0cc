"""Responses of a lumped model to a :class:`~ridelib.lumped.Loading`.

* :func:`forced_response` -- the paper's Eq. (7), ``Z(iw) = G(iw) U(iw)``: the windowed FFT
  of the loading times the frequency response of the chosen states;
* :func:`periodic_steady_state` -- the exact steady state under the record repeated for ever
  (Eq. (7) with the rectangular-window DFT and its inverse);
* :func:`simulate` -- Eq. (5) integrated by Runge-Kutta (scipy ``solve_ivp``), the paper's
  time-domain route;
* :func:`simulate_rk4` -- Eq. (5) by the classical fixed-step Runge-Kutta (Simulink's
  ``ode4``) at the loading's sample time, as the linear recurrence it is;
* :func:`free_response` -- ``exp(A t) y0`` from the model's eigen-solution (Eq. (5), u = 0).

States are 0-based indices into ``y = [x, xdot]``; ``model.state(name, kind)`` names them.
:func:`forced_response` also takes element outputs (``model.element_output("k12", "c12")``:
the half-shaft torque; :mod:`ridelib.lumped.outputs`). For a model with gear meshes or
massless nodes every result is on the physical DOFs (``x = T q + D F``).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import _checks, spectra
from . import outputs as _outputs
from .frequency_response import kept_frf
from .loading import Loading
from .model import LumpedModel


@dataclasses.dataclass(frozen=True)
class ForcedResponse:
    """Steady forced response ``Z(iw) = G(iw) U(iw)`` of Eq. (7) (see :func:`forced_response`).

    Attributes
    ----------
    label : str
        The loading's label (e.g. "engine torques at 3000 rpm").
    freq_hz : numpy.ndarray
        Bins of the windowed record that were kept (Hz).
    Z : numpy.ndarray
        (outputs, bins) complex, amplitude-scaled like :func:`ridelib.spectra.windowed_fft`:
        ``|Z|`` is the amplitude of a periodic component (state units: rad, m, rad/s, m/s).
    enbw_hz : float
        Equivalent noise bandwidth of the window (Hz): ``|Z|^2 / (2 enbw_hz)`` is a PSD.
    outputs : tuple of int or Output
        The state indices (or outputs) of the rows of ``Z``.
    """

    label: str
    freq_hz: np.ndarray
    Z: np.ndarray
    enbw_hz: float
    outputs: tuple

    def __repr__(self):
        a = np.abs(self.Z)
        k = np.unravel_index(int(np.argmax(a)), a.shape) if a.size else (0, 0)
        top = (f"; largest |Z| {a[k]:.3g} at {self.freq_hz[k[1]]:.4g} Hz (output {k[0]})"
               if a.size else "")
        return (f"ForcedResponse({self.label!r}: {len(self.outputs)} output(s), "
                f"{self.freq_hz.size} bins {self.freq_hz[0]:g}-{self.freq_hz[-1]:g} Hz"
                f"{top})") if self.freq_hz.size else f"ForcedResponse({self.label!r}: empty)"

    def to_dict(self) -> dict:
        """Frequencies and ``|Z|`` per output as lists (the complex values as re/im)."""
        return {"label": self.label, "freq_hz": self.freq_hz.tolist(),
                "enbw_hz": self.enbw_hz, "outputs": [str(o) for o in self.outputs],
                "re": self.Z.real.tolist(), "im": self.Z.imag.tolist()}

    def to_csv(self, path=None) -> str:
        """``freq_hz,abs_Z0,abs_Z1,...`` as CSV text; written to ``path`` if given."""
        from .._io import atomic_write_text

        head = "freq_hz," + ",".join(f"abs_Z{i}" for i in range(self.Z.shape[0])) + "\n"
        rows = "".join(f"{f:.9g}," + ",".join(f"{abs(z):.9g}" for z in self.Z[:, j]) + "\n"
                       for j, f in enumerate(self.freq_hz))
        if path is not None:
            atomic_write_text(path, head + rows)
        return head + rows

    def plot(self, ax=None, **kw):
        """The amplitude spectrum of an output (``output=0``, ``db=False``); the axes."""
        from ..plotting import results  # presentation, on demand

        return results.plot_spectrum(self, ax=ax, **kw)

    def peaks_hz(self, n: int = 6, output: int = 0) -> np.ndarray:
        """The ``n`` largest peaks (Hz, ascending) of ``|Z|`` of ``output`` above 1 Hz.

        6 dB prominence; each line is placed by the centroid of its flat-top top
        (:func:`ridelib.spectra.find_peaks_hz` with ``refine="centroid"``).
        """
        return spectra.find_peaks_hz(self.freq_hz, np.abs(self.Z[output]), n=n,
                                     prominence_db=6.0, refine="centroid", fmin_hz=1.0)


def _require_loading(loading) -> Loading:
    if not isinstance(loading, Loading):
        raise TypeError("loading must be a ridelib.lumped.Loading (forces on named DOFs, "
                        "e.g. ridelib.models.driveline.engine_loading(car, "
                        "ridelib.engine.spec.excitation(car.engine, rpm))), "
                        f"got {type(loading).__name__}")
    return loading


def _state_list(model: LumpedModel, outputs) -> list:
    if isinstance(outputs, int | np.integer | _outputs.Output):
        outputs = [outputs]
    return [o if isinstance(o, _outputs.Output) else
            _checks.index("outputs (state index)", o, 2 * model.n_dof) for o in outputs]


def forced_response(model: LumpedModel, loading: Loading, outputs, *, window: str = "flattop",
                    fmin_hz: float = 0.0, fmax_hz: float = 200.0) -> ForcedResponse:
    """Eq. (7): the windowed FFT of the loading times ``G(iw)`` of the chosen states.

    Parameters
    ----------
    model : LumpedModel
        Must be stable, or have a free rigid-body mode with ``fmin_hz > 0``.
    loading : Loading
        Generalised forces on named DOFs of ``model``.
    outputs : sequence of int or Output
        State indices (0-based; ``model.state(name, kind)``) or outputs
        (``model.element_output(...)``) to return.
    window : str
        scipy window for the FFT of the input (the paper uses flattop, which reads the
        amplitude of a line wherever it falls between bins).
    fmin_hz, fmax_hz : float
        Frequency range kept (Hz). ``fmin_hz > 0`` drops the 0 Hz bin and then accepts a
        free rigid-body mode (where G is infinite at 0 Hz).

    Returns
    -------
    ForcedResponse
        ``Z`` (outputs, bins), labelled with the loading's label.
    """
    loading = _require_loading(loading)
    outputs = tuple(_state_list(model, outputs))
    _checks.non_negative("fmin_hz", fmin_hz)
    if not fmax_hz > fmin_hz:
        raise ValueError(f"fmax_hz must be > fmin_hz = {fmin_hz:g}, got {fmax_hz!r}")
    freq, U, enbw = spectra.windowed_fft(loading.values, loading.fs_hz, window)
    keep = (freq >= fmin_hz) & (freq <= fmax_hz)
    freq, U = freq[keep], U[:, keep]
    G = kept_frf(freq, model, tuple(loading.dofs), outputs, fmin_hz > 0)  # (N, p, m)
    Z = np.einsum("fpi,if->pf", G, U)
    return ForcedResponse(loading.label, freq, Z, enbw, outputs)


def periodic_steady_state(model: LumpedModel, loading: Loading) -> np.ndarray:
    """The steady state of Eq. (5) when the loading's record repeats for ever: (2n, N) states.

    The record of length ``T`` is one period of a periodic input whose lines sit exactly on
    the DFT bins ``k / T``; Eq. (7) with the rectangular-window DFT, ``Y_k = G(i 2 pi k / T)
    U_k``, and the inverse DFT give the periodic response at the samples. It is the solution
    the frequency-domain route describes -- the one that needs no initial state -- and
    ``periodic_steady_state(...)[:, 0]`` is the initial state that starts a simulation on it.
    (The DFT interpolates the samples band-limited, :func:`simulate` linearly; the
    difference is a factor ``sinc^2(f / fs)``, 3e-4 at 100 Hz for 10 kHz samples.)

    Parameters
    ----------
    model : LumpedModel
        Must be stable (the 0 Hz bin is evaluated).
    loading : Loading

    Returns
    -------
    numpy.ndarray
        (2n, N) states at the loading's sample times.
    """
    loading = _require_loading(loading)
    n_samples = loading.n_samples
    freq = np.fft.rfftfreq(n_samples, 1.0 / loading.fs_hz)
    G = model.frf(list(loading.dofs))(freq)                     # (F, 2n, m)
    Y = np.einsum("fpi,if->pf", G, np.fft.rfft(loading.values, axis=1))
    return np.fft.irfft(Y, n=n_samples, axis=1)


def simulate(model: LumpedModel, loading: Loading, y0=None, *, rtol: float = 1e-8,
             atol: float = 1e-12) -> np.ndarray:
    """Integrate Eq. (5) with scipy ``solve_ivp`` (DOP853; the paper's Runge-Kutta route).

    Parameters
    ----------
    model : LumpedModel
    loading : Loading
        The forces, linearly interpolated between samples; the solution is returned at the
        loading's sample times ``loading.time_s`` (use ``loading.repeated(k)`` for a longer
        run of a periodic input).
    y0 : array_like, optional
        Initial state (2n,); default rest.
    rtol, atol : float
        solve_ivp tolerances (the step is also limited to one sample).

    Returns
    -------
    numpy.ndarray
        The state history ``y`` (2n, N) of the physical DOFs (for a model with meshes or
        massless nodes integrated in the internal coordinates, ``y0`` then given on the
        physical DOFs and projected, and mapped back: ``x = T q + D F``; a massless node's
        velocity takes ``D dF/dt`` from the samples).
    """
    from scipy.integrate import solve_ivp

    loading, A, B, y0 = _integration_inputs(model, loading, y0)
    t, u = loading.time_s, loading.values
    dt = t[1] - t[0]
    Bu = B @ u

    def rhs(tt, y):
        k = min(max(int((tt - t[0]) / dt), 0), t.size - 2)
        a = (tt - t[k]) / dt
        return A @ y + (1 - a) * Bu[:, k] + a * Bu[:, k + 1]

    sol = solve_ivp(rhs, (t[0], t[-1]), y0, t_eval=t, method="DOP853", rtol=rtol, atol=atol,
                    max_step=dt)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return _physical_history(model, loading, sol.y)


#: :func:`simulate_rk4`'s default largest ``|lambda| h`` (step ``h``, eigenvalues ``lambda``
#: of Eq. (5)): the classical Runge-Kutta is stable up to 2.83 on the imaginary axis; at 1 its
#: amplitude error per step is below 0.3 % for the stiffest mode and far below for the modes
#: that carry the response.
RK4_MAX_LAMBDA_H = 1.0


def rk4_substeps(model: LumpedModel, fs_hz: float, max_lambda_h: float = RK4_MAX_LAMBDA_H) -> int:
    """Runge-Kutta steps per sample interval ``1 / fs_hz`` for ``|lambda| h <= max_lambda_h``
    over every eigenvalue of ``model`` (:func:`simulate_rk4`)."""
    _checks.positive("fs_hz", fs_hz)
    _checks.in_range("max_lambda_h", max_lambda_h, 1e-3, 2.5)
    A, _ = model.state_space([model.dofs[0].name])
    lam = float(np.max(np.abs(np.linalg.eigvals(A)))) if A.size else 0.0
    return max(1, int(np.ceil(lam / fs_hz / max_lambda_h)))


def rk4_recurrence(A, B, dt: float, substeps: int = 1):
    """The classical Runge-Kutta over one sample interval as ``(P, Q0, Q1)``.

    For ``dy/dt = A y + B u(t)`` with ``u`` linear between samples ``u_k``, ``u_{k+1}``,
    ``substeps`` RK4 steps of ``h = dt / substeps`` (stages at ``t``, ``t + h/2``, ``t + h``)
    are linear in ``(y_k, u_k, u_{k+1})``: ``y_{k+1} = P y_k + Q0 u_k + Q1 u_{k+1}`` exactly
    (the same arithmetic in exact numbers; round-off differs). The stages are applied here to
    the matrices instead of to one state, once.
    """
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    n, p = B.shape
    _checks.positive("dt", dt)
    substeps = int(substeps)
    if substeps < 1:
        raise ValueError(f"substeps must be a whole number >= 1, got {substeps}")
    h = dt / substeps
    # Y maps [y_k, u_k, u_{k+1}] to the state; forcing(tau) maps it to B u(t_k + tau)
    Y = np.zeros((n, n + 2 * p))
    Y[:, :n] = np.eye(n)

    def forcing(tau):
        F = np.zeros((n, n + 2 * p))
        F[:, n:n + p] = (1.0 - tau / dt) * B
        F[:, n + p:] = (tau / dt) * B
        return F

    for j in range(substeps):
        tau = j * h
        k1 = A @ Y + forcing(tau)
        k2 = A @ (Y + 0.5 * h * k1) + forcing(tau + 0.5 * h)
        k3 = A @ (Y + 0.5 * h * k2) + forcing(tau + 0.5 * h)
        k4 = A @ (Y + h * k3) + forcing(tau + h)
        Y = Y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return Y[:, :n], Y[:, n:n + p], Y[:, n + p:]


def simulate_rk4(model: LumpedModel, loading: Loading, y0=None, *,
                 substeps: int | None = None) -> np.ndarray:
    """Integrate Eq. (5) by the classical fixed-step Runge-Kutta (Simulink's ``ode4``).

    The time-domain route of a Simulink model run at a fixed step: ``substeps`` RK4 steps per
    sample interval of ``loading`` (default :func:`rk4_substeps`: ``|lambda| h <= 1`` for the
    stiffest mode), the forces linearly interpolated between samples as in :func:`simulate`.
    A linear model makes the integrator a linear recurrence (:func:`rk4_recurrence`), so a
    sample costs one matrix-vector product whatever the number of steps: about 0.3 s for the
    60 000 samples of a 6 s run of the 14-DOF driveline, where adaptive DOP853
    (:func:`simulate`), held to ~20 us steps by the crankshaft's 4 kHz modes, takes ~20 s.

    Parameters and the returned history are those of :func:`simulate`.
    """
    loading, A, B, y0 = _integration_inputs(model, loading, y0)
    u = loading.values
    dt = 1.0 / loading.fs_hz
    if substeps is None:
        substeps = rk4_substeps(model, loading.fs_hz)
    P, Q0, Q1 = rk4_recurrence(A, B, dt, substeps)
    drive = Q0 @ u[:, :-1] + Q1 @ u[:, 1:]          # (n, N-1), every interval at once
    y = np.empty((y0.size, u.shape[1]))
    y[:, 0] = y0
    state = y0.copy()
    for k in range(u.shape[1] - 1):                  # the recurrence itself is sequential
        state = P @ state + drive[:, k]
        y[:, k + 1] = state
    return _physical_history(model, loading, y)


def _integration_inputs(model: LumpedModel, loading, y0):
    """The loading checked, the internal ``A, B`` and the initial internal state (rest by
    default; a physical ``y0`` projected for a model with meshes or massless nodes)."""
    loading = _require_loading(loading)
    A, B = model.state_space(list(loading.dofs))
    n = model.n_dof
    y0 = np.zeros(2 * n) if y0 is None else np.asarray(y0, dtype=float)
    if y0.shape != (2 * n,):
        raise ValueError(f"y0 must have shape ({2 * n},), got {y0.shape}")
    red = model.reduction
    if not red.identity:
        y0 = _to_internal(red, y0)
    return loading, A, B, y0


def _physical_history(model: LumpedModel, loading: Loading, y) -> np.ndarray:
    """An internal state history (``[q, qdot]``) on the physical DOFs: ``x = T q + D F``."""
    red = model.reduction
    if red.identity:
        return y
    F = model.input_matrix(list(loading.dofs)) @ loading.values
    nq = red.M.shape[0]
    x = red.T @ y[:nq] + red.D @ F
    v = red.T @ y[nq:] + red.D @ np.gradient(F, 1.0 / loading.fs_hz, axis=1)
    return np.concatenate([x, v])


def _to_internal(red, y) -> np.ndarray:
    """Physical state(s) ``[x, xdot]`` -> internal ``[q, qdot]`` (least squares through T:
    exact for a state that satisfies the constraints)."""
    n = red.T.shape[0]
    Tp = np.linalg.pinv(red.T)
    return np.concatenate([Tp @ y[:n], Tp @ y[n:]])


def free_response(model: LumpedModel, time_s, y0, outputs=None) -> np.ndarray:
    """``exp(A t) y0``: the free vibration from state ``y0`` (Eq. 5 with u = 0).

    By linearity this is exactly what a wrong initial state adds to a simulation: starting at
    ``y0`` instead of on the steady state ``y_ss(0)`` adds ``free_response(t, y0 - y_ss(0))``.
    Evaluated by the model's eigen-solution (:meth:`LumpedModel.eigen`, balanced,
    conditioning-checked), in chunks.

    Parameters
    ----------
    model : LumpedModel
    time_s : array_like
        Times (s) after the start.
    y0 : array_like
        Initial state (2n,).
    outputs : sequence of int, optional
        State indices; default all ``2n`` states.

    Returns
    -------
    numpy.ndarray
        (len(outputs), len(time_s)) states (physical DOFs; ``y0`` too).
    """
    t = np.asarray(time_s, dtype=float)
    y0 = np.asarray(y0, dtype=float)
    if y0.shape != (2 * model.n_dof,):
        raise ValueError(f"y0 must have shape ({2 * model.n_dof},), got {y0.shape}")
    outputs = list(range(2 * model.n_dof)) if outputs is None else _state_list(model, outputs)
    if any(isinstance(o, _outputs.Output) for o in outputs):
        raise ValueError("free_response takes state indices only")
    eig = model.eigen()
    red = model.reduction
    right = eig.right
    if not red.identity:
        y0 = _to_internal(red, y0)
        right = np.kron(np.eye(2), red.T) @ right     # physical [x, xdot] of each mode
    W = right[outputs, :] * (eig.left @ y0)[None, :]
    out = np.empty((len(outputs), t.size))
    # Chunks bound the (modes x times) exponential table to ~10 MB.
    for s in range(0, t.size, 20000):
        out[:, s:s + 20000] = (W @ np.exp(eig.eigenvalues[:, None] * t[None, s:s + 20000])).real
    return out
