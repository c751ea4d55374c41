"""Unloaded TCA of the hypoid pair: exact conjugate (TE ≡ 0, line contact), local synthesis
meets its design targets, tangency and gap-field methods agree, V-H sensitivity."""

import inspect
from pathlib import Path

import numpy as np
import pytest

from hypoidlab.config import ConfigError
from hypoidlab.geometry.hypoid import machine as M
from hypoidlab.geometry.hypoid import surfaces as S
from hypoidlab.geometry.hypoid import tca as T
from hypoidlab.geometry.hypoid.blank import design_blank, load_case
from hypoidlab.geometry.hypoid.synthesis import design_settings

F3 = Path(__file__).resolve().parents[1] / "config" / "cases" / "iso23509_F3_hypoid.yaml"
ARCSEC = np.pi / (180 * 3600)
TARGETS = {"path_angle": 48.0, "ellipse_length_fraction": 0.2, "te_amplitude": 8.0}


@pytest.fixture(scope="module")
def design():
    pair = M.pair_geometry(design_blank(load_case(F3)))
    d = design_settings(pair, {"pinion": {"method": "synthesis", "synthesize_sides": ["drive"],
                                          "targets": TARGETS}})
    return pair, d


def _grids(pair, gear, pinion, side, n=(17, 25)):
    clearance = pair.pinion.h_fm - pair.gear.h_am
    gg, _, ig = S.flank_grid(gear, pair.gear, "gear", side, *n)
    gp, _, ip = S.flank_grid(pinion, pair.pinion, "pinion", side, *n, u1=S.PINION_TOP_FRACTION,
                             root_lift=clearance,
                             depth_for_lift=pair.pinion.h_fm + pair.pinion.h_am, max_lifts=8)
    return gg, gp, {"gear": ig, "pinion": ip}


def _bounded_tca(pair, side, g, p):
    """TCA of grids g (gear) and p (pinion) on the bounded flanks of the surfaces stage."""
    return T.TCA(pair, side, p, g, bounds=S.working_bounds(pair, g, p))


def test_exact_conjugate_has_zero_te_and_line_contact(design):
    pair, d = design
    side = "drive"
    g, conj = d[side]["gear"], d[side]["pinion_conjugate"]
    bounds = {"gear": S.flank_bounds(g, pair.gear)}
    tca = T.TCA(pair, side, conj, g, bounds=bounds)
    res = tca.run(0.3 * 2 * np.pi / pair.pinion.z, 4)
    ok = np.isfinite(res.te)
    assert ok.sum() >= 5
    assert np.max(np.abs(res.te[ok])) < 0.01 * ARCSEC
    assert np.nanmax(res.residual) < 1e-10
    # line contact: the gap has a zero principal curvature (no finite ellipse)
    a, _b, _, lam = tca.ellipse(res, 4)
    assert lam[0] < 1e-2 * lam[1] and a > 0.5 * (pair.gear.b_toe + pair.gear.b_heel)


def test_synthesized_pinion_meets_design_targets(design):
    pair, d = design
    side = "drive"
    g, p = d[side]["gear"], d[side]["pinion"]
    tca = _bounded_tca(pair, side, g, p)
    pitch = 2 * np.pi / pair.pinion.z
    res = tca.run(1.2 * pitch, 14)
    phi = np.linspace(-pitch, pitch, 257)
    te = T.te_envelope(res.phi1, res.te, pair.pinion.z, phi)
    assert np.all(np.isfinite(te))
    amp = te.max() - te.min()
    assert abs(amp - TARGETS["te_amplitude"] * ARCSEC) < 0.03 * TARGETS["te_amplitude"] * ARCSEC  # 0.25 %
    assert np.all(res.te[np.isfinite(res.te)] <= 1e-12)  # parabola opening downward, vertex at M
    # mean contact point: vertex of the TE parabola, on the gear flank within 1 mm of P
    X0 = tca.solve(np.array(0.0), tca.mean_guess())
    m = T.mean_contact(tca, X0)
    assert np.hypot(m["L"], m["h"]) < 1e-3
    # path direction at the mean point (gear projected plane) within 0.5 deg (measured 0.03 deg)
    Lh = T.projected_coordinates(pair.gear, res.r_gear_body)
    i0 = res.phi1.size // 2
    dv = Lh[i0 + 1] - Lh[i0 - 1]
    dv = dv if dv[1] > 0 else -dv
    assert abs(np.degrees(np.arctan2(dv[1], dv[0])) - TARGETS["path_angle"]) < 0.5
    # contact ellipse at 6.32 um close to the target length
    a, _b, _, lam = tca.ellipse(res, i0)
    assert lam[0] > 0 and abs(2 * a - 0.2 * (pair.gear.b_toe + pair.gear.b_heel)) < 0.5e-3


def test_contact_ellipse_form_converges_at_second_order(design):
    """The gap's quadratic form at the mean point (the contact ellipse) by central differences:
    its eigenvalues converge as h² (successive differences shrink 4× per halving of the step), and
    the default step is within 0.3 % of a 4× finer one (the earlier 0.5 mm was 2 % off on λ_min)."""
    pair, d = design
    g, p = d["drive"]["gear"], d["drive"]["pinion"]
    tca = _bounded_tca(pair, "drive", g, p)
    res = tca.run(1.2 * 2 * np.pi / pair.pinion.z, 14)
    i0 = int(np.argmin(np.abs(res.phi1)))
    h0 = inspect.signature(tca.curvature_form).parameters["h"].default
    lam = {f: np.linalg.eigvalsh(tca.curvature_form(res, i0, h=h0 * f)[0]) for f in (4, 2, 1, 0.5, 0.25)}
    assert np.all(lam[1] > 0)
    ratio = (lam[4] - lam[2]) / (lam[2] - lam[1])
    assert np.all((ratio > 3.5) & (ratio < 4.5)), ratio
    assert np.max(np.abs(lam[1] / lam[0.25] - 1)) < 3e-3


def test_gap_field_agrees_with_tangency_and_vh_signs(design):
    pair, d = design
    side = "drive"
    g, p = d[side]["gear"], d[side]["pinion"]
    gg, gp, bounds = _grids(pair, g, p, side)
    tca = T.TCA(pair, side, p, g, bounds=bounds)
    pitch = 2 * np.pi / pair.pinion.z
    res = tca.run(0.5 * pitch, 6)
    for i in (3, 6, 9):
        assert np.isfinite(res.te[i])
        phi2, point, _ = T.gap_field_contact(gp, gg, tca.p1, tca.p2, res.phi1[i], res.phi2[i])
        assert abs(phi2 - res.phi2[i]) < 0.02 * ARCSEC  # measured 0.005″
        assert np.linalg.norm(point - res.point[i]) < 0.03e-3  # measured 0.01 mm
    # V-H: each assembly error moves the mean contact point (L, h), nearly antisymmetrically in
    # its sign (a component whose first-order shift is small may keep the sign of its quadratic
    # part, so the shift vectors are compared)
    X0 = tca.solve(np.array(0.0), tca.mean_guess())
    vh = T.vh_sensitivity(tca, X0, 0.05e-3, np.radians(0.025))
    for k in range(len(T.ERROR_KINDS)):
        plus, minus = np.array([vh["dL"][k, 0], vh["dh"][k, 0]]), np.array([vh["dL"][k, 1], vh["dh"][k, 1]])
        assert np.all(np.isfinite(plus)) and np.all(np.isfinite(minus))
        assert np.linalg.norm(plus) > 0.1e-3 and np.linalg.norm(minus) > 0.1e-3, T.ERROR_KINDS[k]
        cos = -plus @ minus / (np.linalg.norm(plus) * np.linalg.norm(minus))
        assert cos > 0.9, (T.ERROR_KINDS[k], cos)
        assert np.linalg.norm(plus + minus) < 0.5 * max(np.linalg.norm(plus), np.linalg.norm(minus))
    # the mean contact is the vertex of the TE parabola also when an error moves it beyond the
    # first window (dP = +0.05 mm: to -0.28 pitch): the same point from a narrower window; at
    # dP = +0.1 mm the vertex (-0.61 pitch) lies off the bounded flanks and is not taken
    shifted = T.with_errors(tca, T.AssemblyErrors(dP=0.05e-3))
    wide, narrow = T.mean_contact(shifted, X0), T.mean_contact(shifted, X0, frac=0.15)
    assert wide["found"] and narrow["found"]
    assert abs(wide["phi"]) > 0.25 * pitch
    assert not T.mean_contact(T.with_errors(tca, T.AssemblyErrors(dP=0.1e-3)), X0)["found"]
    assert abs(wide["phi"] - narrow["phi"]) < 0.01 * pitch
    assert np.hypot(wide["L"] - narrow["L"], wide["h"] - narrow["h"]) < 0.02e-3


def test_stages_write_consistent_artefacts(tmp_path, monkeypatch, capsys):
    """machine-settings -> surfaces -> tca through the CLI (coarse), artefacts readable and the
    TCA placements identical to the surfaces' ones."""
    import json

    import xarray as xr

    from hypoidlab.cli import main

    params = json.dumps({"gear_grid": {"nu": 7, "nv": 9}, "pinion_grid": {"nu": 7, "nv": 9},
                         "synthesis_iterations": 0,
                         "tca": {"points_per_pitch": 6, "gap_field_points": 1, "ellipse_every": 3}})
    s, f, t = (str(tmp_path / n) for n in ("settings.nc", "surfaces.nc", "tca.nc"))
    assert main(["machine-settings", "--params", params, "--case", str(F3), "--out", s]) == 0
    # the coarse F.3 coast pinion (no synthesis iterations) is gridded on a reduced flank, and says so
    with pytest.warns(RuntimeWarning, match="pinion coast flank: grid reduced after 2 retries"):
        assert main(["surfaces", "--params", params, "--case", str(F3), "--settings", s, "--out", f]) == 0
    assert main(["tca", "--params", params, "--case", str(F3), "--settings", s, "--surfaces", f,
                 "--out", t]) == 0
    with xr.open_dataset(f) as su, xr.open_dataset(t) as tc:
        assert su["pinion_drive_position"].shape == (7, 9, 3)
        pin, gear = T.placements(M.pair_geometry(design_blank(load_case(F3))), "drive")
        assert np.allclose(su["gear_drive_mount"].values, gear.mount)
        assert np.allclose(su["pinion_drive_axis"].values, pin.axis)
        assert abs(float(tc["drive_mean_L"])) < 1e-3 and np.isfinite(float(tc["drive_te_amplitude"]))
        assert np.nanmax(np.abs(tc["coast_te_pair"].values)) < 0.01 * ARCSEC  # conjugate coast flank
        assert float(su["pinion_drive_u_tip"]) == S.PINION_TOP_FRACTION
    bad = json.dumps({"gear_grid": {"nu": 2}})
    assert main(["surfaces", "--params", bad, "--case", str(F3), "--settings", s, "--out", f]) == 2
    # artefacts of another gear are refused, naming the case, before any work
    other = str(tmp_path / "other.nc")
    assert main(["tca", "--params", params, "--case", str(TRUCK), "--settings", s, "--surfaces", f,
                 "--out", other]) == 2
    assert main(["surfaces", "--params", params, "--case", str(TRUCK), "--settings", s, "--out", other]) == 2
    assert "was made from iso23509_F3_hypoid.yaml, not from the case" in capsys.readouterr().err
    # surfaces generated from other settings of the same gear are refused too
    from hypoidlab.io import read_artefact, write_artefact

    s2 = tmp_path / "settings2.nc"
    write_artefact(read_artefact(s), s2, title="the same settings, another file", stage="test",
                   inputs=[F3], kind="hypoid-settings")
    assert main(["tca", "--params", params, "--case", str(F3), "--settings", str(s2), "--surfaces", f,
                 "--out", other]) == 2
    assert "not from the settings artefact" in capsys.readouterr().err
    assert not (tmp_path / "other.nc").exists()
    with xr.open_dataset(t) as tc:  # the analysed mounting is recorded (none here)
        assert [tc.attrs[f"assembly_{k}"] for k in ("dE_m", "dP_m", "dG_m", "dSigma_rad")] == [0.0] * 4
    # a TE envelope with gaps (one pair's contact spans less than a mesh cycle): the amplitude is
    # NaN, not the peak-to-peak of the covered positions; the coarse conjugate coast flank has such
    # gaps (line contact: no tangency solution at most positions)
    with xr.open_dataset(t) as tc:
        assert np.isnan(tc["coast_ute"].values).any() and np.isnan(float(tc["coast_te_amplitude"]))
        assert np.isfinite(tc["drive_ute"].values).all()
    real = T.analyse_side

    def gapped(*a, **k):
        out = real(*a, **k)
        out["te"] = out["te"].copy()
        out["te"][:3] = np.nan
        return out

    monkeypatch.setattr(T, "analyse_side", gapped)
    t2 = tmp_path / "tca_gapped.nc"
    assert main(["tca", "--params", params, "--case", str(F3), "--settings", s, "--surfaces", f,
                 "--out", str(t2)]) == 0
    with xr.open_dataset(t2) as tc:
        assert np.isnan(float(tc["drive_te_amplitude"]))


TRUCK = Path(__file__).resolve().parents[1] / "config" / "cases" / "hypoid_truck.yaml"


@pytest.fixture(scope="module")
def truck_ltca():
    """Synthesised drive flank of the truck case (design targets of the case file, mean contact
    point at mid working depth) on coarse grids, in the hypoid LTCA model with the half-space
    contact compliance only (no bulk compliance: rigid teeth, enough for the unloaded gap field
    and the light-load pattern)."""
    from hypoidlab.contact.boussinesq import flank_influence
    from hypoidlab.contact.hypoid_ltca import HypoidLTCAModel
    from hypoidlab.contact.ltca import MemberCompliance
    from hypoidlab.contact.separation import PairGeometry

    case = load_case(TRUCK)
    pair = M.pair_geometry(design_blank(case))
    d = design_settings(pair, {"pinion": {"method": "synthesis", "synthesize_sides": ["drive"]}},
                        case["design_targets"], iterations=0)["drive"]
    clearance = pair.pinion.h_fm - pair.gear.h_am
    gg, _, _ = S.flank_grid(d["gear"], pair.gear, "gear", "drive", 11, 15)
    gp, _, _ = S.flank_grid(d["pinion"], pair.pinion, "pinion", "drive", 11, 15, u1=S.PINION_TOP_FRACTION,
                            root_lift=clearance, depth_for_lift=pair.pinion.h_fm + pair.pinion.h_am,
                            max_lifts=8)
    pin, gear = T.placements(pair, "drive", phases=T.generator_phases(d["pinion"], d["gear"]))
    geo = PairGeometry(gp, gg, pin, gear)
    n = gp.u.size * gp.v.size
    rigid = [MemberCompliance(np.array([0]), np.zeros((1, n, n)), g.u, g.v) for g in (gp, gg)]
    E, nu = 206e9, 0.3
    model = HypoidLTCAModel(geo, *rigid, flank_influence(gp, E, nu, E, nu, near=1.5),
                            n_pairs=5, phi2_ref=0.0, cutoff=3e-5)
    return case, pair, d, model


def test_truck_gap_field_te_is_the_design_parabola(truck_ltca):
    """Whole-grid (gap-field) unloaded TE of the multi-pair mesh over one cycle: peak-to-peak within
    3 % of the design amplitude (the synthesis meets it within 2 % on the analytic flanks), largest
    at the mean point (the pair transfer happens at the
    transfer points ±π/z1 of the parabola, not at a flank edge)."""
    case, pair, _, model = truck_ltca
    pitch = 2 * np.pi / pair.pinion.z
    phi = np.linspace(-0.5 * pitch, 0.5 * pitch, 21)
    ute = np.array([model.position(float(p), 0.0).ute for p in phi])
    target = case["design_targets"]["te_amplitude"] * ARCSEC
    assert abs(np.ptp(ute) - target) < 0.03 * target
    assert abs(phi[np.argmax(ute)]) <= 0.1 * pitch
    assert min(ute[0], ute[-1]) < ute.max() - 0.75 * target  # both ends of the cycle are transfer points


def test_windowed_rigid_contact_equals_whole_flank_newton(truck_ltca):
    """The rigid TCA steps on windows of nodes around each pair's remembered minimum; it must
    land where the plain Newton over every node of every pair lands (same gear angle to the
    1e-13 m step tolerance, same gaps), whether the windows are fresh (roll order), stale
    (shuffled order) or absent (cold), and with fewer whole-flank evaluations."""
    _, pair, _, model = truck_ltca
    geo = model.geo
    hmax = geo._h_bound  # the step tolerance scale of rigid_gear_angle
    pitch = 2 * np.pi / pair.pinion.z
    phis = np.linspace(-0.5 * pitch, 0.5 * pitch, 11)
    calls = {"n": 0}
    whole = geo.pair_gap

    def counted(*a, **k):
        calls["n"] += 1
        return whole(*a, **k)

    def plain(teeth, phi1, phi2):
        gt = [geo.gear_tooth_for(k, phi1, phi2) for k in teeth]
        for _ in range(50):
            gaps = [counted(k, phi1, phi2, g) for k, g in zip(teeth, gt)]
            step = min(geo._closure(g) for g in gaps)
            phi2 -= step
            if abs(step) * hmax < 1e-13:
                return phi2, gaps
        raise AssertionError("plain Newton did not converge")

    ref = {}
    for phi1 in phis:
        ref[phi1] = plain(model.teeth_at(phi1, 0.0), phi1, model.ratio * phi1)
    plain_calls = calls["n"]
    geo.pair_gap = counted
    try:
        order = np.random.default_rng(3).permutation(phis)
        for name, seq in (("cold", phis), ("roll order", phis), ("shuffled", order)):
            calls["n"] = 0
            for phi1 in seq:
                if name == "cold":
                    geo.forget_warm_start()
                phi2, gaps = geo.rigid_gear_angle(model.teeth_at(phi1, 0.0), phi1, model.ratio * phi1)
                r2, rg = ref[phi1]
                assert abs(phi2 - r2) * hmax < 3e-13, (name, phi1)
                for g, h in zip(gaps, rg):
                    fin = np.isfinite(h.s)
                    assert np.array_equal(np.isfinite(g.s), fin)
                    # interior projections are unique; an edge node's projection onto the edge
                    # curve can depend on the starting point far from contact (mm), not within reach
                    cmp = fin & (~h.edge | (h.s <= model.cutoff))
                    np.testing.assert_allclose(g.s[cmp], h.s[cmp], rtol=0, atol=1e-12)
            if name == "roll order":
                assert calls["n"] <= 1.2 * len(phis) * model.n_pairs  # about one confirmation each
                assert calls["n"] < 0.5 * plain_calls
    finally:
        del geo.pair_gap
        geo.forget_warm_start()


def test_early_stop_leaves_the_hypoid_cell_gaps_unchanged(truck_ltca):
    """On the face-milled flanks (where most normal lines miss the gear flank and end on its
    boundary) the pair gaps and refined cell gaps of the LTCA — rigid position, separations, edge
    and beyond-edge gaps, contact points — are those of the full iteration (``far`` = inf)."""
    _, _, _, model = truck_ltca
    geo = model.geo
    far = geo._far
    phis = (-0.4 * model.pitch, 0.0, 0.3 * model.pitch)
    runs = []
    try:
        for f in (far, np.full_like(far, np.inf)):
            geo._far = f
            geo.forget_warm_start()
            model._phi2_last = None
            runs.append([model.position(phi1, 0.0) for phi1 in phis])
    finally:
        geo._far = far
        geo.forget_warm_start()
    for p1, p2 in zip(*runs):
        assert abs(p1.phi2 - p2.phi2) <= 1e-13
        np.testing.assert_array_equal(p1.node, p2.node)
        for g1, g2 in zip(p1.gaps, p2.gaps):
            np.testing.assert_array_equal(np.isfinite(g1.s), np.isfinite(g2.s))
            np.testing.assert_array_equal(g1.edge, g2.edge)
            np.testing.assert_array_equal(np.isfinite(g1.beyond), np.isfinite(g2.beyond))
            fin, fb = np.isfinite(g1.s), np.isfinite(g1.beyond)
            np.testing.assert_allclose(g1.s[fin], g2.s[fin], rtol=0, atol=1e-12)
            np.testing.assert_allclose(g1.point[fin], g2.point[fin], rtol=0, atol=1e-12)
            np.testing.assert_allclose(g1.beyond[fb], g2.beyond[fb], rtol=0, atol=1e-12)


def test_truck_light_load_contact_at_mean_point_without_edge_contact(truck_ltca):
    from hypoidlab.contact.hypoid_ltca import EDGES, run_hypoid_ltca

    _, pair, d, model = truck_ltca
    res = run_hypoid_ltca(model, [30.0], 8, phi_centre=0.0)
    assert res.edge_force.shape[-1] == len(EDGES)
    assert np.all(res.edge_force == 0.0)
    # the roll position at the mean point (φ1 = 0): contact centre within 2 mm of M (gear plane)
    j = int(np.argmin(np.abs(res.roll.roll)))
    f = res.contact_force[0, j]
    loaded = f > 0  # nodes whose normal line misses the gear flank have no gear point (NaN)
    pts = T.projected_coordinates(pair.gear, res.gear_point_body[j][loaded])
    centre = (f[loaded][:, None] * pts).sum(axis=0) / f[loaded].sum()
    rb, _ = d["gear"].work_point(np.array(d["gear"].meta["s_P"]), np.array(d["gear"].meta["theta_P"]))
    assert np.linalg.norm(centre - T.projected_coordinates(pair.gear, rb)) < 2e-3


def _check_design_targets(pair, side, d, dt, path_target):
    """Tangency TCA of synthesised flanks (bounded by the blank as the grids) against the case's
    design targets, each measured from the TCA: the mean contact point, the vertex of a parabola
    fitted to one pair's TE over +-0.3 pitch and its gear contact point, lies on the flank within
    1 mm of the requested face/profile position (``machine.mean_point_target``); the multi-pair
    TE amplitude within 4 % (measured 0.25 / 1 % on the drive / coast flank); the path direction
    at the mean point (+-0.1 pitch chord) within 0.5 deg (measured 0.03 deg); the contact
    ellipse at 6.32 um 25-30 % of the face width."""
    g, p = d["gear"], d["pinion"]
    tca = _bounded_tca(pair, side, g, p)
    pitch = 2 * np.pi / pair.pinion.z
    res = tca.run(1.2 * pitch, 12)
    ok = np.isfinite(res.te)
    te = T.te_envelope(res.phi1, res.te, pair.pinion.z, np.linspace(-pitch, pitch, 257))
    assert np.all(np.isfinite(te))
    target = dt["te_amplitude"] * ARCSEC
    assert abs(np.ptp(te) - target) < 0.04 * target
    near = ok & (np.abs(res.phi1) <= 0.31 * pitch)
    c2, c1, _ = np.polyfit(res.phi1[near], res.te[near], 2)
    assert c2 < 0
    phi_v = -c1 / (2 * c2)
    X0 = tca.solve(np.array(0.0), tca.mean_guess())
    rv = tca._result(np.array([phi_v]), tca._continue(0.0, X0, phi_v)[None])
    assert tca.inside("gear", rv.r_gear_body)[0] and tca.inside("pinion", rv.r_pinion_body)[0]
    Lh = T.projected_coordinates(pair.gear, rv.r_gear_body[0])
    mcp = dt["mean_contact_point"]
    L_t, h_t = M.mean_point_target(pair, mcp["face"], mcp["profile"])
    assert np.hypot(Lh[0] - L_t, Lh[1] - h_t) < 1e-3
    face, prof = M.flank_fractions(pair, Lh[0], Lh[1])
    assert abs(face - mcp["face"]) < 0.02 and abs(prof - mcp["profile"]) < 0.08
    r3 = tca._result(np.array([-0.1 * pitch, 0.1 * pitch]),
                     np.stack([tca._continue(0.0, X0, f * pitch) for f in (-0.1, 0.1)]))
    dv = np.diff(T.projected_coordinates(pair.gear, r3.r_gear_body), axis=0)[0]
    dv = dv if dv[1] > 0 else -dv
    assert abs(np.degrees(np.arctan2(dv[1], dv[0])) - path_target) < 0.5
    a, _b, _, lam = tca.ellipse(res, int(np.argmin(np.abs(res.phi1))))
    b2 = pair.gear.b_toe + pair.gear.b_heel
    lo, hi = dt["ellipse_length_fraction"]
    assert lam[0] > 0 and lo * b2 <= 2 * a <= hi * b2


def test_truck_tca_meets_design_targets(truck_ltca):
    """Drive flanks of the truck case (synthesised in the fixture) meet the case's targets."""
    case, pair, d, _ = truck_ltca
    dt = case["design_targets"]
    _check_design_targets(pair, "drive", d, dt, dt["path_angle"]["drive"])


def test_truck_coast_flank_synthesis_meets_design_targets():
    """The coast flank pair synthesised at the mirrored path direction (150 deg: the coast flank's
    conjugate contact lines run at about 20 deg on the gear plane, so a 30 deg path could not be
    localised) meets the same targets; an out-of-range path target is rejected before any work."""
    case = load_case(TRUCK)
    pair = M.pair_geometry(design_blank(case))
    dt = case["design_targets"]
    d = design_settings(pair, {"pinion": {"method": "synthesis", "synthesize_sides": ["coast"]}}, dt,
                        iterations=0)["coast"]
    assert d["report"]["method"] == "synthesis"
    _check_design_targets(pair, "coast", d, dt, dt["path_angle"]["coast"])
    with pytest.raises(ConfigError, match="path_angle"):
        design_settings(pair, {"pinion": {"method": "synthesis"}}, dict(dt, path_angle={"coast": 200.0}))


def test_synthesis_envelope_uses_the_configured_root_margin(tmp_path, monkeypatch, truck_ltca):
    """The TE level of the synthesis is corrected on the flank bounds the surfaces stage grids:
    config hypoid.geometry.root_margin reaches the envelope TCA (it was fixed at 0.03), and the
    bounds it sets change the envelope amplitude."""
    import json

    from hypoidlab.cli import main

    seen = []
    original = S.working_bounds

    def recording(*args, **kwargs):
        seen.append(kwargs.get("root_margin"))
        return original(*args, **kwargs)

    monkeypatch.setattr(S, "working_bounds", recording)
    params = json.dumps({"synthesis_iterations": 0, "root_margin": 0.2})
    assert main(["machine-settings", "--params", params, "--case", str(F3),
                 "--out", str(tmp_path / "settings.nc")]) == 0
    assert seen and set(seen) == {0.2}
    monkeypatch.undo()
    from hypoidlab.geometry.hypoid.synthesis import envelope_amplitude

    # the truck's synthesised drive flank: a gear flank bounded higher above its root shortens
    # the contact of each pair, so the transfer points move up the TE parabolas (measured 7.98″
    # at 0.03, 10.09″ at 0.3)
    _, pair, d, _ = truck_ltca
    low, high = (envelope_amplitude(pair, "drive", d["pinion"], d["gear"], root_margin=m)
                 for m in (0.03, 0.3))
    assert high > 1.1 * low, (low, high)
