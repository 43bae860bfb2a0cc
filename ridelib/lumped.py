"""Lumped-parameter linear models: elements -> M, C, K -> state space -> modes and G(iw).

The equations of motion (paper Eq. 1)

.. math:: \\mathbf{M}\\ddot{\\mathbf{x}} + \\mathbf{C}\\dot{\\mathbf{x}} + \\mathbf{K}\\mathbf{x}
          = \\mathbf{R}\\,\\mathbf{u}(t)

are assembled from element stamps derived by Lagrange's equation in
:mod:`ridelib.symbolic.lumped` (generated into :mod:`ridelib._generated.lumped`); nothing here
re-derives them. The state-space form is Eq. (5)-(6) of the paper with ``y = [x, xdot]``.

Frequency responses ``G(iw) = H (iwI - A)^-1 B`` are evaluated by a modal expansion (one
eigendecomposition of the balanced A, then one complex matrix product for all frequencies),
guarded by the eigenvector conditioning, with a batched second-order solve
``(K - w^2 M + iwC) X = R`` as the fallback and as the independent check.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import weakref

import numpy as np
import scipy.linalg as sla

from . import _checks
from ._generated import lumped as _stamps

KINDS = ("rotation", "translation")


@dataclasses.dataclass(frozen=True)
class Dof:
    """A generalised coordinate with its inertia.

    ``inertia`` is a mass moment of inertia (kg m^2) for a ``rotation`` (rad) or a mass (kg)
    for a ``translation`` (m).
    """

    name: str
    inertia: float
    kind: str = "rotation"
    label: str = ""


@dataclasses.dataclass(frozen=True)
class Spring:
    """Spring ``k`` across ``ca*q[a] + cb*q[b]`` (``b=None``: to ground).

    ``k`` is in N m/rad, N/m or N (m/rad-mixed) units consistent with the combination; a
    gear stage of ratio ``n = w_a / w_b`` is ``ca = 1/n`` (spring referred to shaft ``b``).
    """

    name: str
    k: float
    a: str
    b: str | None = None
    ca: float = 1.0
    cb: float = -1.0
    label: str = ""


@dataclasses.dataclass(frozen=True)
class Damper:
    """Viscous dashpot ``c`` across ``ca*qdot[a] + cb*qdot[b]`` (``b=None``: to ground)."""

    name: str
    c: float
    a: str
    b: str | None = None
    ca: float = 1.0
    cb: float = -1.0
    label: str = ""


@dataclasses.dataclass(frozen=True)
class Coupling:
    """Non-conservative force on ``a``: ``Q_a = -gain * (k q[b] + c qdot[b])``.

    This is the rolling-resistance term ``-A_r (k14 z_u + c14 zdot_u)`` of the paper's
    Eq. (8): it has no energy function, so it makes K and C non-symmetric.
    """

    name: str
    gain: float
    a: str
    b: str
    k: float
    c: float = 0.0
    label: str = ""


@dataclasses.dataclass(frozen=True)
class _Resolved:
    """An element with its DOF names replaced by indices (what the assembly uses)."""

    name: str
    a: int
    b: int | None
    ca: float
    cb: float
    k: float = 0.0
    c: float = 0.0
    gain: float = 0.0


class LumpedModel:
    """A linear lumped-parameter model built from elements.

    Parameters
    ----------
    dofs : sequence of Dof
        Generalised coordinates, in the order of the state vector.
    springs, dampers, couplings : sequences of Spring, Damper, Coupling
        Elements referring to DOFs by name.
    name : str
        A label for plots and errors.

    Raises
    ------
    ValueError
        On a non-positive inertia, a non-finite or negative stiffness or damping, a zero
        coefficient (e.g. a gear ratio of 0 gives ``ca = inf``), an unknown DOF name or a
        duplicate element name.
    """

    def __init__(self, dofs, springs=(), dampers=(), couplings=(), *, name="model"):
        self.name = name
        self.dofs = tuple(dofs)
        self.elements = {"springs": tuple(springs), "dampers": tuple(dampers),
                         "couplings": tuple(couplings)}
        if not self.dofs:
            raise ValueError(f"{name}: a model needs at least one DOF")
        self.index = {}
        for i, d in enumerate(self.dofs):
            if d.name in self.index:
                raise ValueError(f"{name}: duplicate DOF name {d.name!r}")
            _checks.one_of(f"{name}: DOF {d.name!r} kind", d.kind, KINDS)
            _checks.positive(f"{name}: inertia of DOF {d.name!r}", d.inertia)
            self.index[d.name] = i
        seen = set(self.index)
        for group in self.elements.values():
            for e in group:
                if e.name in seen:
                    raise ValueError(f"{name}: duplicate element name {e.name!r}")
                seen.add(e.name)
        self.springs = tuple(self._resolve(s, k=s.k) for s in springs)
        self.dampers = tuple(self._resolve(d, c=d.c) for d in dampers)
        self.couplings = tuple(self._resolve(c, k=c.k, c=c.c, gain=c.gain) for c in couplings)

    def _resolve(self, e, **values) -> _Resolved:
        for key, val in values.items():
            label = {"k": "stiffness", "c": "damping", "gain": "gain"}[key]
            if key == "gain":
                _checks.finite(f"{self.name}: {label} of element {e.name!r}", val)
            else:
                _checks.non_negative(f"{self.name}: {label} of element {e.name!r}", val)
        ca = getattr(e, "ca", 1.0)
        cb = getattr(e, "cb", 0.0)
        for lbl, v in (("ca", ca), ("cb", cb)):
            _checks.finite(f"{self.name}: coefficient {lbl} of element {e.name!r}", v)
        if ca == 0:
            raise ValueError(f"{self.name}: element {e.name!r} has ca = 0 (a gear ratio of 0 "
                             "or infinity is not a connection)")

        def idx(nm, role):
            if nm is None:
                return None
            if nm not in self.index:
                raise ValueError(f"{self.name}: element {e.name!r} {role} DOF {nm!r} is not "
                                 f"a DOF of the model; DOFs: {list(self.index)}")
            return self.index[nm]

        a, b = idx(e.a, "first"), idx(e.b, "second")
        if b is not None and b == a:
            raise ValueError(f"{self.name}: element {e.name!r} connects DOF {e.a!r} to itself")
        return _Resolved(e.name, a, b, float(ca), float(cb) if b is not None else 0.0, **values)

    # -- assembly ---------------------------------------------------------------------------
    @property
    def n_dof(self) -> int:
        return len(self.dofs)

    @property
    def dof_names(self) -> list[str]:
        return [d.name for d in self.dofs]

    def _stamp(self, elements, stamp, attr) -> np.ndarray:
        n = self.n_dof
        out = np.zeros((n, n))
        for e in elements:
            S = stamp(getattr(e, attr), e.ca, e.cb if e.b is not None else 0.0)
            out[e.a, e.a] += S[0, 0]
            if e.b is not None:
                out[e.a, e.b] += S[0, 1]
                out[e.b, e.a] += S[1, 0]
                out[e.b, e.b] += S[1, 1]
        return out

    @functools.cached_property
    def M(self) -> np.ndarray:
        """Mass matrix (diagonal: each DOF carries its own inertia)."""
        return np.diag([d.inertia for d in self.dofs])

    @functools.cached_property
    def K(self) -> np.ndarray:
        """Stiffness matrix (symmetric unless the model has couplings)."""
        K = self._stamp(self.springs, _stamps.spring_stamp, "k")
        for cp in self.couplings:
            K[cp.a, cp.b] += cp.gain * cp.k
        return K

    @functools.cached_property
    def C(self) -> np.ndarray:
        """Damping matrix (symmetric unless the model has couplings)."""
        C = self._stamp(self.dampers, _stamps.dashpot_stamp, "c")
        for cp in self.couplings:
            C[cp.a, cp.b] += cp.gain * cp.c
        return C

    def input_matrix(self, inputs) -> np.ndarray:
        """R (n x m): unit generalised force on each input DOF (names or 0-based indices)."""
        idx = self.dof_indices(inputs, "inputs")
        R = np.zeros((self.n_dof, len(idx)))
        R[idx, np.arange(len(idx))] = 1.0
        return R

    def dof_indices(self, dofs, what="dofs") -> list[int]:
        """0-based indices of DOFs given by name or index."""
        if isinstance(dofs, str | int | np.integer):
            dofs = [dofs]
        out = []
        for d in dofs:
            if isinstance(d, str):
                if d not in self.index:
                    raise ValueError(f"{what}: {d!r} is not a DOF of {self.name}; "
                                     f"DOFs: {list(self.index)}")
                out.append(self.index[d])
            else:
                out.append(_checks.index(what, d, self.n_dof))
        return out

    def state_space(self, inputs):
        """A (2n x 2n) and B (2n x m) of Eq. (5)-(6), states ``y = [x, xdot]``.

        Notes
        -----
        The paper prints ``B = [0; -M^-1 R]``; with the forces on the right-hand side of
        Eq. (1) the sign is ``+``: ``xddot = M^-1 (R u - C xdot - K x)``. We use ``+``.
        """
        n = self.n_dof
        Minv = 1.0 / np.diag(self.M)
        A = np.zeros((2 * n, 2 * n))
        A[:n, n:] = np.eye(n)
        A[n:, :n] = -Minv[:, None] * self.K
        A[n:, n:] = -Minv[:, None] * self.C
        B = np.zeros((2 * n, len(self.dof_indices(inputs, "inputs"))))
        B[n:] = Minv[:, None] * self.input_matrix(inputs)
        return A, B

    # -- modes ------------------------------------------------------------------------------
    @functools.cached_property
    def _eig(self):
        A, _ = self.state_space([0])
        # Balancing equalises row/column norms (rotations vs translations, 1e-3 vs 1e6
        # entries), which keeps the eigenvectors well conditioned.
        Ab, T = sla.matrix_balance(A, permute=False, separate=True)
        scale = T[0]
        lam, Vb = sla.eig(Ab)
        V = Vb * scale[:, None]
        Vinv = sla.inv(Vb) / scale[None, :]
        cond = np.linalg.cond(Vb)
        return lam, V, Vinv, cond

    def modes(self):
        """Eigen-solution of A: the damped natural frequencies and damping ratios.

        Returns
        -------
        Modes
            ``freq_hz`` (damped natural frequencies ``Im(lambda) / 2 pi`` of the oscillatory
            modes, ascending), ``damping_ratio``, ``undamped_hz`` (``|lambda| / 2 pi``),
            ``shapes`` (displacement part of the eigenvectors, columns, normalised to unit
            largest entry), and ``real_poles`` (overdamped / rigid-body eigenvalues).
        """
        lam, V, _, _ = self._eig
        n = self.n_dof
        osc = lam.imag > 1e-9 * max(1.0, np.abs(lam).max())
        lo = lam[osc]
        order = np.argsort(lo.imag)
        lo = lo[order]
        shapes = V[:n, osc][:, order]
        shapes = shapes / shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
        real = np.sort(lam[np.abs(lam.imag) <= 1e-9 * max(1.0, np.abs(lam).max())].real)
        return Modes(
            freq_hz=lo.imag / (2 * np.pi),
            damping_ratio=-lo.real / np.abs(lo),
            undamped_hz=np.abs(lo) / (2 * np.pi),
            shapes=shapes.real if np.allclose(shapes.imag, 0, atol=1e-6) else shapes,
            real_poles=real,
        )

    def _pole_tolerance(self) -> float:
        # Defective zero eigenvalues split by about sqrt(eps) * |A| in floating point.
        return 1e-8 * max(1.0, np.abs(self._eig[0]).max())

    def rigid_body_poles(self) -> int:
        """Number of poles at 0 (free rigid-body motion, e.g. an unrestrained body)."""
        return int(np.sum(np.abs(self._eig[0]) < self._pole_tolerance()))

    def require_stable(self, allow_rigid_body: bool = False) -> None:
        """Raise ``ValueError`` unless every pole has a negative real part.

        A free rigid-body mode has a pole at 0 where ``G`` is infinite at 0 Hz: a steady
        response exists only at f > 0. With ``allow_rigid_body`` such poles are accepted
        (the frequency response then refuses f = 0); growing or undamped oscillatory
        poles never are.
        """
        lam = self._eig[0]
        tol = self._pole_tolerance()
        bad = lam.real >= -tol
        if allow_rigid_body:
            bad &= np.abs(lam) >= tol
        if np.any(bad):
            worst = lam[bad][np.argmax(lam[bad].real)]
            raise ValueError(
                f"{self.name} is not asymptotically stable: pole {worst:.4g} has real part "
                ">= 0 (a free rigid-body mode or an undamped mode); a steady frequency "
                "response needs every DOF restrained and damped"
            )

    # -- frequency response -----------------------------------------------------------------
    def frf(self, inputs, outputs=None) -> FrequencyResponse:
        """The transfer-function matrix ``G(iw)`` from ``inputs`` to ``outputs``.

        Parameters
        ----------
        inputs : sequence of str or int
            Input DOFs (a unit torque or force on each).
        outputs : sequence of int, optional
            0-based *state* indices (``0..n-1`` displacements, ``n..2n-1`` velocities) --
            the paper's "state 14" is index 13, "state 28" index 27. Default: all states.
        """
        return FrequencyResponse(self, inputs, outputs)

    def frf_rigid(self, inputs, outputs=None) -> FrequencyResponse:
        """As :meth:`frf`, for a model with a free rigid-body mode (evaluated at f > 0 only)."""
        return FrequencyResponse(self, inputs, outputs, allow_rigid_body=True)

    # -- derived models ---------------------------------------------------------------------
    def replace(self, **values) -> LumpedModel:
        """A copy with element values replaced: ``replace(k6=1500.0, J6=0.12)``.

        Keys are element or DOF names; a DOF gets a new inertia, a spring a new ``k``,
        a damper a new ``c``, a coupling a new ``gain``.
        """
        values = dict(values)
        dofs = [dataclasses.replace(d, inertia=values.pop(d.name)) if d.name in values else d
                for d in self.dofs]
        field = {"springs": "k", "dampers": "c", "couplings": "gain"}
        groups = {}
        for g, elems in self.elements.items():
            groups[g] = [dataclasses.replace(e, **{field[g]: values.pop(e.name)})
                         if e.name in values else e for e in elems]
        if values:
            raise ValueError(f"{self.name}: no DOF or element named {sorted(values)}")
        return LumpedModel(dofs, **groups, name=self.name)

    def values(self) -> dict[str, float]:
        """Every parameter value by element/DOF name (inertia, k, c or gain)."""
        out = {d.name: d.inertia for d in self.dofs}
        out.update({s.name: s.k for s in self.elements["springs"]})
        out.update({d.name: d.c for d in self.elements["dampers"]})
        out.update({c.name: c.gain for c in self.elements["couplings"]})
        return out

    def static_response(self, forces) -> np.ndarray:
        """Static displacements ``K^-1 F`` under constant generalised forces ``F`` (n,)."""
        F = np.asarray(forces, dtype=float)
        if F.shape != (self.n_dof,):
            raise ValueError(f"forces must have shape ({self.n_dof},), got {F.shape}")
        return np.linalg.solve(self.K, F)

    def __repr__(self):
        e = self.elements
        return (f"LumpedModel({self.name!r}: {self.n_dof} DOFs, {len(e['springs'])} springs, "
                f"{len(e['dampers'])} dampers, {len(e['couplings'])} couplings)")


@dataclasses.dataclass(frozen=True)
class Modes:
    """Result of :meth:`LumpedModel.modes`."""

    freq_hz: np.ndarray
    damping_ratio: np.ndarray
    undamped_hz: np.ndarray
    shapes: np.ndarray
    real_poles: np.ndarray


class FrequencyResponse:
    """Evaluator of ``G(iw)`` for fixed inputs and outputs (see :meth:`LumpedModel.frf`).

    The slider-independent work (eigendecomposition, residue matrix) is done once here
    (and the decomposition is cached per model); each call costs one complex
    ``(N x q) @ (q x p*m)`` product, ``q = 2n`` basis functions (plus one per coupled pair of
    a deflated cluster, see Notes). When the outputs are laid out ``[x_a, x_b, ..., xdot_a,
    xdot_b, ...]`` (e.g. all states, the default) only the displacement half is a product;
    the velocity half is ``iw`` times it.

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

    def __init__(self, model: LumpedModel, inputs, outputs=None, route: str = "auto",
                 allow_rigid_body: bool = False):
        self.model = model
        n = model.n_dof
        self.inputs = model.dof_indices(inputs, "inputs")
        if outputs is None:
            outputs = list(range(2 * n))
        self.outputs = [_checks.index("outputs (state index)", o, 2 * n) for o in outputs]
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
        if route == "modal":
            HV = dec.L[self.outputs, :]        # (p, q) left factors at the outputs
            WB = dec.R @ B                     # (q, m)
            # P[k, o*m + i] = HV[o, k] * WB[k, i]: residues of every (output, input) pair.
            P = (HV.T[:, :, None] * WB[:, None, :]).reshape(dec.lam.size, -1)
            # A state that no input reaches through the pattern of A (e.g. the vehicle's
            # vertical DOFs under engine torque: the coupling is one-way) has G exactly 0;
            # the modal sum would leave rounding noise there, so its residues are zeroed.
            zero = ~_reachable(A, B)[self.outputs].ravel()
            P[:, zero] = 0
            if self.deflated:
                H1 = dec.L1[self.outputs, :]   # (p, c)
                B1 = dec.R1 @ B                # (c, m)
                pairs = [(a, b) for a in range(self.deflated) for b in range(a, self.deflated)]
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
            if (len(self.outputs) % 2 == 0 and all(o < n for o in d)
                    and self.outputs[len(d):] == [n + o for o in d]):
                self._P_disp = np.ascontiguousarray(self._P[:, : len(d) * len(self.inputs)])

    def _basis(self, s: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """Fill ``phi`` (N, q) with the modal route's basis functions at ``s = iw`` (N,)."""
        k = self._lam.size
        np.subtract(s[:, None], self._lam[None, :], out=phi[:, :k])
        np.reciprocal(phi[:, :k], out=phi[:, :k])
        if self.deflated:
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
        with _blas_threads(self.BLAS_THREADS if N >= 64 else None):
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


_BLAS = {}


def _blas_threads(n):
    """Context limiting the BLAS to ``n`` threads (threadpoolctl), or doing nothing when
    ``n`` is None or threadpoolctl is not installed. The controller is made once."""
    if n is None:
        return contextlib.nullcontext()
    if "controller" not in _BLAS:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:
            _BLAS["controller"] = None
        else:
            _BLAS["controller"] = ThreadpoolController()
    ctl = _BLAS["controller"]
    return contextlib.nullcontext() if ctl is None else ctl.limit(limits=n, user_api="blas")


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


def _modal_decomposition(model: LumpedModel) -> _Decomposition:
    """Eigen- (or deflated block-) decomposition of the model's A, cached per model."""
    dec = _DECOMPOSITIONS.get(model)
    if dec is None:
        dec = _DECOMPOSITIONS[model] = _decompose(model)
    return dec


def _decompose(model: LumpedModel) -> _Decomposition:
    lam, V, Vinv, cond = model._eig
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
    tol = model._pole_tolerance()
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
    if sdim != c or np.any(np.tril(T11, -1) != 0):
        return plain
    # T11 X - X T22 = -T12 with T11 upper triangular, row by row from the bottom:
    # X[a] (t_aa I - T22) = -T12[a] - sum_{l > a} t_al X[l]  (c small solves; the pencil
    # t_aa I - T22 is regular because the flagged poles are not eigenvalues of T22).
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


def direct_response(model: LumpedModel, freq_hz, inputs, outputs) -> np.ndarray:
    """G by the second-order solve ``(K - w^2 M + iwC) X = R`` at each frequency (batched).

    Displacement outputs are ``X``, velocity outputs ``iw X``. Independent of the
    eigen-solution: used as the modal route's fallback and as its check.
    """
    f = np.atleast_1d(np.asarray(freq_hz, dtype=float))
    inputs = model.dof_indices(inputs, "inputs")
    R = model.input_matrix(inputs)
    w = 2 * np.pi * f
    Z = (model.K[None] - (w**2)[:, None, None] * model.M[None]
         + 1j * w[:, None, None] * model.C[None])
    X = np.linalg.solve(Z, np.broadcast_to(R, (f.size, *R.shape)))
    Y = np.concatenate([X, 1j * w[:, None, None] * X], axis=1)
    return Y[:, list(outputs), :]


def reference_response(model: LumpedModel, inputs, freq_hz, dps: int = 32, perturb: float = 0.0,
                       seed: int = 0) -> np.ndarray:
    """G(iw) of every state at ``freq_hz`` in ``dps``-digit arithmetic (mpmath), (N, 2n, m).

    The model's float K, M, C, R are taken as exact; ``Z = K - w^2 M + i w C`` is solved by
    ``mpmath.lu_solve`` (X = Z^-1 R); the velocity states are ``i w X``. This is the same
    G as ``H (iwI - A)^-1 B`` with A formed exactly from those matrices (the benchmarks check
    this against a 2n x 2n state-space solve), without the rounding of ``A = -M^-1 K`` to floats.

    ``perturb`` > 0 multiplies every entry of K, M, C by ``1 + perturb * u`` (u uniform in
    [-1, 1], in mpmath, so not rounded away): with ``perturb = 2**-53`` the change of G is
    what merely storing the model in double precision does -- no double-precision method
    can be expected to do better than that.
    """
    import mpmath as mp

    n = model.n_dof
    R = model.input_matrix(inputs)
    rng = np.random.default_rng(seed)
    with mp.workdps(dps):
        K, M, C = ([[mp.mpf(float(x)) * (1 + mp.mpf(perturb) * mp.mpf(float(u)))
                     for x, u in zip(row, rng.uniform(-1, 1, len(row)), strict=True)]
                    for row in Y] for Y in (model.K, model.M, model.C))
    out = np.empty((len(freq_hz), 2 * n, R.shape[1]), dtype=complex)
    with mp.workdps(dps):
        for q, f in enumerate(freq_hz):
            w = 2 * mp.pi * mp.mpf(float(f))
            Z = mp.matrix(n, n)
            for i in range(n):
                for j in range(n):
                    Z[i, j] = mp.mpc(K[i][j] - w * w * M[i][j], w * C[i][j])
            for k in range(R.shape[1]):
                x = mp.lu_solve(Z, mp.matrix([mp.mpf(float(b)) for b in R[:, k]]))
                out[q, :n, k] = [complex(x[i]) for i in range(n)]
                out[q, n:, k] = [complex(mp.mpc(0, w) * x[i]) for i in range(n)]
    return out


def relative_error(G: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """Per frequency: max |G - ref| over entries / max |ref| over entries, (N,)."""
    N = ref.shape[0]
    d = np.abs(np.asarray(G).reshape(N, -1) - ref.reshape(N, -1)).max(axis=1)
    return d / np.abs(ref.reshape(N, -1)).max(axis=1)
