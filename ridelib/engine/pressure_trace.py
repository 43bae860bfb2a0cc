"""A cylinder-pressure record at constant speed, with the engine it was measured on."""

from __future__ import annotations

import dataclasses

import numpy as np

from .. import units
from .engine_geometry import EngineGeometry, require_geometry, wrap_deg


@dataclasses.dataclass(frozen=True)
class PressureTrace:
    """A cylinder-pressure record at constant speed.

    Attributes
    ----------
    rpm : float
    time_s : ndarray, shape (n,)
        Sample times from 0.
    pressure_pa : ndarray, shape (k, n)
        Absolute pressure of cylinder 1 (k = 1) or of cylinders 1..n_cyl (k = n_cyl, the
        geometry's cylinder count).
    crank_angle_at_start_deg : float
        Crank angle of cylinder 1 at ``time_s[0]`` (0 = its firing TDC).
    meta : dict
        Header entries (``synthetic``, model parameters, seed ...).
    source : str
        File name or ``"cycle model"``.
    geometry : EngineGeometry
        The engine of the record: its firing angles phase the cylinders and its slider crank
        turns the pressures into torques (:func:`ridelib.engine.cylinder_torques`).

    Raises
    ------
    ValueError
        If ``geometry`` is not an :class:`EngineGeometry` or ``pressure_pa`` has neither 1
        nor ``geometry.n_cylinders`` rows.
    """

    rpm: float
    time_s: np.ndarray
    pressure_pa: np.ndarray
    crank_angle_at_start_deg: float
    meta: dict
    source: str
    geometry: EngineGeometry

    def __post_init__(self):
        require_geometry(self.geometry, "geometry")
        n_cyl = self.geometry.n_cylinders
        if np.ndim(self.pressure_pa) != 2 or np.shape(self.pressure_pa)[0] not in (1, n_cyl):
            raise ValueError(
                f"{self.source}: pressure_pa has shape {np.shape(self.pressure_pa)}; the engine "
                f"({self.geometry.name or 'geometry'}) has {n_cyl} cylinders: give 1 row "
                f"(cylinder 1) or {n_cyl} (cylinders 1..{n_cyl})")

    @property
    def n_cylinders(self) -> int:
        """Cylinders of the engine (``geometry.n_cylinders``), not of the record."""
        return self.geometry.n_cylinders

    def cylinder_angle_deg(self, t_s) -> np.ndarray:
        """Local crank angle (deg, [-360, 360)) of cylinders 1..n at times ``t_s``: (n, m)."""
        phi1_deg = self.crank_angle_at_start_deg + units.rpm_to_deg_s(self.rpm) * np.asarray(
            t_s, float)
        return wrap_deg(phi1_deg[None, :] - self.geometry.phase_deg()[:, None])

    def cylinder_pressures(self, t_s) -> np.ndarray:
        """Pressure (Pa) of cylinders 1..n at times ``t_s`` (within the record): (n, m).

        With a single measured cylinder, the other cylinders are the same trace shifted by
        their firing angle (the paper's assumption); the shift wraps by one whole cycle at the
        start of the record, which is why a trace must hold at least one full cycle.
        """
        t_s = np.asarray(t_s, float)
        n_cyl = self.n_cylinders
        if self.pressure_pa.shape[0] == n_cyl:
            if t_s.shape == self.time_s.shape and np.array_equal(t_s, self.time_s):
                return self.pressure_pa.copy()   # at the record's own samples (the sliders)
            return np.stack([np.interp(t_s, self.time_s, p) for p in self.pressure_pa])
        t_cycle_s = units.cycle_s(self.rpm)
        shift_s = self.geometry.phase_deg() / units.rpm_to_deg_s(self.rpm)
        out = np.empty((n_cyl, t_s.size))
        for k in range(n_cyl):  # one vectorised interpolation per cylinder
            tk = t_s - shift_s[k]
            tk = np.where(tk < self.time_s[0], tk + t_cycle_s, tk)
            out[k] = np.interp(tk, self.time_s, self.pressure_pa[0])
        return out
