"""The dynamics stages through the CLI on a synthetic meshing artefact and its real Fourier fit."""

import json

import numpy as np
import pytest
import xarray as xr

from hypoidlab.cli import main
from hypoidlab.config import validate
from hypoidlab.io import read_artefact, variable, write_artefact
from hypoidlab.meshing import KIND, validate_meshing
from hypoidlab.stages import fourier as fourier_stage

LOADS = (100.0, 300.0)


def synthetic_meshing(n_roll=24, z1=10, z2=41):
    """A meshing artefact of the shared schema with smooth mesh-periodic quantities."""
    roll = np.arange(n_roll) * (2 * np.pi / z1) / n_roll
    psi = z1 * roll
    nl = len(LOADS)
    n = np.array([0.35, 0.55, 0.758])
    n = n / np.linalg.norm(n)
    k = np.array([3e8 * (1 + 0.1 * np.cos(psi) + 0.03 * np.sin(2 * psi)) * (1 + 0.05 * i) for i in range(nl)])
    lte = np.array([-(2e-5 + 4e-5 * i) - 3e-5 * np.cos(psi) - 1e-5 * np.sin(3 * psi) for i in range(nl)])
    emf = np.array(LOADS)[:, None] / 0.12 * np.ones((nl, n_roll))
    ced = emf / k
    loa = np.broadcast_to(n, (nl, n_roll, 3)).copy()
    lr = ("load", "roll")
    data = {
        "emf": variable(emf, lr, "N", "equivalent meshing force magnitude"),
        "emf_vector": variable(emf[..., None] * loa, (*lr, "xyz"), "N", "equivalent meshing force vector"),
        "emp": variable(np.full((nl, n_roll, 3), 0.05), (*lr, "xyz"), "m", "equivalent meshing point"),
        "loa": variable(loa, (*lr, "xyz"), "1", "line of action unit vector"),
        "lambda_pinion": variable(np.full((nl, n_roll), 0.03), lr, "m", "rotation radius pinion"),
        "lambda_gear": variable(np.full((nl, n_roll), 0.12), lr, "m", "rotation radius gear"),
        "ute": variable(-1e-5 * np.cos(psi), ("roll",), "rad", "unloaded TE"),
        "lte": variable(lte, lr, "rad", "loaded TE"),
        "ced": variable(ced, lr, "m", "comprehensive elastic deformation"),
        "tvms": variable(k, lr, "N m-1", "time-varying mesh stiffness"),
        "tvms_tangent": variable(k, lr, "N m-1", "tangent mesh stiffness"),
        "pair_force": variable(np.stack([emf, 0 * emf], -1), (*lr, "pair"), "N", "pair force"),
        "contact_ratio": variable(np.full(nl, 1.6), ("load",), "1", "contact ratio"),
    }
    coords = {"load": variable(np.array(LOADS), ("load",), "N m", "gear torque"),
              "roll": variable(roll, ("roll",), "rad", "pinion roll angle"),
              "roll_angle": variable(roll, ("roll",), "rad", "pinion roll angle")}
    w1 = 104.71975511965977
    attrs = dict(z_pinion=z1, z_gear=z2, pinion_axis=np.array([1.0, 0, 0]), gear_axis=np.array([0, 1.0, 0]),
                 pinion_centre=np.zeros(3), gear_centre=np.array([0, 0, 0.03]), reference_pinion_speed=w1,
                 mesh_frequency=z1 * w1 / (2 * np.pi), gear_kind="hypoid", pinion_mass=3.0, gear_mass=12.0,
                 pinion_inertia=0.006, gear_inertia=0.15)
    return validate_meshing(xr.Dataset(data, coords=coords, attrs=attrs))


@pytest.fixture(scope="module")
def artefacts(tmp_path_factory):
    d = tmp_path_factory.mktemp("dyn")
    mesh = synthetic_meshing()
    mpath = write_artefact(mesh, d / "meshing.nc", title="synthetic", stage="test", kind=KIND)
    fp = validate({"meshing": "hypoid", "max_order": 4, "kept_orders": [2]}, "fourier")
    four = fourier_stage.build_dataset(mesh, fp)
    fpath = write_artefact(four, d / "coefficients.nc", title="fourier", stage="fourier", kind="fourier")
    params = {"loads": {"hypoid": list(LOADS)}, "transient": 30, "sampled": 20,
              "integrator": {"rtol": 1e-7, "atol": 1e-9, "lle_settle": 5},
              "sweeps": {"omega": {"range": {"start": 0.2, "stop": 1.8, "points": 6}, "chunks": 2},
                         "regime": {"omega": {"start": 0.3, "stop": 1.5, "points": 3},
                                    "zeta": {"start": 0.02, "stop": 0.1, "points": 2}, "chunks": 1}},
              "response": {"omega_h": [0.23, 0.9], "order": 4, "history_periods": 4, "points_per_period": 32}}
    return d, str(mpath), str(fpath), json.dumps(params)


def _model_args(art, load="300", order="2"):
    _, m, f, p = art
    return ["--params", p, "--meshing", m, "--fourier", f, "--load", load, "--order", order]


@pytest.fixture(scope="module")
def omega_chunks(artefacts):
    """The two chunks of the omega sweep (order 2 at 300 N m) and their gathered sweep, written by
    the CLI."""
    d = artefacts[0]
    outs = []
    for c in (0, 1):
        out = str(d / f"omega_c{c}.nc")
        assert main(["dynamics-sweep", *_model_args(artefacts), "--sweep", "omega", "--chunk", str(c),
                     "--out", out]) == 0
        outs.append(out)
    gathered = str(d / "omega.nc")  # the chunks given in any order
    assert main(["dynamics-gather", "--params", artefacts[3], "--chunks", outs[1], outs[0],
                 "--out", gathered]) == 0
    return outs, gathered


def test_sweep_chunks_gather_and_classify(artefacts, omega_chunks, capsys):
    d = artefacts[0]
    outs, gathered = omega_chunks
    ds = read_artefact(gathered, kind="dynamics-sweep")
    assert ds.sizes["point"] == 6 and list(ds["pass"].values) == ["up", "down", "fresh"]
    np.testing.assert_allclose(ds["value"].values, np.linspace(0.2, 1.8, 6))
    assert np.all(ds["status"].values == 0)
    assert np.all(np.isfinite(ds["samples"].values)) and ds["samples"].shape[-2:] == (20, 14)
    # x_n is δ/b_c of the stored states
    s = ds["samples"].values
    n = np.asarray(ds.attrs["line_of_action"])
    np.testing.assert_allclose(ds["x_n"].values, (s[..., 0:3] - s[..., 3:6]) @ n + s[..., 6], rtol=1e-12)
    assert set(np.unique(ds["response_class"].values)) <= {0, 1, 2}
    # the first point of each chunk: the up pass starts from the fresh condition -> equal results
    for i0 in (0, 3):
        np.testing.assert_array_equal(ds["samples"].values[0, i0], ds["samples"].values[2, i0])
    # the stiffness mean and order come from the Fourier artefact (order 2 of the synthetic k)
    assert ds.attrs["tvms_order"] == 2
    np.testing.assert_allclose(ds.attrs["k_cos_relative"], [0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(ds.attrs["k_sin_relative"], [0.0, 0.03], atol=1e-12)
    # a chunk run with other settings (another mesh damping ratio) is not joined to these
    other = dict(json.loads(artefacts[3]), zeta=0.1)
    odd = str(d / "omega_c1_zeta0.1.nc")
    assert main(["dynamics-sweep", *_model_args(artefacts), "--sweep", "omega", "--chunk", "1",
                 "--params", json.dumps(other), "--out", odd]) == 0
    capsys.readouterr()
    assert main(["dynamics-gather", "--params", artefacts[3], "--chunks", outs[0], odd,
                 "--out", str(d / "mixed.nc")]) == 2
    assert "chunks of different hypoidlab_config_sha256" in capsys.readouterr().err
    assert not (d / "mixed.nc").exists()
    # nor one integrated from another meshing/Fourier pair (its provenance names other inputs)
    foreign = read_artefact(outs[1])
    foreign.attrs["hypoidlab_inputs_sha256"] = json.dumps(["0" * 64, "1" * 64])
    foreign.to_netcdf(d / "omega_c1_foreign.nc")
    assert main(["dynamics-gather", "--params", artefacts[3], "--chunks", outs[0],
                 str(d / "omega_c1_foreign.nc"), "--out", str(d / "mixed.nc")]) == 2
    assert "chunks of different hypoidlab_inputs_sha256" in capsys.readouterr().err
    assert not (d / "mixed.nc").exists()


def test_regime_map_and_response(artefacts):
    d = artefacts[0]
    out = str(d / "regime_c0.nc")
    assert main(["dynamics-sweep", *_model_args(artefacts, order="selected"), "--sweep", "regime",
                 "--chunk", "0", "--out", out]) == 0
    assert main(["dynamics-gather", "--params", artefacts[3], "--chunks", out,
                 "--out", str(d / "regime.nc")]) == 0
    ds = read_artefact(d / "regime.nc", kind="dynamics-sweep")
    assert ds["response_class"].shape == (2, 3)
    # the map sets ζ at every point: the nominal ζ is not read (same artefact, same config hash)
    assert "zeta_nominal" not in ds.attrs and "mesh_damping" not in ds.attrs
    other = str(d / "regime_c0_zeta0.1.nc")
    assert main(["dynamics-sweep", *_model_args(artefacts, order="selected"), "--sweep", "regime",
                 "--chunk", "0", "--params", json.dumps(dict(json.loads(artefacts[3]), zeta=0.1)),
                 "--out", other]) == 0
    a, b = read_artefact(out), read_artefact(other)
    np.testing.assert_array_equal(a["samples"].values, b["samples"].values)
    assert a.attrs["hypoidlab_config_sha256"] == b.attrs["hypoidlab_config_sha256"]
    resp = str(d / "response.nc")
    assert main(["dynamics-response", *_model_args(artefacts, order="4"), "--out", resp]) == 0
    r = read_artefact(resp, kind="dynamics-response")
    assert r["x_n"].shape == (2, 4 * 32) and r["spectrum"].shape == (2, 4 * 32 // 2 + 1)
    # the spectrum peaks at a mesh-order line (periodic response), the history is finite
    k = int(np.argmax(r["spectrum"].values[1, 1:])) + 1
    assert r["mesh_order"].values[k] == pytest.approx(round(r["mesh_order"].values[k]))
    assert np.all(np.isfinite(r["history"].values))
    # mesh_cycles counts from the start of the history window: the last 4 of 30 + 20 periods and
    # of any extension of an unresolved response (tau counts from the start of the integration)
    for i, w in enumerate(r["omega_h"].values):
        start = 30 + 20 + int(r["extended_periods"].values[i]) - 4
        np.testing.assert_allclose(r["tau"].values[i], (start + r["mesh_cycles"].values) * 2 * np.pi / w,
                                   rtol=1e-12)
    # the Poincaré samples (x_n and its rate, once per period) are the dense history at the ends
    # of its periods: two outputs of the integrator (event-located samples, dense output) agree
    ends = np.flatnonzero(np.isclose(r["mesh_cycles"].values, np.round(r["mesh_cycles"].values)))
    last = r.sizes["sample"] - 4 + np.round(r["mesh_cycles"].values[ends]).astype(int) - 1
    for hist, samp in (("x_n", "x_n_poincare"), ("x_n_rate", "x_n_poincare_rate")):
        np.testing.assert_allclose(r[hist].values[:, ends], r[samp].values[:, last], rtol=1e-6, atol=1e-9)


def test_missing_load_and_bad_order_are_clear_errors(artefacts, capsys):
    d = artefacts[0]
    rc = main(["dynamics-sweep", *_model_args(artefacts, load="500"), "--sweep", "omega", "--chunk", "0",
               "--out", str(d / "x.nc")])
    assert rc == 2
    err = capsys.readouterr().err
    assert "500" in err and "available: 100, 300" in err
    rc = main(["dynamics-sweep", *_model_args(artefacts, order="9"), "--sweep", "omega", "--chunk", "0",
               "--out", str(d / "x.nc")])
    assert rc == 2 and "order 9" in capsys.readouterr().err
    rc = main(["dynamics-sweep", *_model_args(artefacts), "--sweep", "omega", "--chunk", "5",
               "--out", str(d / "x.nc")])
    assert rc == 2 and "--chunk 5" in capsys.readouterr().err
    assert not (d / "x.nc").exists()
    # a meshing artefact the Fourier artefact was not fitted to (stiffness 1 % higher)
    other = synthetic_meshing()
    other["tvms"] = other["tvms"] * 1.01
    odd = write_artefact(other, d / "meshing_other.nc", title="synthetic", stage="test", kind=KIND)
    _, _, f, p = artefacts
    rc = main(["dynamics-sweep", "--params", p, "--meshing", str(odd), "--fourier", f, "--load", "300",
               "--order", "2", "--sweep", "omega", "--chunk", "0", "--out", str(d / "x.nc")])
    assert rc == 2 and "not fitted to this meshing artefact: mean TVMS at 300 N m" in capsys.readouterr().err
    assert not (d / "x.nc").exists()


def test_selected_order_reuses_an_integer_order_run(artefacts, omega_chunks):
    """'selected' = order n for k and e -> the workflow gathers the order-n chunks, relabelled."""
    from hypoidlab.stages.dynamics_sweep import alias_order

    d, _, fpath, params = artefacts
    four = read_artefact(fpath, kind="fourier")
    # synthetic k has harmonics 1, 2 (selected 2); the TE 1 and 3 (selected 3): no alias
    assert list(four["tvms_selected_order"].values) == [2, 2]
    assert list(four["lte_selected_order"].values) == [3, 3]
    assert alias_order(fpath, 300.0, ["2", "4", "selected"]) == "selected"
    same = four.copy()
    same["lte_selected_order"] = same["lte_selected_order"] * 0 + 2
    spath = write_artefact(same, d / "coefficients_same.nc", title="fourier", stage="test", kind="fourier")
    assert alias_order(spath, 300.0, ["2", "4"]) == "2"
    assert alias_order(spath, 300.0, ["4"]) == "selected"
    with pytest.raises(Exception, match="available: 100, 300"):
        alias_order(spath, 500.0, ["2"])
    chunks, _ = omega_chunks
    out = str(d / "omega_selected.nc")
    assert main(["dynamics-gather", "--params", params, "--chunks", *chunks, "--order", "selected",
                 "--out", out]) == 0
    ds = read_artefact(out, kind="dynamics-sweep")
    ref = read_artefact(d / "omega.nc", kind="dynamics-sweep")
    assert ds.attrs["fourier_order"] == "selected" and ds.attrs["same_run_as_order"] == "2"
    np.testing.assert_array_equal(ds["samples"].values, ref["samples"].values)
    np.testing.assert_array_equal(ds["response_class"].values, ref["response_class"].values)
    # only 'selected' may alias, and only chunks with equal k and e orders
    assert main(["dynamics-gather", "--params", params, "--chunks", *chunks, "--order", "4",
                 "--out", str(d / "bad.nc")]) == 2
    assert not (d / "bad.nc").exists()


def test_poincare_phase_of_the_config_reaches_the_model(artefacts):
    """``dynamics.phase`` (ψ0 of the Poincaré times) is applied: it is recorded and moves the samples."""
    from hypoidlab.dynamics.model import P_PHASE
    from hypoidlab.stages.dynamics_sweep import load_model
    _, m, f, p = artefacts
    params = validate(json.loads(p), "dynamics")
    samples = []
    for phase in (0.0, 0.7):
        _, dm, _ = load_model({**params, "phase": phase}, m, f, 300.0, "2")
        assert dm.p[P_PHASE] == phase
        out = str(artefacts[0] / f"phase_{phase}.nc")
        pj = json.dumps({**json.loads(p), "phase": phase})
        assert main(["dynamics-sweep", "--params", pj, "--meshing", m, "--fourier", f, "--load", "300",
                     "--order", "2", "--sweep", "omega", "--chunk", "0", "--out", out]) == 0
        ds = read_artefact(out, kind="dynamics-sweep-chunk")
        assert ds.attrs["poincare_phase"] == phase
        samples.append(ds["x_n"].values)
    assert np.abs(samples[1] - samples[0]).max() > 1e-3 * np.abs(samples[0]).max()


@pytest.mark.parametrize("source, doubled", [("unloaded", False), ("loaded", True)])
def test_quasi_static_response_and_the_te_source(source, doubled):
    """Quasi-statically the mesh equation k(ψ)(δ − e(ψ)) = F_0 gives δ = e + F_0/k. With e from the
    unloaded TE and the secant TVMS that is the LTCA's loaded TE (−λ_g lte); with e from the loaded
    TE (the paper's excitation) the elastic deflection F_0/k = ced is counted twice."""
    from hypoidlab.dynamics.model import build_model

    mesh = synthetic_meshing()
    lam = float(mesh["lambda_gear"].values[0, 0])
    ute = mesh["ute"].values
    mesh["lte"].values[:] = ute[None, :] - mesh["ced"].values / lam  # lte = ute − θ, ced = λ_g θ
    fp = validate({"meshing": "hypoid", "max_order": 8, "kept_orders": [2]}, "fourier")
    four = fourier_stage.build_dataset(mesh, fp)
    params = validate({"te_excitation": source}, "dynamics")
    psi = 10 * mesh["roll"].values
    for il, load in enumerate(LOADS):
        m = build_model(mesh, four, load, 8, params)
        j = np.arange(1, m.e_cos.size + 1)
        e = m.e_cos @ np.cos(np.outer(j, psi)) + m.e_sin @ np.sin(np.outer(j, psi))
        jk = np.arange(1, m.k_cos.size + 1)
        k = m.k_mean * (1 + m.k_cos @ np.cos(np.outer(jk, psi)) + m.k_sin @ np.sin(np.outer(jk, psi)))
        delta = e + m.f0 / k  # the quasi-static mesh approach, mean TE term not excited
        target = -lam * mesh["lte"].values[il]
        ced = mesh["ced"].values[il]
        fluct = delta - delta.mean(), target - target.mean()
        if doubled:
            np.testing.assert_allclose(fluct[0], fluct[1] + ced - ced.mean(), atol=1e-3 * np.ptp(ced))
            assert np.ptp(fluct[0] - fluct[1]) > 0.5 * np.ptp(ced)
        else:
            np.testing.assert_allclose(fluct[0], fluct[1], atol=1e-3 * np.ptp(ced))


def test_no_impact_record_is_period_one_whatever_its_transient():
    # in contact the Poincaré map is affine: a flip mode μ = −0.997 still decaying after the
    # transient repeats after 2 samples to 1e-6 while x_{j+1} − x_j is still 4e-6 (the 100 N m
    # regime-map point at ζ = 0.005, ω_h = 1.44 of the study); with impacts the period stands
    from hypoidlab.dynamics.analysis import classify_point

    cls = {"lle_tol": 0.005, "period_tol": 1e-6, "relaxed_tol": 1e-3, "k_threshold": 0.5}
    j = np.arange(200)
    mode = 2e-6 * (-0.997) ** j
    x_n = 1.5 + mode
    states = np.column_stack([0.2 + 0.5 * mode, np.full(200, -0.1)])
    args = (x_n, states, -0.006, 0)
    # δ between 1.4 and 1.6 b_c against a half backlash of 1 b_c: always in contact
    assert classify_point(*args, 1.4, 1.6, 1.0, cls) == (0, 1, 0)
    # the same samples with a loss of contact (δ down to 0.5 b_c) keep the period of the test
    assert classify_point(*args, 0.5, 1.6, 1.0, cls) == (0, 2, 1)
