"""Frequency responses ``G(iw) = H (iwI - A)^-1 B`` of a lumped model (Eq. 5-6; Eq. 7's G).

Evaluated by a modal expansion (one eigendecomposition of the balanced A, then one complex
matrix product for all frequencies), guarded by the eigenvector conditioning, with nearly
defective real poles deflated into a triangular block, and a batched second-order solve
``(K - w^2 M + iwC) X = R`` (:func:`direct_response`) as the fallback and as the
independent check. The products run on one BLAS thread (:attr:`FrequencyResponse.BLAS_THREADS`).

The model is any :class:`ridelib.lumped.LumpedModel` (this module reads its ``eigen()``,
``state_space()``, ``K``, ``M``, ``C``, ``reduction``; it does not import the model module,
which imports this one for :meth:`~ridelib.lumped.LumpedModel.frf`). Outputs are state
indices or :class:`~ridelib.lumped.outputs.Output` rows (element forces, accelerations); a
model with gear meshes or massless nodes is evaluated in its internal coordinates and
mapped back to the physical DOFs (``H y + (D_0 + s D_1 + s^2 D_2) u``).
"""

from __future__ import annotations

import dataclasses
import functools
import weakref

import numpy as np
import scipy.linalg as sla

from .. import _blas, _checks, _memo
from . import outputs as _outputs


class FrequencyResponse:
    """Evaluator of ``G(iw)`` for fixed inputs and outputs (see :meth:`LumpedModel.frf`).

    The slider-independent work (eigendecomposition, residue matrix) is done once here
    (and the decomposition is cached per model); each call costs one complex
    ``(N x q) @ (q x p*m)`` product, ``q = 2n`` basis functions (plus one per coupled pair of
    a deflated cluster, see Notes). When the outputs are laid out ``[x_a, x_b, ..., xdot_a,
    xdot_b, ...]`` (e.g. all states, the default) only the displacement half is a product;
    the velocity half is ``iw`` times it.

    Parameters
    ----------
    model : ridelib.lumped.LumpedModel
        The model (must be stable; with ``allow_rigid_body`` a free rigid-body pole is
        accepted and G is refused at 0 Hz).
    inputs : sequence of str or int
        Input DOFs (names or 0-based indices): a unit generalised force on each.
    outputs : sequence of int or Output, optional
        0-based state indices (``model.state(name, kind)``) or outputs
        (``model.element_output(...)``, ``model.motion_output(...)``); default all ``2n``
        states.
    route : {"auto", "modal", "direct"}
        "auto" takes the modal route unless :attr:`condition` reaches
        :attr:`MAX_CONDITION`.
    allow_rigid_body : bool

    Attributes
    ----------
    route : str
        ``"modal"`` or ``"direct"`` (second-order solve), chosen by the conditioning guard.
    condition : float
        2-norm condition number of the (balanced) similarity transform the modal route
        uses: the eigenvector matrix, or, with a deflated cluster, ``[Q1, (Q1 X + Q2) V2]``.
    eigenvector_condition : float
        Condition number of the plain (balanced) eigenvector matrix.
    deflated : int
        Number of poles evaluated in the triangular (Schur) block instead of as simple
        poles (0: plain modal expansion, or the direct route).

    Notes
    -----
    Modal route: ``A`` is balanced (``Ab = D^-1 A D``) and ``Ab = V diag(lambda) V^-1``, so
    ``G = sum_k HV[:, k] (V^-1 B)[k, :] / (iw - lambda_k)``. Its rounding error grows with
    the eigenvector conditioning. A free rigid body restrained only by a weak drag (the
    18-DOF vehicle: poles 0 and -c_d/m = -0.013 rad/s) gives a nearly *defective* pair whose
    two eigenvectors are almost parallel (condition ~3e6), although every other mode is well
    conditioned. Such poles (individual eigenvalue condition numbers above
    :attr:`DEFLATE_KAPPA`, real, at most :attr:`MAX_DEFLATE` of them) are deflated: an
    ordered real Schur form ``Ab = Q [[T11, T12], [0, T22]] Q^T`` puts them in the
    upper-triangular ``T11``, the Sylvester equation ``T11 X - X T22 = -T12`` decouples
    the blocks, and ``T22 = V2 diag(lambda) V2^-1`` is diagonalised. The cluster's
    resolvent ``(sI - T11)^-1`` is evaluated exactly by back substitution (entries
    ``r_a``, ``t_ab r_a r_b``, ... with ``r_a = 1 / (s - t_aa)``), so no ill-conditioned
    eigenvector is ever formed. If the resulting transform is still worse conditioned than
    :attr:`MAX_CONDITION` (e.g. nearly defective oscillatory modes), ``route="auto"``
    falls back to the direct second-order solve.
    """

    #: Condition number of the modal similarity transform above which "auto" goes direct.
    MAX_CONDITION = 1e6
    #: Individual eigenvalue condition number above which a real pole is deflated.
    DEFLATE_KAPPA = 1e4
    #: Largest number of poles deflated into the triangular block.
    MAX_DEFLATE = 4
    #: Frequencies per chunk (bounds the temporary memory; 1024-8192 ran equally fast on
    #: the benchmark machine, 256 and below were slower).
    CHUNK = 2048
    #: BLAS threads for the products of one call (``None``: leave the BLAS setting alone).
    #: The products are small (q <= 2n + 10 inner dimension); with two OpenBLAS threads on
    #: a busy 2-core machine a call waits for a descheduled thread: a (2048 x 28) @ (28 x 1)
    #: product took 8-18 ms instead of 25 us. With one thread an idle machine loses at most
    #: ~1.3x on the widest products. Applied through threadpoolctl when it is installed
    #: (restored on return; other threads' BLAS calls during the call are limited too).
    BLAS_THREADS = 1

    def __init__(self, model, inputs, outputs=None, route: str = "auto",
                 allow_rigid_body: bool = False):
        self.model = model
        n = model.n_dof
        self.inputs = model.dof_indices(inputs, "inputs")
        if outputs is None:
            outputs = list(range(2 * n))
        outputs = list(outputs)
        # The paper's models with state outputs take the plain route (bit-identical to
        # before the toolkit learned element outputs); anything else the general one.
        self._plain = _outputs.is_state_list(outputs) and model.reduction.identity
        if _outputs.is_state_list(outputs):
            self.outputs = [_checks.index("outputs (state index)", o, 2 * n) for o in outputs]
        else:
            _outputs.as_outputs(model, outputs)          # validates
            self.outputs = outputs
        _checks.one_of("route", route, ("auto", "modal", "direct"))
        model.require_stable(allow_rigid_body)
        self.rigid = model.rigid_body_poles() > 0
        dec = _modal_decomposition(model)
        self.eigenvector_condition = dec.eigenvector_condition
        self.condition = dec.condition
        if route == "auto":
            route = "modal" if dec.condition < self.MAX_CONDITION else "direct"
        self.route = route
        self.deflated = dec.T11.shape[0] if route == "modal" else 0
        A, B = model.state_space(self.inputs)
        self._lam = dec.lam
        self.shape = (len(self.outputs), len(self.inputs))
        self._feed = None
        if route == "modal":
            if self._plain:
                Hy = None
                HV = dec.L[self.outputs, :]    # (p, q) left factors at the outputs
            else:
                Hy, Dp = _outputs.internal_matrices(model, self.outputs,
                                                    model.input_matrix(self.inputs))
                HV = Hy @ dec.L
                nz = [k for k in range(3) if Dp[k].any()]
                if nz:
                    self._feed = [(k, Dp[k].ravel().astype(complex)) for k in nz]
            WB = dec.R @ B                     # (q, m)
            # P[k, o*m + i] = HV[o, k] * WB[k, i]: residues of every (output, input) pair.
            P = (HV.T[:, :, None] * WB[:, None, :]).reshape(dec.lam.size, -1)
            # A state that no input reaches through the pattern of A (e.g. the vehicle's
            # vertical DOFs under engine torque: the coupling is one-way) has G exactly 0;
            # the modal sum would leave rounding noise there, so its residues are zeroed.
            reach = _reachable(A, B)
            if self._plain:
                zero = ~reach[self.outputs].ravel()
            else:
                zero = ~(((Hy != 0).astype(np.int64) @ reach) > 0).ravel()
            P[:, zero] = 0
            if self.deflated:
                H1 = dec.L1[self.outputs, :] if self._plain else Hy @ dec.L1   # (p, c)
                B1 = dec.R1 @ B                # (c, m)
                c = self.deflated
                self._triangular = not np.any(np.tril(dec.T11, -1) != 0)
                pairs = ([(a, b) for a in range(c) for b in range(a, c)] if self._triangular
                         else [(a, b) for a in range(c) for b in range(c)])
                P1 = np.stack([(H1[:, a, None] * B1[None, b, :]).ravel() for a, b in pairs])
                P1[:, zero] = 0
                P = np.concatenate([P.astype(complex), P1.astype(complex)])
                self._pairs = pairs
            self._P = np.ascontiguousarray(P, dtype=complex)
            self._T11 = dec.T11
            # Outputs laid out as [x_a, x_b, ..., xdot_a, xdot_b, ...] (e.g. all states):
            # the velocity half is iw times the displacement half.
            d = self.outputs[: len(self.outputs) // 2]
            self._P_disp = None
            if (self._plain and len(self.outputs) % 2 == 0 and all(o < n for o in d)
                    and self.outputs[len(d):] == [n + o for o in d]):
                self._P_disp = np.ascontiguousarray(self._P[:, : len(d) * len(self.inputs)])

    def _basis(self, s: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """Fill ``phi`` (N, q) with the modal route's basis functions at ``s = iw`` (N,)."""
        k = self._lam.size
        np.subtract(s[:, None], self._lam[None, :], out=phi[:, :k])
        np.reciprocal(phi[:, :k], out=phi[:, :k])
        if self.deflated and not self._triangular:
            # a 2 x 2 block in the cluster: its resolvent by a small solve per frequency
            T = self._T11
            inv = np.linalg.inv(s[:, None, None] * np.eye(T.shape[0])[None] - T[None])
            for col, (a, b) in enumerate(self._pairs, start=k):
                phi[:, col] = inv[:, a, b]
        elif self.deflated:
            # Resolvent of the upper-triangular cluster block by back substitution:
            # inv[a, a] = r_a, inv[a, b] = r_a * sum_{a < l <= b} T11[a, l] inv[l, b].
            T = self._T11
            r = 1.0 / (s[:, None] - np.diag(T)[None, :])
            inv = {}
            for b in range(T.shape[0]):
                inv[b, b] = r[:, b]
                for a in range(b - 1, -1, -1):
                    acc = sum(T[a, l] * inv[l, b] for l in range(a + 1, b + 1))
                    inv[a, b] = r[:, a] * acc
            for col, pair in enumerate(self._pairs, start=k):
                phi[:, col] = inv[pair]
        return phi

    def __call__(self, freq_hz, out: np.ndarray | None = None) -> np.ndarray:
        """G at ``freq_hz`` (Hz, >= 0); shape ``(N, outputs, inputs)``, complex.

        Parameters
        ----------
        freq_hz : array_like
            Frequencies (Hz); any order, non-negative.
        out : numpy.ndarray, optional
            Preallocated C-contiguous complex128 array of shape ``(N, outputs, inputs)``
            to fill.
        """
        f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
        _checks.non_negative("freq_hz", f)
        if self.rigid and np.any(f == 0):
            raise ValueError(f"{self.model.name} has a free rigid-body mode: G is infinite at "
                             "freq_hz = 0; evaluate at f > 0 only")
        N = f.size
        p, m = self.shape
        if out is None:
            out = np.empty((N, p, m), dtype=complex)
        elif (out.shape != (N, p, m) or out.dtype != np.complex128
              or not out.flags.c_contiguous):
            raise ValueError(f"out must be complex128 of shape {(N, p, m)} and C-contiguous, "
                             f"got {out.dtype} {out.shape}"
                             + ("" if out.flags.c_contiguous else " (not contiguous)"))
        # Setting the BLAS threads costs ~10 us: not worth it for a few frequencies.
        with _blas.threads(self.BLAS_THREADS if N >= 64 else None):
            self._fill(f, out.reshape(N, p * m))
        return out

    def _fill(self, f: np.ndarray, flat: np.ndarray) -> None:
        N, pm = flat.shape
        if self.route != "modal":
            for s in range(0, N, self.CHUNK):
                sl = slice(s, min(N, s + self.CHUNK))
                flat[sl] = direct_response(self.model, f[sl], self.inputs,
                                           self.outputs).reshape(-1, pm)
            return
        phi = np.empty((min(N, self.CHUNK), self._P.shape[0]), dtype=complex)
        half = self._P_disp.shape[1] if self._P_disp is not None else 0
        for s in range(0, N, self.CHUNK):
            sl = slice(s, min(N, s + self.CHUNK))
            iw = 2j * np.pi * f[sl]
            basis = self._basis(iw, phi[: iw.size])
            if half:
                # Velocity states are iw times the displacement states (y = [x, xdot]):
                # half the product, then one multiply.
                np.matmul(basis, self._P_disp, out=flat[sl, :half])
                np.multiply(iw[:, None], flat[sl, :half], out=flat[sl, half:])
            else:
                np.matmul(basis, self._P, out=flat[sl])
            for k, d in self._feed or ():
                # Feedthrough (mesh forces, loaded massless nodes): (D_0 + s D_1 + s^2 D_2) u.
                flat[sl] += (iw[:, None] ** k) * d[None, :]


@functools.lru_cache(maxsize=16)
def _evaluator(model, inputs: tuple, outputs: tuple, allow_rigid_body) -> FrequencyResponse:
    if allow_rigid_body is None:  # from the model: a free rigid body is evaluated at f > 0
        allow_rigid_body = model.rigid_body_poles() > 0
    return FrequencyResponse(model, list(inputs), list(outputs),
                             allow_rigid_body=allow_rigid_body)


@_memo.on_grid(maxsize=16)
def kept_frf(freq_hz, model, inputs: tuple, outputs: tuple, allow_rigid_body=None) -> np.ndarray:
    """``G`` (N, p, m) of ``model`` at ``freq_hz``, kept per grid: the evaluator is built once
    per (model, inputs, outputs), the values once per grid. A slider asks for the same grid
    at every position (an engine speed: the random part's quadrature grid and the record's
    FFT bins; only the load changes). ``allow_rigid_body=None`` takes it from the model.
    Read-only (shared)."""
    return _evaluator(model, inputs, outputs, allow_rigid_body)(freq_hz)


def _reachable(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """(2n, m) bool: state j is driven by input i through the nonzero pattern of A, B."""
    adj = (A != 0).astype(np.int64)
    reach = B != 0
    while True:
        grown = reach | ((adj @ reach) > 0)
        if np.array_equal(grown, reach):
            return reach
        reach = grown


@dataclasses.dataclass(frozen=True)
class _Decomposition:
    """``A = L diag(lam) R + L1 T11 R1`` (``R L = I``, ``R1 L1 = I``); see FrequencyResponse."""

    lam: np.ndarray
    L: np.ndarray
    R: np.ndarray
    T11: np.ndarray
    L1: np.ndarray
    R1: np.ndarray
    condition: float
    eigenvector_condition: float


_DECOMPOSITIONS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _modal_decomposition(model) -> _Decomposition:
    """Eigen- (or deflated block-) decomposition of the model's A, cached per model."""
    dec = _DECOMPOSITIONS.get(model)
    if dec is None:
        dec = _DECOMPOSITIONS[model] = _decompose(model)
    return dec


def _decompose(model) -> _Decomposition:
    eig = model.eigen()
    lam, V, Vinv, cond = eig.eigenvalues, eig.right, eig.left, eig.condition
    A, _ = model.state_space([0])
    N2 = A.shape[0]
    empty = np.zeros((N2, 0))
    plain = _Decomposition(lam, V, Vinv, np.zeros((0, 0)), empty, empty.T, cond, cond)
    # Individual eigenvalue condition numbers kappa_k = |x_k| |y_k| (y_k^H x_k = 1), on
    # the balanced matrix (the diagonal scaling cancels in each product x_k y_k^H).
    Ab, T = sla.matrix_balance(A, permute=False, separate=True)
    scale = T[0]
    Vb, Wb = V / scale[:, None], Vinv * scale[None, :]
    kappa = np.linalg.norm(Vb, axis=0) * np.linalg.norm(Wb, axis=1)
    bad = kappa > FrequencyResponse.DEFLATE_KAPPA
    tol = eig.pole_tolerance
    c = int(bad.sum())
    if (c == 0 or c > FrequencyResponse.MAX_DEFLATE or c == lam.size
            or np.any(np.abs(lam[bad].imag) > tol)):
        return plain
    # Ordered real Schur form with the flagged poles leading. gees recomputes the
    # eigenvalues (a nearly defective pair moves by ~kappa*eps*|A|), so select by
    # proximity: nearer to a flagged pole than half the gap to the others.
    gap = np.abs(lam[bad][:, None] - lam[~bad][None, :]).min()
    flagged = lam[bad]

    def select(re, im):
        return np.abs(re + 1j * im - flagged).min() < 0.5 * gap

    Tb, Q, sdim = sla.schur(Ab, output="real", sort=select)
    T11, T12, T22 = Tb[:c, :c], Tb[:c, c:], Tb[c:, c:]
    if sdim != c:
        return plain
    if np.any(np.tril(T11, -1) != 0):
        # A nearly defective pair that gees returned as +-i eps (a 2 x 2 block, not two
        # real poles: it depends on the machine's rounding): T11 X - X T22 = -T12 by
        # Bartels-Stewart; the block's resolvent is then a small solve (FrequencyResponse).
        X = sla.solve_sylvester(T11, -T22, -T12)
    else:
        # T11 X - X T22 = -T12 with T11 upper triangular, row by row from the bottom:
        # X[a] (t_aa I - T22) = -T12[a] - sum_{l > a} t_al X[l]  (c small solves; the
        # pencil t_aa I - T22 is regular: the flagged poles are not eigenvalues of T22).
        X = np.zeros((c, T22.shape[0]))
        eye = np.eye(T22.shape[0])
        for a in range(c - 1, -1, -1):
            rhs = -T12[a] - T11[a, a + 1:] @ X[a + 1:]
            X[a] = np.linalg.solve((T11[a, a] * eye - T22).T, rhs)
    lam2, V2 = sla.eig(T22)
    Q1, Q2 = Q[:, :c], Q[:, c:]
    L2 = (Q1 @ X + Q2) @ V2
    Lb = np.concatenate([Q1, L2], axis=1)
    condition = float(np.linalg.cond(Lb))
    # numpy's solve: scipy 1.17's solve took ~10 ms here with two BLAS threads on a busy
    # machine (0.2 ms with one); numpy's takes 0.1 ms either way.
    R2 = np.linalg.solve(V2, Q2.T)
    R1 = Q1.T - X @ Q2.T
    return _Decomposition(
        lam2, L2 * scale[:, None], R2 / scale[None, :], T11,
        Q1 * scale[:, None], R1 / scale[None, :], condition, cond,
    )


def direct_response(model, freq_hz, inputs, outputs) -> np.ndarray:
    """G by the second-order solve ``(K - w^2 M + iwC) X = R`` at each frequency (batched).

    Displacement outputs are ``X``, velocity outputs ``iw X``, an :class:`Output`
    ``e0 X + iw e1 X - w^2 e2 X + f R``. With gear meshes or massless nodes the solve is in
    the internal coordinates (``Z_q X_q = Phi R``, ``X = T X_q + D R``). Independent of the
    eigen-solution: used as the modal route's fallback and as its check.
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    inputs = model.dof_indices(inputs, "inputs")
    R = model.input_matrix(inputs)
    w = 2 * np.pi * f
    outputs = list(outputs)
    red = model.reduction
    if red.identity:
        Z = (model.K[None] - (w**2)[:, None, None] * model.M[None]
             + 1j * w[:, None, None] * model.C[None])
        X = np.linalg.solve(Z, np.broadcast_to(R, (f.size, *R.shape)))
    else:
        Z = (red.K[None] - (w**2)[:, None, None] * red.M[None]
             + 1j * w[:, None, None] * red.C[None])
        FR = red.Phi @ R
        Xq = np.linalg.solve(Z, np.broadcast_to(FR, (f.size, *FR.shape)))
        X = np.einsum("nq,fqm->fnm", red.T, Xq) + (red.D @ R)[None]
    if _outputs.is_state_list(outputs):
        Y = np.concatenate([X, 1j * w[:, None, None] * X], axis=1)
        return Y[:, outputs, :]
    return _outputs.physical_response(model, outputs, w, X, R)
