"""Face-milling generation: blade profile, gear placement from the blank, meshing equation,
settings summaries, flank grids and their error checks."""

import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoidlab.config import ConfigError
from hypoidlab.geometry.hypoid import machine as M
from hypoidlab.geometry.hypoid import surfaces as S
from hypoidlab.geometry.hypoid.blank import design_blank, load_case
from hypoidlab.geometry.hypoid.generation import Blade, GenerationError, cone_distance, meshing_residual

CASES = Path(__file__).resolve().parents[1] / "config" / "cases"
F3 = CASES / "iso23509_F3_hypoid.yaml"
TRUCK = CASES / "hypoid_truck.yaml"


@pytest.fixture(scope="module")
def f3():
    blank = design_blank(load_case(F3))
    return blank, M.pair_geometry(blank)


def test_blade_profile_normal_and_edge_continuity():
    with pytest.raises(GenerationError, match="tangent-continuous"):
        Blade(sigma=1, r_t=0.06, alpha=0.3, r_e=1e-3, a_p=1.0, s0=1e-3)
    for sigma, r_e, a_p in ((1, 0.5e-3, 0.0), (-1, 0.5e-3, 0.0), (1, 0.0, 3.0), (-1, 0.0, -3.0)):
        b = Blade(sigma=sigma, r_t=0.06, alpha=np.radians(20), r_e=r_e, a_p=a_p, s0=2e-3 if a_p else 0.0)
        s = np.linspace(b.s_min() * 0.999, 6e-3, 400)
        rho, zeta, nr, nz = b.profile(s)
        tr, tz = np.gradient(rho, s), np.gradient(zeta, s)
        # normal is a unit vector perpendicular to the profile tangent
        assert np.allclose(nr**2 + nz**2, 1.0, atol=1e-12)
        keep = np.abs(s) > 3 * (s[1] - s[0])  # central differences straddle the curvature jump at 0
        keep[:2] = keep[-2:] = False
        assert np.max(np.abs(tr * nr + tz * nz)[keep] / np.hypot(tr, tz)[keep]) < 2e-3
        # C1 at the edge-arc / blade-line junction and the tip on the tip plane
        eps = 1e-9
        p_lo, p_hi = b.profile(np.array([-eps])), b.profile(np.array([eps]))
        assert np.allclose(np.ravel(p_lo), np.ravel(p_hi), atol=1e-7)
        _r0, z0, _n0r, n0z = b.profile(np.array([b.s_min()]))
        if r_e > 0:
            assert abs(z0[0]) < 1e-12 and abs(n0z[0] - 1.0) < 1e-12
        else:  # the parabola vertex keeps the straight blade's normal
            v = b.profile(np.array([b.s0]))
            assert abs(v[3][0] - np.sin(b.alpha)) < 1e-12
        # normal points into the slot: toward the cutter axis for an outside blade
        assert np.sign(nr[-1]) == -sigma


@pytest.mark.parametrize("case", [F3, TRUCK])
def test_gear_flank_through_mean_point_with_design_angles(case):
    """The formate gear flank passes through P with β_m2 and α_nD/α_nC of the blank (±0.05°),
    measured from finite-difference tangents of the generated surface."""
    blank = design_blank(load_case(case))
    pair = M.pair_geometry(blank)
    for side, key in (("drive", "alpha_nD"), ("coast", "alpha_nC")):
        g = M.formate_gear_generator(pair, side, edge_radius=0.3e-3)
        T = M.body_pose(pair, "gear", side)
        s0, th0, h = g.meta["s_P"], 0.0, 1e-6
        r = lambda s, t, g=g: g.work_point(np.array(s), np.array(t))[0]  # noqa: E731
        P_body = r(s0, th0)
        assert np.linalg.norm(T[:3, :3] @ P_body + T[:3, 3] - pair.P) < 1e-9
        rs = (r(s0 + h, th0) - r(s0 - h, th0)) / (2 * h)
        rt = (r(s0, th0 + h) - r(s0, th0 - h)) / (2 * h)
        n = np.cross(rs, rt)
        n = T[:3, :3] @ (n / np.linalg.norm(n))
        # the generator's own normal (the one the flank grids carry) points out of the gear
        # material, as the design normal does; the tangent cross product only fixes its line
        n_gen = T[:3, :3] @ g.work_point(np.array(s0), np.array(th0))[1]
        assert np.degrees(np.arccos(min(1.0, n_gen @ M.design_normal(pair, side)))) < 1e-5, side
        assert abs(abs(n @ n_gen) - 1.0) < 1e-6, side
        n = n_gen
        np_ = pair.n_pitch
        alpha = np.degrees(np.arcsin(n @ np_))
        trace = np.cross(n, np_)
        trace /= np.linalg.norm(trace)
        et, _er, g2 = M._local_frame(pair, "gear")
        if trace @ g2 < 0:
            trace = -trace
        beta = np.degrees(np.arccos(trace @ g2))
        assert abs(alpha - blank[key]) < 1e-8, (side, alpha, blank[key])  # degrees
        assert abs(beta - blank["beta_m2"]) < 1e-8, (side, beta, blank["beta_m2"])
        # right-hand gear for the left-hand pinion: the trace turns toward +θ going to the heel
        assert np.sign(trace @ et) == (1 if blank["hand1"] == "left" else -1)


def test_pair_checks_against_blank(f3):
    blank, pair = f3
    assert max(abs(v) for v in pair.checks.values()) < np.radians(1e-6)
    bad = dict(blank, Sigma=80.0)
    with pytest.raises(ConfigError, match="Sigma"):
        M.pair_geometry(bad)


def test_spiral_bevel_without_offset_is_refused_by_name():
    """The F.2 spiral bevel (a = 0) has a valid blank, but no pair frame: the stages after the
    blank refuse it with an error naming the offset, not a failure inside the synthesis."""
    blank = design_blank(load_case(CASES / "iso23509_F2_spiral_bevel.yaml"))
    assert blank["a"] == 0.0
    with pytest.raises(ConfigError, match=r"key 'a' = 0 mm: .* need a hypoid offset a > 0"):
        M.pair_geometry(blank)
    M.require_offset({"a": 15.0})  # the F.3 hypoid passes


def test_mirror_image_pair_gets_mirror_image_machine_settings(tmp_path):
    """The truck pair with the hands swapped (right-hand pinion) is its mirror image: the local
    synthesis must give the same cutter-radius mismatch, blade parabola and D, and C of opposite
    sign (the modified roll's quadratic term is odd in the roll angle), both flanks. A contact
    ellipse from a one-diagonal cross-derivative stencil missed this by 0.9 % in Δr."""
    from hypoidlab.geometry.hypoid.synthesis import design_settings
    from hypoidlab.stages.machine_settings import load_pair

    text = TRUCK.read_text()
    assert "\nhand1: left" in text
    mirror = tmp_path / "truck_right.yaml"
    mirror.write_text(text.replace("\nhand1: left", "\nhand1: right"))
    reports = []
    for path in (TRUCK, mirror):
        case, _, pair, settings = load_pair(str(path))
        design = design_settings(pair, settings, case.get("design_targets"), iterations=1)
        reports.append({side: design[side]["report"] for side in M.SIDES})
    left, right = reports
    for side in M.SIDES:
        for key, sign in (("d_radius", 1), ("a_p", 1), ("roll_D", 1), ("roll_C", -1),
                          ("ellipse_length", 1), ("path_angle", 1)):
            a, b = left[side][key], sign * right[side][key]
            assert abs(a - b) <= 1e-5 * abs(a), (side, key, a, b)


def test_summary_roundtrip_and_conjugate_meshing_at_P(f3):
    _, pair = f3
    g = M.formate_gear_generator(pair, "drive")
    p = M.conjugate_pinion_generator(pair, g, "drive")
    f, v = p.meshing(np.array(g.meta["s_P"]), np.array(0.0), np.array(0.0))
    assert abs(f / v) < 1e-12
    rng = np.random.default_rng(1)
    s, th, psi = rng.uniform(0, 5e-3, 20), rng.uniform(-0.2, 0.2, 20), rng.uniform(-0.3, 0.3, 20)
    # modified roll about a roll centre psi_0: nominal roll and ratio at psi_0
    pm = replace(p, roll_C=0.01, roll_D=0.02, roll_centre=0.05)
    phi, dphi = pm.roll(np.array([0.05, 0.0]))
    assert np.allclose([phi[0], dphi[0]], [0.05 * p.ratio, p.ratio], rtol=1e-14)
    assert abs(phi[1] - p.ratio * (-0.01 * 0.05**2 + 0.02 * 0.05**3)) < 1e-15
    for gen in (g, p, pm):
        back = M.generator_from_summary(M.summary_from_generator(gen))
        a, b = gen.work_point(s, th, psi), back.work_point(s, th, psi)
        assert np.allclose(a[0], b[0], atol=1e-14) and np.allclose(a[1], b[1], atol=1e-12)


def test_flank_grids_meshing_residual_and_geometry(f3):
    _, pair = f3
    clearance = pair.pinion.h_fm - pair.gear.h_am
    grids = {}
    for side in M.SIDES:
        g = M.formate_gear_generator(pair, side, edge_radius=0.3e-3)
        p = M.mismatch_cutter(M.conjugate_pinion_generator(pair, g, side), 2e-3, a_p=-1.0)
        gg, _, _ = S.flank_grid(g, pair.gear, "gear", side, 9, 11)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            gp, X, info = S.flank_grid(p, pair.pinion, "pinion", side, 9, 11, u1=0.97, root_lift=clearance,
                                       depth_for_lift=pair.pinion.h_fm + pair.pinion.h_am, max_lifts=8)
        # a reduced grid is announced (this mismatched coast pinion needs two retries), a full one not
        said = [str(w.message) for w in caught if "grid reduced" in str(w.message)]
        assert (info["width_factor"] < 1.0) == bool(said) == (side == "coast")
        assert side == "drive" or ("after 2 retries" in said[0] and "Newton did not converge" in said[0])
        # the equation of meshing holds at every generated node
        assert np.max(meshing_residual(p, X)) <= 1e-9
        # nodes lie on the targeted projected positions and inside the blank
        zR = np.stack([gp.position[..., 2], np.hypot(gp.position[..., 0], gp.position[..., 1])], -1)
        z, R, *_ = S.projected_nodes(pair.pinion, 9, 11, u1=info["u_top"], root_lift=info["root_lift"],
                                     width=(info["width_factor"] * pair.pinion.b_toe,
                                            info["width_factor"] * pair.pinion.b_heel))
        assert np.allclose(zR[..., 0], z, atol=1e-10) and np.allclose(zR[..., 1], R, atol=1e-10)
        assert np.allclose(np.linalg.norm(gp.normal, axis=-1), 1.0)
        grids[side] = (gg, gp)
        # the formate gear flank is the cutter's cone: straight along the blade, and lengthwise
        # the normal curvature of a cone, cos(alpha)/rho (rho the distance from the cutter axis,
        # within a few % of the blade's point radius r_t over the flank): convex on the drive
        # side (kappa1 > 0), concave on the coast side (kappa2 < 0), the other one ~0
        ref = np.cos(g.blade.alpha) / g.blade.r_t
        bent, straight = (gg.kappa1, gg.kappa2) if side == "drive" else (-gg.kappa2, gg.kappa1)
        assert 0.94 < bent.min() / ref and bent.max() / ref < 1.06
        assert np.max(np.abs(straight)) < 0.01 * ref
    for k, member in enumerate(("gear", "pinion")):
        assert S.check_not_pointed(grids["drive"][k], grids["coast"][k], member) > 0
        d, c = grids["drive"][k], grids["coast"][k]
        th = lambda gr: np.arctan2(gr.position[..., 1], gr.position[..., 0])  # noqa: E731
        thick = th(c) - th(d)
        mid = thick[thick.shape[0] // 2].mean()
        # turning the coast flank by the mid-depth thickness makes the tooth pointed near its tip
        with pytest.raises(GenerationError, match="pointed"):
            S.check_not_pointed(d, c.rotated(-mid), member)


def test_undercut_is_reported():
    u = np.linspace(0, 1, 7)
    v = np.linspace(0, 1, 5)
    U, V = np.meshgrid(u, v, indexing="ij")
    fold = np.where(U < 0.5, U, 1.0 - U)  # the surface doubles back on itself
    pos = np.stack([fold, V, 0 * U], -1)
    nor = np.broadcast_to([0.0, 0.0, 1.0], pos.shape)
    with pytest.raises(GenerationError, match="undercut"):
        S.check_regular(pos, nor, u, v, "test flank")


def test_explicit_case_summary_reproduces_generator(f3):
    """A Gleason-style summary in case-file units (mm, deg) rebuilds the same flank generator."""
    from hypoidlab.config import validate
    from hypoidlab.geometry.hypoid.synthesis import design_settings

    _, pair = f3
    g = M.formate_gear_generator(pair, "drive")
    p = M.mismatch_cutter(M.conjugate_pinion_generator(pair, g, "drive"), 2e-3, a_p=-1.0)
    p = replace(p, roll_C=0.01, roll_D=0.02, roll_centre=0.05)
    s = M.summary_from_generator(p).as_dict()
    length = {"radial_setting", "blank_offset", "sliding_base", "machine_centre_to_back",
              "point_radius", "edge_radius", "profile_vertex"}
    angle = {"cradle_angle", "tilt", "swivel", "machine_root_angle", "phase", "blade_angle", "blade_phase",
             "roll_centre"}
    case = {k: (v * 1e3 if k in length else np.degrees(v) if k in angle else v) for k, v in s.items()}
    case["sigma"], case["normal_sign"] = int(case["sigma"]), int(case["normal_sign"])
    case["s_mean"], case["theta_mean"] = p.meta["s_P"] * 1e3, 0.0
    ms = validate({"pinion": {"method": "explicit", "explicit": {"drive": case, "coast": case}}},
                  "hypoid_settings")
    q = design_settings(pair, ms)["drive"]["pinion"]
    rng = np.random.default_rng(2)
    x = rng.uniform([0, -0.1, -0.2], [5e-3, 0.1, 0.2], (10, 3))
    a, b = p.work_point(x[:, 0], x[:, 1], x[:, 2]), q.work_point(x[:, 0], x[:, 1], x[:, 2])
    assert np.allclose(a[0], b[0], atol=1e-12) and np.allclose(a[1], b[1], atol=1e-10)
    with pytest.raises(ConfigError, match="point_radius"):
        validate({"pinion": {"method": "explicit", "explicit": {"drive": dict(case, point_radius=-1.0),
                                                                 "coast": case}}}, "hypoid_settings")
    # a sharp-cornered gear blade would cut no root fillet: refused by name before the surfaces
    with pytest.raises(ConfigError, match="edge_radius"):
        validate({"gear": {"edge_radius": 0.0}}, "hypoid_settings")


@pytest.fixture(scope="module")
def truck():
    return M.pair_geometry(design_blank(load_case(TRUCK)))


@pytest.mark.parametrize("side", M.SIDES)
def test_root_fillets_gear_formate_and_pinion_generated(truck, side):
    """Both fillets: C1 junction with the flank grid, meshing residual, the gear fillet is the cutter's
    edge torus (radius r_e exactly), the generated pinion fillet is concave and never more curved
    than the pinion cutter's edge radius (an envelope touches its tool from outside), and its end
    keeps the clearance from the gear face cone, i.e. lies on the blank's pinion root cone up to
    the blank's own clearance variation."""
    pair, r_e = truck, 1.0e-3
    g = M.formate_gear_generator(pair, side, edge_radius=0.3e-3)
    p = M.mismatch_cutter(M.conjugate_pinion_generator(pair, g, side), 2e-3, a_p=-1.0)
    clearance = pair.pinion.h_fm - pair.gear.h_am
    gg, Xg, _ = S.flank_grid(g, pair.gear, "gear", side, 9, 11)
    gp, Xp, _ = S.flank_grid(p, pair.pinion, "pinion", side, 9, 11, u1=0.97, root_lift=clearance)
    pf = M.pinion_fillet_generator(pair, p, side, r_e)
    # the working flank lies on the blade part of the ball-tipped cutter (q = s - s_c(theta) < 0)
    q = Xp[..., 0] - pf.blade.spine(Xp[..., 1])
    assert np.all(q < 0)
    a, b = p.work_point(Xp[..., 0], Xp[..., 1], Xp[..., 2]), pf.work_point(q, Xp[..., 1], Xp[..., 2])
    assert np.allclose(a[0], b[0], rtol=0, atol=1e-15) and np.allclose(a[1], b[1], rtol=0, atol=1e-12)
    fg = S.fillet_grid(g, pair.gear, Xg[0], gg.v)
    fp = S.fillet_grid(pf, pair.pinion, Xp[0], gp.v, rows=(3, 17))
    for fil, grid in ((fg, gg), (fp, gp)):
        # C1 at the junction line: positions and unit normals continuous
        assert np.max(np.linalg.norm(fil["position"][0] - grid.position[0], axis=-1)) < 1e-9
        assert np.max(np.linalg.norm(fil["normal"][0] - grid.normal[0], axis=-1)) < 1e-9
        # the rows on the blade-line extension descend toward the root (near the slot bottom the
        # surface turns tangent to it and its height along the profile line is no longer monotone)
        assert np.all(np.diff(fil["h"][fil["u"] <= 0.5], axis=0) < 0)
    assert np.max(meshing_residual(pf, fp["params"])) <= 1e-9
    # C1 across the start of the pinion's edge ball (blade -> ball), through the envelope
    i = int(np.argmin(np.abs(fp["u"] - 0.5)))
    x = fp["params"][i]
    assert np.all(x[:, 0] == 0.0)
    r_lo, n_lo = pf.work_point(x[:, 0] - 1e-12, x[:, 1], x[:, 2])
    r_hi, n_hi = pf.work_point(x[:, 0] + 1e-12, x[:, 1], x[:, 2])
    assert np.max(np.linalg.norm(r_hi - r_lo, axis=-1)) < 1e-11
    assert np.max(np.linalg.norm(n_hi - n_lo, axis=-1)) < 1e-9
    # gear (formate): the fillet nodes lie on the cutter's edge torus, radius r_e exactly
    arc = fg["u"] >= 0.5
    T = g.T_cradle_cutter
    rc = (fg["position"][arc] - T[:3, 3]) @ T[:3, :3]
    nc = fg["normal"][arc] @ T[:3, :3]
    rho_c, zeta_c, _, _ = g.blade._edge()
    d = np.stack([np.hypot(rc[..., 0], rc[..., 1]) - rho_c, rc[..., 2] - zeta_c], -1)
    assert np.allclose(np.linalg.norm(d, axis=-1), 0.3e-3, rtol=0, atol=1e-12)
    n_rz = np.stack([(nc[..., 0] * rc[..., 0] + nc[..., 1] * rc[..., 1]) / np.hypot(rc[..., 0], rc[..., 1]),
                     nc[..., 2]], -1)
    assert np.allclose(-d / 0.3e-3, n_rz, atol=1e-9)
    assert np.max(np.abs(rc[fg["u"][arc] == 1.0][..., 2])) < 1e-12  # ends on the cutter tip plane
    assert np.all(fg["h"][-1] - fg["h_root"] >= -1e-9)  # slot bottom on or above the root cone
    # pinion (generated): normal curvature along the fillet rows concave, radius >= r_e
    arc = fp["u"] >= 0.5
    dr, dn = np.diff(fp["position"][arc], axis=0), np.diff(fp["normal"][arc], axis=0)
    kr = -(dr * dn).sum(-1) / (dr * dr).sum(-1) * r_e
    assert np.all(kr > 0) and np.all(kr <= 1.0), (kr.min(), kr.max())
    # the generated slot bottom keeps the clearance c of P from the gear face cone all along the face
    # (the top of the generating tooth is the displaced gear face cone); the blank's pinion root
    # cone is deeper by the blank's own clearance variation, the smallest distance of its root
    # circles from the gear face cone (pair frame, pinion axis X) minus c
    off = fp["h"][-1] - fp["h_root"]
    pb, gb = pair.pinion, pair.gear
    Q, nu = S._profile_lines(pb, gp.v)
    th = np.linspace(-np.pi, np.pi, 4001)
    clr = np.empty(gp.v.size)
    for j in range(gp.v.size):
        z, R = Q[j] + S._cone_hit(Q[j], nu, pb.z_root_apex, pb.delta_f) * nu
        pts = np.stack([z + 0 * th, R * np.cos(th), pair.o1[2] + R * np.sin(th)], -1)
        clr[j] = cone_distance(pts, np.array([0.0, gb.z_face_apex, 0.0]), np.array([0.0, 1.0, 0.0]),
                               gb.delta_a)[0].min()
    c = pb.h_fm - gb.h_am
    assert abs(clr[np.argmin(np.abs(gp.v))] - c) < 5e-6  # the blank: clearance c at P
    assert np.max(np.abs(off - (clr - c))) < 5e-6, (off, clr - c)


def test_pinion_edge_radius_too_large_is_reported(truck):
    alpha = {s: M.formate_gear_generator(truck, s).blade.alpha for s in M.SIDES}
    flat = M.check_pinion_edge_radius(truck, alpha, 1.0e-3)
    assert 0 < flat < M.pinion_root_slot_width(truck, alpha)
    with pytest.raises(ConfigError, match=r"machine_settings\.pinion\.edge_radius = 3 mm .*allowed range"):
        M.check_pinion_edge_radius(truck, alpha, 3.0e-3)
    g = M.formate_gear_generator(truck, "drive")
    p = M.conjugate_pinion_generator(truck, g, "drive")
    # an edge ball larger than the whole tooth does not fit between the blade line and the top cone
    with pytest.raises(ConfigError, match=r"machine_settings\.pinion\.edge_radius"):
        M.pinion_fillet_generator(truck, p, "drive", 0.05)


def test_surfaces_stage_grids_reach_the_clearance_line(truck):
    """The surfaces stage starts the pinion grid on its lower boundary, the clearance line the gear
    tip reaches (no strip of the working flank left out), and the gear grid ``root_margin`` above
    its fillet junction."""
    from hypoidlab.stages.surfaces import build_surfaces

    pair = truck
    clearance = pair.pinion.h_fm - pair.gear.h_am
    gens = {}
    for side in M.SIDES:
        g = M.formate_gear_generator(pair, side, edge_radius=0.3e-3)
        conj = M.conjugate_pinion_generator(pair, g, side)
        gens.update({(side, "gear"): g, (side, "pinion_conjugate"): conj,
                     (side, "pinion"): M.mismatch_cutter(conj, 2e-3, a_p=-1.0)})
    params = {"gear_grid": {"nu": 9, "nv": 11}, "pinion_grid": {"nu": 9, "nv": 11}, "root_margin": 0.03,
              "pinion_top_fraction": 0.97}
    grids, _ = build_surfaces(pair, gens, params)
    for side in M.SIDES:
        gp, info = grids[("pinion", side)]
        assert info["root_lift"] == clearance
        wk = info["width_factor"]
        z, R, _, _, h_low, _ = S.projected_nodes(pair.pinion, 9, 11, u0=0.0, u1=info["u_top"],
                                                 root_lift=clearance,
                                                 width=(wk * pair.pinion.b_toe, wk * pair.pinion.b_heel))
        row0 = np.stack([gp.position[0, :, 2], np.hypot(gp.position[0, :, 0], gp.position[0, :, 1])], -1)
        assert np.allclose(row0, np.stack([z[0], R[0]], -1), atol=1e-10)
        assert np.allclose(info["h_low"], h_low, atol=1e-12)
        assert grids[("gear", side)][0].u[0] == pytest.approx(0.03)
