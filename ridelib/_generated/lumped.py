"""Generated from ridelib/symbolic/lumped.py by `python -m ridelib.symbolic`.

Do not edit: change the derivation and regenerate. tests/test_foundation.py checks
that this file matches the derivation.
"""

import numpy
from numpy import *  # noqa: F403 - printed expressions use bare numpy names

def spring_stamp(k, c_a, c_b):
    """Stiffness stamp (2x2) of a spring k across c_a*q_a + c_b*q_b (d2V/dq2)."""
    _x0 = c_a*c_b*k
    _z = 0.0 * (k + c_a + c_b)
    return numpy.array([
        [c_a**2*k + _z, _x0 + _z],
        [_x0 + _z, c_b**2*k + _z]
    ])


def dashpot_stamp(c, c_a, c_b):
    """Damping stamp (2x2) of a dashpot c across c_a*qdot_a + c_b*qdot_b (d2D/dqdot2)."""
    _x0 = c*c_a*c_b
    _z = 0.0 * (c + c_a + c_b)
    return numpy.array([
        [c*c_a**2 + _z, _x0 + _z],
        [_x0 + _z, c*c_b**2 + _z]
    ])
