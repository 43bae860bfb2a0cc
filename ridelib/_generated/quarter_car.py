"""Generated from ridelib/symbolic/quarter_car.py by `python -m ridelib.symbolic`.

Do not edit: change the derivation and regenerate. tests/test_foundation.py checks
that this file matches the derivation.
"""

import numpy
from numpy import *  # noqa: F403 - printed expressions use bare numpy names

def mass_matrix(ms, mu):
    """Mass matrix (kg) on x = [x1 wheel, x2 body]."""
    _z = 0.0 * (ms + mu)
    return numpy.array([
        [mu + _z, 0 + _z],
        [0 + _z, ms + _z]
    ])


def damping_matrix(cs):
    """Damping matrix (N s/m) on x = [x1, x2]."""
    _x0 = -cs
    _z = 0.0 * (cs)
    return numpy.array([
        [cs + _z, _x0 + _z],
        [_x0 + _z, cs + _z]
    ])


def stiffness_matrix(ks, kt):
    """Stiffness matrix (N/m) on x = [x1, x2]."""
    _x0 = -ks
    _z = 0.0 * (ks + kt)
    return numpy.array([
        [ks + kt + _z, _x0 + _z],
        [_x0 + _z, ks + _z]
    ])


def road_input_stiffness(kt):
    """Force per road displacement (N/m), [x1, x2]."""
    _z = 0.0 * (kt)
    return numpy.array([
        [kt + _z],
        [0 + _z]
    ])


def road_input_damping(cs):
    """Force per road velocity (N s/m), [x1, x2]."""
    _z = 0.0 * (cs)
    return numpy.array([
        [0 + _z],
        [0 + _z]
    ])


def transfer_functions(omega, ms, mu, ks, cs, kt):
    """Road displacement y -> (x1 [m/m], x2 [m/m], body acceleration [(m/s2)/m], suspension travel x2 - x1 [m/m], dynamic tyre force kt (y - x1) [N/m]); omega in rad/s; every argument broadcasts."""
    _x0 = 1j*cs*omega + ks
    _x1 = omega**2
    _x2 = _x1*ms
    _x3 = _x0 - _x2
    _x4 = _x0**2 - _x3*(_x0 - _x1*mu + kt)
    _x5 = _x4**(-1.0)
    _x6 = _x3*kt
    _x7 = _x5*kt
    _x8 = _x0*_x7
    return (-_x5*_x6, -_x8, _x1*_x8, -_x2*_x7, _x7*(_x4 + _x6),)


def undamped_natural_frequencies_hz(ms, mu, ks, kt):
    """Coupled 2-DOF undamped eigenfrequencies (Hz): (body mode, wheel mode)."""
    _x0 = ks*ms
    _x1 = _x0 + ks*mu + kt*ms
    _x2 = sqrt(-4*_x0*kt*mu + _x1**2)
    _x3 = (1/4)*sqrt(2)/(pi*sqrt(ms)*sqrt(mu))
    return (_x3*sqrt(_x1 - _x2), _x3*sqrt(_x1 + _x2),)


def stiffnesses_for_frequencies(ms, mu, f1, f2):
    """(ks, kt) in N/m whose coupled undamped frequencies are f1 < f2 (Hz) for masses ms, mu (kg); the soft-suspension root."""
    _x0 = f1**2
    _x1 = _x0*mu
    _x2 = f2**2
    _x3 = sqrt(mu)*sqrt(-4*_x0*_x2*ms - 2*_x1*_x2 + f1**4*mu + f2**4*mu)
    _x4 = 2*pi**2
    return (_x4*ms*(_x1 + _x2*mu - _x3)/(ms + mu), _x4*(_x3 + mu*(_x0 + _x2)),)
