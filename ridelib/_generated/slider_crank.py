"""Generated from ridelib/symbolic/slider_crank.py by `python -m ridelib.symbolic`.

Do not edit: change the derivation and regenerate. tests/test_foundation.py checks
that this file matches the derivation.
"""

import numpy
from numpy import *  # noqa: F403 - printed expressions use bare numpy names

def piston_travel(theta_rad, r_m, l_m):
    """Piston travel from TDC s(theta) (m); theta from TDC (rad), r, l (m)."""
    return l_m - r_m*cos(theta_rad) + r_m - sqrt(l_m**2 - r_m**2*sin(theta_rad)**2)


def piston_velocity(theta_rad, r_m, l_m, omega_rad_s):
    """Piston-pin velocity dx/dt along the cylinder axis (m/s), x away from crank."""
    _x0 = sin(theta_rad)
    return -_x0*omega_rad_s*r_m*(r_m*cos(theta_rad)/sqrt(-_x0**2*r_m**2 + l_m**2) + 1)


def piston_acceleration(theta_rad, r_m, l_m, omega_rad_s):
    """Piston-pin acceleration d2x/dt2 (m/s^2) at constant crank speed omega."""
    _x0 = cos(theta_rad)
    _x1 = _x0**2
    _x2 = sin(theta_rad)**2
    _x3 = -_x2*r_m**2 + l_m**2
    _x4 = r_m/sqrt(_x3)
    return -omega_rad_s**2*r_m*(_x0 + _x1*_x2*r_m**3/(_x3*sqrt(_x3)) + _x1*_x4 - _x2*_x4)


def gas_torque_exact(theta_rad, r_m, l_m, force_n):
    """Exact gas torque (N m) of a gas force force_n (N) on the piston."""
    _x0 = sin(theta_rad)
    return _x0*force_n*r_m*(r_m*cos(theta_rad)/sqrt(-_x0**2*r_m**2 + l_m**2) + 1)


def inertia_torque_exact(theta_rad, r_m, l_m, omega_rad_s, m_r_kg):
    """Exact inertia torque (N m) of the reciprocating mass m_r (kg) at speed omega."""
    _x0 = sin(theta_rad)
    _x1 = r_m**2
    _x2 = cos(theta_rad)
    _x3 = _x0**2
    _x4 = -_x1*_x3 + l_m**2
    _x5 = r_m/sqrt(_x4)
    _x6 = _x2**2
    return -_x0*_x1*m_r_kg*omega_rad_s**2*(_x2*_x5 + 1)*(_x2 - _x3*_x5 + _x3*_x6*r_m**3/(_x4*sqrt(_x4)) + _x5*_x6)


def torques_exact(theta_rad, r_m, l_m, force_n, omega_rad_s, m_r_kg):
    """Exact gas and inertia torques (N m), one pass over the angles (shared sine, cosine and root)."""
    _x0 = cos(theta_rad)
    _x1 = r_m**2
    _x2 = sin(theta_rad)
    _x3 = _x2**2
    _x4 = -_x1*_x3 + l_m**2
    _x5 = r_m/sqrt(_x4)
    _x6 = _x2*(_x0*_x5 + 1)
    _x7 = _x0**2
    return (_x6*force_n*r_m + 0.0 * (omega_rad_s + m_r_kg), -_x1*_x6*m_r_kg*omega_rad_s**2*(_x0 - _x3*_x5 + _x3*_x7*r_m**3/(_x4*sqrt(_x4)) + _x5*_x7) + 0.0 * force_n,)


def gas_torque_eq3(theta_rad, r_m, l_m, force_n):
    """Gas torque of Eq. (3) of the paper (first order in r/l) (N m)."""
    return force_n*r_m*(1 + r_m*cos(theta_rad)/l_m)*sin(theta_rad)


def inertia_torque_eq4(theta_rad, r_m, l_m, omega_rad_s, m_r_kg):
    """Inertia torque of Eq. (4) of the paper (first order in r/l) (N m)."""
    _x0 = r_m/l_m
    return -1/2*m_r_kg*omega_rad_s**2*r_m**2*(-1/2*_x0*sin(theta_rad) + (3/2)*_x0*sin(3*theta_rad) + sin(2*theta_rad))


def cylinder_volume(theta_rad, r_m, l_m, area_m2, v_clearance_m3):
    """Cylinder volume V = V_c + A_p s(theta) (m^3)."""
    return area_m2*(l_m - r_m*cos(theta_rad) + r_m - sqrt(l_m**2 - r_m**2*sin(theta_rad)**2)) + v_clearance_m3


def cylinder_dvolume(theta_rad, r_m, l_m, area_m2):
    """dV/dtheta (m^3/rad) of the cylinder volume."""
    _x0 = sin(theta_rad)
    return _x0*area_m2*r_m*(r_m*cos(theta_rad)/sqrt(-_x0**2*r_m**2 + l_m**2) + 1)
