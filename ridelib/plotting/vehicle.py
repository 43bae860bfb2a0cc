"""Figures of the 18-DOF vehicle: Fig. 5 (schematic), Fig. 6 (body velocity spectrum, dB) and
the longitudinal 1/3-octave RMS against the ISO 2631 boundary.

The schematic is :func:`ridelib.plotting.driveline.draw_schematic` on the vehicle model (the
same generator as Fig. 1). The numbers come from :mod:`ridelib.vehicle`; this module only
draws them.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import driveline, engine, vehicle, widgets
from . import COLOURS, decorate
from .driveline import draw_schematic


@widgets.slider_figure("fig5", notebook="05_vehicle_longitudinal", sliders={}, report_grid={},
                       figsize=(12.0, 8.0))
def draw_fig5(axes):
    """Fig. 5: the 18-DOF vehicle, drawn from ``vehicle.default_model()``."""
    model = vehicle.default_model()
    draw_schematic(axes[0], model, vehicle.INPUT_DOFS,
                   title="Fig. 5: 18-DOF vehicle (generated from the model's element list)")
    return (f"{model.n_dof} DOFs: {sum(d.kind == 'rotation' for d in model.dofs)} rotations, "
            f"{sum(d.kind == 'translation' for d in model.dofs)} translations, "
            f"{len(model.elements['couplings'])} non-conservative coupling")


@functools.lru_cache(maxsize=1)
def _body_modes_hz() -> np.ndarray:
    return vehicle.body_velocity_peaks_hz(vehicle.default_model())


def plot_body_spectrum_db(ax, resp: driveline.ForcedResponse, lines_hz, modes_hz, *,
                          paper_modes_hz=vehicle.PAPER_MODES_HZ, fmax_hz=200.0):
    """Fig. 6: body fore-aft velocity amplitude in dB re 1 m/s, lines and system modes."""
    db = 20 * np.log10(np.maximum(np.abs(resp.Z[0]), 1e-300))
    ax.plot(resp.freq_hz, db, color=COLOURS[0], lw=1.0, label="body velocity, Eq. (7)")
    for k, f in enumerate(lines_hz):
        ax.axvline(f, color=COLOURS[2], lw=0.7, alpha=0.6,
                   label=f"engine lines k x {resp.rpm / 120:.3g} Hz" if k == 0 else None)
    top = db.max()
    for k, f in enumerate(modes_hz):
        ax.axvline(f, color=COLOURS[1], ls="--", lw=1.0,
                   label="system modes (|G| peaks, ours)" if k == 0 else None)
        ax.text(f, top + 3, f"{f:.4g}", rotation=90, ha="right", va="top", fontsize=7.5,
                color=COLOURS[1])
    for k, f in enumerate(paper_modes_hz):
        ax.axvline(f, color="0.5", ls=":", lw=1.2, label="paper's modes" if k == 0 else None)
    decorate(ax, title=f"Fig. 6: body longitudinal velocity at {resp.rpm:g} rpm",
             xlabel="frequency (Hz)", ylabel="amplitude (dB re 1 m/s)", xlim=(0, fmax_hz),
             ylim=(db[resp.freq_hz > 1].min() - 5, top + 5))
    ax.legend(fontsize=7.5, loc="upper right")
    return ax


@widgets.slider_figure(
    "fig6", notebook="05_vehicle_longitudinal",
    sliders={"rpm": widgets.Slider(engine.RPM_RANGE[0], engine.RPM_RANGE[1], 50, 3000,
                                   "engine speed (rpm)")},
    report_grid={"rpm": list(range(1000, 3001, 250))}, figsize=(8.0, 4.4),
)
def draw_fig6(axes, rpm=3000):
    """Fig. 6 at ``rpm``; returns the largest body-velocity line."""
    resp = vehicle.body_response(rpm)
    lines = driveline.excitation_lines_hz(rpm)
    plot_body_spectrum_db(axes[0], resp, lines, _body_modes_hz())
    bins = driveline.line_bins(resp.freq_hz, lines)
    k = int(np.argmax(np.abs(resp.Z[0, bins])))
    return (f"largest engine line: {lines[k]:.4g} Hz, "
            f"{20 * np.log10(np.abs(resp.Z[0, bins[k]])):.1f} dB re 1 m/s")


def plot_longitudinal_iso(ax, centres_hz, rms_by_rpm: dict, boundary_m_s2, *,
                          exposure="4 h"):
    """Body fore-aft RMS per 1/3-octave band at several speeds against the ISO boundary."""
    for k, (rpm, rms) in enumerate(rms_by_rpm.items()):
        ok = np.asarray(rms) > 0
        ax.loglog(np.asarray(centres_hz)[ok], np.asarray(rms)[ok], "--o", ms=3,
                  color=COLOURS[k % len(COLOURS)], label=f"body, {rpm:g} rpm")
    ax.loglog(centres_hz, boundary_m_s2, "-", lw=2.2, color="k", alpha=0.45,
              label=f"ISO 2631 FDP {exposure}, longitudinal")
    decorate(ax, title="Body longitudinal RMS acceleration vs ISO 2631",
             xlabel="1/3-octave band centre (Hz)", ylabel="RMS acceleration (m/s$^2$)",
             xlim=(0.9, 90))
    ax.legend(fontsize=8, loc="lower right")
    return ax
