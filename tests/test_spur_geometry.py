"""Spur geometry: involute/trochoid invariants, design checks, schema errors, stage artefact."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from hypoidlab.cli import main
from hypoidlab.config import ConfigError, load_yaml
from hypoidlab.geometry import spur
from hypoidlab.io import read_artefact

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "config" / "cases" / "spur_verification.yaml"


@pytest.fixture(scope="module")
def case():
    return load_yaml(CASE)


@pytest.fixture(scope="module")
def pair(case):
    return spur.load_case(case)


def modified(case, **changes):
    data = json.loads(json.dumps(case))
    for key, value in changes.items():
        node = data
        *path, last = key.split("__")
        for p in path:
            node = node[p]
        if value is None:
            del node[last]
        else:
            node[last] = value
    return data


# ---------------------------------------------------------------------------------------------
# circles, thickness
# ---------------------------------------------------------------------------------------------
def test_units_and_circles(pair):
    p, g = pair.pinion, pair.gear
    assert p.m == pytest.approx(3e-3) and p.b == pytest.approx(20e-3)
    assert p.E == pytest.approx(206e9) and p.alpha == pytest.approx(math.radians(20))
    assert p.rho_a0 == pytest.approx(0.38 * 3e-3)
    for mem in (p, g):
        assert mem.r == pytest.approx(mem.m * mem.z / 2)
        assert mem.rf == pytest.approx(mem.r - (1.0 + 0.25) * mem.m + mem.x * mem.m)
        assert mem.ra == pytest.approx(mem.r + mem.m)
        # involute half angle at the pitch circle gives s = m(π/2 + 2x tanα)
        assert 2 * mem.r * mem.half_angle(mem.r) == pytest.approx(mem.s, rel=1e-13)
    shifted = replace(p, x=0.4)
    assert shifted.s == pytest.approx(3e-3 * (math.pi / 2 + 0.8 * math.tan(math.radians(20))))
    assert 2 * shifted.r * shifted.half_angle(shifted.r) == pytest.approx(shifted.s, rel=1e-13)
    assert shifted.rf == pytest.approx(shifted.r - 1.25 * 3e-3 + 0.4 * 3e-3)


def test_contact_ratio_textbook(pair):
    m, a = 3.0, math.radians(20.0)
    z1, z2 = 25, 35
    r1, r2 = m * z1 / 2, m * z2 / 2
    ra1, ra2, rb1, rb2 = r1 + m, r2 + m, r1 * math.cos(a), r2 * math.cos(a)
    eps = (math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - (r1 + r2) * math.sin(a)) / (
        math.pi * m * math.cos(a))
    assert pair.contact_ratio == pytest.approx(eps, rel=1e-12)
    assert 1.64 < pair.contact_ratio < 1.66
    assert pair.a_w == pytest.approx(0.090) and pair.alpha_w == pytest.approx(a)
    assert pair.approach_length + pair.recess_length == pytest.approx(pair.path_length)
    # SAP radii lie between form radius and pitch radius
    assert pair.pinion.r_form < pair.r_sap_pinion < pair.pinion.r
    assert pair.gear.r_form < pair.r_sap_gear < pair.gear.r


def test_profile_shifted_pair(case):
    pair = spur.load_case(modified(case, pinion__profile_shift=0.35, gear__profile_shift=0.1))
    p, g = pair.pinion, pair.gear
    a = math.radians(20)
    lhs = math.tan(pair.alpha_w) - pair.alpha_w
    assert lhs == pytest.approx(math.tan(a) - a + 2 * math.tan(a) * 0.45 / 60, rel=1e-13)
    assert pair.a_w == pytest.approx(pair.a * math.cos(a) / math.cos(pair.alpha_w))
    assert pair.a_w > pair.a
    # tip alteration keeps the bottom clearance c* m on both sides at the working distance
    assert pair.a_w - p.ra - g.rf == pytest.approx(0.25 * p.m, rel=1e-10)
    assert pair.a_w - g.ra - p.rf == pytest.approx(0.25 * p.m, rel=1e-10)
    assert p.k < 0
    # zero backlash at a_w: the working-circle thicknesses sum to the working pitch
    sw1 = 2 * pair.rw1 * p.half_angle(pair.rw1)
    sw2 = 2 * pair.rw2 * g.half_angle(pair.rw2)
    assert sw1 + sw2 == pytest.approx(2 * math.pi * pair.rw1 / p.z, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# fillet and involute
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_fillet_is_equidistant_of_trochoid_and_joins_involute(pair, member):
    g = getattr(pair, member)
    phi = np.linspace(g.phi_root, g.phi_form, 201)
    pts, nrm = g.fillet_right(phi)
    troch = g.trochoid_right(phi)
    # at distance ρ_a0 from the trochoid, along the trochoid's normal (envelope of the round)
    off = pts - troch
    assert np.allclose(np.linalg.norm(off, axis=1), g.rho_a0, rtol=1e-12)
    h = 1e-7
    tang = (g.trochoid_right(phi + h) - g.trochoid_right(phi - h)) / (2 * h)
    cosang = np.abs((off * tang).sum(1)) / (np.linalg.norm(off, axis=1) * np.linalg.norm(tang, axis=1))
    assert cosang.max() < 1e-6
    # fillet normal ⟂ fillet tangent
    ftan = (g.fillet_right(phi + h)[0] - g.fillet_right(phi - h)[0]) / (2 * h)
    assert np.abs((nrm * ftan).sum(1) / np.linalg.norm(ftan, axis=1)).max() < 1e-6
    # starts on the root circle, tangent to it (outward normal radial: material below r_f)
    assert np.linalg.norm(pts[0]) == pytest.approx(g.rf, rel=1e-13)
    assert np.dot(nrm[0], pts[0] / np.linalg.norm(pts[0])) == pytest.approx(1.0, abs=1e-12)
    # radius grows monotonically from r_f to the form radius r_Ff (no undercut loop)
    rad = np.linalg.norm(pts, axis=1)
    assert np.all(np.diff(rad) > 0)
    assert rad[-1] == pytest.approx(g.r_form, rel=1e-12)
    # continuity and tangency with the involute at r_Ff
    ipt, inrm = g.involute_right(np.array([g.r_form]))
    assert np.linalg.norm(pts[-1] - ipt[0]) < 1e-12
    assert np.linalg.norm(nrm[-1] - inrm[0]) < 1e-9


@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_involute_normal_tangent_to_base_circle(pair, member):
    g = getattr(pair, member)
    r = np.linspace(g.r_form, g.ra, 101)
    pts, nrm = g.involute_right(r)
    assert np.allclose(np.linalg.norm(nrm, axis=1), 1.0)
    # the normal line's distance from the centre is r_b
    assert np.allclose(np.abs(pts[:, 0] * nrm[:, 1] - pts[:, 1] * nrm[:, 0]), g.rb, rtol=1e-12)
    # normal ⟂ curve and pointing away from the tooth centre line (right flank: +x)
    h = 1e-9
    tang = (g.involute_right(r[1:] + h)[0] - g.involute_right(r[1:] - h)[0]) / (2 * h)
    assert np.abs((tang * nrm[1:]).sum(1) / np.linalg.norm(tang, axis=1)).max() < 1e-6
    assert np.all(nrm[:, 0] > 0)


def test_outline_shape(pair):
    for g in (pair.pinion, pair.gear):
        left, right = spur.tooth_outline(g, n_fillet=20, n_involute=30, n_root=5)
        assert left.shape == right.shape == (5 + 20 + 30 - 2, 2)
        assert np.array_equal(left, right * [-1, 1])
        assert np.all(left[:, 0] < 0)  # drive flank on x < 0
        rad = np.linalg.norm(left, axis=1)
        assert np.all(np.diff(rad[4:]) > 0) and np.allclose(rad[:5], g.rf)
        assert np.linalg.norm(np.diff(left, axis=0), axis=1).min() > 1e-7  # no duplicates
        assert rad[-1] == pytest.approx(g.ra)
        ang0 = math.atan2(-left[0, 0], left[0, 1])
        assert ang0 == pytest.approx(math.pi / g.z)
        # tip corner half angle equals the analytic one
        assert math.atan2(-left[-1, 0], left[-1, 1]) == pytest.approx(float(g.half_angle(g.ra)))
        # angular position decreases monotonically (toward the tooth centre) along the outline
        ang = np.arctan2(-left[:, 0], left[:, 1])
        assert np.all(np.diff(ang) < 0)


@pytest.mark.parametrize(("z", "x"), [(25, 0.0), (35, 0.0), (25, 0.3), (18, 0.1), (60, -0.2)])
def test_fillet_matches_iso6336_3_critical_section(pair, z, x):
    """ISO 6336-3 method B closed forms (root chord s_Fn and fillet radius ρ_F at the 30° tangent
    of the fillet generated by a rack with tip radius) against the generated fillet."""
    g = replace(pair.pinion, z=z, x=x)
    m, a, h_fp, rho = g.m, g.alpha, g.h_a0, g.rho_a0
    e = math.pi / 4 * m - h_fp * math.tan(a) - (1 - math.sin(a)) * rho / math.cos(a)
    gg = rho / m - h_fp / m + x
    hh = 2 / z * (math.pi / 2 - e / m) - math.pi / 3
    th = math.pi / 6
    for _ in range(100):
        th = 2 * gg / z * math.tan(th) - hh
    s_fn = m * (z * math.sin(math.pi / 3 - th) + math.sqrt(3) * (gg / math.cos(th) - rho / m))
    rho_f = rho + m * 2 * gg**2 / (math.cos(th) * (z * math.cos(th) ** 2 - 2 * gg))
    point, rho_c = spur.fillet_tangent_point(g, math.pi / 6)
    assert 2 * point[0] == pytest.approx(s_fn, rel=1e-8)
    assert rho_c == pytest.approx(rho_f, rel=1e-5)


def _material_intrusion(g):
    """Max angle (rad) by which the generated fillet enters the involute tooth (>0 = undercut)."""
    phi = np.linspace(g.phi_root, g.phi_form, 4001)
    pts, _ = g.fillet_right(phi)
    r = np.linalg.norm(pts, axis=1)
    beta = np.arctan2(pts[:, 0], pts[:, 1])
    sel = r > g.rb * (1 + 1e-9)
    return float(np.max(g.half_angle(r[sel]) - beta[sel])) if sel.any() else -1.0


def test_undercut_limit_matches_generated_geometry(case):
    base = spur.load_case(case).pinion
    g = replace(base, z=10, x=0.0)
    assert g.undercut_margin < 0
    assert _material_intrusion(g) > 1e-4  # the generated root cuts into the involute
    x_min = g.x_min_undercut
    assert x_min == pytest.approx(1.25 - 0.38 * (1 - math.sin(g.alpha)) - 5 * math.sin(g.alpha) ** 2)
    assert _material_intrusion(replace(g, x=x_min + 0.02)) < 1e-12
    assert _material_intrusion(replace(g, x=x_min - 0.02)) > 0
    with pytest.raises(ValueError, match="undercut"):
        spur.tooth_outline(g)
    with pytest.raises(ConfigError, match=r"pinion z = 10 .*undercut.*pinion.profile_shift >= 0\.41"):
        spur.load_case(modified(case, pinion__teeth=10))


def test_pointed_tooth_raises(case):
    with pytest.raises(ConfigError, match=r"pinion.*pointed.*s_a = .*need pinion.profile_shift <= "):
        spur.load_case(modified(case, pinion__teeth=12, pinion__profile_shift=1.2))
    g = replace(spur.load_case(case).pinion, z=12)
    x_max = spur._x_max_pointed(g, 0.2 * g.m)
    assert replace(g, x=x_max).sa == pytest.approx(0.2 * g.m, rel=1e-9)


def test_pair_checks(case):
    with pytest.raises(ConfigError, match="bore_radius"):
        spur.load_case(modified(case, pinion__bore_radius=32.0))
    with pytest.raises(ConfigError, match="bore_radius"):  # no bore: nothing to clamp the FE body at
        spur.load_case(modified(case, gear__bore_radius=0.0))
    with pytest.raises(ConfigError, match="tip_radius_coefficient"):
        spur.load_case(modified(case, tip_radius_coefficient=0.55))
    # large rack tip radius (short straight rack flank) and a near-rack mate: the gear tip reaches
    # below the pinion's form radius
    bad = modified(case, tip_radius_coefficient=0.45, pinion__teeth=18, gear__teeth=400,
                   gear__bore_radius=100.0)
    with pytest.raises(ConfigError, match=r"mating tip reaches the pinion fillet.*pinion.profile_shift"):
        spur.load_case(bad)
    pair = spur.load_case(modified(bad, tip_radius_coefficient=0.38))
    assert pair.r_sap_pinion > pair.pinion.r_form


@pytest.mark.parametrize(("change", "pattern"), [
    ({"module": -3.0}, r"key 'module'.*\(allowed: > 0"),
    ({"pinion__teeth": 4}, r"key 'pinion.teeth'.*\(allowed: >= 5, <= 400\)"),
    ({"pressure_angle": 40.0}, r"key 'pressure_angle'.*\(allowed: >= 10, <= 35\)"),
    ({"pressure_angle": 5.0}, r"key 'pressure_angle'.*>= 10"),
    ({"face_width": None}, r"'face_width' is a required property"),
    ({"gear__teeth": 35.5}, r"key 'gear.teeth'.*type integer"),
    ({"material__density": "steel"}, r"key 'material.density'.*type number"),
    ({"modulus": 3.0}, r"Additional properties"),
])
def test_schema_errors_name_key_and_range(case, change, pattern):
    with pytest.raises(ConfigError, match=pattern):
        spur.load_case(modified(case, **change))


# ---------------------------------------------------------------------------------------------
# flank grids, inertia
# ---------------------------------------------------------------------------------------------
def test_flank_grid(pair):
    g = pair.pinion
    grid = spur.flank_grid(g, "drive", n_profile=61, n_face=7, member="pinion", r_start=pair.r_sap_pinion)
    pos, nrm = grid.position, grid.normal
    assert grid.shape == (61, 7)
    assert np.allclose(np.linalg.norm(pos[..., :2], axis=-1)[0], pair.r_sap_pinion)
    assert np.allclose(np.linalg.norm(pos[..., :2], axis=-1)[-1], g.ra)
    assert np.allclose(pos[0, :, 2], np.linspace(-0.01, 0.01, 7))
    assert np.allclose(np.linalg.norm(nrm, axis=-1), 1.0) and np.all(nrm[..., 0] < 0)
    # analytic curvature equals the finite-difference curvature of the sampled profile,
    # κ = (dn/du · dr/du) / |dr/du|² (> 0 convex for an outward normal), none along the face
    ru = np.gradient(pos[:, 3], grid.u, axis=0)
    nu_ = np.gradient(nrm[:, 3], grid.u, axis=0)
    k_fd = (ru * nu_).sum(-1) / (ru * ru).sum(-1)
    assert np.allclose(k_fd[1:-1], grid.kappa1[1:-1, 3], rtol=2e-3)
    assert np.allclose(np.gradient(nrm, grid.v, axis=1), 0.0)
    assert np.allclose(grid.kappa1[:, 0], 1 / (g.rb * grid.u))
    # areas: involute arc length (ρ1² − ρ0²)/(2 r_b) times b
    rho = g.rb * grid.u
    arc = (rho[-1] ** 2 - rho[0] ** 2) / (2 * g.rb)
    assert grid.area.sum() == pytest.approx(arc * g.b, rel=1e-4)
    coast = spur.flank_grid(g, "coast", 11, 3)
    assert np.allclose(coast.position[..., 0], -spur.flank_grid(g, "drive", 11, 3).position[..., 0])


def _rotate(v, angle):
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def test_drive_flanks_meet_at_pitch_point_along_line_of_action(pair):
    """Pinion at O1, gear at O2 = (0, a_w) turned by ≈π: both left flanks touch at the pitch
    point with opposite normals along the line of action (−cos α_w, sin α_w)."""
    aw = pair.alpha_w
    p1, n1 = pair.pinion.involute_right(np.array([pair.rw1]))
    p1, n1 = p1[0] * [-1, 1], n1[0] * [-1, 1]  # left = drive
    rot1 = -math.atan2(-p1[0], p1[1])  # bring the point onto +y
    q1, m1 = _rotate(p1, rot1), _rotate(n1, rot1)
    assert q1 == pytest.approx([0.0, pair.rw1], abs=1e-12)
    assert m1 == pytest.approx([-math.cos(aw), math.sin(aw)], abs=1e-12)
    p2, n2 = pair.gear.involute_right(np.array([pair.rw2]))
    p2, n2 = p2[0] * [-1, 1], n2[0] * [-1, 1]
    rot2 = math.pi - math.atan2(-p2[0], p2[1])  # bring the point onto −y of the gear
    q2, m2 = _rotate(p2, rot2) + np.array([0.0, pair.a_w]), _rotate(n2, rot2)
    assert q2 == pytest.approx(q1, abs=1e-12)
    assert m2 == pytest.approx(-m1, abs=1e-12)


def test_mesh_placement_is_conjugate(pair):
    """Placed drive involutes meet on the line of action at the same point for any roll angle
    inside the path of contact (law of gearing), with opposite normals along the line."""
    from scipy.optimize import brentq

    aw, rw1 = pair.alpha_w, pair.rw1
    u = np.array([-math.cos(aw), math.sin(aw)])
    o2 = np.array([0.0, pair.a_w])

    def on_line(mem, theta, origin):
        def dist(r):  # signed distance of the placed drive-flank point from the line of action
            p = _rotate(mem.involute_right(np.array([r]))[0][0] * [-1, 1], theta) + origin
            d = p - np.array([0.0, rw1])
            return d[0] * u[1] - d[1] * u[0]
        r = brentq(dist, mem.r_form, mem.ra, xtol=1e-15)
        p, n = (x[0] * [-1, 1] for x in mem.involute_right(np.array([r])))
        return _rotate(p, theta) + origin, _rotate(n, theta)

    xi0 = np.dot(on_line(pair.pinion, 0.0, np.zeros(2))[0] - np.array([0.0, rw1]), u)
    for phi1 in np.linspace(-0.12, 0.12, 7):
        t1, t2 = spur.mesh_placement(pair, phi1)
        p1, n1 = on_line(pair.pinion, t1, np.zeros(2))
        p2, n2 = on_line(pair.gear, t2, o2)
        assert np.linalg.norm(p1 - p2) < 1e-11
        assert n1 == pytest.approx(u, abs=1e-12) and n2 == pytest.approx(-u, abs=1e-12)
        # the contact point moves along +u (from T1 toward T2) by r_b1 φ1
        xi = np.dot(p1 - np.array([0.0, rw1]), u)
        assert xi == pytest.approx(xi0 + pair.pinion.rb * phi1, abs=1e-12)


@pytest.mark.parametrize("member", ["pinion", "gear"])
def test_member_inertia_against_radial_integration(pair, member):
    from scipy.integrate import quad

    g = getattr(pair, member)
    mass, inertia = spur.member_inertia(g, n=600)
    # independent: teeth above r_Ff by the involute width 2ψ(r) r; fillet zone from the outline
    left, _ = spur.tooth_outline(g, 2000, 20, 400)
    rad, ang = np.linalg.norm(left, axis=1), np.arctan2(-left[:, 0], left[:, 1])
    r_f, a_f = rad[399:2399], ang[399:2399]  # the fillet points (root arc = first 400)

    def width(r):  # angular width of one tooth at radius r (rad)
        if r >= g.r_form:
            return 2 * float(g.half_angle(r))
        return 2 * float(np.interp(r, r_f, a_f))

    area = quad(lambda r: width(r) * r, g.rf, g.ra, points=[g.r_form], limit=200)[0]
    polar = quad(lambda r: width(r) * r**3, g.rf, g.ra, points=[g.r_form], limit=200)[0]
    a_tot = g.z * area + math.pi * (g.rf**2 - g.bore_radius**2)
    j_tot = g.z * polar + 0.5 * math.pi * (g.rf**4 - g.bore_radius**4)
    assert mass == pytest.approx(g.density * g.b * a_tot, rel=2e-5)
    assert inertia == pytest.approx(g.density * g.b * j_tot, rel=2e-5)
    # bounds: between the root disc and the tip disc
    assert math.pi * (g.rf**2 - g.bore_radius**2) < mass / (g.density * g.b) < math.pi * (
        g.ra**2 - g.bore_radius**2)


# ---------------------------------------------------------------------------------------------
# stage
# ---------------------------------------------------------------------------------------------
def test_cli_writes_artefact(tmp_path, pair):
    out = tmp_path / "spur" / "geometry.nc"
    params = load_yaml(ROOT / "config" / "quick.yaml")["spur"]["geometry"]
    rc = main(["spur-geometry", "--case", str(CASE), "--params", json.dumps(params), "--out", str(out)])
    assert rc == 0
    ds = read_artefact(out, kind="spur-geometry")
    assert ds.attrs["contact_ratio"] == pytest.approx(pair.contact_ratio)
    assert ds.attrs["centre_distance"] == pytest.approx(0.09)
    back = spur.load_pair(ds)
    assert back == pair
    grids = spur.load_grids(ds)
    assert grids["pinion"].shape == (params["n_profile"], params["n_face"])
    assert grids["gear"].member == "gear" and grids["gear"].side == "drive"
    r0 = np.linalg.norm(grids["pinion"].position[0, 0, :2])
    assert r0 == pytest.approx(spur.grid_start_radius(pair, "pinion", params["sap_margin"]))
    assert pair.pinion.r_form <= r0 < pair.r_sap_pinion
    outl = spur.load_outlines(ds)
    left, right = spur.tooth_outline(pair.gear, params["n_fillet"], params["n_involute"], params["n_root"])
    assert np.array_equal(outl["gear"][0], left) and np.array_equal(outl["gear"][1], right)
    mass, inertia = spur.member_inertia(pair.pinion, params["inertia_points"])
    assert ds.attrs["pinion_mass"] == pytest.approx(mass) and ds.attrs["pinion_inertia"] == inertia
    # bad params: exit code 2 before any work
    rc = main(["spur-geometry", "--case", str(CASE), "--params", '{"n_face": 1}', "--out",
               str(tmp_path / "bad.nc")])
    assert rc == 2 and not (tmp_path / "bad.nc").exists()
    bad_case = tmp_path / "undercut.yaml"
    data = load_yaml(CASE)
    data["pinion"]["teeth"] = 10
    bad_case.write_text(json.dumps(data))
    rc = main(["spur-geometry", "--case", str(bad_case), "--params", "{}", "--out", str(tmp_path / "bad.nc")])
    assert rc == 2 and not (tmp_path / "bad.nc").exists()
