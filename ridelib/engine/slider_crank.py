"""Torques of one cylinder's slider crank: gas torque (Eq. 3) and inertia torque (Eq. 4).

The formulas are generated from the symbolic derivation (``ridelib/symbolic/slider_crank.py``)
into ``ridelib._generated.slider_crank``, so this module never imports sympy. Each routine
takes the engine geometry explicitly.
"""

from __future__ import annotations

import numpy as np

from .. import _checks, units
from .._generated import slider_crank as _sc
from .engine_geometry import EngineGeometry, require_geometry

#: Torque formulas: the exact slider crank, or the paper's first-order series in r/l.
FORMULAS = ("exact", "paper")


def gas_torque(angle_deg, pressure_pa, geom: EngineGeometry, *, formula: str = "exact"):
    """Gas torque of one cylinder (N m), Eq. (3) of the paper.

    Parameters
    ----------
    angle_deg : array_like
        Crank angle of this cylinder after its firing TDC (deg).
    pressure_pa : array_like
        Absolute cylinder pressure (Pa); the force is (p - p_crankcase) A_p.
    geom : EngineGeometry
        Engine geometry (bore, crank radius, conrod, crankcase pressure).
    formula : {"exact", "paper"}
        Exact slider crank, or the first-order Eq. (3).

    Returns
    -------
    ndarray
        Torque on the crankshaft (N m), broadcast of ``angle_deg`` and ``pressure_pa``.

    Raises
    ------
    ValueError
        If ``geom`` is not an :class:`EngineGeometry` or ``formula`` is unknown.

    Notes
    -----
    .. math:: T_g = F_g r \\sin\\theta (1 + r\\cos\\theta / \\sqrt{l^2 - r^2\\sin^2\\theta})
    """
    require_geometry(geom)
    _checks.one_of("formula", formula, FORMULAS)
    fn = _sc.gas_torque_exact if formula == "exact" else _sc.gas_torque_eq3
    force_n = (np.asarray(pressure_pa, float) - geom.crankcase_pressure_pa) * geom.piston_area_m2
    return fn(np.radians(angle_deg), geom.crank_radius_m, geom.conrod_m, force_n)


def inertia_torque(angle_deg, rpm, geom: EngineGeometry, *, formula: str = "exact"):
    """Inertia torque of one cylinder's reciprocating mass (N m), Eq. (4) of the paper.

    Parameters
    ----------
    angle_deg : array_like
        Crank angle after this cylinder's TDC (deg).
    rpm : float
        Constant crank speed (rpm).
    geom : EngineGeometry
        Engine geometry (crank radius, conrod, reciprocating mass).
    formula : {"exact", "paper"}
        Exact slider crank or the first-order Eq. (4).

    Returns
    -------
    ndarray
        Torque on the crankshaft (N m), the shape of ``angle_deg``.

    Raises
    ------
    ValueError
        If ``geom`` is not an :class:`EngineGeometry`, ``rpm`` is not positive or
        ``formula`` is unknown.
    """
    require_geometry(geom)
    _checks.positive("rpm", rpm)
    _checks.one_of("formula", formula, FORMULAS)
    fn = _sc.inertia_torque_exact if formula == "exact" else _sc.inertia_torque_eq4
    return fn(np.radians(angle_deg), geom.crank_radius_m, geom.conrod_m, units.rpm_to_rad_s(rpm),
              geom.reciprocating_mass_kg)


def torques(angle_deg, pressure_pa, rpm, geom: EngineGeometry, *, formula: str = "exact"):
    """Gas and inertia torques of one cylinder together: ``(gas, inertia)`` (N m).

    The same numbers as :func:`gas_torque` and :func:`inertia_torque` (to rounding); the
    exact formula's sine, cosine and root are taken once for both, which was a third of a
    new engine speed's compute for the sliders (every record's torques, twice per speed).
    """
    require_geometry(geom)
    _checks.positive("rpm", rpm)
    _checks.one_of("formula", formula, FORMULAS)
    if formula != "exact":
        return (gas_torque(angle_deg, pressure_pa, geom, formula=formula),
                inertia_torque(angle_deg, rpm, geom, formula=formula))
    force_n = (np.asarray(pressure_pa, float) - geom.crankcase_pressure_pa) * geom.piston_area_m2
    return _sc.torques_exact(np.radians(angle_deg), geom.crank_radius_m, geom.conrod_m, force_n,
                             units.rpm_to_rad_s(rpm), geom.reciprocating_mass_kg)


def series_error(lam, n_theta: int = 2048) -> dict:
    """Peak error of Eq. (3) and Eq. (4) against the exact slider crank, as a function of r/l.

    Parameters
    ----------
    lam : array_like
        Crank-to-conrod ratio lambda = r/l (0 < lam < 1).
    n_theta : int
        Crank angles per revolution at which the peaks are taken.

    Returns
    -------
    dict
        ``lam``, ``gas`` = max|T_eq3 - T_exact| / max|T_exact| at constant force, ``inertia``
        the same for Eq. (4) (both independent of r, F, m_r and omega, so no geometry).
    """
    lam = np.atleast_1d(np.asarray(_checks.in_range("lam", lam, 1e-6, 0.99), float))
    theta_rad = np.linspace(0, 2 * np.pi, n_theta, endpoint=False)[None, :]
    conrod_per_crank = 1.0 / lam[:, None]  # l in units of r = 1
    g_ex = _sc.gas_torque_exact(theta_rad, 1.0, conrod_per_crank, 1.0)
    g_s = _sc.gas_torque_eq3(theta_rad, 1.0, conrod_per_crank, 1.0)
    i_ex = _sc.inertia_torque_exact(theta_rad, 1.0, conrod_per_crank, 1.0, 1.0)
    i_s = _sc.inertia_torque_eq4(theta_rad, 1.0, conrod_per_crank, 1.0, 1.0)

    def rel(a, b):
        return np.max(np.abs(a - b), axis=1) / np.max(np.abs(b), axis=1)

    return {"lam": lam, "gas": rel(g_s, g_ex), "inertia": rel(i_s, i_ex)}


def indicated_work_j(angle_deg, pressure_pa, geom: EngineGeometry) -> float:
    """Closed-cycle integral of p dV (J) of one cylinder over the given 720-deg angle grid.

    Parameters
    ----------
    angle_deg : array_like
        Increasing local crank angles (deg) spanning one cycle.
    pressure_pa : array_like
        Cylinder pressure at those angles (Pa).
    geom : EngineGeometry
        Engine geometry (the cylinder volume V(angle)).

    Returns
    -------
    float
        Trapezoidal sum of p dV (J); 4 cylinders x W / (4 pi) is the mean engine torque.
    """
    require_geometry(geom)
    v_m3 = geom.volume(angle_deg)
    p_pa = np.asarray(pressure_pa, float)
    return float(np.sum(0.5 * (p_pa[1:] + p_pa[:-1]) * np.diff(v_m3)))
