"""How sure the verdicts are: a seeded Latin-hypercube Monte Carlo over a car's bounded values.

**The space** (:func:`parameter_space`). Every documented value of the car that has a
plausible range ``[low, high]`` (:meth:`ridelib.car.Car.parameters`) in the groups the
outputs depend on -- :data:`SAMPLED_GROUPS`: the engine's geometry and cycle model, the
driveline chain, the final drive, the tyres, the driven axle's bushes, the 18-DOF vehicle's
overrides, both axles and the body (the quarter car is the average corner of body and axles,
:func:`ridelib.models.quarter_car.from_car`) -- and, with ``damping="physical"``, the
driveline's loss factor, the tyres' slip stiffness and the slip damping's axle load
(:data:`PHYSICAL_GROUPS`, :data:`PHYSICAL_VALUES`). Not sampled: the drag (``aero``: the
operating points that state an engine speed take the vehicle model's drag override, and the
paper's is sampled as ``vehicle18.drag_damping_ns_per_m``), the seat and the occupant (no
output here reads them), the gear ratios (no ranges). A value inside a sampled group that no
output reads (the body's pitch inertia and wheelbase, the half car's) is sampled all the
same: the rule is the group, and a Latin hypercube pays nothing for a dimension. Keys are the
car's paths (``"driveline.J6"``); a list value's entries are ``path[i]`` (each cylinder's heat
factor and phase offset independently). Each value is log-uniform over its range where
``low > 0`` (the ranges span factors and nothing in the sources favours a value inside
them), uniform where the range reaches zero or below (angles). The samples are a Latin
hypercube (``scipy.stats.qmc.LatinHypercube``, seeded); the engine's columns come from a
second hypercube seeded ``[seed, ENGINE_STREAM]``, so that sampling the engine leaves every
other column as it was. An engine without a cycle model (known only by its pressure files)
is not sampled: no model says how its record moves.

**A sample** is ``car.with_values(row)``; its outputs come from the models every other study
uses, at the operating point: the driveline (:func:`ridelib.models.driveline.model_at`): its
five lowest damped modes, the shuffle's damping ratio and the |G(J2 -> wheel)| peaks matched
to the paper's five by the nearest (:func:`~ridelib.models.driveline.frf_peaks_hz`,
``refine="parabolic"``); the vehicle (:func:`ridelib.models.vehicle.model_at`): its modes
matched to the paper's two and the body's fore-aft band RMS acceleration under the engine
(:func:`ridelib.models.engine_response.response_from`, ``band_rms(quadrature="reduced")``);
the quarter car's vertical band RMS at the point's road speed on its road
(:func:`ridelib.studies.ride.vertical_band_rms`) and its two natural frequencies; the ISO
2631 (1974) boundaries at the point's exposure. The cheap options (parabolic peaks, reduced
quadrature) are tested against the defaults in ``tests/test_study_uncertainty.py``;
:func:`evaluate` takes the defaults too. The nominal sample (the car itself) gives exactly
the unsampled results.

**The engine** of a sample is the car's record at the point's engine speed
(:func:`ridelib.engine.spec.split`: its pressure file there, or its cycle model) moved by the
change the cycle model predicts from the car's values to the sample's
(:class:`EngineRoute`): the lines by the change of their coefficients
(:meth:`ridelib.engine.parametric.EngineInput.with_change`), the cycle-to-cycle density by
the change of the density of the record's cycles so moved. The cycle model is evaluated by
:class:`ridelib.engine.parametric.ParametricRecord` (about 2 ms, the preview fidelity with
the record's own cycle draws: common random numbers); at an engine speed where a cycle holds
no whole number of samples, by a preview trace per sample (about 20 ms). The instrument of
a synthetic record (noise, filter, rates, seed) is bookkeeping, not sampled. The engine runs
at the nominal car's ``op.engine_rpm(car)`` in every sample (a sampled final drive or tyre
radius changes the driveline's gearing, not the engine's speed): an operating point that
states its engine speed, as the paper's does, is the intended use.

**The paper's car.** Its sampled space is the *literature* space, as before:
``run(Car.load("data/cars/paper", variant="estimated"), OperatingPoint.paper())``. The
paper-exact calibration (the car folder's own values) lies outside it at the wheel end, so
the paper's second |G| peak (the wheel mode) is not among the outcomes (see
``data/cars/paper/variants/plausible.toml``).
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from scipy.stats import qmc

from .. import _blas, _checks, paper, spectra, units
from ..car import DAMPING_OPTIONS, Car, OperatingPoint
from ..car import car as car_module
from ..models import driveline, engine_response, quarter_car, vehicle
from ..standards import iso2631_1974
from . import ride
from .sampled_engine import EngineRoute, engine_route, moved_spectrum  # noqa: F401

#: The car's parts a sample's outputs read: all but the seat and its occupant (tested); the
#: store names a run by their values (:mod:`ridelib.reproduction.cached`).
READ_PARTS = tuple(p for p in car_module.PARTS if p not in car_module.SEAT_PARTS)
SAMPLES = 2000
SEED = 14
#: The second hypercube's stream (the engine's columns): ``[seed, ENGINE_STREAM]``.
ENGINE_STREAM = 2
#: The engine's groups (sampled from the second hypercube).
ENGINE_GROUPS = ("geometry", "cycle")
#: The groups whose bounded values are sampled.
SAMPLED_GROUPS = ("geometry", "cycle", "driveline", "gearbox", "tyre", "driven_axle",
                  "vehicle18", "front_axle", "rear_axle", "body")
#: Sampled with ``damping="physical"`` only: the groups ...
PHYSICAL_GROUPS = ("damping", "slip_damping")
#: ... and the values of other groups.
PHYSICAL_VALUES = ("tyre.slip_stiffness_per_load",)
#: The driveline modes kept per sample (the paper's five |G| peaks).
DRIVELINE_MODES = 5
#: The cheap routes of the shared models the Monte Carlo takes.
PEAK_REFINE = "parabolic"
QUADRATURE = "reduced"
#: Below this many samples :func:`run` stays in one process (starting workers costs more).
MIN_PARALLEL_SAMPLES = 200
#: Chunks of samples per process of :func:`run`.
CHUNKS_PER_WORKER = 4


# -- the space --------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class Space:
    """The sampled values: car paths with their nominal values and ``[low, high]``.

    Attributes
    ----------
    keys : tuple of str
        Car paths (``"driveline.J6"``, ``"cycle.cylinder_heat_factor[2]"``).
    nominal, low, high : numpy.ndarray
        (P,) the car's values and their ranges (the path's unit).
    """

    keys: tuple
    nominal: np.ndarray
    low: np.ndarray
    high: np.ndarray

    def __len__(self) -> int:
        return len(self.keys)

    @property
    def log(self) -> np.ndarray:
        """(P,) bool: the values sampled log-uniformly (``low > 0``)."""
        return self.low > 0

    def _bounds(self):
        lg = self.log
        lo = np.where(lg, np.log(np.where(lg, self.low, 1.0)), self.low)
        hi = np.where(lg, np.log(np.where(lg, self.high, 1.0)), self.high)
        return lg, lo, hi

    def values(self, unit_samples) -> np.ndarray:
        """Points in [0, 1)^P -> values in ``[low, high]``: (N, P), log-uniform where
        ``low > 0``, uniform elsewhere."""
        lg, lo, hi = self._bounds()
        x = lo + np.asarray(unit_samples, dtype=float) * (hi - lo)
        return np.where(lg, np.exp(x), x)

    def unit(self, values) -> np.ndarray:
        """The inverse of :meth:`values`: values (N, P) -> points in [0, 1]."""
        lg, lo, hi = self._bounds()
        v = np.asarray(values, dtype=float)
        x = np.where(lg, np.log(np.where(lg, v, 1.0)), v)
        return (x - lo) / (hi - lo)

    def group(self, name: str) -> np.ndarray:
        """(P,) bool: the columns of car group ``name`` (``"driveline"``, ``"cycle"``...)."""
        return np.array([k.split(".", 1)[0] == name for k in self.keys], dtype=bool)

    @property
    def engine(self) -> np.ndarray:
        """(P,) bool: the engine's columns (:data:`ENGINE_GROUPS`)."""
        return np.logical_or.reduce([self.group(g) for g in ENGINE_GROUPS])

    def row(self, values) -> dict[str, float]:
        """One sample's values (P,) as ``{path: value}`` for :meth:`ridelib.car.Car.with_values`."""
        return dict(zip(self.keys, map(float, values), strict=True))


def parameter_space(car: Car, damping: str) -> Space:
    """Every bounded value of ``car`` the outputs depend on (see the module docstring).

    Parameters
    ----------
    car : Car
    damping : {"paper", "physical"}
        With ``"physical"`` the physical damping's values are sampled too.
    """
    _checks.one_of("damping", damping, DAMPING_OPTIONS)
    groups = SAMPLED_GROUPS + (PHYSICAL_GROUPS if damping == "physical" else ())
    if car.engine.cycle is None:
        groups = tuple(g for g in groups if g not in ENGINE_GROUPS)
    keys, nom, lo, hi = [], [], [], []
    for path, p in car.parameters().items():
        if p.bounds is None or path.split(".", 1)[0] not in groups:
            continue
        if path in PHYSICAL_VALUES and damping != "physical":
            continue
        entries = ([(f"{path}[{i}]", v) for i, v in enumerate(p.value)]
                   if isinstance(p.value, tuple | list) else [(path, p.value)])
        for key, v in entries:
            keys.append(key)
            nom.append(float(v))
            lo.append(float(p.low))
            hi.append(float(p.high))
    return Space(tuple(keys), np.array(nom), np.array(lo), np.array(hi))


def latin_hypercube(space: Space, n: int = SAMPLES, seed: int = SEED) -> np.ndarray:
    """``n`` seeded Latin-hypercube samples of ``space``: (n, P) values.

    The engine's columns come from a second hypercube seeded ``[seed, ENGINE_STREAM]`` (so
    that adding them changes no other column); each column is stratified either way.
    """
    n = int(_checks.positive("n", n))
    eng = space.engine
    u = np.empty((n, len(space)))
    if (~eng).any():
        u[:, ~eng] = qmc.LatinHypercube(d=int((~eng).sum()), seed=seed).random(n)
    if eng.any():
        stream = np.random.default_rng([int(seed), ENGINE_STREAM])
        u[:, eng] = qmc.LatinHypercube(d=int(eng.sum()), seed=stream).random(n)
    return space.values(u)


# -- one sample through the models ------------------------------------------------------------
def _nearest(found, targets) -> np.ndarray:
    found = np.asarray(found, dtype=float)
    if found.size == 0:
        return np.full(len(targets), np.nan)
    return np.array([found[np.argmin(np.abs(np.log(found / t)))] for t in targets])


def _first(x, n: int) -> np.ndarray:
    x = np.asarray(x, dtype=float)[:n]
    return np.concatenate([x, np.full(n - x.size, np.nan)])


def evaluate(car: Car, op: OperatingPoint, route: EngineRoute, *, refine: str = PEAK_REFINE,
             quadrature: str = QUADRATURE) -> dict[str, np.ndarray]:
    """The outputs of one sample ``car`` at ``op`` (see the module docstring).

    Parameters
    ----------
    car : Car
        The sample (``car.with_values(space.row(x))``) or the car itself.
    op : OperatingPoint
        States a road, and an engine or road speed.
    route : EngineRoute
        The nominal car's engine at the point (:func:`engine_route`).
    refine, quadrature : str
        The options of :func:`ridelib.models.driveline.frf_peaks_hz` and
        :meth:`ridelib.models.engine_response.EngineResponse.band_rms` (the Monte Carlo's
        cheap ones by default; ``"bounded"``, ``"gauss"`` are the models' defaults).

    Returns
    -------
    dict
        ``driveline_modes_hz`` (5,), ``shuffle_damping_ratio``, ``driveline_peaks_hz`` (5,),
        ``vehicle_modes_hz`` (2,), ``longitudinal_rms_m_s2`` (20,), ``vertical_rms_m_s2``
        (20,), ``quarter_car_hz`` (2,).
    """
    dl = driveline.model_at(car, op)
    modes = dl.modes()
    veh = vehicle.model_at(car, op, base=dl)
    lines, spectrum = route.sample(car)
    body = engine_response.response_from(car, veh, lines, spectrum,
                                         veh.state(vehicle.BODY, "velocity"))
    qc_hz = quarter_car.natural_frequencies_hz(quarter_car.from_car(car))
    return {
        "driveline_modes_hz": _first(modes.freq_hz, DRIVELINE_MODES),
        "shuffle_damping_ratio": np.float64(modes.damping_ratio[0]),
        "driveline_peaks_hz": _nearest(driveline.frf_peaks_hz(dl, refine=refine),
                                       paper.DRIVELINE_FRF_PEAKS_HZ),
        "vehicle_modes_hz": _nearest(veh.modes().freq_hz, paper.VEHICLE_MODES_HZ),
        "longitudinal_rms_m_s2": body.band_rms(1, quadrature=quadrature),
        "vertical_rms_m_s2": ride.vertical_band_rms(car, op).rms,
        "quarter_car_hz": np.array([float(np.ravel(f)[0]) for f in qc_hz]),
    }


def _evaluate_rows(args) -> dict[str, np.ndarray]:
    """The outputs of rows of samples (a process pool's task: picklable arguments)."""
    car, op, route, space, rows = args
    # one process per CPU: one BLAS thread each (ridelib._blas)
    with _blas.threads(1):
        out = [evaluate(car.with_values(space.row(r)), op, route) for r in rows]
    return {k: np.array([o[k] for o in out]) for k in out[0]}


# -- the whole Monte Carlo --------------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class MonteCarlo:
    """Result of :func:`run`: the samples and every output per sample.

    Attributes
    ----------
    car : str
        The car's name.
    op : OperatingPoint
        The point (its damping option is the run's).
    engine_rpm : float
        The engine speed every sample's engine ran at.
    seed : int
    damping : str
    space : Space
    samples : numpy.ndarray
        (N, P) the sampled values (columns ``space.keys``).
    driveline_modes_hz, driveline_peaks_hz : numpy.ndarray
        (N, 5) the five lowest damped modes; the |G| peaks nearest the paper's five.
    shuffle_damping_ratio : numpy.ndarray
        (N,)
    vehicle_modes_hz : numpy.ndarray
        (N, 2) the vehicle's modes nearest the paper's two.
    longitudinal_rms_m_s2, vertical_rms_m_s2 : numpy.ndarray
        (N, 20) band RMS accelerations at the point (body fore-aft, quarter car vertical).
    quarter_car_hz : numpy.ndarray
        (N, 2) the quarter car's body and wheel frequencies.
    vertical_boundary_m_s2, longitudinal_boundary_m_s2 : numpy.ndarray
        (20,) the ISO 2631 (1974) boundaries at the point's exposure.
    """

    car: str
    op: OperatingPoint
    engine_rpm: float
    seed: int
    damping: str
    space: Space
    samples: np.ndarray
    driveline_modes_hz: np.ndarray
    driveline_peaks_hz: np.ndarray
    shuffle_damping_ratio: np.ndarray
    vehicle_modes_hz: np.ndarray
    longitudinal_rms_m_s2: np.ndarray
    vertical_rms_m_s2: np.ndarray
    quarter_car_hz: np.ndarray
    vertical_boundary_m_s2: np.ndarray
    longitudinal_boundary_m_s2: np.ndarray

    @property
    def n(self) -> int:
        return self.samples.shape[0]

    def p05_p95(self, x) -> np.ndarray:
        """The 5 % and 95 % quantiles along the samples: (..., 2)."""
        return np.moveaxis(np.nanquantile(np.asarray(x), [0.05, 0.95], axis=0), 0, -1)

    @property
    def vertical_exceed_probability(self) -> np.ndarray:
        """(20,) per band, the fraction of samples whose vertical RMS exceeds the boundary."""
        return np.mean(self.vertical_rms_m_s2 > self.vertical_boundary_m_s2, axis=0)

    @property
    def longitudinal_under(self) -> np.ndarray:
        """(N,) bool: the longitudinal RMS under the boundary in every band."""
        return np.all(self.longitudinal_rms_m_s2 < self.longitudinal_boundary_m_s2, axis=1)

    @property
    def longitudinal_under_probability(self) -> float:
        return float(np.mean(self.longitudinal_under))

    @property
    def vertical_above_in_paper_region(self) -> np.ndarray:
        """(N,) bool: the vertical RMS above the boundary in some band of 1-11 Hz (the
        paper's "around 1-11 Hz")."""
        c = spectra.NOMINAL_CENTRES_HZ
        band = (c >= 1.0) & (c <= 11.0)
        return np.any(self.vertical_rms_m_s2[:, band] > self.vertical_boundary_m_s2[band],
                      axis=1)

    def robustness(self, threshold: float = 0.9) -> dict[str, tuple[str, float | None]]:
        """Claim id (:mod:`ridelib.reproduction.claims`) -> ("robust" | "fragile" | "not
        sampled", fraction of the samples for which the paper's statement holds).

        "robust" when it holds in at least ``threshold`` of the samples. The statements (the
        paper's numbers, whatever the car): all five |G| peaks within 1 % of the paper's; the
        lowest mode in 2-8 Hz; a driveline mode within 3 % of the engine's 2nd line at the
        run's engine speed; both vehicle modes within 2 %; both quarter-car frequencies
        within 1 %; the vertical RMS above the boundary in a band of 1-11 Hz; the
        longitudinal RMS under it everywhere. The engine's line orders and the paper's
        equation discrepancies do not depend on the sampled values; the seat's claims are
        not sampled.
        """
        def rel(x, ref):
            return np.abs(np.asarray(x) / np.asarray(ref) - 1)

        line2_hz = 2 * float(units.cycle_hz(self.engine_rpm))
        holds = {
            "driveline_frf_peaks": np.all(rel(self.driveline_peaks_hz,
                                              paper.DRIVELINE_FRF_PEAKS_HZ) < 0.01, axis=1),
            "shuffle_in_2_8_hz": (self.driveline_modes_hz[:, 0] >= paper.SHUFFLE_RANGE_HZ[0])
            & (self.driveline_modes_hz[:, 0] <= paper.SHUFFLE_RANGE_HZ[1]),
            "resonance_amplifies_line": np.any(rel(self.driveline_modes_hz, line2_hz) < 0.03,
                                               axis=1),
            "vehicle_body_modes": np.all(rel(self.vehicle_modes_hz, paper.VEHICLE_MODES_HZ)
                                         < 0.02, axis=1),
            "quarter_car_frequencies": np.all(rel(self.quarter_car_hz,
                                                  paper.QUARTER_CAR_FREQUENCIES_HZ) < 0.01,
                                              axis=1),
            "vertical_above_iso": self.vertical_above_in_paper_region,
            "longitudinal_under_iso": self.longitudinal_under,
        }
        out = {}
        for cid, ok in holds.items():
            f = float(np.mean(ok))
            out[cid] = ("robust" if f >= threshold else "fragile", f)
        for cid in ("excitation_orders", "eq10_rms", "eq6_b_sign"):
            out[cid] = ("robust", 1.0)          # independent of the sampled values
        for cid in ("seat_vertical_above_iso", "seat_longitudinal_under_iso",
                    "quarter_car_suitable"):
            out[cid] = ("not sampled", None)
        return out

    def headline(self) -> dict:
        """The headline numbers: probabilities, 5-95 % ranges and the robustness."""
        q = self.p05_p95
        return {
            "car": self.car, "operating_point": self.op.label(), "engine_rpm": self.engine_rpm,
            "n": self.n, "seed": self.seed, "damping": self.damping,
            "sampled_values": len(self.space),
            "longitudinal_under_probability": self.longitudinal_under_probability,
            "vertical_above_in_paper_region_probability":
                float(np.mean(self.vertical_above_in_paper_region)),
            "vertical_exceed_probability": self.vertical_exceed_probability.tolist(),
            "driveline_modes_hz_p05_p95": q(self.driveline_modes_hz).tolist(),
            "driveline_peaks_hz_p05_p95": q(self.driveline_peaks_hz).tolist(),
            "shuffle_damping_ratio_p05_p95": q(self.shuffle_damping_ratio).tolist(),
            "vehicle_modes_hz_p05_p95": q(self.vehicle_modes_hz).tolist(),
            "quarter_car_hz_p05_p95": q(self.quarter_car_hz).tolist(),
            "robustness": {k: list(v) for k, v in self.robustness().items()},
        }

    def to_dict(self, samples: bool = False) -> dict:
        """:meth:`headline` with the space and the bands; ``samples=True`` adds every array
        (the samples and every output per sample) as lists."""
        out = {**self.headline(), "space": {
            "keys": list(self.space.keys), "nominal": self.space.nominal.tolist(),
            "low": self.space.low.tolist(), "high": self.space.high.tolist()},
            "band_centres_hz": spectra.NOMINAL_CENTRES_HZ.tolist(),
            "vertical_boundary_m_s2": self.vertical_boundary_m_s2.tolist(),
            "longitudinal_boundary_m_s2": self.longitudinal_boundary_m_s2.tolist()}
        if samples:
            for f in dataclasses.fields(self):
                v = getattr(self, f.name)
                if isinstance(v, np.ndarray) and f.name not in out:
                    out[f.name] = v.tolist()
        return out

    def __repr__(self):
        shuffle = self.p05_p95(self.driveline_modes_hz[:, 0])
        robust = sum(1 for label, _ in self.robustness().values() if label == "robust")
        return (f"MonteCarlo({self.car or 'unnamed car'!r} at {self.op.label()}: {self.n} "
                f"samples of {len(self.space)} values, seed {self.seed}; shuffle "
                f"{shuffle[0]:.3g}-{shuffle[1]:.3g} Hz (5-95 %), longitudinal under the "
                f"{self.op.exposure} boundary in {self.longitudinal_under_probability:.1%}, "
                f"vertical above it in 1-11 Hz in "
                f"{np.mean(self.vertical_above_in_paper_region):.1%}; {robust} claims robust)")


def run(car: Car, op: OperatingPoint, n: int = SAMPLES, seed: int = SEED,
        damping: str | None = None, workers: int | None = None, *,
        start_method: str | None = None, progress=None) -> MonteCarlo:
    """The seeded Monte Carlo of ``car`` at ``op`` (see the module docstring).

    Parameters
    ----------
    car : Car
        The nominal car (for the paper's: ``Car.load("data/cars/paper",
        variant="estimated")``, the literature space).
    op : OperatingPoint
        Must state a road and an exposure, and an engine or road speed
        (:meth:`OperatingPoint.paper`).
    n : int
        Number of Latin-hypercube samples.
    seed : int
        Seed of the hypercube.
    damping : {"paper", "physical"}, optional
        The driveline's damping option; default the point's (``op.damping``), a value given
        replaces it. ``"physical"`` also samples the physical damping's values.
    workers : int, optional
        Processes; default one below :data:`MIN_PARALLEL_SAMPLES` samples, else the CPUs
        (at most 8). The results do not depend on it.
    start_method : str, optional
        The processes' start method (``"spawn"``, ``"fork"``, ...); default the platform's.
    progress : callable, optional
        ``progress(done, n)`` after each chunk of samples (the command line prints it).
    """
    _checks.positive("n", n)
    if damping is not None:
        op = op.replace(damping=damping)
    op.require("road", "exposure")
    space = parameter_space(car, op.damping)
    X = latin_hypercube(space, n, seed)
    route = engine_route(car, op, space)
    if workers is None:
        workers = 1 if n < MIN_PARALLEL_SAMPLES else min(os.cpu_count() or 1, 8)
    workers = int(_checks.positive("workers", workers))
    # a few chunks per process: a process that falls behind (a busy CPU) is not waited for
    chunks = [(car, op, route, space, rows)
              for rows in np.array_split(X, CHUNKS_PER_WORKER * workers if workers > 1 else 1)
              if rows.size]
    parts = []

    def collect(results):
        for p in results:
            parts.append(p)
            if progress is not None:
                progress(sum(len(q["shuffle_damping_ratio"]) for q in parts), X.shape[0])

    if workers > 1 and len(chunks) > 1:
        context = multiprocessing.get_context(start_method)
        with ProcessPoolExecutor(workers, mp_context=context) as ex:
            collect(ex.map(_evaluate_rows, chunks))
    else:
        collect(map(_evaluate_rows, chunks))
    res = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    c = spectra.NOMINAL_CENTRES_HZ
    return MonteCarlo(
        car.name, op, route.rpm, int(seed), op.damping, space, X, res["driveline_modes_hz"],
        res["driveline_peaks_hz"], res["shuffle_damping_ratio"], res["vehicle_modes_hz"],
        res["longitudinal_rms_m_s2"], res["vertical_rms_m_s2"], res["quarter_car_hz"],
        iso2631_1974.boundary(c, "vertical", exposure=op.exposure),
        iso2631_1974.boundary(c, "longitudinal", exposure=op.exposure))
