"""Lagrange equations of lumped-parameter models (paper Eq. 1 and 8).

A lumped model is a set of generalised coordinates ``q`` (rotations in rad, translations in
m) joined by elements:

* an inertia ``J`` on coordinate ``a``:  kinetic energy ``T = J qdot_a**2 / 2``;
* a spring ``k`` across the linear combination ``d = c_a q_a + c_b q_b``:  potential energy
  ``V = k d**2 / 2`` (``c_b = 0`` for a spring to ground; a gear stage of ratio ``n`` is
  ``c_a = 1/n, c_b = -1``; a tyre of radius ``R`` joining a rotation to a translation is
  ``c_b = -1/R``);
* a dashpot ``c`` across the same kind of combination: Rayleigh function
  ``D = c ddot**2 / 2``;
* a non-conservative coupling (the rolling-resistance term of Eq. 8): a generalised force
  ``Q_a = -g (k_z q_b + c_z qdot_b)`` that has no energy function and makes K and C
  non-symmetric.

Lagrange's equation ``d/dt dT/dqdot - dT/dq + dD/dqdot + dV/dq = Q`` gives
``M qddot + C qdot + K q = F``. Here it is derived once per element type ("stamps"),
generated into :mod:`ridelib._generated.lumped`, and the numeric builder adds the stamps
into the model matrices. :func:`equations_of_motion` derives a whole model symbolically
from the same energies, so tests can check the numeric assembly against it.
"""

from __future__ import annotations

import sympy as sp

from .codegen import Function

t = sp.Symbol("t")


def _lagrange(T, V, D, qs, qd):
    """Mass, damping and stiffness matrices of a linear system from T, V and D."""
    n = len(qs)
    M = sp.Matrix(n, n, lambda i, j: sp.diff(T, qd[i], qd[j]))
    C = sp.Matrix(n, n, lambda i, j: sp.diff(D, qd[i], qd[j]))
    K = sp.Matrix(n, n, lambda i, j: sp.diff(V, qs[i], qs[j]))
    return M, C, K


def element_stamps():
    """Symbolic 2x2 stamps of a spring and a dashpot across ``c_a q_a + c_b q_b``."""
    k, c, ca, cb = sp.symbols("k c c_a c_b", real=True)
    qa, qb = sp.symbols("q_a q_b", real=True)
    qad, qbd = sp.symbols("q_a_dot q_b_dot", real=True)
    V = k * (ca * qa + cb * qb) ** 2 / 2
    D = c * (ca * qad + cb * qbd) ** 2 / 2
    _, Cs, Ks = _lagrange(sp.Integer(0), V, D, [qa, qb], [qad, qbd])
    return {"k": k, "c": c, "c_a": ca, "c_b": cb, "spring": Ks, "dashpot": Cs}


def generated():
    s = element_stamps()
    return [
        Function(
            "spring_stamp",
            [s["k"], s["c_a"], s["c_b"]],
            s["spring"],
            "Stiffness stamp (2x2) of a spring k across c_a*q_a + c_b*q_b (d2V/dq2).",
        ),
        Function(
            "dashpot_stamp",
            [s["c"], s["c_a"], s["c_b"]],
            s["dashpot"],
            "Damping stamp (2x2) of a dashpot c across c_a*qdot_a + c_b*qdot_b (d2D/dqdot2).",
        ),
    ]


def equations_of_motion(model, symbolic: bool = True):
    """Derive M, C, K of a whole :class:`ridelib.lumped.LumpedModel` with sympy.

    Parameters
    ----------
    model : ridelib.lumped.LumpedModel
        The numeric model; only its element list is used.
    symbolic : bool
        With True every parameter becomes a symbol (``J_<name>``, ``k_<name>``,
        ``c_<name>``) and the substitution dict is returned too; with False the numeric
        values are used directly (exact rationals are not needed: floats are kept).

    Returns
    -------
    M, C, K : sympy.Matrix
    subs : dict
        Symbol -> numeric value (empty when ``symbolic`` is False).
    """
    n = model.n_dof
    qs = [sp.Symbol(f"q{i + 1}", real=True) for i in range(n)]
    qd = [sp.Symbol(f"q{i + 1}_dot", real=True) for i in range(n)]
    subs = {}

    def par(prefix, name, value):
        if not symbolic:
            return sp.Float(value, 17)
        sym = sp.Symbol(f"{prefix}_{{{name}}}", positive=True)
        subs[sym] = value
        return sym

    T = sum(par("J", d.name, d.inertia) * qd[i] ** 2 / 2 for i, d in enumerate(model.dofs))
    V = sp.Integer(0)
    D = sp.Integer(0)
    for s in model.springs:
        d = sp.Float(s.ca, 17) * qs[s.a] + (sp.Float(s.cb, 17) * qs[s.b] if s.b is not None else 0)
        V += par("k", s.name, s.k) * d**2 / 2
    for s in model.dampers:
        d = sp.Float(s.ca, 17) * qd[s.a] + (sp.Float(s.cb, 17) * qd[s.b] if s.b is not None else 0)
        D += par("c", s.name, s.c) * d**2 / 2
    M, C, K = _lagrange(T, V, D, qs, qd)
    # Non-conservative couplings: Q_a = -g (k_z q_b + c_z qdot_b) moves to the left side.
    for cp in model.couplings:
        g = par("g", cp.name, cp.gain)
        K[cp.a, cp.b] += g * sp.Float(cp.k, 17)
        C[cp.a, cp.b] += g * sp.Float(cp.c, 17)
    return M, C, K, subs
