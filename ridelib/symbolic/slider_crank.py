"""Slider-crank kinematics and torques (paper section 2.1.3, Eq. (3) and (4)), derived exactly.

Geometry and sign convention::

              piston (reciprocating mass m_r)
               ___
              |   |  ^ x  (piston pin, measured from the crank centre O)
              |___|  |
                \\    |        theta : crank angle from top dead centre (TDC) of this
        conrod l \\   |                cylinder, positive in the sense of rotation
                  \\  |        omega : constant crank speed, theta = omega * t
                   o crank pin
                  / r
                 O  crank centre

    x(theta) = r cos(theta) + sqrt(l**2 - r**2 sin(theta)**2)
    s(theta) = r + l - x(theta)        piston travel from TDC (0 .. 2 r)

Torques are positive when they drive the crank in its sense of rotation, so the gas torque
is positive in the power stroke (0 < theta < pi) -- the convention of Eq. (3) of the paper
with ``omega t`` read as the crank angle from the firing TDC.

Both torques follow from virtual work on the single degree of freedom theta:

* gas force ``F_g`` pushes the piston towards the crank (-x): ``T_g dtheta = -F_g dx``;
* d'Alembert inertia force of the reciprocating mass, ``-m_r xddot``, acts along x:
  ``T_inr dtheta = -m_r xddot dx``.

The conrod is split into two point masses (1/3 at the pin, reciprocating; 2/3 at the crank
pin, rotating), as the paper does (``m_r ~ m_piston + m_conrod/3``). At constant speed the
rotating part adds no torque. (The two-mass split does not keep the conrod's moment of
inertia about its centre of mass; the small correction couple is neglected, as in the paper.)

The series in ``lam = r/l`` are taken at fixed ``r``; to first order they are exactly the
paper's Eq. (3) and Eq. (4) (checked in ``tests/test_slider_crank.py``).
"""

from __future__ import annotations

import functools

import sympy as sp

from .codegen import Function

theta = sp.Symbol("theta_rad", real=True)
r = sp.Symbol("r_m", positive=True)
l = sp.Symbol("l_m", positive=True)
lam = sp.Symbol("lam", positive=True)
omega = sp.Symbol("omega_rad_s", positive=True)
force = sp.Symbol("force_n", real=True)
m_r = sp.Symbol("m_r_kg", positive=True)
area = sp.Symbol("area_m2", positive=True)
v_clear = sp.Symbol("v_clearance_m3", positive=True)

#: Square root that appears everywhere: conrod projection on the cylinder axis.
root = sp.sqrt(l**2 - r**2 * sp.sin(theta) ** 2)

#: Piston pin position from the crank centre (m).
x = r * sp.cos(theta) + root
#: Piston travel from TDC (m).
s = r + l - x
#: Piston velocity and acceleration along x at constant crank speed (m/s, m/s^2).
dx_dtheta = sp.diff(x, theta)
velocity = omega * dx_dtheta
acceleration = omega**2 * sp.diff(x, theta, 2)

#: Exact gas torque from virtual work, T_g = -F dx/dtheta.
gas_torque_exact = -force * dx_dtheta
#: The closed form quoted in the issue; equal to ``gas_torque_exact`` (tested).
gas_torque_closed = force * r * sp.sin(theta) * (1 + r * sp.cos(theta) / root)
#: Exact inertia torque of the reciprocating mass, T_inr = -m_r xddot dx/dtheta.
inertia_torque_exact = -m_r * acceleration * dx_dtheta

#: Cylinder volume and its crank-angle derivative (m^3, m^3/rad): V = V_c + A_p s.
volume = v_clear + area * s
dvolume_dtheta = sp.diff(volume, theta)

# Paper, Eq. (3) and Eq. (4), typed once here (with r/l written as lam*... via l).
gas_torque_eq3 = force * r * (sp.sin(theta) + r / l * sp.sin(theta) * sp.cos(theta))
inertia_torque_eq4 = (
    sp.Rational(1, 2) * m_r * r**2 * omega**2
    * (r / (2 * l) * sp.sin(theta) - sp.sin(2 * theta) - 3 * r / (2 * l) * sp.sin(3 * theta))
)


# kept: the notebook and the tests take several orders of the same expressions, and
# simplify and series are the slow steps (about 0.4 and 1 s each for the inertia torque)
@functools.lru_cache(maxsize=64)
def in_lambda(expr):
    """``expr`` with ``l`` replaced by ``r / lam`` (so a series in lam is at fixed r)."""
    return sp.simplify(expr.subs(l, r / lam))


@functools.lru_cache(maxsize=64)
def series_in_lambda(expr, order: int):
    """Taylor series of ``expr`` in ``lam = r/l`` at fixed r, up to and including lam**order."""
    ser = sp.series(in_lambda(expr), lam, 0, order + 1).removeO()
    return sp.expand(sp.expand_trig(ser))


def first_order_gas():
    """Eq. (3) recovered: first-order series of the exact gas torque, written with ``l``."""
    return series_in_lambda(gas_torque_exact, 1).subs(lam, r / l)


def first_order_inertia():
    """Eq. (4) recovered: first-order series of the exact inertia torque, written with ``l``."""
    return series_in_lambda(inertia_torque_exact, 1).subs(lam, r / l)


def generated() -> list[Function]:
    """Numeric functions for :mod:`ridelib._generated.slider_crank`."""
    return [
        Function("piston_travel", [theta, r, l], s,
                 "Piston travel from TDC s(theta) (m); theta from TDC (rad), r, l (m)."),
        Function("piston_velocity", [theta, r, l, omega], velocity,
                 "Piston-pin velocity dx/dt along the cylinder axis (m/s), x away from crank."),
        Function("piston_acceleration", [theta, r, l, omega], acceleration,
                 "Piston-pin acceleration d2x/dt2 (m/s^2) at constant crank speed omega."),
        Function("gas_torque_exact", [theta, r, l, force], gas_torque_exact,
                 "Exact gas torque (N m) of a gas force force_n (N) on the piston."),
        Function("inertia_torque_exact", [theta, r, l, omega, m_r], inertia_torque_exact,
                 "Exact inertia torque (N m) of the reciprocating mass m_r (kg) at speed omega."),
        Function("torques_exact", [theta, r, l, force, omega, m_r],
                 (gas_torque_exact, inertia_torque_exact),
                 "Exact gas and inertia torques (N m), one pass over the angles (shared sine, "
                 "cosine and root)."),
        Function("gas_torque_eq3", [theta, r, l, force], gas_torque_eq3,
                 "Gas torque of Eq. (3) of the paper (first order in r/l) (N m)."),
        Function("inertia_torque_eq4", [theta, r, l, omega, m_r], inertia_torque_eq4,
                 "Inertia torque of Eq. (4) of the paper (first order in r/l) (N m)."),
        Function("cylinder_volume", [theta, r, l, area, v_clear], volume,
                 "Cylinder volume V = V_c + A_p s(theta) (m^3)."),
        Function("cylinder_dvolume", [theta, r, l, area], dvolume_dtheta,
                 "dV/dtheta (m^3/rad) of the cylinder volume."),
    ]


def as_harmonics(expr):
    """``expr`` with products of sines and cosines rewritten as single harmonics."""
    from sympy.simplify.fu import TR8

    return sp.expand(TR8(sp.expand(expr)))


def pretty(expr):
    """``expr`` with the code symbols renamed for display (theta, r, l, F_g, m_r, omega)."""
    names = {theta: sp.Symbol("theta"), r: sp.Symbol("r"), l: sp.Symbol("l"),
             lam: sp.Symbol("lambda"), omega: sp.Symbol("omega"), force: sp.Symbol("F_g"),
             m_r: sp.Symbol("m_r"), area: sp.Symbol("A_p"), v_clear: sp.Symbol("V_c")}
    return expr.subs(names)
