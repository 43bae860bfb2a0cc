"""Generated from ridelib/symbolic/half_car.py by `python -m ridelib.symbolic`.

Do not edit: change the derivation and regenerate. tests/test_foundation.py checks
that this file matches the derivation.
"""

import numpy
from numpy import *  # noqa: F403 - printed expressions use bare numpy names

def mass_matrix(m, I, muf, mur):
    """Mass matrix on q = [z (m), theta (rad), zf (m), zr (m)]: kg, kg m^2."""
    _z = 0.0 * (m + I + muf + mur)
    return numpy.array([
        [m + _z, 0 + _z, 0 + _z, 0 + _z],
        [0 + _z, I + _z, 0 + _z, 0 + _z],
        [0 + _z, 0 + _z, muf + _z, 0 + _z],
        [0 + _z, 0 + _z, 0 + _z, mur + _z]
    ])


def damping_matrix(a, b, csf, csr):
    """Damping matrix (N s/m, N s, N m s) on q = [z, theta, zf, zr]."""
    _x0 = a*csf
    _x1 = b*csr
    _x2 = _x0 - _x1
    _x3 = -csf
    _x4 = -csr
    _x5 = -_x0
    _z = 0.0 * (a + b + csf + csr)
    return numpy.array([
        [csf + csr + _z, _x2 + _z, _x3 + _z, _x4 + _z],
        [_x2 + _z, a**2*csf + b**2*csr + _z, _x5 + _z, _x1 + _z],
        [_x3 + _z, _x5 + _z, csf + _z, 0 + _z],
        [_x4 + _z, _x1 + _z, 0 + _z, csr + _z]
    ])


def stiffness_matrix(a, b, ksf, ksr, ktf, ktr):
    """Stiffness matrix (N/m, N, N m) on q = [z, theta, zf, zr]."""
    _x0 = a*ksf
    _x1 = b*ksr
    _x2 = _x0 - _x1
    _x3 = -ksf
    _x4 = -ksr
    _x5 = -_x0
    _z = 0.0 * (a + b + ksf + ksr + ktf + ktr)
    return numpy.array([
        [ksf + ksr + _z, _x2 + _z, _x3 + _z, _x4 + _z],
        [_x2 + _z, a**2*ksf + b**2*ksr + _z, _x5 + _z, _x1 + _z],
        [_x3 + _z, _x5 + _z, ksf + ktf + _z, 0 + _z],
        [_x4 + _z, _x1 + _z, 0 + _z, ksr + ktr + _z]
    ])


def road_input_stiffness(ktf, ktr):
    """Generalised force per road displacement (N/m), rows q, columns [yf, yr]."""
    _z = 0.0 * (ktf + ktr)
    return numpy.array([
        [0 + _z, 0 + _z],
        [0 + _z, 0 + _z],
        [ktf + _z, 0 + _z],
        [0 + _z, ktr + _z]
    ])


def road_input_damping(ktf, ktr):
    """Generalised force per road velocity (N s/m), rows q, columns [yf, yr] (zero: the tyres are undamped, as in the quarter car)."""
    _z = 0.0 * (ktf + ktr)
    return numpy.array([
        [0 + _z, 0 + _z],
        [0 + _z, 0 + _z],
        [0 + _z, 0 + _z],
        [0 + _z, 0 + _z]
    ])


def body_point_rows(x, h):
    """Rows mapping q to the body point at x (m, forward of the CG) and height h (m, above the pitch axis): [vertical (m), fore-aft (m)]."""
    _z = 0.0 * (x + h)
    return numpy.array([
        [1 + _z, x + _z, 0 + _z, 0 + _z],
        [0 + _z, -h + _z, 0 + _z, 0 + _z]
    ])


def bounce_pitch_frequencies_hz(m, I, a, b, ksf, ksr, ktf, ktr):
    """Undamped frequencies (Hz) of the body [z, theta] on the axles' ride rates ks kt / (ks + kt), wheels massless: (lower, upper)."""
    _x0 = ksf*ksr
    _x1 = ksf*ktr
    _x2 = ksr*ktf
    _x3 = ktf*ktr
    _x4 = _x0 + _x1 + _x2 + _x3
    _x5 = _x4**(-1.0)
    _x6 = I*_x0
    _x7 = _x1*ktf
    _x8 = _x2*ktr
    _x9 = a**2
    _x10 = _x0*m
    _x11 = b**2
    _x12 = I*_x7 + I*_x8 + _x10*_x11*ktr + _x10*_x9*ktf + _x11*_x8*m + _x6*ktf + _x6*ktr + _x7*_x9*m
    _x13 = sqrt(_x12**2*_x5 - 4*_x3*_x6*m*(_x11 + _x9 + 2*a*b))/sqrt(_x4)
    _x14 = (1/4)*sqrt(2)/(pi*sqrt(I)*sqrt(m))
    return (_x14*sqrt(_x12*_x5 - _x13), _x14*sqrt(_x12*_x5 + _x13),)
