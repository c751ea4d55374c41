"""LTCA engine: separations, rigid TCA, synthetic load sharing, Hertz sanity, the spur roll loop,
and the spur-ltca stage end to end on a coarse synthetic case."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hypoidlab.contact.boussinesq import compliance_factor, flank_influence
from hypoidlab.contact.ltca import LTCAModel, MemberCompliance, roll_loop
from hypoidlab.contact.separation import PairGeometry, spur_placements
from hypoidlab.contact.solver import solve_load_distribution
from hypoidlab.geometry.grid import FlankGrid, tributary_area
from hypoidlab.geometry.spur import flank_grid, grid_start_radius, load_case

CASE = str(Path(__file__).resolve().parents[1] / "config" / "cases" / "spur_verification.yaml")
#: grids start this many base pitches below the start of active profile; the gear grid as far as
#: the study's (spur geometry `sap_margin`), so that the pinion tip's loaded contact stays on it
SAP_MARGIN = {"pinion": 0.02, "gear": 0.1}


@pytest.fixture(scope="module")
def pair():
    return load_case(CASE)


def grids_of(pair, n_profile, n_face):
    return {t: flank_grid(getattr(pair, t), "drive", n_profile, n_face, t,
                          r_start=grid_start_radius(pair, t, SAP_MARGIN[t])) for t in ("pinion", "gear")}


def beam_compliance(grid, root_radius, k_member=6e8, length=4e-3, neighbour=0.05):
    """SPD beam-like compliance: cantilever Green's function along the height × exponential kernel
    across the face (Schur product of SPD kernels), scaled to 1/k_member for a line load at mid
    profile; the neighbour teeth see ``neighbour`` of it."""
    pos = grid.position.reshape(-1, 3)
    y = np.linalg.norm(pos[:, :2], axis=1) - root_radius
    lo, hi = np.minimum.outer(y, y), np.maximum.outer(y, y)
    K = (lo**2 * (3 * hi - lo) / 6 + 0.5 * lo * 1e-5) * np.exp(
        -np.abs(np.subtract.outer(pos[:, 2], pos[:, 2])) / length)
    nu, nv = grid.shape
    f = np.zeros((nu, nv))
    f[nu // 2] = 1.0 / nv
    K *= (1.0 / k_member) / (f.ravel() @ K @ f.ravel())
    return MemberCompliance(np.array([-1, 0, 1]), np.stack([neighbour * K, K, neighbour * K]),
                            grid.u, grid.v)


def spur_model(pair, grids, cp, cg, contact, cutoff=3e-5, cell_gap="mean"):
    pin, gear, ref = spur_placements(pair.a_w, pair.pinion.z, pair.gear.z)
    geo = PairGeometry(grids["pinion"], grids["gear"], pin, gear)
    return LTCAModel(geo, cp, cg, contact, n_pairs=3, phi2_ref=ref, cutoff=cutoff, cell_gap=cell_gap)


@pytest.mark.parametrize("cell_gap", ["closest", "mean"])
def test_rigid_tca_of_involutes_is_conjugate(pair, cell_gap):
    """Unmodified involutes at the zero-backlash centre distance: the rigid gear angle is the
    conjugate one, ute ≡ 0, and the closed pairs touch along their whole face (under both cell
    gap rules: each pair's cells are turned onto its exact rigid contact)."""
    grids = grids_of(pair, 21, 5)
    model = spur_model(pair, grids, beam_compliance(grids["pinion"], pair.pinion.rf),
                       beam_compliance(grids["gear"], pair.gear.rf), np.zeros((105, 105)), cell_gap=cell_gap)
    centre = model.find_centre()
    for phi1 in centre + np.linspace(-0.5, 0.5, 5) * model.pitch:
        pos = model.position(float(phi1), centre)
        assert abs(pos.ute) < 1e-8  # rad
        in_contact = [a for a in range(3) if pos.closure[a] * pair.gear.rb < 1e-9]
        assert 1 <= len(in_contact) <= 2
        for a in in_contact:
            g = pos.gaps[a]
            k = int(np.argmin(g.s))
            # moment arm of a contact on the line of action is the gear base radius (the cell point
            # is the vertex of a parabola through sub-samples 1/7 of a node spacing apart: O(Δ³))
            assert g.h[k] == pytest.approx(pair.gear.rb, rel=2e-5)
            assert np.sum(g.s < 1e-9) >= grids["pinion"].shape[1]  # a line across the face


def test_winkler_springs(pair):
    """Independent springs c per pinion node (no gear, no contact compliance): every loaded cell
    obeys c p_k = h_k θ − s_k, every unloaded one h_k θ ≤ s_k, dT/dθ = Σ_loaded h_k²/c, and the
    pair shares are the sums of their cells."""
    grids = grids_of(pair, 15, 4)
    N = grids["pinion"].u.size * grids["pinion"].v.size
    c = 1e-9
    cp = MemberCompliance(np.array([0]), c * np.eye(N)[None], grids["pinion"].u, grids["pinion"].v)
    cg = MemberCompliance(np.array([0]), np.zeros((1, N, N)), grids["gear"].u, grids["gear"].v)
    model = spur_model(pair, grids, cp, cg, np.zeros((N, N)))
    centre = model.find_centre()
    n_pairs_loaded = set()
    for phi1 in centre + np.linspace(-0.5, 0.45, 6) * model.pitch:
        pos = model.position(float(phi1), centre)
        res = model.solve(pos, 150.0)
        sol = res.solution
        s = np.array([pos.gaps[a].s[k] for a, k in zip(res.cells_pair, res.cells_node)])
        h = np.array([pos.gaps[a].h[k] for a, k in zip(res.cells_pair, res.cells_node)])
        on = sol.p > 0
        np.testing.assert_allclose(c * sol.p[on], h[on] * sol.theta - s[on], rtol=1e-9,
                                   atol=1e-12 * sol.theta * h.max())
        assert np.all(h[~on] * sol.theta <= s[~on] + 1e-12 * sol.theta * h.max())
        assert sol.angular_stiffness == pytest.approx(np.sum(h[on] ** 2) / c, rel=1e-12)
        np.testing.assert_allclose(res.pair_force, np.bincount(res.cells_pair, sol.p, minlength=3))
        n_pairs_loaded.add(int((res.pair_force > 0).sum()))
    assert n_pairs_loaded == {1, 2}


CYLINDER_RADIUS = 0.02


def _cylinder_and_plane(x_e, y_e, lean):
    """PairGeometry of a pinion cylinder (radius 0.02 m about z; ψ ∈ ±0.2 rad × z ∈ ±5 mm, 41 × 5
    nodes) against a gear plane through (x_e, y_e) that leans toward it with slope −``lean``, from
    x = −6 mm to its tip edge x = x_e; identity placements. Returns (geo, ψ, z, cylinder normals,
    plane normal)."""
    from hypoidlab.contact.separation import MemberPlacement

    R = CYLINDER_RADIUS
    psi, z = np.linspace(-0.2, 0.2, 41), np.linspace(-0.005, 0.005, 5)
    P, Z = np.meshgrid(psi, z, indexing="ij")
    nrm = np.stack([np.sin(P), np.cos(P), 0 * P], -1)
    pin = R * nrm + np.stack([0 * P, 0 * P, Z], -1)
    x, zg = np.linspace(-0.006, x_e, 31), np.linspace(-0.01, 0.01, 9)
    X, ZG = np.meshgrid(x, zg, indexing="ij")
    gear = np.stack([X, y_e - lean * (X - x_e), ZG], -1)
    flat = np.zeros(X.shape)
    gp = FlankGrid(pin, nrm, tributary_area(pin), np.full(P.shape, -1 / R), 0 * P, psi, z)
    n_plane = -np.array([lean, 1.0, 0.0]) / np.hypot(lean, 1.0)
    gg = FlankGrid(gear, np.tile(n_plane, (*X.shape, 1)), tributary_area(gear), flat, flat, x, zg)
    place = MemberPlacement(np.array([0.0, 0.0, 1.0]), np.zeros(3), np.eye(3), 1000)
    return PairGeometry(gp, gg, place, place), psi, z, nrm, n_plane


def test_edge_cell_stands_for_its_node_where_the_node_is_closest():
    """A cell at the pinion grid's edge is a half box that does not sample its node. Where the node
    is the closest point of its cell (the gear plane's closest approach lies beyond the pinion
    flank, so the gap falls toward the edge row) the cell keeps the node's gap and with it the
    node's contact point, normal and moment arm (they came from the best sample, 7 µm inside)."""
    geo, psi, z, _, _ = _cylinder_and_plane(0.02, 0.02001, np.tan(0.3))
    gap = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
    last = np.arange(gap.s.size)[-z.size:]  # the row ψ = 0.2
    assert np.all(np.isfinite(gap.s[last])) and not gap.edge[last].any()
    node = {f: getattr(gap, f)[last].copy() for f in ("s", "point", "normal", "h")}
    geo.refine_cells(gap, np.flatnonzero(np.isfinite(gap.s)), 0.0, 0.0, rule="closest")
    for f, value in node.items():
        np.testing.assert_array_equal(getattr(gap, f)[last], value, err_msg=f)
    # the rows inside are sampled through their node: their gap can only fall
    assert np.all(np.diff(gap.s.reshape(psi.size, z.size)[:, 2]) < 0)


def test_mean_cell_gap_is_the_mean_over_the_box():
    """``rule="mean"``: a cell whose box faces the gear plane throughout takes the mean of the gaps
    at its 7 × 3 samples (here the exact cylinder–plane gaps along the cylinder normal, to the
    0.1 nm of the pinion spline near its ends); its point, normal, moment arm and gear parameters
    stay those of its closest point, and the returned closures are the closest points', the same
    under both rules."""
    geo, psi, z, _, n_plane = _cylinder_and_plane(0.006, 0.02001, 0.2)
    R = CYLINDER_RADIUS
    closest = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
    mean = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
    nodes = np.flatnonzero(np.isfinite(mean.s))
    q_closest = geo.refine_cells(closest, nodes, 0.0, 0.0, rule="closest")
    q_mean = geo.refine_cells(mean, nodes, 0.0, 0.0, rule="mean")
    np.testing.assert_allclose(q_mean, q_closest, rtol=1e-6)  # two projections (warm starts)
    iu, iv = np.divmod(nodes, z.size)
    interior = (iu > 0) & (iu < psi.size - 1) & (iv > 0) & (iv < z.size - 1) & (psi[iu] < 0.1)
    k = nodes[interior]
    dpsi = psi[1] - psi[0]
    samples = psi[iu[interior], None] + dpsi * ((np.arange(7) + 0.5) / 7 - 0.5)
    m = np.stack([np.sin(samples), np.cos(samples), 0 * samples], -1)
    plane = (n_plane @ [0.006, 0.02001, 0.0] - R * (m @ n_plane)) / (m @ n_plane)
    np.testing.assert_allclose(mean.s[k], plane.mean(axis=1), rtol=0, atol=1e-10)  # spline of the cylinder
    assert np.all(mean.s[k] > closest.s[k])
    for f in ("point", "normal", "h", "u_gear", "v_gear"):
        np.testing.assert_allclose(getattr(mean, f)[k], getattr(closest, f)[k], rtol=1e-6, atol=1e-12,
                                   err_msg=f)
    with pytest.raises(ValueError, match="cell gap rule 'middle'"):
        geo.refine_cells(mean, nodes, 0.0, 0.0, rule="middle")


def test_cell_whose_box_reaches_the_gear_edge_is_an_edge_contact():
    """A node just inside the gear plane's tip edge (ψ_e 2.7 mrad beyond it, less than half a node
    step) has an inner normal line, but its cell's closest point is the edge point: the cell's
    edge flag, which the edge-load diagnostics read, follows that point, under both rules; cells
    whose boxes stay inside keep an inner point and no flag."""
    x_e, y_e = 0.02001 * np.tan(0.1027), 0.02001
    geo, psi, z, _, _ = _cylinder_and_plane(x_e, y_e, 0.2)
    psi_e = np.arctan2(x_e, y_e)
    gap = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
    step = psi[1] - psi[0]
    reach = np.repeat((psi < psi_e) & (psi + 0.5 * step > psi_e), z.size)  # inside, box crosses
    inner = np.repeat(psi + 0.5 * step < psi_e, z.size)
    assert reach.sum() == z.size and not gap.edge[reach].any()
    nodes = np.flatnonzero(np.isfinite(gap.s))
    for rule in ("closest", "mean"):
        cell = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
        geo.refine_cells(cell, nodes, 0.0, 0.0, rule=rule)
        np.testing.assert_allclose(cell.point[reach][:, :2], np.tile([x_e, y_e], (z.size, 1)), atol=1e-12)
        assert cell.edge[reach].all(), rule
        assert not cell.edge[inner].any(), rule
        assert cell.edge[gap.edge].all(), rule  # the nodes past the edge stay edge contacts


def test_edge_contact_gap_is_the_distance_of_the_edge():
    """A pinion cylinder (radius R about z) against a gear plane that leans toward it and ends at
    its tip edge (x_e, y_e) before its closest approach: the edge is the closest point, and where a
    pinion normal line passes beyond it the gap is the edge line's distance from the cylinder,
    hypot(x_e, y_e) − R, for nodes and refined cells alike, with the edge point as contact point
    and the cylinder's normal at its foot. (Measured along the node's own normal it came out short
    by ≈ R δψ²/2, δψ the node's angle past the edge: 1.5 nm here, 5 µm on the quick grids of the
    ISO 23509 F.3 hypoid.) The foot of a point beyond the flank is the closest point of its
    boundary, also on a skewed parametrisation."""
    R, x_e, y_e, lean = CYLINDER_RADIUS, 0.002, 0.02001, 0.2
    geo, psi, z, nrm, n_plane = _cylinder_and_plane(x_e, y_e, lean)
    exact = np.hypot(x_e, y_e) - R
    psi_e = np.arctan2(x_e, y_e)
    gap = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
    # inside: along the normal to the plane −n_plane·X = −n_plane·(x_e, y_e, 0)
    m = nrm.reshape(-1, 3)
    plane = (n_plane @ [x_e, y_e, 0.0] - R * (m @ n_plane)) / (m @ n_plane)
    inside = np.repeat(psi < psi_e, z.size)
    np.testing.assert_allclose(gap.s[inside], plane[inside], rtol=1e-9)
    assert np.all(plane[inside] > exact)  # the edge is the closest point
    assert gap.edge.sum() == z.size  # the first row of nodes past the edge
    np.testing.assert_allclose(gap.s[gap.edge], exact, rtol=1e-8)
    naive = np.repeat(x_e * np.sin(psi) + y_e * np.cos(psi) - R, z.size)[gap.edge]
    assert np.all(exact - naive > 1e-9)  # the error of the gap along the node's own normal
    np.testing.assert_allclose(gap.point[gap.edge][:, :2], np.tile([x_e, y_e], (z.size, 1)), atol=1e-12)
    np.testing.assert_allclose(gap.normal[gap.edge], np.tile([np.sin(psi_e), np.cos(psi_e), 0.0],
                                                             (z.size, 1)), atol=1e-9)
    # cells (7 × 3 samples each): those that reach the edge stand for the edge point (under the
    # mean rule with the mean gap of their samples, which is above the edge's)
    nodes = np.flatnonzero(np.isfinite(gap.s))
    row = np.abs(psi - psi_e) < 0.5 * (psi[1] - psi[0])
    at_edge = np.repeat(row, z.size)
    for rule in ("closest", "mean"):
        cell = geo.pair_gap(0, 0.0, 0.0, gear_tooth=0)
        geo.refine_cells(cell, nodes, 0.0, 0.0, rule=rule)
        if rule == "closest":
            np.testing.assert_allclose(cell.s[at_edge], exact, rtol=1e-8)
        else:
            assert np.all(cell.s[at_edge] > exact)
        np.testing.assert_allclose(cell.point[at_edge][:, :2], np.tile([x_e, y_e], (z.size, 1)), atol=1e-12)
        assert np.all(cell.s[np.isfinite(cell.s)] >= exact * (1 - 1e-8))
    # feet beyond the flank: the closest point of its boundary, here on a skewed parametrisation
    # of the cylinder (ψ = u + 2 v, z = v: S_u · S_v ≠ 0), where the Gauss–Newton step clipped into
    # the box would stop off it
    from scipy.optimize import minimize_scalar

    from hypoidlab.contact.separation import FlankSurface

    U, V = np.meshgrid(psi, z, indexing="ij")
    skew = np.stack([R * np.sin(U + 2 * V), R * np.cos(U + 2 * V), V], -1)
    surf = FlankSurface(FlankGrid(skew, skew * [1, 1, 0] / R, tributary_area(skew), 0 * U, 0 * U, psi, z))
    Q = np.array([[0.021 * np.sin(0.3), 0.021 * np.cos(0.3), 0.001]])
    fu, fv, F, _ = surf.foot(Q, [0.0], [0.0])
    edge = minimize_scalar(lambda w: np.linalg.norm(surf.evaluate([0.2], [w])[0][0] - Q[0]),
                           bounds=(-0.005, 0.005), method="bounded", options={"xatol": 1e-12})
    assert fu[0] == 0.2 and fv[0] == pytest.approx(edge.x, abs=1e-9)
    assert np.linalg.norm(F[0] - Q[0]) == pytest.approx(edge.fun, rel=1e-12)


def test_hertz_line_contact():
    """Cylinder on a plane, half-space cells only (uniform h = 1 m): the contact half-width and the
    peak pressure at mid length match Hertz (Johnson 1985, eq. 4.43) within a cell and 6 %."""
    E, nu, R, w, L = 206e9, 0.3, 0.01, 2e5, 0.01
    Estar = 1.0 / (np.pi * compliance_factor(E, nu, E, nu))  # 1/E* = (1-ν²)/E + (1-ν²)/E
    b = np.sqrt(4 * w * R / (np.pi * Estar))
    x = np.linspace(-2.5 * b, 2.5 * b, 51)
    zz = np.linspace(-0.5 * L, 0.5 * L, 9)
    pos = np.stack(np.broadcast_arrays(x[:, None], 0 * x[:, None] + 0 * zz[None], zz[None]), -1)
    grid = FlankGrid(pos, np.tile([0.0, 1.0, 0.0], (*pos.shape[:2], 1)), tributary_area(pos),
                     np.zeros(pos.shape[:2]), np.zeros(pos.shape[:2]), x, zz)
    C = flank_influence(grid, E, nu, E, nu, near=3)
    s = np.repeat(x**2 / (2 * R), zz.size)
    sol = solve_load_distribution(C, s, np.ones(s.size), w * L)
    p = sol.p.reshape(x.size, zz.size)
    dx, dz = x[1] - x[0], zz[1] - zz[0]
    mid = zz.size // 2
    # the free ends carry more (edge effect of a finite line contact): compare the middle section
    # with Hertz for the load per length it actually carries
    w_mid = p[:, mid].sum() / dz
    b_mid = np.sqrt(4 * w_mid * R / (np.pi * Estar))
    half = 0.5 * (np.ptp(x[p[:, mid] > 0]) + dx)
    assert half == pytest.approx(b_mid, abs=dx)
    assert (p[:, mid] / (dx * dz)).max() == pytest.approx(2 * w_mid / (np.pi * b_mid), rel=0.03)


@pytest.fixture(scope="module")
def spur_run(pair):
    grids = grids_of(pair, 17, 4)
    N = 17 * 4
    contact = flank_influence(grids["pinion"], pair.pinion.E, pair.pinion.nu, pair.gear.E,
                              pair.gear.nu, near=1.5)
    model = spur_model(pair, grids, beam_compliance(grids["pinion"], pair.pinion.rf),
                       beam_compliance(grids["gear"], pair.gear.rf), contact)
    assert contact.shape == (N, N)
    torque = 200e3 * pair.gear.b * pair.gear.r
    return roll_loop(model, [torque], 10, 2), torque


def test_spur_roll_torque_balance_and_kkt(spur_run, pair):
    res, torque = spur_run
    assert res.torque_residual.max() <= 1e-9
    assert res.kkt_residual.max() <= 1e-9
    assert np.abs(res.torque_mismatch).max() <= 1e-9  # planar force system: T = |F| λ_g
    np.testing.assert_allclose(res.emf * res.lambda_gear, torque, rtol=1e-9)
    # every pinion involute normal is tangent to the pinion base circle: |F| λ_p = r_b1 Σ p (to the
    # accuracy of the cell normals, cross products of cubic-spline tangents: O(h³))
    np.testing.assert_allclose(res.emf * res.lambda_pinion, pair.pinion.rb * res.pair_force.sum(-1),
                               rtol=1e-6)
    # λ_g = r_b2 on the line of action; contacts of the gear tip edge lie off it (extended contact)
    np.testing.assert_allclose(res.lambda_gear, pair.gear.rb, rtol=4e-3)
    assert np.abs(res.ute).max() < 1e-7
    assert np.all(res.theta > 0)


def test_spur_single_double_alternation(spur_run, pair):
    res, _ = spur_run
    share = res.pair_force[0] / res.pair_force[0].sum(-1, keepdims=True)
    n_loaded = (share > 1e-3).sum(-1)
    assert set(n_loaded.tolist()) == {1, 2}
    single, double = n_loaded == 1, n_loaded == 2
    assert res.tvms[0, double].min() > res.tvms[0, single].max()
    # the loaded contact ratio exceeds the geometric one (contact extends under load: 1.824
    # against 1.649 here)
    cr = float(res.contact_ratio()[0])
    assert pair.contact_ratio + 0.1 <= cr <= pair.contact_ratio + 0.25
    # a pair alone in contact: its single-pair stiffness is the mesh stiffness
    for j in np.flatnonzero(single):
        a = int(np.argmax(share[j]))
        assert res.pair_stiffness[0, j, a] == pytest.approx(res.tvms[0, j], rel=1e-9)
    # two mesh cycles: periodic
    np.testing.assert_allclose(res.tvms[0, 10:], res.tvms[0, :10], rtol=1e-6)


def _stage_inputs(tmp_path, pair, sap_margin):
    """Coarse spur geometry artefact (13 × 3 flank grids starting ``sap_margin`` base pitches below
    the SAP) and a compliance artefact of the synthetic beam compliance, in ``tmp_path``."""
    from hypoidlab.config import validate
    from hypoidlab.contact.fe import BulkCompliance
    from hypoidlab.geometry.spur import case_json, geometry_dataset, load_grids
    from hypoidlab.io import write_artefact

    gparams = validate({"n_profile": 13, "n_face": 3, "sap_margin": sap_margin}, "spur_geometry")
    gds = geometry_dataset(pair, gparams, json.loads(case_json(CASE)))
    write_artefact(gds, tmp_path / "geometry.nc", title="g", stage="test", kind="spur-geometry")
    grids = load_grids(gds)
    parts = []
    for tag, member in (("pinion", pair.pinion), ("gear", pair.gear)):
        mc = beam_compliance(grids[tag], member.rf)
        bc = BulkCompliance(mc.matrix, mc.offsets, np.zeros(mc.matrix.shape[1:]), 1, 1, {},
                            grids[tag].shape, (1e-3, 1e-3), member=tag)
        parts.append(bc.to_dataset(prefix=f"{tag}_"))
    write_artefact(xr.merge(parts), tmp_path / "compliance.nc", title="c", stage="test",
                   inputs=[tmp_path / "geometry.nc"], kind="spur-compliance")
    return gds


def test_stage_writes_valid_meshing(tmp_path, pair, capsys):
    """spur-ltca end to end on the coarse geometry with a synthetic bulk compliance file."""
    from hypoidlab.cli import main
    from hypoidlab.io import read_artefact, write_artefact
    from hypoidlab.meshing import VARIABLES, validate_meshing

    # the stand-in beam compliance is softer than the FE's: the loaded tips reach further down
    gds = _stage_inputs(tmp_path, pair, 0.25)
    params = {"loads": [300, 100], "n_roll": 8, "cycles": 1, "contact_near": 1.5}
    rc = main(["spur-ltca", "--params", json.dumps(params), "--geometry", str(tmp_path / "geometry.nc"),
               "--compliance", str(tmp_path / "compliance.nc"), "--out", str(tmp_path / "meshing.nc")])
    assert rc == 0
    ds = validate_meshing(read_artefact(tmp_path / "meshing.nc", kind="meshing"))
    assert set(VARIABLES) <= set(ds.data_vars)
    np.testing.assert_allclose(ds["load"].values, np.array([100e3, 300e3]) * pair.gear.b * pair.gear.r)
    np.testing.assert_allclose(ds["tvms"].values, ds["emf"].values / ds["ced"].values)
    np.testing.assert_allclose(ds["load_sharing"].sum("pair").values, 1.0, rtol=1e-12)
    assert ds.attrs["pinion_mass"] == pytest.approx(gds.attrs["pinion_mass"])
    assert ds["force_map"].sum(("pinion_u", "pinion_v")).values == pytest.approx(ds["pair_force"].values)
    # bad parameter: named with its range before any work
    rc = main(["spur-ltca", "--params", json.dumps({"n_roll": 3}), "--geometry",
               str(tmp_path / "geometry.nc"), "--compliance", str(tmp_path / "compliance.nc"),
               "--out", str(tmp_path / "bad.nc")])
    assert rc == 2 and not (tmp_path / "bad.nc").exists()
    # a compliance computed for another geometry artefact is refused before any work
    other = tmp_path / "other.nc"
    write_artefact(gds.assign_attrs(note="another file"), other, title="g", stage="test",
                   kind="spur-geometry")
    rc = main(["spur-ltca", "--params", json.dumps(params), "--geometry", str(other),
               "--compliance", str(tmp_path / "compliance.nc"), "--out", str(tmp_path / "bad.nc")])
    assert rc == 2 and not (tmp_path / "bad.nc").exists()
    assert "not from the geometry artefact" in capsys.readouterr().err


def test_stage_stops_on_contact_beyond_the_flank_grids(tmp_path, pair, capsys):
    """Flank grids that start at the start of active profile (``sap_margin`` 0): under load the
    tips reach below them. The stage stops naming load and position, and writes nothing; the
    pinion-side check on its own names the row and the remedy."""
    from types import SimpleNamespace

    from hypoidlab.cli import main
    from hypoidlab.io import ArtefactError
    from hypoidlab.stages.spur_ltca import check_pinion_root

    _stage_inputs(tmp_path, pair, 0.0)
    params = {"loads": [300], "n_roll": 8, "cycles": 1, "contact_near": 1.5}
    rc = main(["spur-ltca", "--params", json.dumps(params), "--geometry", str(tmp_path / "geometry.nc"),
               "--compliance", str(tmp_path / "compliance.nc"), "--out", str(tmp_path / "meshing.nc")])
    err = capsys.readouterr().err
    assert rc == 2 and not (tmp_path / "meshing.nc").exists()
    assert re.search(r"pinion angle .* (gear torque|line load) .*contact beyond the modelled", err), err
    fmap = np.zeros((2, 4, 3, 5, 2))
    fmap[1, 2, 0, 0, 1] = 7.0  # a loaded cell on the lowest pinion row at the second load
    res = SimpleNamespace(force_map=fmap, roll=np.linspace(-0.1, 0.1, 4))
    with pytest.raises(ArtefactError, match=r"pinion angle 0.0333333 rad, line load 300 N/mm: 7 N on the "
                                            r"lowest row of the pinion flank grid.*sap_margin"):
        check_pinion_root(res, [100, 300])
    fmap[1, 2, 0, 0, 1] = 0.0
    check_pinion_root(SimpleNamespace(force_map=fmap, roll=res.roll), [100, 300])


def test_cutoff_does_not_change_the_answer(pair):
    """A tiny cut-off leaves out cells that close under load; the post-solve penetration check
    must add them back, giving the same θ and forces as a generous cut-off."""
    grids = grids_of(pair, 15, 4)
    contact = flank_influence(grids["pinion"], pair.pinion.E, pair.pinion.nu, pair.gear.E,
                              pair.gear.nu, near=1.5)
    cp = beam_compliance(grids["pinion"], pair.pinion.rf)
    cg = beam_compliance(grids["gear"], pair.gear.rf)
    torque = 300e3 * pair.gear.b * pair.gear.r
    out = {}
    for cut in (2e-7, 1e-4):
        model = spur_model(pair, grids, cp, cg, contact, cutoff=cut)
        centre = model.find_centre()
        pos = model.position(float(centre + 0.1 * model.pitch), centre)
        n0 = pos.pair.size
        res = model.solve(pos, torque)
        out[cut] = (res.solution.theta, res.pair_force, n0, res.cells_pair.size)
    assert out[2e-7][2] < out[1e-4][2]  # the small cut-off started from fewer cells ...
    assert out[2e-7][3] > out[2e-7][2]  # ... and had to add some
    assert out[2e-7][0] == pytest.approx(out[1e-4][0], rel=1e-10)
    np.testing.assert_allclose(out[2e-7][1], out[1e-4][1], rtol=1e-8, atol=1e-9 * torque)


def test_bilinear_interpolation_of_compliance_is_exact_at_nodes():
    from hypoidlab.contact.ltca import _interp2, bilinear_weights

    rng = np.random.default_rng(3)
    u, v = np.linspace(0, 1, 5), np.linspace(-1, 1, 4)
    A = rng.normal(size=(20, 20))
    C = A @ A.T
    uu, vv = np.repeat(u, 4), np.tile(v, 5)
    idx, w = bilinear_weights(u, v, uu, vv)
    np.testing.assert_allclose(_interp2(C, idx, w, idx, w), C, rtol=1e-12, atol=1e-12)
    # midway between two nodes along u: the mean of the two rows/columns
    i2, w2 = bilinear_weights(u, v, np.array([0.125]), np.array([v[1]]))
    np.testing.assert_allclose(_interp2(C, i2, w2, idx, w)[0], 0.5 * (C[1] + C[5]), rtol=1e-12)


@pytest.mark.parametrize("cell_gap", ["closest", "mean"])
def test_tangent_stiffness_is_the_local_derivative(pair, cell_gap):
    """tvms_tangent = d emf/d ced at each load: equal to a centred difference of the LTCA at
    T(1 ± 1e-4), at loads a decade apart (where a difference across the loads would not be)."""
    grids = grids_of(pair, 17, 4)
    contact = flank_influence(grids["pinion"], pair.pinion.E, pair.pinion.nu, pair.gear.E,
                              pair.gear.nu, near=1.5)
    model = spur_model(pair, grids, beam_compliance(grids["pinion"], pair.pinion.rf),
                       beam_compliance(grids["gear"], pair.gear.rf), contact, cell_gap=cell_gap)
    torques = 200e3 * pair.gear.b * pair.gear.r * np.array([0.02, 0.2, 2.0])
    res = roll_loop(model, torques, 5, single_pair=False)
    eps = 1e-4
    for il, T in enumerate(torques):
        r2 = roll_loop(model, [T * (1 - eps), T * (1 + eps)], 5, single_pair=False,
                       phi_centre=res.phi_centre)
        fd = (r2.emf[1] - r2.emf[0]) / (r2.ced[1] - r2.ced[0])
        np.testing.assert_allclose(res.tvms_tangent[il], fd, rtol=1e-6)
    # the stiffening contact: the tangent is never below the secant (equal where every loaded cell
    # was closed at no load, as for a single loaded cell at light load) and above it at high load
    # (at every position for closest-point cells; mean cells of this coarse grid, 17 nodes over
    # the profile, keep the light-load cell set up to the highest load at 2 of the 5 positions)
    assert np.all(res.tvms_tangent >= res.tvms * (1 - 1e-9))
    assert res.tvms_tangent[-1].mean() > res.tvms[-1].mean() * 1.01
    if cell_gap == "closest":
        assert np.all(res.tvms_tangent[-1] > res.tvms[-1] * 1.01)


def test_contact_ratio_places_entry_and_exit_by_the_share_below_the_threshold():
    """A pair carrying a share below the loaded threshold (1e-3) has the indicator share − 1e-3,
    not 0: its exit lies just after the last loaded sample, not a whole step later."""
    from hypoidlab.contact.ltca import RollResult

    nr, z1 = 4, 10
    force = np.array([[1.0, 0.0], [0.6, 0.4], [5e-4, 1 - 5e-4], [0.0, 1.0]])[None]  # (load, roll, pair)
    gap = np.where(force > 0, 0.0, 0.5)  # smallest loaded gap g/(h θ) of a pair without force
    step = 2 * np.pi / z1 / nr
    none = {name: None for name in RollResult.__dataclass_fields__}
    res = RollResult(**{**none, "roll": step * np.arange(nr), "pinion_teeth": np.tile([0, 1], (nr, 1)),
                        "emf": np.ones((1, nr)), "pair_force": force, "pair_gap": gap, "z_pinion": z1,
                        "timing": {}})
    # tooth 0: ψ = 0.999, 0.599, −5e-4, −0.5 and at the wrap tooth 1's first sample, −0.5;
    # tooth 1: −0.5, 0.399, 0.9985, 0.999 and tooth 2 (not tracked), −1
    loaded = (1 + 0.599 / 0.5995) + (0.399 / 0.899 + 2 + 0.999 / 1.999)
    assert res.contact_ratio()[0] == pytest.approx(loaded / nr, rel=1e-12)
