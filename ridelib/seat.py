"""Beyond the paper: the seat cushion and a seated occupant -- transmissibility and SEAT value.

The paper's criterion is the *seat* vibration; it evaluates the body. Between the two sit the
cushion and the person on it: the floor at the seat moves by ``u``; the seat surface (the
cushion top, where ISO 2631-1 measures with a seat pad) by ``zs``. The occupant is Wan &
Schimmels' 4-DOF model (``data/seat.toml``); the equations come from
``ridelib/symbolic/seat.py`` through ``ridelib/_generated/seat.py``::

        [m4] head
          |
        [m3] upper torso ---+
          |                 | spine (k5, c5)
        [m2] viscera        |
          |                 |
        [m1] thighs, pelvis +
          |  k1, c1 (buttock tissue)
      ==[ mc ]==  seat surface zs  <- ISO 2631-1 seat-pan measurement
          |  kc, cc (cushion)
      ~~~~~~~~~~  floor u (body at the seat; ridelib.half_car)

* :func:`transmissibility` -- ``T(f) = Zs / U``, the seat's vertical transmissibility with
  the occupant on it (what a seat test on a shaker measures);
* :func:`apparent_mass` -- the occupant on a rigid seat, ``F / a`` (kg): the check of the
  occupant model against the biodynamic literature;
* :func:`seat_value` -- SEAT (%): weighted seat-surface over weighted floor vibration
  (Griffin's seat effective amplitude transmissibility) for a floor spectrum.

The occupant's reaction on the car body is neglected (the seat is driven by the floor
motion of the half car without the occupant's dynamics): 61 kg of apparent mass on a
1270 kg body, as a seat is tested on a shaker.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from . import _checks, _memo, params
from . import iso2631_1997 as iso97
from ._generated import seat as _gen

PARAM_FILE = "seat.toml"
DOFS = ("zs", "z1", "z2", "z3", "z4")
#: Stiffness (N/m) that makes a cushion rigid for :func:`rigid_cushion`: its mode sits above
#: 10 kHz, so ``|T| - 1 < 1e-4`` below 100 Hz.
RIGID_STIFFNESS_N_PER_M = 1e10


@dataclasses.dataclass(frozen=True)
class Cushion:
    """The seat cushion: moving mass of its top ``mc_kg``, stiffness ``kc_n_per_m`` and
    damping ``cc_ns_per_m`` between the floor and the seat surface."""

    mc_kg: float
    kc_n_per_m: float
    cc_ns_per_m: float

    def __post_init__(self):
        _checks.positive("Cushion.mc_kg", self.mc_kg)
        _checks.positive("Cushion.kc_n_per_m", self.kc_n_per_m)
        _checks.non_negative("Cushion.cc_ns_per_m", self.cc_ns_per_m)


@dataclasses.dataclass(frozen=True)
class Occupant:
    """Wan & Schimmels' seated occupant: masses ``m1..m4`` (kg: thighs/pelvis, viscera,
    upper torso, head), springs ``k1..k5`` (N/m) and dampers ``c1..c5`` (N s/m); ``k1, c1``
    seat surface - pelvis, ``k2..k4`` up the chain, ``k5, c5`` pelvis - upper torso."""

    m1_kg: float
    m2_kg: float
    m3_kg: float
    m4_kg: float
    k1_n_per_m: float
    k2_n_per_m: float
    k3_n_per_m: float
    k4_n_per_m: float
    k5_n_per_m: float
    c1_ns_per_m: float
    c2_ns_per_m: float
    c3_ns_per_m: float
    c4_ns_per_m: float
    c5_ns_per_m: float

    def __post_init__(self):
        for f in dataclasses.fields(self):
            check = _checks.non_negative if f.name.startswith("c") else _checks.positive
            check(f"Occupant.{f.name}", getattr(self, f.name))

    @property
    def masses_kg(self) -> tuple:
        return (self.m1_kg, self.m2_kg, self.m3_kg, self.m4_kg)

    @property
    def total_mass_kg(self) -> float:
        """Mass carried by the seat (kg): the static apparent mass."""
        return float(sum(self.masses_kg))


@dataclasses.dataclass(frozen=True)
class SeatPosition:
    """Where the seats are on the half car: seat-pan centre of the front and of the rear
    seat behind the front axle (m), and the seat surface's height above the pitch axis (m)."""

    seat_behind_front_axle_m: float
    rear_seat_behind_front_axle_m: float
    seat_height_above_pitch_axis_m: float

    def __post_init__(self):
        _checks.non_negative("SeatPosition.seat_behind_front_axle_m",
                             self.seat_behind_front_axle_m)
        _checks.non_negative("SeatPosition.rear_seat_behind_front_axle_m",
                             self.rear_seat_behind_front_axle_m)
        _checks.finite("SeatPosition.seat_height_above_pitch_axis_m",
                       self.seat_height_above_pitch_axis_m)


@functools.lru_cache(maxsize=1)
def _defaults():
    return (params.build(Cushion, PARAM_FILE, "cushion"),
            params.build(Occupant, PARAM_FILE, "occupant"),
            params.build(SeatPosition, PARAM_FILE, "position"))


def load_cushion(**overrides) -> Cushion:
    """The cushion of ``data/seat.toml`` ([cushion]), with overrides."""
    return dataclasses.replace(_defaults()[0], **overrides) if overrides else _defaults()[0]


def load_occupant(**overrides) -> Occupant:
    """The occupant of ``data/seat.toml`` ([occupant]), with overrides."""
    return dataclasses.replace(_defaults()[1], **overrides) if overrides else _defaults()[1]


def load_position(**overrides) -> SeatPosition:
    """The seat positions of ``data/seat.toml`` ([position]), with overrides."""
    return dataclasses.replace(_defaults()[2], **overrides) if overrides else _defaults()[2]


def rigid_cushion() -> Cushion:
    """A cushion that does not deflect: the seat surface moves with the floor (SEAT 100 %)."""
    c = load_cushion()
    return Cushion(c.mc_kg, RIGID_STIFFNESS_N_PER_M, 0.0)


def _pair(cushion, occupant) -> tuple[Cushion, Occupant]:
    cushion = load_cushion() if cushion is None else cushion
    occupant = load_occupant() if occupant is None else occupant
    if not isinstance(cushion, Cushion) or not isinstance(occupant, Occupant):
        raise ValueError(f"cushion must be a Cushion and occupant an Occupant, got "
                         f"{cushion!r}, {occupant!r}")
    return cushion, occupant


def matrices(cushion: Cushion | None = None, occupant: Occupant | None = None):
    """``M, C, K, Ku, Cu`` of ``M q'' + C q' + K q = Ku u + Cu u'``, q = [zs, z1..z4]."""
    cu, oc = _pair(cushion, occupant)
    return (_gen.mass_matrix(cu.mc_kg, *oc.masses_kg),
            _gen.damping_matrix(cu.cc_ns_per_m, oc.c1_ns_per_m, oc.c2_ns_per_m,
                                oc.c3_ns_per_m, oc.c4_ns_per_m, oc.c5_ns_per_m),
            _gen.stiffness_matrix(cu.kc_n_per_m, oc.k1_n_per_m, oc.k2_n_per_m,
                                  oc.k3_n_per_m, oc.k4_n_per_m, oc.k5_n_per_m),
            _gen.floor_input_stiffness(cu.kc_n_per_m),
            _gen.floor_input_damping(cu.cc_ns_per_m))


def receptances(freq_hz, cushion: Cushion | None = None,
                occupant: Occupant | None = None) -> np.ndarray:
    """``Q / U`` (complex, shape ``(..., 5)``): every DOF per unit floor displacement."""
    f = np.asarray(freq_hz, dtype=float)
    _checks.non_negative("freq_hz", f)
    return _receptances(f, *_pair(cushion, occupant))


@_memo.on_grid()
def _receptances(f, cushion: Cushion, occupant: Occupant) -> np.ndarray:
    M, C, K, Ku, Cu = matrices(cushion, occupant)
    w = 2 * np.pi * np.atleast_1d(f).ravel()[:, None, None]
    Q = np.linalg.solve(-(w**2) * M + 1j * w * C + K, Ku + 1j * w * Cu)[..., 0]
    return Q.reshape(*f.shape, len(DOFS))


def transmissibility(freq_hz, cushion: Cushion | None = None,
                     occupant: Occupant | None = None) -> np.ndarray:
    """Vertical seat transmissibility ``Zs / U`` (complex): seat surface over floor."""
    return receptances(freq_hz, cushion, occupant)[..., 0]


def natural_frequencies_hz(cushion: Cushion | None = None,
                           occupant: Occupant | None = None) -> np.ndarray:
    """Undamped natural frequencies (Hz) of seat and occupant on a fixed floor, ascending."""
    M, _, K, _, _ = matrices(cushion, occupant)
    s = 1.0 / np.sqrt(np.diag(M))
    lam = np.linalg.eigvalsh(K * s[:, None] * s[None, :])
    return np.sqrt(np.maximum(lam, 0.0)) / (2 * np.pi)


def apparent_mass(freq_hz, occupant: Occupant | None = None) -> np.ndarray:
    """Apparent mass ``F / a`` (kg, complex) of the occupant on a rigid seat.

    The force the seat surface exerts, ``sum m_i a_i``, over its acceleration (the base of
    ``k1, c1``): at 0 Hz the occupant's total mass.
    """
    oc = _pair(None, occupant)[1]
    f = np.asarray(freq_hz, dtype=float)
    _checks.positive("freq_hz", f)
    # Occupant alone on a moving base zs: the [z1..z4] block, the base column as the input.
    M, C, K, _, _ = matrices(rigid_cushion(), oc)
    w = 2 * np.pi * np.atleast_1d(f).ravel()[:, None, None]
    Z = -(w**2) * M[1:, 1:] + 1j * w * C[1:, 1:] + K[1:, 1:]
    X = np.linalg.solve(Z, -(K[1:, 0] + 1j * w[..., 0] * C[1:, 0])[..., None])[..., 0]
    return (X @ np.array(oc.masses_kg)).reshape(f.shape)


def seat_value(freq_hz, floor_psd, transmissibility_values, axis: str = "vertical") -> float:
    """SEAT (%) = 100 a_w(seat surface) / a_w(floor), weighted for ``axis`` (Wk vertical).

    Parameters
    ----------
    freq_hz : array_like
        Increasing frequency grid (Hz) covering the weighting (e.g.
        ``iso2631_1997.PSD_GRID_HZ``).
    floor_psd : array_like
        One-sided floor acceleration PSD ((m/s^2)^2/Hz) on ``freq_hz``.
    transmissibility_values : array_like
        Seat transmissibility (complex or magnitude) on ``freq_hz``.
    """
    s = np.asarray(floor_psd, dtype=float)
    floor = iso97.weighted_rms_from_psd(freq_hz, s, axis)
    if floor <= 0:
        raise ValueError("floor_psd has no weighted power: SEAT is undefined")
    seat = iso97.weighted_rms_from_psd(freq_hz, np.abs(transmissibility_values) ** 2 * s, axis)
    return 100.0 * seat / floor


def relative_state_space(cushion: Cushion | None = None, occupant: Occupant | None = None):
    """State space driven by the floor *acceleration*: ``(A, B, C, D)``.

    In coordinates relative to the floor, ``r = q - u`` (every spring and damper acts on
    differences, so ``K 1 = Ku`` and ``C 1 = Cu``), ``M r'' + C r' + K r = -M 1 u''``: the
    state ``[r, r']`` (10), the input ``u''`` (m/s^2), the output the seat surface's absolute
    acceleration ``zs'' = r_s'' + u''`` (m/s^2). Its transfer function is
    :func:`transmissibility`.
    """
    M, C, K, _, _ = matrices(cushion, occupant)
    Minv = np.linalg.inv(M)
    n = len(DOFS)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    B = np.vstack([np.zeros((n, 1)), -np.ones((n, 1))])
    Cout = A[n:n + 1].copy()   # r_s'' + u'' = (-M^-1 K r - M^-1 C r')_s
    return A, B, Cout, np.zeros((1, 1))
