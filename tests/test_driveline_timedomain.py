"""Time-domain tools (ridelib.lumped) on a car's driveline: exact routes against solve_ivp, mode
readings; the paper's time-domain checks of ridelib.studies.driveline_checks."""

import numpy as np
import pytest
import scipy.linalg as sla

from ridelib import lumped
from ridelib.engine import spec as engine_spec
from ridelib.lumped import Damper, Dof, LumpedModel, Spring
from ridelib.models import driveline as dl
from ridelib.models import vehicle
from ridelib.studies import driveline_checks


@pytest.fixture(scope="module")
def model(car):
    return dl.build_model(car, car.driveline.gearbox.engaged)


def _toy():
    return LumpedModel(
        [Dof("a", 0.2), Dof("b", 0.05), Dof("c", 1.0)],
        [Spring("k1", 2e3, "a", "b"), Spring("k2", 5e3, "b", "c", ca=1 / 3.0),
         Spring("k3", 1e4, "c")],
        [Damper("c1", 3.0, "a", "b"), Damper("c2", 3.0, "b", "c", ca=1 / 3.0),
         Damper("c3", 15.0, "c")],
        name="toy",
    )


def test_rigid_motion_follows_the_gear_ratios(car, model, op):
    """Crank side at 1, after the gear stage 1 / i_g, after the final drive 1 / (i_g i_f)."""
    box = car.driveline.gearbox
    ig, i_f = box.ratio(box.engaged), box.final_drive_ratio
    gb, fd = car.chain.gearbox_spring, car.chain.final_drive_spring
    r = lumped.rigid_motion(model)
    np.testing.assert_allclose(r[:gb], 1.0)                    # J1 .. gearbox input
    np.testing.assert_allclose(r[gb:fd], 1 / ig)               # gearbox output .. pinion
    np.testing.assert_allclose(r[fd:], 1 / (ig * i_f))         # differential .. treads
    v = vehicle.model_at(car, op)
    rv = lumped.rigid_motion(v)
    R = car.tyre.rolling_radius_m
    wheel = r[model.index[dl.wheel(model)]]
    assert rv[v.index["xu"]] == pytest.approx(R * wheel)
    assert rv[v.index[vehicle.BODY]] == pytest.approx(R * wheel)
    assert np.isnan(rv[v.index["zu"]])   # vertical DOFs are not on the spring chain


def test_mode_energy_shares_and_the_shuffle_reading(car, model):
    e = lumped.mode_energy(model, 5)
    np.testing.assert_allclose(e.kinetic.sum(axis=0), 1.0)
    np.testing.assert_allclose(e.strain.sum(axis=0), 1.0)
    flywheel = f"J{car.chain.labels.index('flywheel') + 1}"
    clutch = f"k{car.chain.spring_labels.index('clutch damper') + 1}"
    assert e.dominant(0, "kinetic", 1)[0][0] == flywheel == "J6"    # the flywheel swings
    assert e.dominant(2, "strain", 1)[0][0] == clutch == "k6"       # the clutch-damper mode


def test_periodic_steady_state_plus_free_response_is_the_simulation():
    """Two exact routes (DFT x G, and exp(At)) against the Runge-Kutta integration."""
    m = _toy()
    fs = 2000.0
    t = np.arange(4000) / fs
    rng = np.random.default_rng(3)
    u = (np.sin(2 * np.pi * 5.0 * t) + 0.3 * np.sin(2 * np.pi * 17.5 * t)
         + 0.05 * rng.normal(size=t.size))[None, :]
    ld = lumped.Loading(["a"], fs, u, "two sines and noise")
    y_ss = lumped.periodic_steady_state(m, ld)
    # Started on the steady state, the simulation stays on it for a whole period ...
    # (rtol 1e-6: the 5.6e-5 gap to the exact routes is the input's interpolation -- linear
    # between samples here, band-limited in the DFT -- the same down to rtol 1e-9, 7x slower)
    y = lumped.simulate(m, ld, y0=y_ss[:, 0], rtol=1e-6, atol=1e-10)
    scale = np.abs(y_ss[2]).max()
    assert np.abs(y[2] - y_ss[2]).max() < 2e-3 * scale
    # ... and started from rest it differs exactly by the free response from -y_ss(0).
    y_rest = lumped.simulate(m, ld, rtol=1e-6, atol=1e-10)
    free = lumped.free_response(m, t, -y_ss[:, 0], [2])[0]
    assert np.abs(y_rest[2] - (y_ss[2] + free)).max() < 2e-3 * scale


def test_starting_on_the_steady_state_costs_nothing_and_rest_costs_a_decaying_error(
        car, model, op):
    """initial_state_cost: from y_ss(0) the transient is zero; from rest it is largest in the
    first record and shrinks in later ones (the shuffle's decay)."""
    rpm = op.engine_rpm(car)
    y_ss = lumped.periodic_steady_state(
        model, dl.engine_loading(car, engine_spec.excitation(car.engine, rpm)))
    starts = [0.0, 2.0, 20.0]
    on = driveline_checks.initial_state_cost(car, model, rpm, y_ss[:, 0], starts)
    np.testing.assert_allclose(on.line_error, 0.0, atol=1e-9)
    np.testing.assert_allclose(on.rms_error, 0.0, atol=1e-9)
    rest = driveline_checks.initial_state_cost(car, model, rpm, np.zeros(2 * model.n_dof),
                                               starts)
    np.testing.assert_allclose(rest.lines_hz, dl.excitation_lines_hz(rpm)[:4], atol=0.5)
    assert rest.rms_error[0] > rest.rms_error[1] > rest.rms_error[2] > 0


def test_decay_time_constant_of_a_damped_oscillation():
    t = np.linspace(0, 10, 20001)
    x = np.exp(-t / 2.5) * np.cos(2 * np.pi * 4 * t)
    assert driveline_checks.decay_time_constant_s(t, x) == pytest.approx(2.5, rel=1e-3)
    with pytest.raises(ValueError, match="do not decay"):
        driveline_checks.decay_time_constant_s(t, np.cos(2 * np.pi * 4 * t) * (1 + 0.01 * t))
    with pytest.raises(ValueError, match="fewer than 3 peaks"):
        driveline_checks.decay_time_constant_s(t, np.exp(-t), t_start_s=0.0)


def test_engine_lines_and_their_names():
    lines = dl.excitation_lines_hz(3000.0, 100.0)
    np.testing.assert_allclose(lines, [25, 50, 75, 100])
    assert dl.peak_origin(50.3, 3000.0, [50.72]).startswith("line 2")
    assert "resonance 50.72" in dl.peak_origin(50.3, 3000.0, [50.72])
    assert dl.peak_origin(37.0, 3000.0, [50.72]) == "-"
    with pytest.raises(ValueError, match="rpm must be > 0"):
        dl.excitation_lines_hz(0.0)


def test_mode_energy_reads_the_vehicle_too(car, op):
    """The reading is general: on the vehicle model the shares still sum to 1 per mode and
    the vertical DOFs (off the spring chain from J1) have no referred shape."""
    v = vehicle.model_at(car, op)
    e = lumped.mode_energy(v, 8)
    np.testing.assert_allclose(e.kinetic.sum(axis=0), 1.0)
    np.testing.assert_allclose(e.strain.sum(axis=0), 1.0)
    assert e.dof_names == tuple(v.dof_names) and np.isnan(e.shapes[v.index["zu"]]).all()


def test_free_response_is_the_matrix_exponential():
    m = _toy()
    A, _ = m.state_space([0])
    y0 = np.array([0.01, -0.02, 0.005, 0.3, 0.0, -0.1])
    t = np.array([0.0, 0.013, 0.2, 1.7])
    y = lumped.free_response(m, t, y0)
    for k, tk in enumerate(t):
        np.testing.assert_allclose(y[:, k], sla.expm(A * tk) @ y0, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(lumped.free_response(m, t, y0, [m.state("c", "velocity")]),
                               y[[5]], rtol=1e-12, atol=1e-15)


def _rk4_by_hand(A, B, u, dt, substeps):
    """The classical Runge-Kutta written out on one state at a time: the textbook stages
    (Butcher's tableau of RK4), the input linear between samples."""
    h = dt / substeps
    y = np.zeros(A.shape[0])
    out = [y]
    for k in range(u.shape[1] - 1):
        def f(tau, yy, k=k):
            a = tau / dt
            return A @ yy + B @ ((1 - a) * u[:, k] + a * u[:, k + 1])
        for j in range(substeps):
            tau = j * h
            k1 = f(tau, y)
            k2 = f(tau + h / 2, y + h / 2 * k1)
            k3 = f(tau + h / 2, y + h / 2 * k2)
            k4 = f(tau + h, y + h * k3)
            y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(y)
    return np.array(out).T


def test_rk4_recurrence_is_the_textbook_runge_kutta():
    """simulate_rk4's matrices give the same numbers as the stages applied step by step."""
    m = _toy()
    fs = 500.0
    rng = np.random.default_rng(7)
    u = rng.normal(size=(2, 300))
    ld = lumped.Loading(["a", "c"], fs, u, "noise")
    A, B = m.state_space(["a", "c"])
    for substeps in (1, 3):
        y = lumped.simulate_rk4(m, ld, substeps=substeps)
        ref = _rk4_by_hand(A, B, u, 1 / fs, substeps)
        np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_rk4_converges_at_fourth_order():
    """Halving the Runge-Kutta step divides its error by 2^4: the differences between runs at
    2, 4 and 8 steps per sample (Richardson) shrink 16-fold. (The exact solution of the
    sampled input is not the reference here: both routes integrate the input linear between
    samples, the exact one through the DFT's band-limited interpolant.)"""
    m = _toy()
    fs = 400.0
    t = np.arange(800) / fs
    ld = lumped.Loading(["a"], fs, np.sin(2 * np.pi * 5.0 * t)[None, :], "5 Hz")
    y2, y4, y8 = (lumped.simulate_rk4(m, ld, substeps=n)[2] for n in (2, 4, 8))
    ratio = np.abs(y2 - y4).max() / np.abs(y4 - y8).max()
    assert 14 < ratio < 18, ratio


def test_rk4_default_step_and_the_driveline_against_the_exact_solution(car, model, op):
    """The default substeps keep |lambda| h <= 1 (three for the paper car's 4.1 kHz mode at
    10 kHz); the run from rest equals the exact solution to 1e-4 of the wheel speed."""
    rpm = op.engine_rpm(car)
    exc = engine_spec.excitation(car.engine, rpm)
    ld = dl.engine_loading(car, exc)
    A, _ = model.state_space([model.dofs[0].name])
    lam = np.abs(np.linalg.eigvals(A)).max()
    n = lumped.rk4_substeps(model, ld.fs_hz)
    assert lam / (n * ld.fs_hz) <= 1.0 < lam / ((n - 1) * ld.fs_hz) if n > 1 else True
    y = lumped.simulate_rk4(model, ld)
    y_ss = lumped.periodic_steady_state(model, ld)
    exact = y_ss + lumped.free_response(model, ld.time_s, -y_ss[:, 0])
    w = model.state(dl.wheel(model), "velocity")
    assert np.abs(y[w] - exact[w]).max() < 1e-4 * np.abs(exact[w]).max()


def test_rk4_on_a_model_with_meshes_and_massless_nodes_stays_on_the_steady_state():
    """simulate_rk4 maps back to the physical DOFs (the mesh holds); started on the exact
    periodic steady state of whole periods of a sine it stays on it."""
    from test_lumped_elements import _geared

    m = _geared()
    fs = 20000.0
    t = np.arange(6000) / fs                       # 45 whole periods of 150 Hz
    ld = lumped.Loading(["m"], fs, np.sin(2 * np.pi * 150 * t)[None, :])
    steady = lumped.periodic_steady_state(m, ld)
    y4 = lumped.simulate_rk4(m, ld, y0=steady[:, 0])
    assert y4.shape == steady.shape == (2 * m.n_dof, t.size)
    np.testing.assert_allclose(y4[m.index["g2"]], -y4[m.index["g1"]] / 1.7, atol=1e-14)
    # the displacements (a massless node's velocity is D dF/dt from the samples, a finite
    # difference); the 4.8e-4 gap is the input's interpolation (linear between samples, the
    # DFT's band-limited), the same for solve_ivp at rtol 1e-10 and for 1-10 RK4 substeps
    n = m.n_dof
    np.testing.assert_allclose(y4[:n], steady[:n], atol=1e-3 * np.abs(steady[:n]).max())


def test_rk4_bad_arguments():
    A, B = np.eye(2), np.ones((2, 1))
    with pytest.raises(ValueError, match="substeps"):
        lumped.rk4_recurrence(A, B, 1e-3, 0)
    with pytest.raises(ValueError, match="dt"):
        lumped.rk4_recurrence(A, B, -1.0)
    with pytest.raises(ValueError, match="max_lambda_h"):
        lumped.rk4_substeps(_toy(), 1000.0, max_lambda_h=5.0)
