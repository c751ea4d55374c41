"""Hexahedral sector mesh and FE compliance of bevel/hypoid members (synthetic bevel members).

Checks: every element right-handed at all Gauss points; element volumes sum to the analytic
volume of the sector (Pappus for the rim, exact tooth-section integrals for the teeth); Maxwell–
Betti reciprocity of the influence numbers, within one tooth and between teeth; neighbour blocks
decay with the tooth offset; a straight bevel tooth deflects like a cantilever beam on an elastic
foundation; the stage writes a complete artefact.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from hypoidlab.contact.hypoid_mesh import (
    MeshSpec,
    Support,
    SyntheticBevel,
    flank_operator,
    flank_patches,
    hypoid_compliance,
    hypoid_sector,
    reciprocity_measures,
)
from hypoidlab.reference.potential_energy import SAINSOT_COEFFICIENTS

E, NU = 206e9, 0.3


def _support(sb: SyntheticBevel, ratio: float = 0.6) -> Support:
    return Support("cylinder", ratio * sb.zr(0.0, -0.5 * sb.b)[1])


def _analytic_volume(sb: SyntheticBevel, r_s: float, n_teeth: int) -> float:
    """Sector volume: teeth ∫dL ∫ 2 s(y) dy (dA = dh dL since ν ⟂ g) plus the rim quadrilateral
    (root line, profile lines, cylinder r_s) revolved over n_teeth pitches, ∬ R dA = ½∮ R² dz."""
    g, w = np.polynomial.legendre.leggauss(6)
    L, wl = 0.5 * sb.b * g, 0.5 * sb.b * w
    hr, hf = sb.heights(L)
    lam = (sb.R_m + L) / sb.R_m
    v_tooth = float(np.sum(wl * (lam * sb.s_m * (hf - hr) - math.tan(sb.alpha) * (hf**2 - hr**2))))
    corners = []
    for Lk in (-0.5 * sb.b, 0.5 * sb.b):
        z0, R0, _ = sb.zr(0.0, Lk)
        z1, R1, _ = sb.zr(1.0, Lk)
        t = (R0 - r_s) / (R1 - R0)
        corners.append(((z0, R0), (z0 - t * (z1 - z0), r_s)))
    poly = np.array([corners[0][0], corners[1][0], corners[1][1], corners[0][1]])
    q = np.roll(poly, -1, axis=0)
    ring = abs(np.sum((q[:, 0] - poly[:, 0]) * (poly[:, 1]**2 + poly[:, 1] * q[:, 1] + q[:, 1]**2) / 6))
    return n_teeth * v_tooth + ring * n_teeth * 2 * math.pi / sb.z


@pytest.mark.parametrize("twist", [0.0, 8.0])
def test_jacobians_positive_and_volume_matches_analytic(twist):
    sb = SyntheticBevel(twist=twist)
    drive, coast = sb.flanks(9, 9)  # grid nodes = fine mesh nodes of the flank
    sup = _support(sb)
    sector = hypoid_sector(drive, coast, sb.z, sup, MeshSpec(thickness=2, height=4, space=1, rim=2, face=4))
    mapping = sector.mesh._mapping()
    g = np.polynomial.legendre.leggauss(3)[0] * 0.5 + 0.5
    X = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1)
    det = mapping.detDF(X)
    assert np.all(det > 0) or np.all(det < 0)
    assert sector.mesh.nelements == 3 * 2 * 4 * 4 + 3 * (2 * 1 + 2) * 2 * 4
    v_exact = _analytic_volume(sb, sup.value, 3)
    assert sector.volume() == pytest.approx(v_exact, rel=1e-5)
    # the drive flank of the mesh passes through the grid nodes
    surf = sector.drive_surface(0)
    d = np.linalg.norm(drive.position.reshape(-1, 1, 3) - surf.reshape(1, -1, 3), axis=-1).min(axis=1)
    assert d.max() < 1e-9


def _fillets(sb: SyntheticBevel, drive, widening: float, rows: int = 25, drive_side: int = 1):
    u0, nv = float(drive.u[0]), drive.shape[1]
    return (sb.fillet(drive_side, rows, nv, u0, widening), sb.fillet(-drive_side, rows, nv, u0, widening))


def test_overlapping_fillets_rejected():
    sb = SyntheticBevel()
    drive, coast = sb.flanks(6, 5, u0=0.2)
    with pytest.raises(ValueError, match="overlap"):
        hypoid_sector(drive, coast, sb.z, _support(sb), fillets=_fillets(sb, drive, 0.004))
    with pytest.raises(ValueError, match="same profile lines"):
        other = SyntheticBevel(delta=math.radians(26.0)).flank(-1, 6, 5, u0=0.2, name="coast")
        hypoid_sector(drive, other, sb.z, _support(sb))
    # a fillet that does not start at the first grid row, or leaves the profile lines
    fd, fc = _fillets(sb, drive, 0.0005)
    with pytest.raises(ValueError, match="start at the flank grid's first row"):
        hypoid_sector(drive, coast, sb.z, _support(sb), fillets=(fd[1:], fc))
    shifted = fd.copy()
    shifted[..., 2] += 1e-4
    with pytest.raises(ValueError, match="off the flank's profile lines"):
        hypoid_sector(drive, coast, sb.z, _support(sb), fillets=(shifted, fc))


def _psi_of(p: np.ndarray) -> np.ndarray:
    return np.arctan2(-p[..., 0], p[..., 1])


@pytest.mark.parametrize("twist", [0.0, 6.0])
def test_tooth_sides_follow_the_fillet_to_the_cap(twist):
    """Below the first grid row the mesh's tooth side is the fillet (exact Bézier of the synthetic
    member, sampled at 25 rows) down to the cap angle, straight below it, and ends on the slot
    bottom (the root cone here); the cap sits where the exact fillet leans the cap angle; the
    reported deviation bounds the sliver left out below the cap."""
    sb = SyntheticBevel(twist=twist)
    drive, coast = sb.flanks(6, 5, u0=0.2)
    widening, cap = 0.0006, math.radians(70.0)
    spec = MeshSpec(thickness=2, height=10, space=1, rim=2, face=4, fillet_max_slope=cap)
    sector = hypoid_sector(drive, coast, sb.z, _support(sb), spec, fillets=_fillets(sb, drive, widening))
    pair, side = sector.pair, sector.pair.hi
    L = sector.L_fine[::2]  # the layers at the grid's columns
    np.testing.assert_allclose(L, drive.v, atol=1e-15)
    hr, hf = sb.heights(L)
    h0 = hr + 0.2 * (hf - hr)
    W, LL = np.meshgrid(np.linspace(0.0, 0.2, 801), L, indexing="ij")  # root line → first grid row
    h = hr[None] + W * (hf - hr)[None]
    zt, Rt = pair.zr(W, LL)  # the mesh's root line is the slot bottom, here the root cone
    z_ex, R_ex, _ = sb.zr(W, LL)
    np.testing.assert_allclose(np.stack([zt, Rt]), np.stack([z_ex, R_ex]), atol=1e-9)
    _, hi = pair.psi_sides(W, LL)
    t = 1.0 - np.sqrt(np.clip((h - hr) / (h0 - hr), 0.0, None))  # h(t) = h_r + (h_0 − h_r)(1 − t)²
    exact = _psi_of(sb.fillet_point(t, 0.2, LL, 1, widening))

    def lean(t, L):  # tan β = R |dψ/dh| of the exact fillet (lateral arc against the profile length)
        d = 1e-7
        p1, p0 = sb.fillet_point(t + d, 0.2, L, 1, widening), sb.fillet_point(t - d, 0.2, L, 1, widening)
        hr_, hf_ = sb.heights(L)
        dh = -2 * (0.2 * (hf_ - hr_)) * (1 - t) * 2 * d
        return np.hypot(p1[..., 0], p1[..., 1]) * np.abs(_psi_of(p1) - _psi_of(p0)) / np.abs(dh)

    tan_b = lean(np.minimum(t, 1 - 1e-6), LL)
    followed = tan_b < 0.97 * math.tan(cap)
    straight = tan_b > 1.03 * math.tan(cap)
    assert np.count_nonzero(followed) > 1000 and np.count_nonzero(straight) > 20
    err = np.abs(hi - exact) * Rt
    assert err[followed].max() < 2e-6  # m: PCHIP through 25 fillet rows of a 0.9 mm fillet
    gap = (exact - hi) * Rt  # the real fillet lies further into the space than the capped side
    assert np.all(gap[straight] > -1e-7)
    assert gap[straight].max() <= 1.05 * side.fillet.deviation.max()
    # the cap: the exact fillet leans the cap angle there (PCHIP slope of 25 rows)
    t_cap = 1.0 - np.sqrt(side.fillet.u_cap / 0.2)
    np.testing.assert_allclose(np.degrees(np.arctan(lean(t_cap, L))), 70.0, atol=0.3)
    g = np.polynomial.legendre.leggauss(3)[0] * 0.5 + 0.5
    det = sector.mesh._mapping().detDF(np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1))
    assert np.all(det > 0) or np.all(det < 0)


@pytest.fixture(scope="module")
def skew_member():
    """Skew (twisted) bevel member, root fillets below the grid, 5-tooth sector."""
    sb = SyntheticBevel(twist=6.0)
    drive, coast = sb.flanks(5, 6, u0=0.15)
    spec = MeshSpec(thickness=2, height=5, space=1, rim=2, face=5, n_teeth=5)
    bc, sector = hypoid_compliance(drive, coast, z_teeth=sb.z, support=_support(sb), E=E, nu=NU,
                                   module=0.004, spec=spec, element="hex27", intorder=6,
                                   fillets=_fillets(sb, drive, 0.0004, rows=9))
    return bc, sector, drive


def test_patches_are_the_clipped_rectangles(skew_member):
    """The FE load patches are the rectangles whose half-space response is removed: on every
    tooth, the area the facet quadrature sees is the clipped rectangle's (measured −1.1 … +1.4 %,
    +3.2 % at the tip–heel corner), also for the patches at the flank's corners, whose clip
    depends on an edge ending exactly at the node (−48 % there when round-off lost the clip)."""
    bc, sector, drive = skew_member
    a_s, a_z = bc.patch
    for tooth in (-1, 0, 1):
        _, _, area, _, rect = flank_patches(sector, sector.model, drive, tooth, a_s, a_z, 6)
        s_lo, s_hi, t_lo, t_hi = rect
        np.testing.assert_allclose(area, (s_hi - s_lo) * (t_hi - t_lo), rtol=0.05)


def test_maxwell_reciprocity(skew_member):
    bc, sector, drive = skew_member
    C0 = bc.total[list(bc.offsets).index(0)]
    assert np.abs(C0 - C0.T).max() <= 1e-10 * np.abs(C0).max()  # measured 2e-16
    assert np.all(np.diag(C0) > 0)
    # between teeth: load on tooth +1 read on tooth 0 equals load on tooth 0 read on tooth +1
    model = sector.model
    a_s, a_z = bc.patch
    L0, _ = flank_operator(sector, model, drive, 0, a_s, a_z, 6)
    L1, _ = flank_operator(sector, model, drive, 1, a_s, a_z, 6)
    C10 = L0.T @ model.solve(L1.toarray())
    C01 = bc.block(1)
    assert np.abs(C10 - C01.T).max() <= 1e-10 * np.abs(C01).max()  # measured 5e-16
    # the numbers the verification stage reports: the FE centre block is symmetric to round-off;
    # on a sector with clamped cuts, C[+o] and C[-o]^T differ (the cuts break the rotational
    # symmetry of the loaded pair), increasingly with the offset, as the cut comes closer
    rec = reciprocity_measures(bc.matrix, bc.offsets, bc.halfspace)
    assert rec["centre_asymmetry"] < 1e-12
    assert list(rec["offset"]) == [1, 2]
    assert np.all(rec["cross_tooth_mismatch"] > 1e-3)
    assert rec["cross_tooth_mismatch"][1] > rec["cross_tooth_mismatch"][0]
    assert np.all(rec["cross_tooth_mismatch_rms"] <= rec["cross_tooth_mismatch"] * np.sqrt(drive.u.size
                                                                                            * drive.v.size))


def test_reciprocity_measures_on_known_blocks():
    """The measures of constructed blocks: a known skew part of the centre block and a known
    mismatch between C[+1] and C[-1]^T are found exactly; the half space is added back."""
    rng = np.random.default_rng(3)
    n = 6
    a = rng.normal(size=(n, n))
    sym = a + a.T + 4 * n * np.eye(n)
    skew = np.zeros((n, n))
    skew[1, 4], skew[4, 1] = 0.05, -0.05
    b = rng.normal(size=(n, n))
    b_minus = b.T.copy()
    b_minus[2, 3] += 0.2  # C[-1]^T[3, 2] differs from C[+1][3, 2] by 0.2
    hs = np.full((n, n), 0.5)
    blocks = np.stack([b_minus, sym - hs + skew, b])
    rec = reciprocity_measures(blocks, [-1, 0, 1], hs)
    assert rec["centre_asymmetry"] == pytest.approx(0.1 / np.abs(sym + skew).max(), rel=1e-12)
    assert rec["cross_tooth_mismatch"][0] == pytest.approx(0.2 / np.abs(b).max(), rel=1e-12)
    assert rec["cross_tooth_mismatch_rms"][0] == pytest.approx(0.2 / np.linalg.norm(b), rel=1e-12)
    sym_only = reciprocity_measures(np.stack([b.T, sym, b]), [-1, 0, 1])
    assert sym_only["centre_asymmetry"] == 0.0 and sym_only["cross_tooth_mismatch"][0] == 0.0
    with pytest.raises(ValueError, match="centre block"):
        reciprocity_measures(blocks[:2], [-1, 1])
    with pytest.raises(ValueError, match="one block per"):
        reciprocity_measures(blocks, [-1, 0])


def test_neighbour_blocks_decay(skew_member):
    bc, _, _ = skew_member
    peak = {o: np.abs(bc.block(o)).max() for o in bc.offsets}
    for o in (-1, 1):
        assert peak[o] < 0.25 * peak[0]
        assert peak[2 * o] < 0.5 * peak[o]
    # the FE centre block (bulk + half space) is positive definite: any load does positive work
    total = bc.total[list(bc.offsets).index(0)]
    assert np.linalg.eigvalsh(0.5 * (total + total.T)).min() > 0


def test_straight_bevel_tooth_is_a_cantilever_on_an_elastic_foundation():
    """Rectangular straight bevel tooth (α = 0, δ = 5°: nearly cylindrical), unit load spread
    uniformly over the tip-row patches, mean normal deflection of the same patches (bulk: the
    half-space near field removed) against Timoshenko beam (plane strain, shear factor 1.2)
    plus the Sainsot et al. (2004) gear-body foundation term. The FE model is a 3-tooth sector
    with clamped cut faces and a clamped cylinder below the rim, stiffer than the full gear body
    of Sainsot's fit, so the band is [0.65, 1.0] (measured 0.73, see docs)."""
    sb = SyntheticBevel(delta=math.radians(5.0), R_m=0.30, b=0.02, h_a=0.004, h_f=0.005, s_m=0.0055,
                        alpha=0.0, z=12)
    drive, coast = sb.flanks(4, 5)
    _, R_root, _ = sb.zr(0.0, 0.0)
    r_s = R_root - 0.012
    bc, _ = hypoid_compliance(drive, coast, z_teeth=sb.z, support=Support("cylinder", r_s), E=E, nu=NU,
                              module=0.004, spec=MeshSpec(thickness=2, height=4, space=1, rim=2, face=2),
                              element="hex27", intorder=6)
    top = np.arange(drive.shape[1]) + (drive.shape[0] - 1) * drive.shape[1]
    fe = bc.block(0)[np.ix_(top, top)].sum() / top.size**2
    H = sb.h_a + sb.h_f - 0.5 * bc.patch[0]  # load height above the root line (patch clipped at tip)
    t, b = sb.s_m, sb.b
    Ep, G = E / (1 - NU**2), E / (2 * (1 + NU))
    bending = H**3 / (3 * Ep * b * t**3 / 12)
    shear = 1.2 * H / (G * b * t)
    h_fi, th_f = R_root / r_s, t / (2 * R_root)
    Ls, Ms, Ps, _ = SAINSOT_COEFFICIENTS @ np.array([1 / th_f**2, h_fi**2, h_fi / th_f, 1 / th_f, h_fi, 1.0])
    foundation = (Ls * (H / t) ** 2 + Ms * (H / t) + Ps) / (E * b)
    ratio = fe / (bending + shear + foundation)
    assert 0.65 < ratio < 1.0, ratio
    assert fe > bending + shear  # the foundation is not rigid


def test_stage_writes_complete_artefact(tmp_path, capsys):
    import json

    import xarray as xr

    from hypoidlab.cli import main
    from hypoidlab.io import file_sha256, read_artefact, variable, write_artefact

    sb = SyntheticBevel(twist=4.0)
    drive, coast = sb.flanks(4, 5, u0=0.1)
    surf = xr.merge([drive.to_dataset("pinion_drive_"), coast.to_dataset("pinion_coast_")])
    for side, fil in zip(("drive", "coast"), _fillets(sb, drive, 0.0003, rows=7)):
        surf[f"pinion_{side}_fillet_position"] = variable(fil, (f"pinion_{side}_fillet_u", f"pinion_{side}_v",
                                                                "xyz"), "m", "root fillet point")
    surf.attrs.update(pinion_drive_fillet_status="generated",
                      pinion_coast_fillet_status="not generated: test of the fallback")
    write_artefact(surf, tmp_path / "surfaces.nc", title="synthetic", stage="test", kind="hypoid-surfaces")
    _, R_toe, _ = sb.zr(0.0, -0.5 * sb.b)
    blank = xr.Dataset({k: variable(v, (), u, k) for k, (v, u) in {
        "z1": (sb.z, "1"), "z2": (40, "1"), "m_mn": (0.004, "m"), "youngs_modulus": (E, "Pa"),
        "poisson_ratio": (NU, "1"), "dfi1": (2 * R_toe, "m"), "pinion_bore_diameter": (0.0, "m"),
        "gear_bore_diameter": (0.2, "m"), "gear_mounting_face_distance": (0.03, "m")}.items()})
    write_artefact(blank, tmp_path / "blank.nc", title="synthetic", stage="test", kind="hypoid-blank")
    params = ('{"n_teeth": 5, "max_offset": 1, '
              '"mesh": {"thickness": 1, "height": 3, "space": 1, "rim": 1, "face": 2}, '
              '"fillet_max_slope": 70, "quadrature_order": 4}')
    out = tmp_path / "compliance_pinion.nc"
    argv = ["hypoid-compliance", "--member", "pinion", "--surfaces", str(tmp_path / "surfaces.nc"),
            "--blank", str(tmp_path / "blank.nc"), "--params", params, "--out", str(out)]
    assert main(argv) == 0
    ds = read_artefact(out, kind="hypoid-compliance")
    n = drive.shape[0] * drive.shape[1]
    assert ds["bulk_compliance"].shape == (3, n, n)
    assert list(ds["offset"].values) == [-1, 0, 1]
    assert ds["node_position"].shape == (n, 3)
    np.testing.assert_allclose(ds["node_position"].values, drive.position.reshape(-1, 3))
    assert int(ds["fe_elements_teeth"]) + int(ds["fe_elements_rim"]) == int(ds["fe_elements"])
    assert int(ds["fe_dof"]) > 0 and float(ds["time_wall"]) > 0 and float(ds["peak_memory"]) > 0
    assert ds.attrs["support"] == "cylinder"
    assert ds.attrs["full_ring"] == 1 and ds.attrs["n_teeth_model"] == sb.z  # the pinion default
    # the loaded side meshed on its fillet, the other continued along its flank (no fillet given)
    assert ds.attrs["fillet_loaded"] == "generated"
    assert ds.attrs["fillet_opposite"].startswith("not generated")
    assert "fillet_deviation_loaded" in ds and "fillet_deviation_opposite" not in ds
    assert ds["fillet_deviation_loaded"].attrs["units"] == "m"
    assert 0 < float(ds["fillet_deviation_loaded"].max()) < 3e-4
    # the coast flank as the loaded one
    out_c = tmp_path / "compliance_pinion_coast.nc"
    assert main([*argv[:-4], "--params", params[:-1] + ', "side": "coast"}', "--out", str(out_c)]) == 0
    dc = read_artefact(out_c, kind="hypoid-compliance")
    np.testing.assert_allclose(dc["node_position"].values, coast.position.reshape(-1, 3))
    assert dc.attrs["loaded_side"] == "coast" and dc.attrs["fillet_opposite"] == "generated"
    assert "fillet_deviation_opposite" in dc and "fillet_deviation_loaded" not in dc
    assert dc.attrs["loaded_side_sign"] == -ds.attrs["loaded_side_sign"]
    # bad input stops before the FE work, naming the key
    bad = [*argv[:-4], "--params", '{"n_teeth": 4, "pinion": {"full_ring": false}}', "--out",
           str(tmp_path / "x.nc")]
    assert main(bad) == 2
    assert not (tmp_path / "x.nc").exists()
    # a support cylinder inside the pinion's bore (from the blank) is refused, naming the key
    blank["pinion_bore_diameter"] = variable(1.3 * R_toe, (), "m", "bore")
    write_artefact(blank, tmp_path / "blank_bored.nc", title="synthetic", stage="test", kind="hypoid-blank")
    bored = [*argv[:5], "--blank", str(tmp_path / "blank_bored.nc"), "--params", params, "--out",
             str(tmp_path / "x.nc")]
    capsys.readouterr()
    assert main(bored) == 2
    assert "support_radius_ratio" in capsys.readouterr().err and not (tmp_path / "x.nc").exists()
    # the LTCA stage reads a compliance only as the member it was computed for
    from hypoidlab.io import ArtefactError
    from hypoidlab.stages.hypoid_ltca import member_compliance

    with pytest.raises(ArtefactError, match="passed as the gear compliance, but the artefact is the pinion"):
        member_compliance(ds, "gear", drive)
    # the verification stage on these artefacts (the ring as the "pinion", the coast-loaded ring
    # relabelled as the "gear", each relabelled as its own refined level) and two synthetic meshing
    # artefacts whose TVMS at 2000 N m differ by a known factor
    def relabel(src, name, **attrs):  # the same FE numbers under another member / mesh level
        d = read_artefact(src)
        d.attrs.update(attrs)
        d.to_netcdf(tmp_path / name)
        return str(tmp_path / name)

    gear = relabel(out_c, "cg.nc", member="gear")
    pin_ref = relabel(out, "cp_ref.nc", refinement=1.5)
    gear_ref = relabel(out_c, "cg_ref.nc", member="gear", refinement=1.5)
    roll = np.linspace(0, 1, 8, endpoint=False)
    tvms = 7e8 * (1 + 0.1 * np.cos(2 * np.pi * roll))
    for name, f, made_from in (("base", 1.0, (out, gear)), ("refined", 0.98, (pin_ref, gear_ref)),
                               ("far", 0.95, (pin_ref, gear_ref))):
        xr.Dataset({"tvms": (("load", "roll"), np.stack([0.5 * tvms, f * tvms]), {"units": "N m-1"})},
                   coords={"load": [1000.0, 2000.0], "roll": roll},
                   attrs={"hypoidlab_kind": "meshing",  # the provenance of an LTCA on these compliances
                          "hypoidlab_inputs_sha256": json.dumps([file_sha256(c) for c in made_from])},
                   ).to_netcdf(tmp_path / f"m_{name}.nc")
    ver = ["hypoid-verify", "--params", '{"load": 2000}', "--compliance-pinion", str(out),
           "--compliance-pinion-refined", pin_ref, "--compliance-gear", gear,
           "--compliance-gear-refined", gear_ref, "--meshing", str(tmp_path / "m_base.nc")]
    # a pinion artefact given as the gear, a "refined" level that is not finer: refused
    for swap, message in (((gear, str(out_c)), "passed as the gear compliance, but it is the pinion's"),
                          ((pin_ref, str(out)), "refined pinion compliance has mesh refinement 1.0")):
        wrong = [swap[1] if a == swap[0] else a for a in ver]
        assert main([*wrong, "--meshing-refined", str(tmp_path / "m_refined.nc"),
                     "--out", str(tmp_path / "bad.nc")]) == 2
        assert message in capsys.readouterr().err
        assert not (tmp_path / "bad.nc").exists()
    # the two LTCAs swapped: each must come from the compliances of its own level
    swapped = [str(tmp_path / "m_refined.nc") if a == str(tmp_path / "m_base.nc") else a for a in ver]
    assert main([*swapped, "--meshing-refined", str(tmp_path / "m_base.nc"),
                 "--out", str(tmp_path / "bad.nc")]) == 2
    assert "not from the base pinion compliance" in capsys.readouterr().err
    assert main([*ver, "--meshing-refined", str(tmp_path / "m_refined.nc"),
                 "--out", str(tmp_path / "v.nc")]) == 0
    v = read_artefact(tmp_path / "v.nc", kind="hypoid-verification")
    assert float(v["tvms_mean_change"]) == pytest.approx(-0.02, rel=1e-9)
    assert float(v["tvms_max"].sel(level="base")) == pytest.approx(7.7e8, rel=1e-9)
    assert int(v["passed_tvms_convergence"]) == 1 and list(v["passed_reciprocity"].values) == [1, 1]
    rec = reciprocity_measures(ds["bulk_compliance"].values, ds["offset"].values,
                               ds["halfspace_compliance"].values)
    assert float(v["centre_asymmetry"].sel(member="pinion", level="base")) == rec["centre_asymmetry"]
    np.testing.assert_array_equal(v["cross_tooth_mismatch"].sel(member="pinion", level="refined").values,
                                  rec["cross_tooth_mismatch"])
    assert int(v["fe_dof"].sel(member="gear", level="refined")) == int(dc["fe_dof"])
    assert main([*ver, "--meshing-refined", str(tmp_path / "m_far.nc"), "--out", str(tmp_path / "w.nc")]) == 0
    assert int(read_artefact(tmp_path / "w.nc")["passed_tvms_convergence"]) == 0
    assert main([*ver, "--meshing-refined", str(tmp_path / "m_far.nc"), "--params", '{"load": 1500}',
                 "--out", str(tmp_path / "y.nc")]) == 2  # no load case at 1500 N m


@pytest.mark.parametrize("drive_side", [1, -1])
def test_lifted_truncated_grid_is_continued_to_root_and_face_cones(drive_side):
    """A grid whose rows start 0.6 mm above the root cone and stop at 95 % of the depth (the
    pinion grids of the surfaces stage) is continued along its tangents to both cones: the mesh
    volume stays within 1e-4 of the analytic sector volume, and the drive flank sits on the
    requested side."""
    sb = SyntheticBevel(twist=-5.0)
    drive, coast = sb.flanks(8, 7, drive_side=drive_side, lift=0.0006, u1=0.95)
    sup = _support(sb)
    sector = hypoid_sector(drive, coast, sb.z, sup, MeshSpec(thickness=2, height=6, space=1, rim=2, face=4),
                           root_lift=(0.0006, 0.0006))
    assert sector.pair.sign_drive == drive_side
    assert sector.volume() == pytest.approx(_analytic_volume(sb, sup.value, 3), rel=1e-4)
    surf = sector.drive_surface(0).reshape(-1, 3)
    d = np.linalg.norm(drive.position.reshape(-1, 1, 3) - surf[None], axis=-1).min(axis=1)
    assert d.max() < 0.6 * sb.b / 8  # the grid lies on the drive side of the mesh (not the coast)


def test_narrower_coast_grid_is_continued_along_the_face():
    """A coast grid covering only 80 % of the face width (same surface) gives the same mesh volume."""
    sb = SyntheticBevel(twist=3.0)
    drive, _ = sb.flanks(7, 9)

    coast = replace(sb, b=0.8 * sb.b).flank(-1, 7, 7, name="coast")
    sup = _support(sb)
    sector = hypoid_sector(drive, coast, sb.z, sup, MeshSpec(thickness=2, height=4, space=1, rim=2, face=4))
    assert sector.volume() == pytest.approx(_analytic_volume(sb, sup.value, 3), rel=1e-4)


def test_full_ring_is_closed_and_has_the_volume_of_revolution():
    """n_teeth = z (even z = 12) closes the ring: no cut faces, volume of the full solid, and,
    the ring being rotationally periodic, C[+1] = C[−1]ᵀ (periodicity and Maxwell–Betti)."""
    sb = SyntheticBevel(twist=4.0)
    drive, coast = sb.flanks(5, 5)
    sup = _support(sb)
    spec = MeshSpec(thickness=1, height=3, space=1, rim=1, face=3, n_teeth=sb.z)
    sector = hypoid_sector(drive, coast, sb.z, sup, spec)
    assert sector.cut_facets.size == 0
    assert sector.volume() == pytest.approx(_analytic_volume(sb, sup.value, sb.z), rel=1e-5)
    bc, _ = hypoid_compliance(drive, coast, z_teeth=sb.z, support=sup, E=E, nu=NU, module=0.004,
                              spec=spec, max_offset=1, intorder=6)
    assert list(bc.offsets) == [-1, 0, 1]
    np.testing.assert_allclose(bc.block(1), bc.block(-1).T, rtol=0, atol=1e-6 * np.abs(bc.block(1)).max())
    rec = reciprocity_measures(bc.matrix, bc.offsets, bc.halfspace)
    assert rec["centre_asymmetry"] < 1e-12 and rec["cross_tooth_mismatch"][0] < 1e-9
    # the two-level full-ring correction with the coarse level = the fine mesh gives the ring back
    # exactly (sector + ring − sector), and without it the clamped sector is stiffer than the ring
    kw = dict(z_teeth=sb.z, support=sup, E=E, nu=NU, module=0.004, max_offset=1, intorder=6)
    five = replace(spec, n_teeth=5)
    plain, _ = hypoid_compliance(drive, coast, spec=five, **kw)
    corr, sec = hypoid_compliance(drive, coast, spec=five, full_ring_correction=1.0, **kw)
    np.testing.assert_allclose(corr.matrix, bc.matrix, rtol=0, atol=1e-9 * np.abs(bc.matrix).max())
    np.testing.assert_allclose(sec.correction, bc.matrix - plain.matrix, rtol=0,
                               atol=1e-9 * np.abs(bc.matrix).max())
    for o in (-1, 0, 1):
        assert np.abs(plain.block(o)).mean() < np.abs(bc.block(o)).mean()
    with pytest.raises(ValueError, match="full_ring_correction"):
        hypoid_compliance(drive, coast, spec=five, full_ring_correction=1.5, **kw)


def test_gear_support_is_the_mounting_face_of_the_blank():
    """The gear is clamped on the case's mounting face (the blank's body dimensions), the plane
    ``gear_mounting_face_distance`` behind the heel root point, with the case's bore."""
    import xarray as xr

    from hypoidlab.config import validate
    from hypoidlab.io import variable
    from hypoidlab.stages.hypoid_compliance import member_inputs

    sb = SyntheticBevel(twist=4.0)
    drive, _ = sb.flanks(4, 5, u0=0.1)
    params = validate({}, "hypoid_fe")

    def support(distance):
        blank = xr.Dataset({k: variable(v, (), u, k) for k, (v, u) in {
            "z2": (40, "1"), "m_mn": (0.004, "m"), "youngs_modulus": (E, "Pa"), "poisson_ratio": (NU, "1"),
            "gear_bore_diameter": (0.2, "m"), "gear_mounting_face_distance": (distance, "m")}.items()})
        return member_inputs(blank, "gear", params, drive)["support"]

    near, far = support(0.03), support(0.05)
    assert near.kind == "plane" and near.bore == pytest.approx(0.1, rel=1e-15)
    assert far.value - near.value == pytest.approx(0.02, rel=1e-12)
    # the plane lies behind (+z) the heel end of the root line by the distance
    heel = drive.position[0, -1, 2] - drive.u[0] * (drive.position[1, -1, 2] - drive.position[0, -1, 2]) / (
        drive.u[1] - drive.u[0])
    assert near.value - heel == pytest.approx(0.03, rel=1e-12)
