"""Fourier fits, order selection and the `fourier` stage on synthetic meshing artefacts."""

import csv
import json

import numpy as np
import pytest

from hypoidlab import fourier
from hypoidlab.cli import main
from hypoidlab.config import ConfigError
from hypoidlab.io import ArtefactError, read_artefact, write_artefact
from hypoidlab.meshing import VARIABLES, build_meshing, mesh_period

TWO_PI = 2 * np.pi


def uniform_phase(n, offset=0.0):
    return offset + TWO_PI * np.arange(n) / n


def series(phase, mean, a, b):
    i = np.arange(1, len(a) + 1)
    return mean + np.cos(np.multiply.outer(phase, i)) @ a + np.sin(np.multiply.outer(phase, i)) @ b


A3 = np.array([0.30, -0.12, 0.05])
B3 = np.array([-0.20, 0.08, 0.03])


# ---------------------------------------------------------------------------------------- fits

@pytest.mark.parametrize("offset", [0.0, 0.37])
def test_exact_recovery_uniform(offset):
    psi = uniform_phase(40, offset)
    y = series(psi, 2.5, A3, B3)
    fit = fourier.fit_fourier(psi, y, 3)
    assert abs(fit.mean - 2.5) < 1e-10
    np.testing.assert_allclose(fit.cos, A3, atol=1e-10, rtol=0)
    np.testing.assert_allclose(fit.sin, B3, atol=1e-10, rtol=0)
    assert fit.r2 > 1 - 1e-12 and fit.rms < 1e-12
    # a higher order recovers the same coefficients and zero extra harmonics
    fit6 = fourier.fit_fourier(psi, y, 6)
    np.testing.assert_allclose(fit6.cos, np.r_[A3, 0, 0, 0], atol=1e-10, rtol=0)
    np.testing.assert_allclose(fit6.sin, np.r_[B3, 0, 0, 0], atol=1e-10, rtol=0)


def test_exact_recovery_nonuniform_large_scale():
    rng = np.random.default_rng(1)
    psi = np.sort(rng.uniform(0, TWO_PI, 30))
    a, b = 1e8 * A3, 1e8 * B3
    y = series(psi, 3e9, a, b)
    fit = fourier.fit_fourier(psi, y, 3)
    assert abs(fit.mean - 3e9) < 1e-10 * 3e9
    np.testing.assert_allclose(fit.cos, a, atol=1e-10 * 1e8, rtol=0)
    np.testing.assert_allclose(fit.sin, b, atol=1e-10 * 1e8, rtol=0)


def test_least_squares_equals_dft_on_uniform_samples():
    rng = np.random.default_rng(2)
    psi = uniform_phase(33, offset=-0.8)
    y = rng.normal(size=33)  # not a finite series: the coefficients are still the DFT ones
    for n in (1, 5, 16):
        fit = fourier.fit_fourier(psi, y, n)
        m, ca, cb = fourier.dft_coefficients(psi, y, n)
        assert abs(m - fit.mean) < 1e-12
        np.testing.assert_allclose(ca, fit.cos, atol=1e-12, rtol=0)
        np.testing.assert_allclose(cb, fit.sin, atol=1e-12, rtol=0)
        assert fourier.dft_deviation(psi, y, fit) < 1e-12


def test_r2_adjusted_r2_rms_against_direct_formulas():
    rng = np.random.default_rng(3)
    psi = uniform_phase(25)
    y = series(psi, 1.0, A3, B3) + 0.05 * rng.normal(size=25)
    fit = fourier.fit_fourier(psi, y, 2)
    res = y - fit(psi)
    r2 = 1 - np.sum(res**2) / np.sum((y - y.mean()) ** 2)
    assert fit.r2 == pytest.approx(r2, rel=1e-12)
    assert fit.adj_r2 == pytest.approx(1 - (1 - r2) * 24 / (25 - 5), rel=1e-12)
    assert fit.rms == pytest.approx(np.sqrt(np.mean(res**2)), rel=1e-12)
    assert fit.adj_r2 < fit.r2 < 1
    # no degrees of freedom left: adjusted R² undefined, R² = 1 (interpolation)
    full = fourier.fit_fourier(psi, y, 12)
    assert np.isnan(full.adj_r2) and full.r2 == pytest.approx(1.0, abs=1e-12)


def test_amplitude_phase_convention():
    a, b = np.array([0.3, -0.5, 0.0]), np.array([0.4, -0.2, -1.0])
    amp, phi = fourier.amplitude_phase(a, b)
    x = np.linspace(0, TWO_PI, 50)
    for i in range(3):
        np.testing.assert_allclose(a[i] * np.cos((i + 1) * x) + b[i] * np.sin((i + 1) * x),
                                   amp[i] * np.sin((i + 1) * x + phi[i]), atol=1e-14)
    assert amp[0] == pytest.approx(0.5)


def test_time_derivatives_against_finite_differences():
    omega = 2 * np.pi * 350.0  # mesh circular frequency, rad/s
    t = np.linspace(0, 3 / 350, 7)
    h = 1e-7 / 350
    f = lambda tt, d=0: fourier.evaluate(2.0, A3, B3, omega * tt, derivative=d, omega=omega)  # noqa: E731
    d1 = (f(t + h) - f(t - h)) / (2 * h)
    h2 = 1e-4 / 350  # larger step for the second difference (round-off)
    d2 = (f(t + h2) - 2 * f(t) + f(t - h2)) / h2**2
    np.testing.assert_allclose(f(t, 1), d1, rtol=1e-6, atol=1e-6 * omega)
    np.testing.assert_allclose(f(t, 2), d2, rtol=1e-5, atol=1e-5 * omega**2)
    # analytic check of a single harmonic
    np.testing.assert_allclose(fourier.evaluate(0.0, [0.0, 1.0], [0.0, 0.0], 0.3, 1, omega),
                               -2 * omega * np.sin(0.6), rtol=1e-14)


# ------------------------------------------------------------------------------ order selection

def three_harmonic_r2(n_samples=64, noise=0.0):
    psi = uniform_phase(n_samples)
    y = series(psi, 1.0, A3, B3)
    if noise:
        y = y + noise * np.random.default_rng(4).normal(size=n_samples)
    fits = fourier.fit_orders(psi, y, 10)
    return np.array([f.r2 for f in fits]), np.array([f.adj_r2 for f in fits])


def test_three_harmonic_signal_selects_three():
    r2, adj = three_harmonic_r2()
    assert r2[1] < 0.999 <= r2[2]
    assert fourier.select_order(r2, adj, "r2_threshold", 0.999) == (3, True)


def test_threshold_is_inclusive_and_monotone():
    r2, adj = three_harmonic_r2()
    assert fourier.select_order(r2, adj, "r2_threshold", r2[1]) == (2, True)  # R² == threshold
    assert fourier.select_order(r2, adj, "r2_threshold", np.nextafter(r2[1], 2))[0] == 3
    assert fourier.select_order(r2, adj, "r2_threshold", r2[0])[0] == 1


def test_unreached_threshold_falls_back_and_flags():
    # a square wave never reaches R² = 0.999 with 10 harmonics; it has odd harmonics only, so
    # the 10th adds nothing and costs a degree of freedom: the adjusted R² peaks at 9
    psi = uniform_phase(128)
    y = np.where(np.sin(psi) >= 0, 1.0, 0.0)
    fits = fourier.fit_orders(psi, y, 10)
    r2 = np.array([f.r2 for f in fits])
    adj = np.array([f.adj_r2 for f in fits])
    assert r2.max() < 0.999
    assert fourier.select_order(r2, adj, "r2_threshold", 0.999) == (9, False)
    assert fourier.select_order(r2, adj, "r2_threshold", 0.999, "max_order") == (10, False)
    with pytest.raises(fourier.FourierError, match="unknown order-selection fallback 'bic'"):
        fourier.select_order(r2, adj, "r2_threshold", 0.999, "bic")


def test_fallback_does_not_fit_the_noise():
    # three harmonics plus 1 % noise (1 − R² ≈ 1.2e-3 at n = 3, 0.9e-3 at 10): a threshold the
    # noise puts out of reach takes the 3 true harmonics, not the 7 noise harmonics after them
    r2, adj = three_harmonic_r2(noise=0.01)
    assert r2.max() < 0.99999
    assert fourier.select_order(r2, adj, "r2_threshold", 0.99999) == (3, False)
    assert fourier.select_order(r2, adj, "r2_threshold", 0.99999, "max_order") == (10, False)


def test_adjusted_r2_rule_with_noise():
    r2, adj = three_harmonic_r2(noise=0.01)
    assert fourier.select_order(r2, adj, "adjusted_r2_max", 0.999) == (3, False)
    assert fourier.select_order(r2, adj, "adjusted_r2_max", 0.998) == (3, True)
    # more harmonics fit noise: R² keeps growing, adjusted R² is penalised
    assert np.all(np.diff(r2) >= -1e-15)
    assert np.all(adj[3:] < adj[2])
    with pytest.raises(fourier.FourierError, match="unknown order-selection rule"):
        fourier.select_order(r2, adj, "aic")


# ------------------------------------------------------------------------------------- guards

def test_too_high_order_is_refused():
    psi = uniform_phase(9)
    with pytest.raises(fourier.FourierError, match=r"order 5 needs 2n\+1 = 11 .* 9 samples"):
        fourier.fit_fourier(psi, np.ones(9), 5)
    fourier.fit_fourier(psi, np.ones(9), 4)  # 2n+1 == N is allowed


def test_rank_deficient_phases_refused():
    psi = np.tile([0.0, np.pi], 5)  # only two distinct phases
    with pytest.raises(fourier.FourierError, match="rank"):
        fourier.fit_fourier(psi, np.cos(psi), 2)


def test_bad_samples_refused():
    psi = uniform_phase(12)
    y = np.ones(12)
    y[3] = np.nan
    with pytest.raises(fourier.FourierError, match="finite"):
        fourier.fit_fourier(psi, y, 2)
    with pytest.raises(fourier.FourierError, match="equal length"):
        fourier.fit_fourier(psi, np.ones(11), 2)
    with pytest.raises(fourier.FourierError, match="uniformly spaced"):
        fourier.dft_coefficients(psi ** 1.1, np.ones(12), 2)


# -------------------------------------------------------------------------------------- stage

Z1 = 10
LOADS = (500.0, 1000.0, 2000.0)
K_A = {500.0: [0.08e8, 0.02e8, 0.01e8], 1000.0: [0.1e8, -0.03e8, 0.005e8], 2000.0: [0.12e8, 0.0, 0.0]}
K_B = {500.0: [-0.05e8, 0.01e8, 0.004e8], 1000.0: [0.06e8, 0.01e8, -0.002e8], 2000.0: [0.0, 0.0, 0.0]}


A6 = 1e-6 * np.array([8.0, -3.0, 1.5, 0.6, 0.3, 0.15])
B6 = 1e-6 * np.array([2.0, 1.0, -0.8, 0.4, -0.2, 0.1])


def synthetic_meshing(n_roll=40, roll_start=0.0):
    roll = roll_start + np.linspace(0.0, mesh_period(Z1), n_roll, endpoint=False)
    psi = Z1 * roll
    shapes = {"load": len(LOADS), "roll": n_roll, "pair": 3, "xyz": 3}
    data = {name: np.ones([shapes[d] for d in dims]) for name, (dims, _, _) in VARIABLES.items()}
    data["tvms"] = np.stack([series(psi, 3e8 + 1e5 * t, np.array(K_A[t]), np.array(K_B[t]))
                             for t in LOADS])
    # LTE: a 6-harmonic series (rad), mean growing with load
    data["lte"] = np.stack([series(psi, -1e-8 * t, A6 * t / 1000, B6) for t in LOADS])
    data["lambda_gear"] = np.full((len(LOADS), n_roll), 0.09)
    data["lambda_pinion"] = np.full((len(LOADS), n_roll), 0.02)
    attrs = dict(z_pinion=Z1, z_gear=41, pinion_axis=[1.0, 0, 0], gear_axis=[0, 1.0, 0],
                 pinion_centre=[0, 0, 0.038], gear_centre=[0.0, 0, 0],
                 reference_pinion_speed=2 * np.pi * 50, mesh_frequency=500.0, gear_kind="hypoid",
                 pinion_mass=5.0, gear_mass=40.0, pinion_inertia=0.01, gear_inertia=1.0)
    return build_meshing(LOADS, roll, data, attrs)


def run_stage(tmp_path, ds, **params):
    src = tmp_path / "meshing.nc"
    write_artefact(ds, src, title="synthetic meshing", stage="test", kind="meshing")
    out = tmp_path / "fourier" / "coefficients.nc"
    argv = ["fourier", "--params", json.dumps({"max_order": 8, **params}), "--meshing", str(src),
            "--out", str(out), "--tvms-csv", str(tmp_path / "fourier" / "tvms_coefficients.csv"),
            "--lte-csv", str(tmp_path / "fourier" / "lte_coefficients.csv")]
    return main(argv), out


def read_csv(path):
    with open(path) as fh:
        return list(csv.reader(fh))


def test_stage_on_synthetic_meshing(tmp_path):
    rc, out = run_stage(tmp_path, synthetic_meshing())
    assert rc == 0
    ds = read_artefact(out, kind="fourier")
    assert ds["tvms_cos"].dims == ("load", "order", "harmonic")
    assert ds.sizes["order"] == ds.sizes["harmonic"] == 8
    assert ds["tvms_cos"].attrs["units"] == "N m-1" and ds["lte_sin"].attrs["units"] == "rad"
    # 2000 N m has a pure 1st harmonic; the others need 3 harmonics
    assert ds["tvms_selected_order"].values.tolist() == [3, 3, 1]
    # the 6-harmonic LTE: the 6th harmonic holds less than 1e-3 of its variance
    assert ds["lte_selected_order"].values.tolist() == [5, 5, 5]
    assert ds["tvms_threshold_met"].values.tolist() == ds["lte_threshold_met"].values.tolist() == [1, 1, 1]
    for l, t in enumerate(LOADS):
        np.testing.assert_allclose(ds["tvms_cos"].values[l, 7, :3], K_A[t], atol=1e-10 * 3e8)
        np.testing.assert_allclose(ds["tvms_sin"].values[l, 7, :3], K_B[t], atol=1e-10 * 3e8)
        np.testing.assert_allclose(ds["tvms_mean"].values[l, :], 3e8 + 1e5 * t, rtol=1e-12)
        np.testing.assert_allclose(ds["tvms_cos"].values[l, 7, 3:], 0.0, atol=1e-10 * 3e8)
    assert np.all(ds["tvms_dft_deviation"].values < 1e-12)
    # harmonics above the order are zero by construction
    assert np.all(ds["tvms_cos"].values[:, 1, 2:] == 0.0)
    assert ds["kept_orders"].values.tolist() == [2, 8]
    assert float(ds.attrs["mesh_frequency"]) == 500.0
    np.testing.assert_allclose(ds["lambda_gear_mean"].values, 0.09)

    tvms = read_csv(tmp_path / "fourier" / "tvms_coefficients.csv")
    assert tvms[0][:6] == ["load [N m]", "order", "R2", "adj_R2", "rms [N/m]", "k_m [N/m]"]
    assert [r[1] for r in tvms[1:]] == ["3", "3", "1"]
    assert float(tvms[1][6]) == pytest.approx(K_A[500.0][0], rel=1e-7)
    assert tvms[3][8:] == ["", "", "", ""]  # order 1 at 2000 N m: no 2nd/3rd harmonic
    lte = read_csv(tmp_path / "fourier" / "lte_coefficients.csv")
    assert lte[0][5] == "e_m [urad]"
    assert float(lte[2][5]) == pytest.approx(-1e-8 * 1000 * 1e6, rel=1e-7)


def test_stage_order_too_high_for_samples(tmp_path, capsys):
    rc, _ = run_stage(tmp_path, synthetic_meshing(n_roll=12), max_order=8)
    assert rc == 2
    err = capsys.readouterr().err
    assert "fourier.max_order = 8" in err and "max_order <= 5" in err


def test_stage_refuses_bad_config_and_artefacts(tmp_path, capsys):
    rc, _ = run_stage(tmp_path, synthetic_meshing(), kept_orders=[2, 9])
    assert rc == 2 and "fourier.kept_orders" in capsys.readouterr().err
    rc, _ = run_stage(tmp_path, synthetic_meshing(), selection={"r2_threshold": 1.5})
    assert rc == 2 and "r2_threshold" in capsys.readouterr().err
    ds = synthetic_meshing().drop_vars("lte")
    rc, _ = run_stage(tmp_path, ds)
    assert rc == 2 and "missing variable 'lte'" in capsys.readouterr().err
    ds = synthetic_meshing()
    roll = ds["roll"].values.copy()
    roll[5] += 1e-4
    ds = ds.assign_coords(roll=("roll", roll, ds["roll"].attrs), roll_angle=("roll", roll, ds["roll"].attrs))
    rc, _ = run_stage(tmp_path, ds)
    assert rc == 2 and "not uniformly spaced" in capsys.readouterr().err
    ds = synthetic_meshing()
    roll = np.linspace(0.0, mesh_period(Z1), ds.sizes["roll"])  # end point included: not periodic
    ds = ds.assign_coords(roll=("roll", roll, ds["roll"].attrs), roll_angle=("roll", roll, ds["roll"].attrs))
    rc, _ = run_stage(tmp_path, ds)
    assert rc == 2 and "not one mesh cycle" in capsys.readouterr().err
    ds = synthetic_meshing()
    ds.attrs["mesh_frequency"] = 400.0
    rc, _ = run_stage(tmp_path, ds)
    assert rc == 2 and "mesh_frequency" in capsys.readouterr().err


def test_check_params_direct():
    p = {"max_order": 4, "kept_orders": [2], "selection": {"rule": "r2_threshold", "r2_threshold": 0.9}}
    fourier.check_params(p, 9)
    with pytest.raises(ConfigError, match="max_order <= 3"):
        fourier.check_params(p, 8)
    with pytest.raises(ConfigError, match=r"8 roll positions \(hypoid.ltca.n_roll\)"):
        fourier.check_params(p, 8, "hypoid.ltca.n_roll")


def test_stage_phase_is_that_of_the_roll_angle(tmp_path):
    """The study's roll grid starts off zero (−0.355 rad in the hypoid artefact): the series is in
    ψ = z1·φ1 of the stored roll angle, so the coefficients come back as generated, for TVMS and
    LTE alike."""
    rc, out = run_stage(tmp_path, synthetic_meshing(roll_start=-0.355))
    assert rc == 0
    ds = read_artefact(out, kind="fourier")
    for l, t in enumerate(LOADS):
        np.testing.assert_allclose(ds["tvms_cos"].values[l, 7, :3], K_A[t], atol=1e-10 * 3e8)
        np.testing.assert_allclose(ds["tvms_sin"].values[l, 7, :3], K_B[t], atol=1e-10 * 3e8)
        np.testing.assert_allclose(ds["lte_cos"].values[l, 7, :6], A6 * t / 1000, atol=1e-12 * 1e-5)
        np.testing.assert_allclose(ds["lte_sin"].values[l, 7, :6], B6, atol=1e-12 * 1e-5)
        np.testing.assert_allclose(ds["lte_mean"].values[l, 7], -1e-8 * t, atol=1e-17)


def test_stage_refuses_the_other_gear_and_leaves_no_table(tmp_path, capsys, monkeypatch):
    """config fourier.meshing must name the pair the artefact holds; a failed netCDF write takes
    the tables already written with it."""
    import xarray as xr

    rc, _ = run_stage(tmp_path, synthetic_meshing(), meshing="spur")
    assert rc == 2 and "a hypoid pair, config fourier.meshing says 'spur'" in capsys.readouterr().err
    assert not (tmp_path / "fourier").exists()

    def full_disk(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full_disk)  # the input is written already
    out = tmp_path / "fourier"
    rc = main(["fourier", "--params", "{}", "--meshing", str(tmp_path / "meshing.nc"), "--out",
               str(out / "c.nc"), "--tvms-csv", str(out / "k.csv"), "--lte-csv", str(out / "e.csv")])
    assert rc == 1 and "No space left on device" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == []


def test_stage_reads_only_meshing_kind(tmp_path, capsys):
    ds = synthetic_meshing()
    src = tmp_path / "other.nc"
    write_artefact(ds, src, title="x", stage="test", kind="hypoid-tca")
    with pytest.raises(ArtefactError, match="expected a 'meshing' artefact"):
        read_artefact(src, kind="meshing")
    rc = main(["fourier", "--params", "{}", "--meshing", str(src), "--out", str(tmp_path / "o.nc"),
               "--tvms-csv", str(tmp_path / "a.csv"), "--lte-csv", str(tmp_path / "b.csv")])
    assert rc == 2 and "expected a 'meshing' artefact" in capsys.readouterr().err


def test_figures_from_stage_output(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from hypoidlab.plotting import fourier as fplot

    mesh = synthetic_meshing()
    rc, out = run_stage(tmp_path, mesh)
    assert rc == 0
    coeffs = read_artefact(out, kind="fourier")
    assert fplot.select_loads(coeffs, [LOADS[0], LOADS[2], LOADS[0]]) == [0, 2]
    with pytest.raises(ArtefactError, match=r"load 480 N m is not in the artefact.*fourier.plot_loads"):
        fplot.select_loads(coeffs, [480.0])  # never the nearest stored load
    assert fplot.shown_orders(coeffs, "tvms", 0) == ([2, 3, 8], 3)
    fig = fplot.plot_fits(mesh, coeffs, "tvms", [500.0])
    ax = fig.axes[0]
    assert len(ax.lines) == 4  # data + orders 2, 3 (selected), 8
    # the order-8 curve passes through the data (exact 3-harmonic synthetic signal)
    psi = Z1 * mesh["roll"].values
    np.testing.assert_allclose(fplot.series_curve(coeffs, "tvms", 0, 8, psi), mesh["tvms"].values[0],
                               rtol=1e-12)
    fig = fplot.plot_r2(coeffs)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 2 * len(LOADS) + 1
    matplotlib.pyplot.close("all")
