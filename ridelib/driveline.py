"""The 14-DOF driveline of the paper's Fig. 1: model, calibration, modes, forced response.

::

     J1     J2    J3    J4    J5    J6      J7     J8   [i_g]   J9    J10
    pulley  cyl1  cyl2  cyl3  cyl4  flywh.  clutch input       output prop.
     o--k1--o--k2--o--k3--o--k4--o--k5--o--k6--o--k7--o--k8--o--k9--o--k10--+
                                                                            |
      ground ||--k14--o--k13--o--k12--o--k11--o-----------------------------+
                      J14     J13     J12  [i_f]  J11
                      treads  rims    diff.       pinion

Every spring ``k_i`` has a dashpot ``c_i`` across it (dashpots across springs, not modal
damping: modal damping would couple J2 to distant DOFs). The gear stage (``k8``) and the final
drive (``k11``) refer their compliance to the slower shaft. The rear wheels are fixed to the
ground through the tyre (``k14``, slip stiffness x R^2), and the vehicle inertia is taken as
infinite, as the paper says. Inputs: the fluctuating torques ``T_f,1..4`` on J2..J5 (Eq. 1).

Parameter values: ``data/driveline/estimated.toml`` (typical values, every one estimated)
and ``data/driveline/calibrated.toml`` (fitted by :func:`calibrate` to the paper's five
transfer-function peaks).
"""

from __future__ import annotations

import dataclasses
import functools
import tomllib

import numpy as np
from scipy import optimize

from . import _checks, calibration, params, spectra, summary
from ._io import atomic_write_text, data_path
from .lumped import Damper, Dof, LumpedModel, Spring

N_DOF = 14
#: 0-based DOF indices of the four cylinders (Eq. 1: F = [0, T_f1..T_f4, 0, ...]).
INPUT_DOFS = (1, 2, 3, 4)
#: 0-based index of the wheel rotation (the paper's "state 14"); its speed is state 28.
WHEEL_DOF = 13
#: The paper's peaks of |G| from J2 to the wheel (Section 2.2), Hz.
PAPER_FRF_PEAKS_HZ = (3.996, 12.54, 50.76, 109.7, 138.5)

LABELS = (
    "crank pulley", "cylinder 1", "cylinder 2", "cylinder 3", "cylinder 4", "flywheel",
    "clutch disc", "gearbox input", "gearbox output", "propshaft", "final-drive pinion",
    "differential", "wheel rims", "tyre treads",
)
SPRING_LABELS = (
    "crank nose", "crank 1-2", "crank 2-3", "crank 3-4", "crank-flywheel", "clutch damper",
    "input shaft", "gearbox (ref. output)", "propshaft front", "propshaft rear",
    "final drive (ref. crown)", "half-shafts", "tyre sidewalls", "tyre-ground",
)

ESTIMATED_FILE = "driveline/estimated.toml"
CALIBRATED_FILE = "driveline/calibrated.toml"


@dataclasses.dataclass(frozen=True)
class DrivelineParams:
    """Parameters of the 14-DOF driveline (SI).

    ``J1..J14`` inertias (kg m^2); ``k1..k14`` torsional stiffnesses (N m/rad), ``k_i``
    between J_i and J_(i+1), ``k14`` from J14 to ground; ``c1..c14`` dashpots across them
    (N m s/rad); ``gear_ratio`` (engaged gear, J8 : J9 speed) and ``final_drive_ratio``
    (J11 : J12). Sources and status of each value are in the data files.
    """

    J1: float
    J2: float
    J3: float
    J4: float
    J5: float
    J6: float
    J7: float
    J8: float
    J9: float
    J10: float
    J11: float
    J12: float
    J13: float
    J14: float
    k1: float
    k2: float
    k3: float
    k4: float
    k5: float
    k6: float
    k7: float
    k8: float
    k9: float
    k10: float
    k11: float
    k12: float
    k13: float
    k14: float
    c1: float
    c2: float
    c3: float
    c4: float
    c5: float
    c6: float
    c7: float
    c8: float
    c9: float
    c10: float
    c11: float
    c12: float
    c13: float
    c14: float
    gear_ratio: float
    final_drive_ratio: float

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if f.name.startswith(("J", "gear", "final")):
                _checks.positive(f"DrivelineParams.{f.name}", v)
            else:
                _checks.non_negative(f"DrivelineParams.{f.name}", v)

    def replace(self, **kw) -> DrivelineParams:
        return dataclasses.replace(self, **kw)


def load_params(which: str = "calibrated") -> DrivelineParams:
    """Load ``"calibrated"`` (default) or ``"estimated"`` parameters from ``data/driveline``."""
    _checks.one_of("which", which, ("calibrated", "estimated"))
    path = data_path(CALIBRATED_FILE if which == "calibrated" else ESTIMATED_FILE)
    return params.build(DrivelineParams, path, "params")


def build_model(p: DrivelineParams | None = None) -> LumpedModel:
    """The 14-DOF :class:`~ridelib.lumped.LumpedModel` of Fig. 1 (see the module sketch)."""
    p = load_params() if p is None else p
    dofs = [Dof(f"J{i + 1}", getattr(p, f"J{i + 1}"), "rotation", LABELS[i])
            for i in range(N_DOF)]
    springs, dampers = [], []
    for i in range(N_DOF):
        a = f"J{i + 1}"
        b = f"J{i + 2}" if i < N_DOF - 1 else None
        ca = {8: 1 / p.gear_ratio, 11: 1 / p.final_drive_ratio}.get(i + 1, 1.0)
        springs.append(Spring(f"k{i + 1}", getattr(p, f"k{i + 1}"), a, b, ca, -1.0,
                              SPRING_LABELS[i]))
        dampers.append(Damper(f"c{i + 1}", getattr(p, f"c{i + 1}"), a, b, ca, -1.0,
                              SPRING_LABELS[i]))
    return LumpedModel(dofs, springs, dampers, name="14-DOF driveline")


@functools.lru_cache(maxsize=4)
def default_model(which: str = "calibrated") -> LumpedModel:
    """The model built from the shipped parameter set (cached)."""
    return build_model(load_params(which))


# -- transfer functions and peaks -----------------------------------------------------------
FRF_GRID_HZ = np.linspace(0.05, 200.0, 8000)


def frf_j2_to_wheel(model: LumpedModel, freq_hz=FRF_GRID_HZ) -> np.ndarray:
    """|G| from a unit torque at J2 to wheel rotation (state 14) and speed (state 28).

    Returns
    -------
    numpy.ndarray
        Complex array (N, 2): column 0 rad/(N m), column 1 (rad/s)/(N m).
    """
    n = model.n_dof
    G = model.frf([1], [WHEEL_DOF, n + WHEEL_DOF])(freq_hz)
    return G[:, :, 0]


def frf_peaks_hz(model: LumpedModel, fmax_hz: float = 200.0) -> np.ndarray:
    """Frequencies of the peaks of |G(J2 -> wheel rotation)| below ``fmax_hz``, refined.

    Each peak found on a coarse grid is refined by a bounded scalar maximisation of |G|,
    so the result does not depend on the grid spacing.
    """
    f = np.linspace(0.2, fmax_hz, 4000)
    frf = model.frf([1], [WHEEL_DOF])
    mag = np.abs(frf(f)[:, 0, 0])
    idx = [i for i in range(1, f.size - 1) if mag[i] > mag[i - 1] and mag[i] >= mag[i + 1]]
    out = []
    for i in idx:
        res = optimize.minimize_scalar(
            lambda x: -abs(frf([x])[0, 0, 0]), bounds=(f[i - 1], f[i + 1]), method="bounded",
            options={"xatol": 1e-7},
        )
        out.append(res.x)
    return np.array(out)


# -- calibration -----------------------------------------------------------------------------
#: Parameters the calibration may change, with their physically plausible bounds (SI).
CALIBRATION_BOUNDS = {
    "J6": (0.08, 0.25),
    "J7": (0.002, 0.02),
    "J9": (0.003, 0.03),
    "J10": (0.003, 0.03),
    "J12": (0.02, 0.10),
    "J13": (0.8, 4.5),
    "J14": (0.05, 1.0),
    "k6": (400.0, 3000.0),
    "k7": (5e3, 8e4),
    "k8": (1e4, 1e5),
    "k9": (8e3, 4e4),
    "k10": (8e3, 4e4),
    "k11": (2e4, 2e5),
    "k12": (5e3, 4e4),
    "k13": (2e4, 3e5),
    "k14": (8e3, 4e4),
}


def calibrate(start: DrivelineParams | None = None, targets_hz=PAPER_FRF_PEAKS_HZ,
              bounds: dict | None = None) -> calibration.FitResult:
    """Fit the driveline so its |G(J2 -> wheel)| peaks sit at ``targets_hz``.

    :func:`ridelib.calibration.fit_peaks` on the parameters of :data:`CALIBRATION_BOUNDS`
    (16 parameters for 5 targets: the weak prior towards the estimated values picks the
    solution), matching the lowest damped natural frequencies in order. The paper reads its
    values off the frequency function, so the |G| peaks (not the eigenvalues, which differ
    by up to 2 % here) are what end on target.

    Returns
    -------
    ridelib.calibration.FitResult
        ``values`` holds every driveline parameter; ``DrivelineParams(**values)`` rebuilds it.
    """
    start = load_params("estimated") if start is None else start
    return calibration.fit_peaks(
        lambda v: build_model(DrivelineParams(**v)), dataclasses.asdict(start),
        dict(CALIBRATION_BOUNDS if bounds is None else bounds), targets_hz,
        peaks=frf_peaks_hz, match="lowest",
    )


def write_calibrated(result: calibration.FitResult, path) -> None:
    """Write a calibrated parameter file (TOML) with targets and residuals.

    Refuses to overwrite an existing file under ``data/`` (delete it by hand to
    recalibrate the shipped set).
    """
    start_doc = params.read_table(data_path(ESTIMATED_FILE), "params")
    lines = [
        "# 14-DOF driveline, CALIBRATED by ridelib.driveline.calibrate() to the paper's",
        "# |G(J2 -> wheel)| peaks. Regenerate: python -m ridelib.driveline --calibrate PATH",
        "# Free parameters were fitted (status 'calibrated'); the rest are the estimated",
        "# starting values of data/driveline/estimated.toml.",
        'title = "14-DOF driveline, calibrated to the paper\'s five transfer-function peaks"',
        "",
        "[calibration]",
        f"targets_hz = {[float(t) for t in result.targets_hz]}",
        f"achieved_hz = {[round(float(a), 5) for a in result.achieved_hz]}",
        f"relative_error = {[float(f'{e:.3e}') for e in result.relative_error]}",
        f"free = {list(result.free)}",
        f'method = "bounded least squares on log-parameters (scipy least_squares TRF), '
        f'weak prior 0.02 to the estimated values; {result.message}"',
        "",
        "[params]",
    ]
    for f in dataclasses.fields(DrivelineParams):
        v = result.values[f.name]
        src = start_doc[f.name]
        if f.name in result.free:
            lo, hi = result.bounds[f.name]
            status = "calibrated"
            source = (f"fitted to the paper's five |G| peaks (bounds {lo:g}-{hi:g}); start "
                      f"{src.value:g}: {src.source}")
        else:
            status, source = src.status, src.source
        source = source.replace('"', "'")
        lines.append(f'{f.name} = {{ value = {float(f"{v:.6g}")!r}, unit = "{src.unit}", '
                     f'status = "{status}", source = "{source}" }}')
    atomic_write_text(path, "\n".join(lines) + "\n")


def calibration_record() -> dict:
    """The ``[calibration]`` table of the shipped calibrated file."""
    with open(data_path(CALIBRATED_FILE), "rb") as fh:
        return tomllib.load(fh)["calibration"]


# -- forced response (Eq. 7) ---------------------------------------------------------------
@dataclasses.dataclass(frozen=True)
class ForcedResponse:
    """Steady forced response ``Z(iw) = G(iw) U(iw)`` of Eq. (7).

    ``freq_hz`` bins of the windowed record; ``Z`` (outputs, bins), amplitude-scaled like
    :func:`ridelib.spectra.windowed_fft` (``|Z|`` is the amplitude of a periodic component);
    ``enbw_hz`` the window's noise bandwidth; ``outputs`` the state indices.
    """

    rpm: float
    freq_hz: np.ndarray
    Z: np.ndarray
    enbw_hz: float
    outputs: tuple


def forced_response(model: LumpedModel, rpm: float, outputs, *, input_dofs=INPUT_DOFS,
                    fmin_hz: float = 0.0, fmax_hz: float = 200.0,
                    window: str = "flattop") -> ForcedResponse:
    """Eq. (7): windowed FFT of the four fluctuating torques times ``G(iw)``.

    Parameters
    ----------
    model : LumpedModel
        Driveline or vehicle model (must be stable).
    rpm : float
        Engine speed; the torques come from :func:`ridelib.engine.excitation`.
    outputs : sequence of int
        State indices (0-based) to return.
    input_dofs : sequence of int
        The DOFs the four cylinder torques act on.
    fmin_hz, fmax_hz : float
        Frequency range kept (``fmin_hz > 0`` for a model with a free rigid-body mode,
        which is then allowed).
    window : str
        scipy window for the FFT of the input (the paper uses flattop).
    """
    from . import engine

    exc = engine.excitation(rpm)
    freq, U, enbw = spectra.windowed_fft(exc.torque_nm, exc.fs_hz, window)
    keep = (freq >= fmin_hz) & (freq <= fmax_hz)
    freq, U = freq[keep], U[:, keep]
    G = _cached_frf(model, tuple(input_dofs), tuple(outputs), fmin_hz > 0)(freq)  # (N, p, 4)
    Z = np.einsum("fpi,if->pf", G, U)
    return ForcedResponse(float(rpm), freq, Z, enbw, tuple(outputs))


@functools.lru_cache(maxsize=16)
def _cached_frf(model, inputs, outputs, allow_rigid_body):
    if allow_rigid_body:
        return model.frf_rigid(list(inputs), list(outputs))
    return model.frf(list(inputs), list(outputs))


# -- time-domain cross-check ----------------------------------------------------------------
def simulate(model: LumpedModel, time_s, torque_nm, input_dofs=INPUT_DOFS, y0=None,
             *, rtol: float = 1e-8, atol: float = 1e-12):
    """Integrate Eq. (5) with scipy ``solve_ivp`` (the paper's Runge-Kutta route).

    The input torque is linearly interpolated between samples. Returns the state history
    ``y`` of shape (2n, len(time_s)); ``y0`` defaults to rest.
    """
    from scipy.integrate import solve_ivp

    t = np.asarray(time_s, dtype=float)
    u = np.asarray(torque_nm, dtype=float)
    A, B = model.state_space(list(input_dofs))
    if u.shape != (B.shape[1], t.size):
        raise ValueError(f"torque_nm must have shape ({B.shape[1]}, {t.size}), got {u.shape}")
    y0 = np.zeros(A.shape[0]) if y0 is None else np.asarray(y0, dtype=float)
    dt = t[1] - t[0]
    Bu = B @ u

    def rhs(tt, y):
        k = min(max(int((tt - t[0]) / dt), 0), t.size - 2)
        a = (tt - t[k]) / dt
        return A @ y + (1 - a) * Bu[:, k] + a * Bu[:, k + 1]

    sol = solve_ivp(rhs, (t[0], t[-1]), y0, t_eval=t, method="DOP853", rtol=rtol, atol=atol,
                    max_step=dt)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    return sol.y


# -- summary -------------------------------------------------------------------------------
@summary.section("driveline14")
def _summary() -> dict:
    model = default_model()
    modes = model.modes()
    resp = forced_response(model, 3000.0, [model.n_dof + WHEEL_DOF])
    peaks = spectra.find_peaks_hz(resp.freq_hz, np.abs(resp.Z[0]), n=6, prominence_db=6.0,
                                  fmin_hz=1.0)
    return {
        "M": model.M, "C": model.C, "K": model.K,
        "input_dofs": list(INPUT_DOFS), "wheel_dof": WHEEL_DOF,
        "damped_natural_frequencies_hz": modes.freq_hz,
        "damping_ratios": modes.damping_ratio,
        "frf_peaks_hz": frf_peaks_hz(model),
        "paper_frf_peaks_hz": list(PAPER_FRF_PEAKS_HZ),
        "forced_3000rpm_wheel_speed_peaks_hz": peaks,
    }


def main(argv=None) -> int:
    import argparse

    ap = argparse.ArgumentParser(prog="python -m ridelib.driveline")
    ap.add_argument("--calibrate", metavar="PATH", help="calibrate and write a TOML file")
    args = ap.parse_args(argv)
    if args.calibrate:
        res = calibrate()
        write_calibrated(res, args.calibrate)
        for t, a in zip(res.targets_hz, res.achieved_hz, strict=True):
            print(f"target {t:8.3f} Hz  achieved {a:9.4f} Hz  ({100 * (a / t - 1):+.3f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
