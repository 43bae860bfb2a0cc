"""Generated from ridelib/symbolic/skyhook.py by `python -m ridelib.symbolic`.

Do not edit: change the derivation and regenerate. tests/test_foundation.py checks
that this file matches the derivation.
"""

import numpy
from numpy import *  # noqa: F403 - printed expressions use bare numpy names

def damping_matrix(cs, c_sky):
    """Damping matrix (N s/m) on x = [x1, x2] with the skyhook c_sky on the body."""
    _x0 = -cs
    _z = 0.0 * (cs + c_sky)
    return numpy.array([
        [cs + _z, _x0 + _z],
        [_x0 + _z, c_sky + cs + _z]
    ])


def transfer_functions(omega, ms, mu, ks, cs, c_sky, kt):
    """Road displacement y -> (x1 [m/m], x2 [m/m], body acceleration [(m/s2)/m], suspension travel x2 - x1 [m/m], dynamic tyre force kt (y - x1) [N/m]) of the quarter car with passive cs and ideal skyhook c_sky (N s/m); omega in rad/s; every argument broadcasts."""
    _x0 = 1j*cs
    _x1 = _x0*omega + ks
    _x2 = omega**2
    _x3 = 1j*(c_sky + cs)
    _x4 = -_x2*ms + _x3*omega + ks
    _x5 = _x1**2 - _x4*(_x1 - _x2*mu + kt)
    _x6 = _x5**(-1.0)
    _x7 = _x4*kt
    _x8 = _x6*kt
    _x9 = _x1*_x8
    return (-_x6*_x7, -_x9, _x2*_x9, -_x8*omega*(_x0 - _x3 + ms*omega), _x8*(_x5 + _x7),)
