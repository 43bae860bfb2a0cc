"""Figures beyond the paper: ISO 2631-1:1997 weightings and comfort, the suspension trade-off.

Slider figures: ``comfort1997`` (notebook 08: weighted body-acceleration PSD for a speed and
road class, status = 1997 label and 1974 verdict) and ``tradeoff`` (notebook 09: carpet plot
and Pareto front for a road class and speed). Numbers come from :mod:`ridelib.beyond` and
:mod:`ridelib.iso2631_1997`; this module only draws them.
"""

from __future__ import annotations

import functools

import numpy as np

from .. import beyond, quarter_car, ride, road, widgets
from .. import iso2631_1997 as iso97
from . import COLOURS, decorate


def plot_weightings(ax, freq_hz, table: dict | None = None):
    """|Wk| and |Wd| of the analog filters, with the standard's Table 3 as markers."""
    for i, name in enumerate(iso97.WEIGHTINGS):
        ax.loglog(freq_hz, np.abs(iso97.weighting(freq_hz, name)), color=COLOURS[i],
                  label=f"{name} (filters, Annex A)")
        if table is not None:
            ax.loglog(table["freq_nominal_hz"], table[name], "o", ms=3.5, mfc="none",
                      color=COLOURS[i], label=f"{name} Table 3 (nominal f)")
    decorate(ax, title="ISO 2631-1:1997 frequency weightings", xlabel="frequency (Hz)",
             ylabel="weighting factor |W|", ylim=(1e-2, 2.0))
    ax.legend(fontsize=8, loc="lower center")
    return ax


def plot_weighted_psd(ax, freq_hz, psd, weighted_psd, *, label="body vertical", estimate=None):
    """Body-acceleration PSD, unweighted and Wk-weighted; optional (f, psd, label) estimate."""
    ax.loglog(freq_hz, psd, color=COLOURS[0], alpha=0.5, label=f"{label}, unweighted")
    ax.loglog(freq_hz, weighted_psd, color=COLOURS[0], label=f"{label}, Wk-weighted")
    if estimate is not None:
        f, p, lab = estimate
        ax.loglog(f, p, ".", ms=2, color="0.35", label=lab)
    decorate(ax, xlabel="frequency (Hz)", ylabel="PSD ((m/s$^2$)$^2$/Hz)",
             xlim=(0.2, 100), ylim=(1e-6, 1e3))
    ax.legend(fontsize=8, loc="lower left")
    return ax


def plot_standards_map(ax, rows: list[dict]):
    """Speed x road map of the 1997 a_w (colour, label) with the 1974 FDP verdict (hatched =
    some band exceeds the 4 h FDP boundary)."""
    roads = list(dict.fromkeys(r["road"] for r in rows))
    speeds = sorted({r["speed_kmh"] for r in rows})
    aw = np.full((len(roads), len(speeds)), np.nan)
    for r in rows:
        aw[roads.index(r["road"]), speeds.index(r["speed_kmh"])] = r["a_w_m_s2"]
    im = ax.imshow(np.log10(aw), origin="lower", aspect="auto", cmap="magma_r",
                   vmin=np.log10(0.2), vmax=np.log10(10.0))
    for r in rows:
        i, j = roads.index(r["road"]), speeds.index(r["speed_kmh"])
        ax.text(j, i, f"{r['a_w_m_s2']:.2f}", ha="center", va="center", fontsize=8,
                color="w" if r["a_w_m_s2"] > 1.5 else "k")
        if r["fdp_bands_exceeding"]:
            ax.add_patch(_hatch(j, i))
    ax.set_xticks(range(len(speeds)), [f"{v:g}" for v in speeds])
    ax.set_yticks(range(len(roads)), roads)
    ax.grid(False)
    cb = ax.figure.colorbar(im, ax=ax, label="a_w (m/s$^2$), log scale")
    ticks = np.array([0.315, 0.63, 1.0, 1.6, 2.5, 5.0])
    cb.set_ticks(np.log10(ticks), labels=[f"{t:g}" for t in ticks])
    decorate(ax, title="1997 a_w (numbers) vs 1974 FDP 4 h (hatched: a band exceeds)",
             xlabel="speed (km/h)", ylabel="road class (Wong)")
    return ax


def _hatch(x, y):
    from matplotlib.patches import Rectangle

    return Rectangle((x - 0.5, y - 0.5), 1, 1, fill=False, hatch="///", edgecolor="0.5",
                     lw=0)


def _feasible(s: beyond.Sweep) -> np.ndarray:
    return ((s.travel_rms_m <= beyond.TRAVEL_RMS_MAX_M)
            & (s.f_body_hz[:, None] >= beyond.F_BODY_MIN_HZ))


def front_2d(s: beyond.Sweep) -> np.ndarray:
    """Mask of the (a_w, tyre load) Pareto front among points meeting the travel and
    body-mode limits (what the 2-D front plot shows)."""
    ok = _feasible(s).ravel()
    pts = np.column_stack([s.a_w_m_s2.ravel(), s.tyre_load_ratio.ravel()])
    mask = np.zeros(ok.size, dtype=bool)
    mask[np.flatnonzero(ok)] = pareto_mask_2d(pts[ok])
    return mask.reshape(s.a_w_m_s2.shape)


def pareto_mask_2d(points) -> np.ndarray:
    """:func:`ridelib.beyond.pareto_mask` for two criteria in O(n log n) (same result).

    Sorted by (first, second) criterion, a point is dominated exactly when some point
    strictly before its group of equal points has a second criterion <= its own (equal
    points do not dominate each other). The all-pairs test costs ~0.1 s at the slider's
    1296 designs; this, ~0.3 ms.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"points must be an (n, 2) array, got shape {p.shape}")
    if p.shape[0] == 0:
        return np.zeros(0, dtype=bool)
    order = np.lexsort((p[:, 1], p[:, 0]))
    a, b = p[order, 0], p[order, 1]
    new_group = np.ones(a.size, dtype=bool)
    new_group[1:] = (a[1:] != a[:-1]) | (b[1:] != b[:-1])
    idx = np.arange(a.size)
    group_start = np.maximum.accumulate(np.where(new_group, idx, 0))
    run_min = np.concatenate([[np.inf], np.minimum.accumulate(b)])  # min of b[:i] at i
    dominated = run_min[group_start] <= b
    keep = np.empty(a.size, dtype=bool)
    keep[order] = ~dominated
    return keep


def plot_carpet(ax, s: beyond.Sweep, opt: beyond.Optimum | None = None,
                paper: beyond.Optimum | None = None):
    """Carpet plot over (ks, cs): a_w filled; tyre-load, travel and body-mode limits and the
    1974 FDP boundary (worst band = boundary) as lines."""
    K, C = np.meshgrid(s.ks_n_per_m / 1e3, s.cs_ns_per_m, indexing="ij")
    levels = np.geomspace(0.3, 8.0, 22)
    cf = ax.contourf(K, C, np.clip(s.a_w_m_s2, levels[0], levels[-1]), levels=levels,
                     cmap="viridis", norm="log")
    ax.figure.colorbar(cf, ax=ax, label="a_w (m/s$^2$)", ticks=[0.315, 0.63, 1, 2, 4, 8],
                       format="%g")
    ct = ax.contour(K, C, s.tyre_load_ratio, levels=[beyond.TYRE_LOAD_RATIO_MAX],
                    colors="w", linewidths=1.5)
    ax.clabel(ct, fmt=f"tyre load {beyond.TYRE_LOAD_RATIO_MAX:g}", fontsize=7)
    if s.fdp_ratio.min() < 1.0 < s.fdp_ratio.max():
        ax.contour(K, C, s.fdp_ratio, levels=[1.0], colors=COLOURS[1], linewidths=1.2,
                   linestyles="-.")
        ax.plot([], [], color=COLOURS[1], ls="-.", lw=1.2,
                label="1974: worst band = 4 h FDP (met inside)")
    if s.travel_rms_m.max() > beyond.TRAVEL_RMS_MAX_M:
        cw = ax.contour(K, C, s.travel_rms_m, levels=[beyond.TRAVEL_RMS_MAX_M],
                        colors="orange", linewidths=1.2, linestyles="--")
        ax.clabel(cw, fmt=f"travel {beyond.TRAVEL_RMS_MAX_M * 1e3:g} mm", fontsize=7)
    k_min = s.ks_n_per_m[np.argmax(s.f_body_hz >= beyond.F_BODY_MIN_HZ)] / 1e3
    ax.axvline(k_min, color="w", ls=":", lw=1)
    ax.text(k_min, s.cs_ns_per_m[-1], f" body mode {beyond.F_BODY_MIN_HZ:g} Hz", color="w",
            fontsize=7, va="top")
    _mark(ax, paper, opt, scale=1e3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    decorate(ax, title=f"a_w over (ks, cs): {s.speed_kmh:g} km/h, {s.road} road",
             xlabel="ks (kN/m)", ylabel="cs (N s/m)", legend=False)
    ax.legend(fontsize=7, loc="lower right")
    return ax


def _mark(ax, paper, opt, scale=None):
    for pt, style, lab in ((paper, dict(marker="*", ms=13, color=COLOURS[1]), "paper"),
                           (opt, dict(marker="P", ms=10, color=COLOURS[4]), "optimum")):
        if pt is None:
            continue
        x, y = ((pt.ks_n_per_m / scale, pt.cs_ns_per_m) if scale
                else (pt.tyre_load_ratio, pt.a_w_m_s2))
        ax.plot(x, y, ls="none", mec="k", label=lab, **style)


def plot_front(ax, fronts: dict, paper: beyond.Optimum | None = None,
               optima: dict | None = None):
    """Pareto fronts a_w vs tyre load ratio; ``fronts`` maps label -> Sweep."""
    for i, (label, s) in enumerate(fronts.items()):
        m = front_2d(s)
        ok = _feasible(s)
        ax.plot(s.tyre_load_ratio[ok], s.a_w_m_s2[ok], ".", ms=1.5, alpha=0.25,
                color=COLOURS[2 * i % len(COLOURS)])
        order = np.argsort(s.tyre_load_ratio[m])
        ax.plot(s.tyre_load_ratio[m][order], s.a_w_m_s2[m][order], "-o", ms=2.5,
                color=COLOURS[2 * i % len(COLOURS)], label=f"{label}: Pareto front")
    for i, (label, opt) in enumerate((optima or {}).items()):
        ax.plot(opt.tyre_load_ratio, opt.a_w_m_s2, "P", ms=10, mec="k",
                color=COLOURS[(4 + i) % len(COLOURS)], label=f"{label} optimum")
    if paper is not None:
        ax.plot(paper.tyre_load_ratio, paper.a_w_m_s2, "*", ms=13, mec="k", color=COLOURS[1],
                label="paper's suspension")
    ax.axvline(beyond.TYRE_LOAD_RATIO_MAX, color="0.5", ls=":", lw=1)
    ax.set_yscale("log")
    ticks = [0.1, 0.2, 0.5, 1, 2, 5, 10]
    ax.set_yticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    decorate(ax, title="comfort vs road holding (limits met)",
             xlabel="RMS dynamic tyre load / static load", ylabel="a_w Wk (m/s$^2$)",
             xlim=(0.15, 0.8))
    ax.legend(fontsize=7, loc="upper right")
    return ax


def plot_body_mode_study(ax, rows: list[dict]):
    """Vertical (road) and longitudinal (engine) a_w against the body-mode frequency."""
    f = [r["f_body_hz"] for r in rows]
    ax.plot(f, [r["a_w_vertical_m_s2"] for r in rows], "-o", color=COLOURS[0],
            label="vertical a_w, road (Wk)")
    ax.plot(f, [r["a_w_longitudinal_m_s2"] * 10 for r in rows], "--s", color=COLOURS[1],
            label="longitudinal a_w x 10, engine 3000 rpm (Wd)")
    ax.plot(f, [r["transmissibility_at_engine"] * 10 for r in rows], ":^", color=COLOURS[2],
            label=f"|x2/x1| x 10 at {rows[0]['engine_freq_hz']:.3g} Hz")
    for r in rows:
        if r["scale"] == 1.0:  # the paper's suspension
            ax.axvline(r["f_body_hz"], color="0.5", lw=0.8, ls=":")
    decorate(ax, title="moving the body mode (springs x s, damping ratio kept)",
             xlabel="body-mode frequency (Hz)", ylabel="m/s$^2$ (and x 10 scaled)")
    ax.legend(fontsize=7)
    return ax


def plot_damping_study(ax, rows: list[dict]):
    """Body resonance gain and engine-order transmissibility against the damping ratio."""
    z = [r["damping_ratio"] for r in rows]
    ax.plot(z, [r["body_resonance_gain"] for r in rows], "-o", color=COLOURS[0],
            label="peak |x2/y| near the body mode (road path)")
    ax.plot(z, [r["transmissibility_at_engine"] * 10 for r in rows], "--s", color=COLOURS[1],
            label=f"|x2/x1| x 10 at {rows[0]['engine_freq_hz']:.3g} Hz (engine path)")
    ax.axvline(quarter_car.load().body_damping_ratio, color="0.5", lw=0.8, ls=":")
    decorate(ax, title="the passive compromise: one damper, two paths",
             xlabel="body damping ratio", ylabel="gain")
    ax.legend(fontsize=7)
    return ax


# -- slider figures ---------------------------------------------------------------------------
_F_PSD_HZ = np.geomspace(0.2, 100.0, 500)


@widgets.slider_figure(
    "comfort1997", notebook="08_iso2631_1997",
    sliders={"speed_kmh": widgets.Slider(40, 140, 10, 80, "speed (km/h)"),
             "road": widgets.Choice(road.WONG_CLASSES, "average", "road class (Wong)")},
    report_grid={"speed_kmh": range(40, 141, 20), "road": road.WONG_CLASSES},
    figsize=(7.0, 4.2),
)
def draw_comfort1997(axes, speed_kmh=ride.PAPER_SPEED_KMH, road=ride.PAPER_ROAD):
    """Weighted body-acceleration PSD; status: 1997 a_w and label, 1974 FDP verdict."""
    psd = quarter_car.response_psd(_F_PSD_HZ, speed_kmh, road)
    wpsd = np.abs(iso97.weighting(_F_PSD_HZ, "vertical")) ** 2 * psd
    plot_weighted_psd(axes[0], _F_PSD_HZ, psd, wpsd)
    aw = beyond.vertical_aw(speed_kmh, road)
    axes[0].set_title(f"{speed_kmh:g} km/h, {road} road: a_w = {aw:.3g} m/s$^2$")
    a = ride.assess(speed_kmh, road, 4)
    n = int(a.vertical_exceeds.sum())
    fdp = f"1974: {n} band(s) above the 4 h FDP" if n else "1974: below the 4 h FDP"
    return f"1997: a_w = {aw:.3g} m/s2, {iso97.comfort_label(aw)} | {fdp}"


#: The slider's grid (coarser than the notebook's 64 x 64 so a new frame draws in ~0.3 s).
SLIDER_KS_N_PER_M = np.geomspace(8e3, 1.6e5, 36)
SLIDER_CS_NS_PER_M = np.geomspace(2e2, 1.2e4, 36)


@functools.lru_cache(maxsize=64)
def _slider_sweep(speed_kmh: float, road_name: str):
    s = beyond.sweep(SLIDER_KS_N_PER_M, SLIDER_CS_NS_PER_M, speed_kmh, road_name)
    try:
        opt = beyond.optimum(s)
    except ValueError:  # rough roads: no design meets the limits
        opt = None
    return s, opt, beyond.paper_point(speed_kmh, road_name)


@widgets.slider_figure(
    "tradeoff", notebook="09_suspension_tradeoff",
    sliders={"road": widgets.Choice(road.WONG_CLASSES, "average", "road class (Wong)"),
             "speed_kmh": widgets.Slider(40, 140, 20, 80, "speed (km/h)")},
    report_grid={"road": road.WONG_CLASSES, "speed_kmh": range(40, 141, 20)},
    ncols=2, figsize=(11.0, 4.3),
)
def draw_tradeoff(axes, road=ride.PAPER_ROAD, speed_kmh=ride.PAPER_SPEED_KMH):
    """Carpet plot and Pareto front for one road and speed; status: the optimum."""
    s, opt, paper = _slider_sweep(float(speed_kmh), road)
    plot_carpet(axes[0], s, opt, paper)
    plot_front(axes[1], {"passive": s}, paper, {"passive": opt} if opt else None)
    if opt is None:
        return (f"no (ks, cs) meets tyre load <= {beyond.TYRE_LOAD_RATIO_MAX:g}, travel <= "
                f"{beyond.TRAVEL_RMS_MAX_M * 1e3:g} mm, body mode >= "
                f"{beyond.F_BODY_MIN_HZ:g} Hz (paper: a_w {paper.a_w_m_s2:.3g} m/s2)")
    return (f"optimum ks = {opt.ks_n_per_m / 1e3:.3g} kN/m, cs = {opt.cs_ns_per_m:.0f} N s/m: "
            f"a_w {opt.a_w_m_s2:.3g} m/s2 ({iso97.comfort_label(opt.a_w_m_s2)}) vs the "
            f"paper's {paper.a_w_m_s2:.3g}")
