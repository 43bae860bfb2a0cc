"""Engine excitation: cylinder pressure -> slider-crank torques -> T_f,1..4(t) (paper section 2.1).

The chain of paper section 2.1::

    cylinder pressure p_i(t)          (shipped synthetic trace, a user's measured trace,
        |                               or the single-zone cycle model in memory)
        v
    gas torque  T_g,i   (Eq. 3)       exact slider crank, generated from
    inertia torque T_inr,i (Eq. 4)    ridelib/symbolic/slider_crank.py
        |
        v
    T_tot,i = T_g,i + T_inr,i (Eq. 2) four cylinders phased by the firing order 1-3-4-2
        |
        v
    T_f,i = T_tot,i - mean            inputs of Eq. (1), :func:`excitation`

The paper's measured pressure traces (Fig. 2) are not published; ``data/engine/`` ships
synthetic ones from :func:`synthetic_trace` (single-zone model, Wiebe heat release, cycle-to-
cycle and cylinder-to-cylinder variation, measurement-like noise, zero-phase filtering).
Crank angles are in degrees of cylinder 1 with 0 at its firing TDC unless said otherwise.

This module never imports sympy: the torque formulas come from ``ridelib._generated``.
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import io
import sys
from pathlib import Path

import numpy as np

from . import _checks, params, summary
from ._generated import slider_crank as _sc
from ._io import atomic_write_text, data_path

#: Parameter file of the engine and its cycle model.
PARAM_FILE = data_path("engine", "gm_family2.toml")
#: Speeds of the paper (and of the shipped traces), rpm.
PAPER_RPM = (1000, 2000, 3000)
#: Speed range the cycle model is used for, rpm.
RPM_RANGE = (800.0, 6000.0)
#: Sample rate of the torque series handed to the driveline, Hz.
TORQUE_FS_HZ = 10_000.0
#: Pressure units accepted in a trace header, with their factor to Pa.
PRESSURE_UNITS = {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6}
#: Axis columns accepted in a trace file, with their factor to s or deg.
AXIS_COLUMNS = {"time_s": 1.0, "time_ms": 1e-3, "crank_angle_deg": 1.0}
#: Assumed crank angle of the peak pressure after firing TDC, used only to phase a user's time
#: trace that does not state ``crank_angle_at_start_deg`` (REFERENCE.md: 10-20 deg ATDC).
PEAK_AFTER_TDC_DEG = 12.0


# --------------------------------------------------------------------------- parameters
@dataclasses.dataclass(frozen=True)
class EngineGeometry:
    """Slider-crank geometry and masses of the four-cylinder engine (``[geometry]`` table).

    Notes
    -----
    Derived: crank radius r = stroke/2, conrod l = ``conrod_to_crank_ratio`` * r (paper: 3.5),
    reciprocating mass m_r = m_piston + m_conrod/3 (Eq. (4) of the paper), piston area
    A_p = pi Bore^2/4 (Eq. (3)), clearance volume V_c = V_d/(CR - 1).
    """

    bore_m: float
    stroke_m: float
    conrod_to_crank_ratio: float
    compression_ratio: float
    piston_mass_kg: float
    conrod_mass_kg: float
    firing_order: tuple
    power_stroke_deg: tuple
    crankcase_pressure_pa: float

    def __post_init__(self):
        for name in ("bore_m", "stroke_m", "piston_mass_kg", "conrod_mass_kg"):
            _checks.positive(name, getattr(self, name))
        _checks.in_range("conrod_to_crank_ratio", self.conrod_to_crank_ratio, 1.5, 10.0)
        _checks.in_range("compression_ratio", self.compression_ratio, 2.0, 25.0)
        _checks.non_negative("crankcase_pressure_pa", self.crankcase_pressure_pa)
        order = tuple(int(c) for c in self.firing_order)
        if sorted(order) != [1, 2, 3, 4]:
            raise ValueError(f"firing_order must be a permutation of 1..4, got {order}")
        object.__setattr__(self, "firing_order", order)
        object.__setattr__(self, "power_stroke_deg", tuple(float(a) for a in self.power_stroke_deg))
        if len(self.power_stroke_deg) != 4:
            raise ValueError(f"power_stroke_deg needs 4 angles, got {self.power_stroke_deg}")

    @property
    def crank_radius_m(self) -> float:
        return self.stroke_m / 2

    @property
    def conrod_m(self) -> float:
        return self.conrod_to_crank_ratio * self.crank_radius_m

    @property
    def reciprocating_mass_kg(self) -> float:
        return self.piston_mass_kg + self.conrod_mass_kg / 3

    @property
    def piston_area_m2(self) -> float:
        return np.pi * self.bore_m**2 / 4

    @property
    def swept_volume_m3(self) -> float:
        """Swept volume of one cylinder (m^3)."""
        return self.piston_area_m2 * self.stroke_m

    @property
    def clearance_volume_m3(self) -> float:
        return self.swept_volume_m3 / (self.compression_ratio - 1)

    def phase_deg(self) -> np.ndarray:
        """Firing angle of cylinders 1..4 (deg after cylinder 1's firing TDC), shape (4,)."""
        out = np.empty(4)
        for cyl, angle in zip(self.firing_order, self.power_stroke_deg, strict=True):
            out[cyl - 1] = angle
        return out

    def volume(self, angle_deg) -> np.ndarray:
        """Cylinder volume (m^3) at local crank angle ``angle_deg`` (0 = TDC)."""
        return _sc.cylinder_volume(np.radians(angle_deg), self.crank_radius_m, self.conrod_m,
                                   self.piston_area_m2, self.clearance_volume_m3)


@dataclasses.dataclass(frozen=True)
class CycleModel:
    """Single-zone SI cycle model parameters (``[cycle]`` table); see :func:`cycle_pressure`."""

    manifold_pressure_pa: float
    exhaust_pressure_pa: float
    intake_temperature_k: float
    volumetric_efficiency: float
    air_fuel_ratio: float
    fuel_lhv_j_kg: float
    heat_release_fraction: float
    compression_exponent: float
    expansion_exponent: float
    wiebe_a: float
    wiebe_m: float
    burn_duration_deg: float
    combustion_start_deg: float
    exhaust_valve_opening_deg: float
    blowdown_width_deg: float
    overlap_width_deg: float
    cylinder_heat_factor: tuple
    cylinder_phase_offset_deg: tuple
    cycle_heat_cov: float
    cycle_phase_std_deg: float
    noise_std_pa: float
    filter_cutoff_hz: float
    raw_sample_rate_hz: float
    sample_rate_hz: float
    duration_s: float
    crank_angle_at_start_deg: float
    seed: int

    def __post_init__(self):
        for name in ("manifold_pressure_pa", "exhaust_pressure_pa", "intake_temperature_k",
                     "air_fuel_ratio", "fuel_lhv_j_kg", "burn_duration_deg", "blowdown_width_deg",
                     "overlap_width_deg", "filter_cutoff_hz", "raw_sample_rate_hz",
                     "sample_rate_hz", "duration_s", "wiebe_a"):
            _checks.positive(name, getattr(self, name))
        for name in ("cycle_heat_cov", "cycle_phase_std_deg", "noise_std_pa", "wiebe_m"):
            _checks.non_negative(name, getattr(self, name))
        _checks.in_range("volumetric_efficiency", self.volumetric_efficiency, 0.05, 1.5)
        _checks.in_range("heat_release_fraction", self.heat_release_fraction, 0.0, 1.0)
        _checks.in_range("compression_exponent", self.compression_exponent, 1.01, 1.67)
        _checks.in_range("expansion_exponent", self.expansion_exponent, 1.01, 1.67)
        _checks.in_range("combustion_start_deg", self.combustion_start_deg, -90.0, 30.0)
        _checks.in_range("exhaust_valve_opening_deg", self.exhaust_valve_opening_deg,
                         self.combustion_start_deg + self.burn_duration_deg, 180.0)
        for name in ("cylinder_heat_factor", "cylinder_phase_offset_deg"):
            val = tuple(float(v) for v in getattr(self, name))
            if len(val) != 4:
                raise ValueError(f"{name} needs 4 values (cylinders 1..4), got {val}")
            object.__setattr__(self, name, val)
        _checks.positive("cylinder_heat_factor", np.array(self.cylinder_heat_factor))
        if self.raw_sample_rate_hz < 2 * self.filter_cutoff_hz or \
                self.raw_sample_rate_hz % self.sample_rate_hz:
            raise ValueError(
                f"raw_sample_rate_hz must be a multiple of sample_rate_hz and above twice "
                f"filter_cutoff_hz, got {self.raw_sample_rate_hz}")
        if self.sample_rate_hz < 2 * self.filter_cutoff_hz:
            raise ValueError(f"sample_rate_hz must be >= 2 * filter_cutoff_hz, got "
                             f"{self.sample_rate_hz}")
        object.__setattr__(self, "seed", int(self.seed))

    def heat_release_j(self, geom: EngineGeometry) -> float:
        """Nominal net heat release per cycle and cylinder (J).

        ``Q = f_hr * eta_v * p_man V_d / (R T_in) / AFR * LHV`` with R = 287 J/(kg K).
        """
        air_kg = (self.volumetric_efficiency * self.manifold_pressure_pa * geom.swept_volume_m3
                  / (287.0 * self.intake_temperature_k))
        return self.heat_release_fraction * air_kg / self.air_fuel_ratio * self.fuel_lhv_j_kg


@functools.lru_cache(maxsize=4)
def geometry(path=None) -> EngineGeometry:
    """The engine geometry from ``data/engine/gm_family2.toml`` (or ``path``)."""
    return params.build(EngineGeometry, path or PARAM_FILE, "geometry")


@functools.lru_cache(maxsize=4)
def cycle_model(path=None) -> CycleModel:
    """The cycle-model parameters from ``data/engine/gm_family2.toml`` (or ``path``)."""
    return params.build(CycleModel, path or PARAM_FILE, "cycle")


def _check_rpm(rpm) -> float:
    _checks.in_range("rpm", rpm, *RPM_RANGE)
    return float(rpm)


# --------------------------------------------------------------------------- torques
def gas_torque(angle_deg, pressure_pa, geom: EngineGeometry | None = None, *,
               formula: str = "exact"):
    """Gas torque of one cylinder (N m), Eq. (3) of the paper.

    Parameters
    ----------
    angle_deg : array_like
        Crank angle of this cylinder after its firing TDC (deg).
    pressure_pa : array_like
        Absolute cylinder pressure (Pa); the force is (p - p_crankcase) A_p.
    formula : {"exact", "paper"}
        Exact slider crank, or the first-order Eq. (3).

    Notes
    -----
    .. math:: T_g = F_g r \\sin\\theta (1 + r\\cos\\theta / \\sqrt{l^2 - r^2\\sin^2\\theta})
    """
    geom = geom or geometry()
    _checks.one_of("formula", formula, ("exact", "paper"))
    fn = _sc.gas_torque_exact if formula == "exact" else _sc.gas_torque_eq3
    force = (np.asarray(pressure_pa, float) - geom.crankcase_pressure_pa) * geom.piston_area_m2
    return fn(np.radians(angle_deg), geom.crank_radius_m, geom.conrod_m, force)


def inertia_torque(angle_deg, rpm, geom: EngineGeometry | None = None, *,
                   formula: str = "exact"):
    """Inertia torque of one cylinder's reciprocating mass (N m), Eq. (4) of the paper.

    Parameters
    ----------
    angle_deg : array_like
        Crank angle after this cylinder's TDC (deg).
    rpm : float
        Constant crank speed (rpm), omega = 2 pi rpm / 60.
    formula : {"exact", "paper"}
        Exact slider crank or the first-order Eq. (4).
    """
    geom = geom or geometry()
    _checks.positive("rpm", rpm)
    _checks.one_of("formula", formula, ("exact", "paper"))
    fn = _sc.inertia_torque_exact if formula == "exact" else _sc.inertia_torque_eq4
    omega = 2 * np.pi * rpm / 60
    return fn(np.radians(angle_deg), geom.crank_radius_m, geom.conrod_m, omega,
              geom.reciprocating_mass_kg)


def series_error(lam, n_theta: int = 2048) -> dict:
    """Peak error of Eq. (3) and Eq. (4) against the exact slider crank, as a function of r/l.

    Parameters
    ----------
    lam : array_like
        Crank-to-conrod ratio lambda = r/l (0 < lam < 1).

    Returns
    -------
    dict
        ``lam``, ``gas`` = max|T_eq3 - T_exact| / max|T_exact| at constant force, ``inertia``
        the same for Eq. (4) (both independent of r, F, m_r and omega).
    """
    lam = np.atleast_1d(np.asarray(_checks.in_range("lam", lam, 1e-6, 0.99), float))
    th = np.linspace(0, 2 * np.pi, n_theta, endpoint=False)[None, :]
    ll = 1.0 / lam[:, None]
    g_ex = _sc.gas_torque_exact(th, 1.0, ll, 1.0)
    g_s = _sc.gas_torque_eq3(th, 1.0, ll, 1.0)
    i_ex = _sc.inertia_torque_exact(th, 1.0, ll, 1.0, 1.0)
    i_s = _sc.inertia_torque_eq4(th, 1.0, ll, 1.0, 1.0)

    def rel(a, b):
        return np.max(np.abs(a - b), axis=1) / np.max(np.abs(b), axis=1)

    return {"lam": lam, "gas": rel(g_s, g_ex), "inertia": rel(i_s, i_ex)}


# --------------------------------------------------------------------------- cycle model
def _wrap(angle_deg):
    """Angle wrapped into [-360, 360) (one four-stroke cycle around firing TDC)."""
    return np.mod(np.asarray(angle_deg, float) + 360.0, 720.0) - 360.0


def _model_pressure(phi, cidx, heat_j, soc_deg, geom: EngineGeometry, cyc: CycleModel,
                    n_table: int = 1441):
    """Pressure (Pa) of the single-zone model at local angles ``phi`` in [-360, 360).

    ``cidx`` indexes the per-cycle heat releases ``heat_j`` and combustion starts ``soc_deg``.
    """
    pman, pexh = cyc.manifold_pressure_pa, cyc.exhaust_pressure_pa
    nc, ne = cyc.compression_exponent, cyc.expansion_exponent
    evo = cyc.exhaust_valve_opening_deg
    v_bdc = geom.swept_volume_m3 + geom.clearance_volume_m3

    # Combustion + expansion, soc..evo: first law with a polytropic exponent,
    #   d(p V^n)/dphi = (n - 1) V^(n-1) dQ/dphi   (integrating factor; Q from Wiebe)
    # tabulated per cycle on a normalised angle grid and cumulatively integrated (vectorised).
    u = np.linspace(0.0, 1.0, n_table)
    span = evo - soc_deg
    tab_phi = soc_deg[:, None] + u[None, :] * span[:, None]
    tab_v = geom.volume(tab_phi)
    y = (tab_phi - soc_deg[:, None]) / cyc.burn_duration_deg
    a, m1 = cyc.wiebe_a, cyc.wiebe_m + 1
    dxb = np.where(y > 0, a * m1 / cyc.burn_duration_deg * np.abs(y) ** cyc.wiebe_m
                   * np.exp(-a * np.abs(y) ** m1), 0.0)
    integrand = tab_v ** (ne - 1) * dxb
    dphi = (span / (n_table - 1))[:, None]
    cum = np.concatenate([np.zeros((len(span), 1)),
                          np.cumsum(0.5 * (integrand[:, 1:] + integrand[:, :-1]) * dphi, axis=1)],
                         axis=1)
    v_s = tab_v[:, 0]
    p_s = pman * (v_bdc / v_s) ** nc
    tab_y = (p_s * v_s**ne)[:, None] + (ne - 1) * heat_j[:, None] * cum  # = p V^ne
    p_evo = tab_y[:, -1] / tab_v[:, -1] ** ne

    # Each sample is in one stroke: evaluate only that stroke's formula there (the same
    # element-wise arithmetic as evaluating all four and selecting, at a quarter of the cost).
    out = np.empty(phi.shape)
    intake = phi < -180.0
    comp = ~intake & (phi < soc_deg[cidx])
    burn = ~intake & ~comp & (phi < evo)
    exh = ~(intake | comp | burn)

    ph = phi[intake]
    out[intake] = pman + (pexh - pman) * np.exp(-(((ph + 360.0) / cyc.overlap_width_deg) ** 2))

    out[comp] = pman * (v_bdc / geom.volume(phi[comp])) ** nc

    ph, c = phi[burn], cidx[burn]
    f = np.clip((ph - soc_deg[c]) / span[c], 0.0, 1.0) * (n_table - 1)
    i0 = np.minimum(f.astype(np.intp), n_table - 2)
    w = f - i0
    y_burn = tab_y[c, i0] * (1 - w) + tab_y[c, i0 + 1] * w
    out[burn] = y_burn / geom.volume(ph) ** ne

    ph, c = phi[exh], cidx[exh]
    v_evo = geom.volume(evo)
    out[exh] = pexh + (p_evo[c] * (v_evo / geom.volume(ph)) ** ne - pexh) * np.exp(
        -(((ph - evo) / cyc.blowdown_width_deg) ** 2))
    return out


def cycle_pressure(angle_deg, *, heat_release_j: float | None = None,
                   combustion_start_deg: float | None = None,
                   geom: EngineGeometry | None = None, cyc: CycleModel | None = None):
    """One noise-free cycle of the single-zone model (Pa) at local crank angles ``angle_deg``.

    Parameters
    ----------
    angle_deg : array_like
        Crank angle after firing TDC (deg); wrapped into [-360, 360).
    heat_release_j, combustion_start_deg : float, optional
        Net heat release per cycle (default :meth:`CycleModel.heat_release_j`) and start of
        combustion (default from the parameter file).

    Notes
    -----
    Strokes (0 = firing TDC)::

        -360..-180 intake       p = p_man (+ overlap decay from p_exh)
        -180..soc  compression  p V^n_c = const from p_man at BDC
        soc..EVO   combustion   d(p V^n_e)/dphi = (n_e - 1) V^(n_e - 1) dQ/dphi,
                                Q = Q_tot (1 - exp(-a ((phi - soc)/dphi_b)^(m+1)))  (Wiebe)
        EVO..360   blowdown and exhaust stroke, Gaussian decay to p_exh
    """
    geom = geom or geometry()
    cyc = cyc or cycle_model()
    q = cyc.heat_release_j(geom) if heat_release_j is None else heat_release_j
    soc = cyc.combustion_start_deg if combustion_start_deg is None else combustion_start_deg
    _checks.non_negative("heat_release_j", q)
    _checks.in_range("combustion_start_deg", soc, -90.0,
                     cyc.exhaust_valve_opening_deg - cyc.burn_duration_deg)
    phi = _wrap(angle_deg)
    return _model_pressure(phi, np.zeros(phi.shape, np.intp), np.array([float(q)]),
                           np.array([float(soc)]), geom, cyc)


@dataclasses.dataclass(frozen=True)
class PressureTrace:
    """A cylinder-pressure record at constant speed.

    Attributes
    ----------
    rpm : float
    time_s : ndarray, shape (n,)
        Sample times from 0.
    pressure_pa : ndarray, shape (k, n)
        Absolute pressure of cylinder 1 (k = 1) or of cylinders 1..4 (k = 4).
    crank_angle_at_start_deg : float
        Crank angle of cylinder 1 at ``time_s[0]`` (0 = its firing TDC).
    meta : dict
        Header entries (``synthetic``, model parameters, seed ...).
    source : str
        File name or ``"cycle model"``.
    """

    rpm: float
    time_s: np.ndarray
    pressure_pa: np.ndarray
    crank_angle_at_start_deg: float
    meta: dict
    source: str

    def cylinder_angle_deg(self, t_s) -> np.ndarray:
        """Local crank angle (deg, [-360, 360)) of cylinders 1..4 at times ``t_s``: (4, n)."""
        phi1 = self.crank_angle_at_start_deg + 6.0 * self.rpm * np.asarray(t_s, float)
        return _wrap(phi1[None, :] - geometry().phase_deg()[:, None])

    def cylinder_pressures(self, t_s) -> np.ndarray:
        """Pressure (Pa) of cylinders 1..4 at times ``t_s`` (within the record): (4, n).

        With a single measured cylinder, cylinders 2..4 are the same trace shifted by their
        firing angle (the paper's assumption); the shift wraps by one whole cycle at the start
        of the record, which is why a trace must hold at least one full cycle.
        """
        t_s = np.asarray(t_s, float)
        if self.pressure_pa.shape[0] == 4:
            return np.stack([np.interp(t_s, self.time_s, p) for p in self.pressure_pa])
        t_cycle = 120.0 / self.rpm
        shift = geometry().phase_deg() / (6.0 * self.rpm)
        out = np.empty((4, t_s.size))
        for k in range(4):  # four cylinders, each one vectorised interpolation
            tk = t_s - shift[k]
            tk = np.where(tk < self.time_s[0], tk + t_cycle, tk)
            out[k] = np.interp(tk, self.time_s, self.pressure_pa[0])
        return out


def _seed_rng(seed: int, rpm: float) -> np.random.Generator:
    return np.random.default_rng([int(seed), int(round(rpm))])


def _unwrapped_angles(t_s, rpm: float, geom: EngineGeometry, cyc: CycleModel) -> np.ndarray:
    """Unwrapped local crank angle (deg) of cylinders 1..4 at times ``t_s``: (4, n)."""
    phi1 = cyc.crank_angle_at_start_deg + 6.0 * rpm * t_s
    return phi1[None, :] - geom.phase_deg()[:, None]


def _cycle_draws(rng: np.random.Generator, n_cyc: int, geom: EngineGeometry,
                 cyc: CycleModel) -> tuple[np.ndarray, np.ndarray]:
    """Heat release (J) and combustion start (deg) of each cylinder and cycle: (4, n_cyc)."""
    z_heat = rng.standard_normal((4, n_cyc))
    z_soc = rng.standard_normal((4, n_cyc))
    heat = (cyc.heat_release_j(geom) * np.asarray(cyc.cylinder_heat_factor)[:, None]
            * (1 + cyc.cycle_heat_cov * z_heat))
    soc = (cyc.combustion_start_deg + np.asarray(cyc.cylinder_phase_offset_deg)[:, None]
           + cyc.cycle_phase_std_deg * z_soc)
    soc = np.minimum(soc, cyc.exhaust_valve_opening_deg - cyc.burn_duration_deg)
    return np.maximum(heat, 0.0), soc


def synthetic_trace(rpm: float, seed: int | None = None, *,
                    geom: EngineGeometry | None = None, cyc: CycleModel | None = None,
                    noise: bool = True) -> PressureTrace:
    """Synthetic 'measured' pressure of the four cylinders from the single-zone cycle model.

    Parameters
    ----------
    rpm : float
        Engine speed, 800..6000 rpm.
    seed : int, optional
        Random seed (default from the parameter file); the generator is seeded with
        ``[seed, round(rpm)]``.
    noise : bool
        Add the measurement noise and filter it (as the shipped traces); ``False`` gives the
        model with cycle-to-cycle variation only.

    Notes
    -----
    Per cylinder k and cycle j the heat release is ``Q_nom f_k (1 + cov z)`` and the start of
    combustion ``soc + d_k + sigma w`` (z, w standard normal): ``f_k, d_k`` are fixed
    cylinder-to-cylinder differences, ``cov, sigma`` cycle-to-cycle scatter. The fixed part
    makes the total torque repeat only every 720 deg, so it has lines at k x rpm/120 (half
    orders) as the paper's spectra at 3000 rpm do (k x 24.9 Hz). The model is evaluated at
    ``raw_sample_rate_hz``, white noise ``noise_std_pa`` is added, then a zero-phase
    4th-order Butterworth low-pass at ``filter_cutoff_hz`` removes it and the result is
    decimated to ``sample_rate_hz``.
    """
    from scipy import signal

    rpm = _check_rpm(rpm)
    geom = geom or geometry()
    cyc = cyc or cycle_model()
    seed = cyc.seed if seed is None else int(seed)
    rng = _seed_rng(seed, rpm)
    decim = int(round(cyc.raw_sample_rate_hz / cyc.sample_rate_hz))
    n_out = int(round(cyc.duration_s * cyc.sample_rate_hz))
    t_raw = np.arange(n_out * decim) / cyc.raw_sample_rate_hz
    psi = _unwrapped_angles(t_raw, rpm, geom, cyc)
    cycle = np.floor((psi + 360.0) / 720.0).astype(np.intp)
    c0 = cycle.min()
    n_cyc = cycle.max() - c0 + 1
    heat, soc = _cycle_draws(rng, n_cyc, geom, cyc)
    cidx = (cycle - c0) + n_cyc * np.arange(4)[:, None]          # flat (cylinder, cycle) index
    p = _model_pressure(_wrap(psi).ravel(), cidx.ravel(), heat.ravel(), soc.ravel(), geom,
                        cyc).reshape(4, -1)
    if noise:
        p = p + cyc.noise_std_pa * rng.standard_normal(p.shape)
        sos = signal.butter(4, cyc.filter_cutoff_hz, fs=cyc.raw_sample_rate_hz, output="sos")
        p = signal.sosfiltfilt(sos, p, axis=1)
    p = p[:, ::decim]
    meta = {
        "synthetic": True, "rpm": rpm, "seed": seed, "sample_rate_hz": cyc.sample_rate_hz,
        "crank_angle_at_start_deg": cyc.crank_angle_at_start_deg,
        "model": "ridelib.engine.synthetic_trace (single-zone, polytropic, Wiebe)",
        "nominal_heat_release_j": cyc.heat_release_j(geom), "noise": bool(noise),
        **{f.name: getattr(cyc, f.name) for f in dataclasses.fields(cyc)},
    }
    return PressureTrace(rpm, np.arange(n_out) / cyc.sample_rate_hz, p,
                         cyc.crank_angle_at_start_deg, meta, "cycle model")


#: Nodes of the per-cycle combustion table of the preview route (the full route: 1441, i.e.
#: 0.104 deg at a 150 deg combustion span; 241 is 0.63 deg, well under a 10 kHz sample at
#: 800 rpm, 0.48 deg).
PREVIEW_TABLE_POINTS = 241


def preview_trace(rpm: float) -> PressureTrace:
    """Fast approximation of :func:`synthetic_trace` (default seed) for the sliders.

    The same cycle model with the same random cycle-to-cycle draws (heat release, start of
    combustion per cylinder and cycle, from the same seeded generator), evaluated directly at
    ``sample_rate_hz`` (the output instants of the full route), without the measurement
    noise and its low-pass filter, and with a :data:`PREVIEW_TABLE_POINTS`-node combustion
    table. About 10x cheaper than the full route (which evaluates 4 x 80 000 samples at
    ``raw_sample_rate_hz``, adds noise and filters it: 40-80 ms). :func:`trace` uses it for
    speeds other than the shipped 1000/2000/3000 rpm; ``tests/test_engine_preview.py``
    measures the difference to the full route (engine-order lines of the torque spectrum,
    mean torque, peak pressure).
    """
    rpm = _check_rpm(rpm)
    geom, cyc = geometry(), cycle_model()
    rng = _seed_rng(cyc.seed, rpm)
    decim = int(round(cyc.raw_sample_rate_hz / cyc.sample_rate_hz))
    n_out = int(round(cyc.duration_s * cyc.sample_rate_hz))
    # The cycles spanned by the full route's raw grid (its first and last sample) fix how
    # many draws it takes from the generator: take the same number, get the same draws.
    ends = _unwrapped_angles(np.arange(n_out * decim)[[0, -1]] / cyc.raw_sample_rate_hz,
                             rpm, geom, cyc)
    c_ends = np.floor((ends + 360.0) / 720.0).astype(np.intp)
    c0 = c_ends.min()
    n_cyc = c_ends.max() - c0 + 1
    heat, soc = _cycle_draws(rng, n_cyc, geom, cyc)
    t = np.arange(n_out) / cyc.sample_rate_hz
    psi = _unwrapped_angles(t, rpm, geom, cyc)
    cidx = (np.floor((psi + 360.0) / 720.0).astype(np.intp) - c0) + n_cyc * np.arange(4)[:, None]
    p = _model_pressure(_wrap(psi).ravel(), cidx.ravel(), heat.ravel(), soc.ravel(), geom, cyc,
                        n_table=PREVIEW_TABLE_POINTS).reshape(4, -1)
    meta = {
        "synthetic": True, "rpm": rpm, "seed": cyc.seed, "sample_rate_hz": cyc.sample_rate_hz,
        "crank_angle_at_start_deg": cyc.crank_angle_at_start_deg,
        "model": "ridelib.engine.preview_trace (single-zone, polytropic, Wiebe; no noise)",
        "route": "preview", "nominal_heat_release_j": cyc.heat_release_j(geom), "noise": False,
        **{f.name: getattr(cyc, f.name) for f in dataclasses.fields(cyc)},
    }
    return PressureTrace(rpm, t, p, cyc.crank_angle_at_start_deg, meta, "cycle model")


# --------------------------------------------------------------------------- trace files
def trace_csv_text(trace: PressureTrace) -> str:
    """The CSV text of a four-cylinder trace (header comments, then bar to 0.1 mbar)."""
    if trace.pressure_pa.shape[0] != 4:
        raise ValueError("trace_csv_text writes four-cylinder traces only")
    head = [
        "# ridelib cylinder-pressure trace",
        "# SYNTHETIC: not a measurement. The paper's measured traces (Fig. 2) are not "
        "published; this is the single-zone cycle model of ridelib.engine.synthetic_trace.",
        "# columns: time from record start (s); absolute pressure of cylinders 1..4 (bar)",
        "# crank angle of cylinder 1 = crank_angle_at_start_deg + 6 * rpm * time_s "
        "(0 = firing TDC of cylinder 1); firing order 1-3-4-2",
        "# load: part throttle, manifold_pressure_pa below (assumed road load)",
    ]
    for key, val in trace.meta.items():
        if isinstance(val, tuple | list):
            val = " ".join(f"{v:g}" for v in val)
        elif isinstance(val, float):
            val = f"{val:.10g}"
        head.append(f"# {key}: {val}")
    cols = np.column_stack([trace.time_s, *(trace.pressure_pa / 1e5)])
    buf = io.StringIO()
    np.savetxt(buf, cols, fmt=["%.4f"] + ["%.4f"] * 4, delimiter=",")
    body = buf.getvalue()
    return "\n".join(head) + "\ntime_s,cyl1_bar,cyl2_bar,cyl3_bar,cyl4_bar\n" + body


def trace_file(rpm: int) -> Path:
    """Path of the shipped synthetic trace at ``rpm`` (1000, 2000 or 3000)."""
    _checks.one_of("rpm", int(rpm), PAPER_RPM)
    return data_path("engine", f"pressure_{int(rpm)}rpm.csv")


def write_synthetic_traces(out_dir, rpms=PAPER_RPM, seed: int | None = None) -> list[Path]:
    """Write ``pressure_<rpm>rpm.csv`` for each speed into ``out_dir``; return the paths.

    Refuses to overwrite files under ``data/`` (see :mod:`ridelib._io`); the same seed gives
    the same bytes.
    """
    out = []
    for rpm in rpms:
        trace = synthetic_trace(rpm, seed)
        path = Path(out_dir) / f"pressure_{int(round(rpm))}rpm.csv"
        out.append(atomic_write_text(path, trace_csv_text(trace)))
    return out


def _parse_meta(lines) -> dict:
    meta = {}
    for ln in lines:
        body = ln.lstrip("#").strip()
        if ":" in body:
            key, val = body.split(":", 1)
            key = key.strip()
            if key and " " not in key:
                meta[key] = val.strip()
    return meta


def load_pressure_trace(path, rpm: float | None = None) -> PressureTrace:
    """Read a measured (or shipped) cylinder-pressure trace from CSV.

    Format::

        # rpm: 2000                          (or pass rpm=...)
        # crank_angle_at_start_deg: -360     (optional for a time axis, see Notes)
        time_s,pressure_bar                  axis: time_s | time_ms | crank_angle_deg
        0.0000,0.45                          pressure columns <name>_<unit>,
        ...                                  unit Pa | kPa | bar | MPa; 1 column = cylinder 1,
                                             4 columns = cylinders 1..4

    A ``crank_angle_deg`` axis is cylinder 1's angle, 0 = its firing TDC. For a time axis
    without ``crank_angle_at_start_deg`` the phase is estimated: the peak of the cycle-
    averaged pressure is put at ``PEAK_AFTER_TDC_DEG`` after firing TDC.

    Raises
    ------
    ValueError
        Naming the file, row (1-based line number) or column and the rule broken: unknown
        axis or unit, non-numeric cell, non-monotonic axis, non-finite or negative pressure,
        missing rpm, less than one full cycle (720 deg).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{path}: cannot read pressure trace ({exc.strerror or exc})") from None
    lines = text.splitlines()
    n_head = 0
    while n_head < len(lines) and (lines[n_head].startswith("#") or not lines[n_head].strip()):
        n_head += 1
    if n_head >= len(lines):
        raise ValueError(f"{path}: no column header line (e.g. 'time_s,pressure_bar')")
    meta = _parse_meta(lines[:n_head])
    names = [c.strip() for c in lines[n_head].split(",")]
    if names[0] not in AXIS_COLUMNS:
        raise ValueError(f"{path}: row {n_head + 1}, column 1 is {names[0]!r}; the first column "
                         f"must be one of {list(AXIS_COLUMNS)}")
    if len(names) not in (2, 5):
        raise ValueError(f"{path}: row {n_head + 1}: need 1 or 4 pressure columns, got "
                         f"{len(names) - 1} ({names[1:]})")
    factors = []
    for j, name in enumerate(names[1:], start=2):
        unit = name.rsplit("_", 1)[-1] if "_" in name else ""
        if unit not in PRESSURE_UNITS:
            raise ValueError(f"{path}: column {j} {name!r} has unknown pressure unit {unit!r}; "
                             f"name it <label>_<unit> with unit one of {list(PRESSURE_UNITS)}")
        factors.append(PRESSURE_UNITS[unit])

    if rpm is None:
        if "rpm" not in meta:
            raise ValueError(f"{path}: no engine speed: add a '# rpm: <value>' header line or "
                             "pass rpm=...")
        try:
            rpm = float(meta["rpm"])
        except ValueError:
            raise ValueError(f"{path}: header rpm {meta['rpm']!r} is not a number") from None
    try:
        _checks.positive("rpm", rpm)
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
    rpm = float(rpm)

    first = n_head + 2  # 1-based line number of the first data row
    try:
        data = np.loadtxt(io.StringIO("\n".join(lines[n_head + 1:])), delimiter=",", ndmin=2)
    except ValueError:
        for i, ln in enumerate(lines[n_head + 1:]):  # slow path only to name the bad row
            cells = ln.split(",")
            if len(cells) != len(names):
                raise ValueError(f"{path}: row {first + i} has {len(cells)} columns, the "
                                 f"header has {len(names)}") from None
            for j, c in enumerate(cells):
                try:
                    float(c)
                except ValueError:
                    raise ValueError(f"{path}: row {first + i}, column {j + 1} ({names[j]}): "
                                     f"{c.strip()!r} is not a number") from None
        raise ValueError(f"{path}: cannot parse the data rows") from None
    if data.shape[0] < 2 or data.shape[1] != len(names):
        raise ValueError(f"{path}: need at least 2 data rows with {len(names)} columns")
    axis = data[:, 0] * AXIS_COLUMNS[names[0]]
    bad = np.flatnonzero(~np.isfinite(axis))
    if bad.size:
        raise ValueError(f"{path}: row {first + bad[0]}, column 1 ({names[0]}): axis value is "
                         "not finite")
    step = np.flatnonzero(np.diff(axis) <= 0)
    if step.size:
        i = step[0] + 1
        raise ValueError(f"{path}: row {first + i}, column 1 ({names[0]}): axis must increase "
                         f"strictly, {data[i, 0]!r} follows {data[i - 1, 0]!r}")
    pres = data[:, 1:].T * np.asarray(factors)[:, None]
    for rule, mask in (("is not finite", ~np.isfinite(pres)), ("is negative", pres < 0)):
        if mask.any():
            j, i = np.argwhere(mask.T)[0][::-1]
            raise ValueError(f"{path}: row {first + i}, column {j + 2} ({names[j + 1]}): "
                             f"pressure {data[i, j + 1]!r} {rule}; pressures must be finite "
                             "absolute values >= 0")
    if names[0] == "crank_angle_deg":
        span_deg = axis[-1] - axis[0]
        time_s = (axis - axis[0]) / (6.0 * rpm)
        start = float(axis[0])
    else:
        time_s = axis - axis[0]
        span_deg = 6.0 * rpm * time_s[-1]
        start = None
    if span_deg < 720.0:
        raise ValueError(f"{path}: the record spans {span_deg:.1f} deg of crank angle at "
                         f"{rpm:g} rpm, less than one full cycle (720 deg)")
    if start is None:
        if "crank_angle_at_start_deg" in meta:
            start = float(meta["crank_angle_at_start_deg"])
        else:
            start = _estimate_start_angle(time_s, pres[0], rpm)
            meta["crank_angle_at_start_deg_estimated"] = True
    return PressureTrace(rpm, time_s, pres, float(start), meta, str(path))


def _estimate_start_angle(time_s, p, rpm) -> float:
    """Cylinder-1 crank angle at t = 0 from the peak of the cycle-averaged pressure."""
    rel = np.mod(6.0 * rpm * time_s, 720.0)
    bins = np.floor(rel).astype(np.intp)
    mean = np.bincount(bins, p, 720) / np.maximum(np.bincount(bins, minlength=720), 1)
    peak_rel = np.argmax(mean) + 0.5
    # peak occurs at PEAK_AFTER_TDC_DEG: start + peak_rel = PEAK_AFTER_TDC_DEG (mod 720)
    return float(_wrap(PEAK_AFTER_TDC_DEG - peak_rel))


@functools.lru_cache(maxsize=8)
def shipped_trace(rpm: int) -> PressureTrace:
    """The shipped synthetic trace at 1000, 2000 or 3000 rpm (read once)."""
    return load_pressure_trace(trace_file(rpm))


def trace(rpm: float) -> PressureTrace:
    """Pressure trace at ``rpm``: the shipped file at the paper's speeds, else the model.

    At other speeds this is :func:`preview_trace` (the cycle model without measurement noise
    and filter, a coarser combustion table: an approximation of :func:`synthetic_trace`,
    its difference measured in ``tests/test_engine_preview.py``), cached per 0.1 rpm.
    """
    rpm = _check_rpm(rpm)
    if rpm in PAPER_RPM and trace_file(int(rpm)).exists():
        return shipped_trace(int(rpm))
    return _model_trace(round(rpm, 1))


@functools.lru_cache(maxsize=32)
def _model_trace(rpm: float) -> PressureTrace:
    return preview_trace(rpm)


# --------------------------------------------------------------------------- excitation
@dataclasses.dataclass(frozen=True)
class CylinderTorques:
    """Per-cylinder torques of a record at a uniform rate (cylinders 1..4 on axis 0)."""

    rpm: float
    fs_hz: float
    time_s: np.ndarray
    angle_deg: np.ndarray      # (n,) cylinder-1 crank angle, unwrapped
    pressure_pa: np.ndarray    # (4, n)
    gas_nm: np.ndarray         # (4, n)  Eq. (3)
    inertia_nm: np.ndarray     # (4, n)  Eq. (4)
    cycle_mask: np.ndarray     # (n,) samples inside the whole cycles used for means

    @property
    def total_nm(self) -> np.ndarray:
        """T_tot,i = T_g,i + T_inr,i, Eq. (2) of the paper: (4, n)."""
        return self.gas_nm + self.inertia_nm

    def mean_nm(self) -> np.ndarray:
        """Mean total torque of each cylinder over the whole cycles of the record: (4,)."""
        return self.total_nm[:, self.cycle_mask].mean(axis=1)


def cylinder_torques(tr: PressureTrace, fs_hz: float = TORQUE_FS_HZ, *,
                     formula: str = "exact") -> CylinderTorques:
    """Gas and inertia torques of the four cylinders of a pressure record (Eq. 2-4).

    The record is resampled (linear interpolation) to ``fs_hz`` from its start; the means
    use the largest whole number of 720-deg cycles from the start, so a record that is not a
    whole number of cycles does not bias them.
    """
    _checks.positive("fs_hz", fs_hz)
    geom = geometry()
    n = int(np.floor(tr.time_s[-1] * fs_hz + 1e-9)) + 1
    t = np.arange(n) / fs_hz
    p = tr.cylinder_pressures(t)
    ang = tr.cylinder_angle_deg(t)
    gas = gas_torque(ang, p, geom, formula=formula)
    inr = inertia_torque(ang, tr.rpm, geom, formula=formula)
    t_cycle = 120.0 / tr.rpm
    mask = t < np.floor((t[-1] + 1 / fs_hz) / t_cycle) * t_cycle
    phi1 = tr.crank_angle_at_start_deg + 6.0 * tr.rpm * t
    return CylinderTorques(tr.rpm, float(fs_hz), t, phi1, p, gas, inr, mask)


@functools.lru_cache(maxsize=32)
def _torques_cached(rpm: float) -> CylinderTorques:
    return cylinder_torques(trace(rpm))


def torques(rpm: float) -> CylinderTorques:
    """Cached :func:`cylinder_torques` of :func:`trace` at ``rpm`` (rounded to 0.1 rpm)."""
    return _torques_cached(round(_check_rpm(rpm), 1))


@dataclasses.dataclass(frozen=True)
class Excitation:
    """Engine excitation of the driveline, the inputs of Eq. (1) of the paper.

    Attributes
    ----------
    rpm : float
    fs_hz : float
        Sample rate of the torque series (Hz).
    time_s : ndarray, shape (n,)
        2 s record (not necessarily a whole number of engine cycles).
    torque_nm : ndarray, shape (4, n)
        Fluctuating torques T_f,1..T_f,4 (each cylinder's mean removed), cylinders 1..4.
    total_torque_nm : ndarray, shape (n,)
        Sum of the four total torques (gas + inertia), mean not removed.
    """

    rpm: float
    fs_hz: float
    time_s: np.ndarray
    torque_nm: np.ndarray
    total_torque_nm: np.ndarray


def excitation_from_trace(tr: PressureTrace, fs_hz: float = TORQUE_FS_HZ, *,
                          formula: str = "exact") -> Excitation:
    """:class:`Excitation` from any pressure record (e.g. a user's measured trace)."""
    ct = cylinder_torques(tr, fs_hz, formula=formula)
    tot = ct.total_nm
    return Excitation(ct.rpm, ct.fs_hz, ct.time_s, tot - ct.mean_nm()[:, None], tot.sum(axis=0))


@functools.lru_cache(maxsize=64)
def _excitation_cached(rpm: float) -> Excitation:
    ct = _torques_cached(rpm)
    tot = ct.total_nm
    ex = Excitation(ct.rpm, ct.fs_hz, ct.time_s, tot - ct.mean_nm()[:, None], tot.sum(axis=0))
    for arr in (ex.time_s, ex.torque_nm, ex.total_torque_nm):
        arr.setflags(write=False)  # shared through the cache: keep callers from editing it
    return ex


def excitation(rpm: float) -> Excitation:
    """Fluctuating cylinder torques T_f,1..4(t) at ``rpm`` (800..6000), cached.

    Uses the shipped synthetic trace at 1000/2000/3000 rpm (exact). At other speeds the
    pressure comes from :func:`preview_trace`: the cycle model with the same seeded
    cycle-to-cycle draws as :func:`synthetic_trace`, but **approximated** for slider speed
    (evaluated at 10 kHz without the measurement noise and its filter, coarser combustion
    table; ~5 ms instead of 40-80 ms). Its difference to the full route is measured in
    ``tests/test_engine_preview.py``: the lines k x rpm/120 of the total torque spectrum of
    at least 10 % of the largest agree within 0.5 %, every line within 0.5 % of the largest
    (the small half-order lines differ by the left-out measurement noise), the mean torque
    within 0.1 %, the peak pressure within 0.5 %. For the full route at any speed use
    ``excitation_from_trace(synthetic_trace(rpm))``.
    Exact slider-crank torques (Eq. 2-4 without the r/l truncation).
    The sample rate is :data:`TORQUE_FS_HZ`. Results are cached per speed rounded to 0.1 rpm
    and read-only.
    """
    return _excitation_cached(round(_check_rpm(rpm), 1))


@dataclasses.dataclass(frozen=True)
class CycleView:
    """The first complete cycle (cylinder-1 angle 0..720 deg) of the engine torques (Fig. 3)."""

    rpm: float
    angle_deg: np.ndarray
    pressure_bar: np.ndarray   # cylinder 1
    gas_total_nm: np.ndarray   # sum of the four gas torques
    inertia_total_nm: np.ndarray
    total_nm: np.ndarray       # Fig. 3(b)
    mean_nm: float             # mean of the total torque over the whole record cycles


@functools.lru_cache(maxsize=64)
def _cycle_view_cached(rpm: float) -> CycleView:
    ct = _torques_cached(rpm)
    a0 = np.ceil((ct.angle_deg[0]) / 720.0) * 720.0
    sel = (ct.angle_deg >= a0) & (ct.angle_deg < a0 + 720.0)
    gas = ct.gas_nm[:, sel].sum(axis=0)
    inr = ct.inertia_nm[:, sel].sum(axis=0)
    return CycleView(ct.rpm, ct.angle_deg[sel] - a0, ct.pressure_pa[0, sel] / 1e5, gas, inr,
                     gas + inr, float(ct.mean_nm().sum()))


def cycle_view(rpm: float) -> CycleView:
    """Engine torques over 720 deg at ``rpm`` (cached): the curves of Fig. 3 of the paper."""
    return _cycle_view_cached(round(_check_rpm(rpm), 1))


def indicated_work_j(angle_deg, pressure_pa, geom: EngineGeometry | None = None) -> float:
    """Closed-cycle integral of p dV (J) of one cylinder over the given 720-deg angle grid."""
    geom = geom or geometry()
    v = geom.volume(angle_deg)
    p = np.asarray(pressure_pa, float)
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(v)))


def numbers(rpm: float) -> dict:
    """Headline numbers at ``rpm`` (the ``by_rpm`` entries of the summary)."""
    ct = torques(rpm)
    return {
        "mean_torque_nm": float(ct.mean_nm().sum()),
        "gas_torque_peak_nm": float(ct.gas_nm.sum(axis=0).max()),
        "inertia_torque_peak_nm": float(np.abs(ct.inertia_nm.sum(axis=0)).max()),
        "peak_pressure_bar": float(ct.pressure_pa[0].max() / 1e5),
    }


def formula_comparison(rpm: float) -> dict:
    """Engine torques at ``rpm`` from the exact slider crank and from Eq. (3)/(4) of the paper.

    Returns
    -------
    dict
        ``{"exact": numbers, "paper": numbers}`` with the keys of :func:`numbers` except the
        pressure, computed from the same pressure record.
    """
    ct_ex = torques(rpm)
    ct_pa = cylinder_torques(trace(rpm), ct_ex.fs_hz, formula="paper")
    out = {}
    for key, ct in (("exact", ct_ex), ("paper", ct_pa)):
        out[key] = {
            "mean_torque_nm": float(ct.mean_nm().sum()),
            "gas_torque_peak_nm": float(ct.gas_nm.sum(axis=0).max()),
            "inertia_torque_peak_nm": float(np.abs(ct.inertia_nm.sum(axis=0)).max()),
        }
    return out


def torque_spectrum(rpm: float, which: str = "total") -> tuple[np.ndarray, np.ndarray]:
    """Flat-top amplitude spectrum of the engine torque at ``rpm``: (freq_hz, amplitude_nm).

    ``which`` is ``"total"`` (sum of the four total torques, mean removed) or ``"cyl1"``
    (T_f,1). Uses :func:`ridelib.spectra.windowed_fft` over the whole 2 s record.
    """
    from . import spectra

    _checks.one_of("which", which, ("total", "cyl1"))
    ex = excitation(rpm)
    x = ex.total_torque_nm - ex.total_torque_nm.mean() if which == "total" else ex.torque_nm[0]
    f, X, _ = spectra.windowed_fft(x, ex.fs_hz, "flattop")
    return f, np.abs(X)


def order_amplitudes(rpm: float, orders, which: str = "total") -> np.ndarray:
    """Spectrum amplitude (N m) at engine orders ``orders`` (frequency = order * rpm/60).

    Half orders (0.5, 1.5, ...) are the lines at k * rpm/120 of the paper (k odd).
    """
    f, amp = torque_spectrum(rpm, which)
    freq = np.asarray(orders, float) * rpm / 60.0
    return amp[np.argmin(np.abs(f[None, :] - freq[:, None]), axis=1)]


@summary.section("engine")
def _summary() -> dict:
    g = geometry()
    return {
        "geometry": {
            "bore_m": g.bore_m, "stroke_m": g.stroke_m, "crank_radius_m": g.crank_radius_m,
            "conrod_m": g.conrod_m, "reciprocating_mass_kg": g.reciprocating_mass_kg,
            "firing_order": list(g.firing_order),
        },
        "by_rpm": {str(rpm): numbers(rpm) for rpm in PAPER_RPM},
    }


def main(argv=None) -> int:
    """``python -m ridelib.engine --write-traces DIR [--rpm R ...] [--seed S]``."""
    ap = argparse.ArgumentParser(prog="python -m ridelib.engine", description=main.__doc__)
    ap.add_argument("--write-traces", metavar="DIR", required=True,
                    help="write synthetic pressure_<rpm>rpm.csv files into DIR")
    ap.add_argument("--rpm", type=float, action="append", help="speed (repeatable)")
    ap.add_argument("--seed", type=int, default=None)
    args = ap.parse_args(argv)
    try:
        for p in write_synthetic_traces(args.write_traces, args.rpm or PAPER_RPM, args.seed):
            print(f"wrote {p}")
    except ValueError as exc:
        print(f"ridelib.engine: error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
