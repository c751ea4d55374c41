"""3-D FE compliance: element kernel vs scikit-fem, cantilever vs Timoshenko, sector influence
numbers (reciprocity, convergence with refinement), artefact round trip."""

import itertools

import numpy as np
import pytest

from hypoidlab.contact import fe
from hypoidlab.geometry import spur

E, NU = 206e9, 0.3


def test_elasticity_kernel_equals_skfem_form():
    from skfem import Basis, ElementHex2, ElementVector, asm
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    pair = spur.load_case("config/cases/spur_verification.yaml")
    g = pair.pinion
    left, right = spur.tooth_outline(g, 8, 8, 3)
    spec = fe.SectorSpec(thickness=1, height=2, neck=1, rim=1, face=1, n_teeth=1, smoothing=20)
    blocks, _ = fe.sector_blocks(left, right, g.z, g.bore_radius, g.m, spec)
    hm = fe.extrude_blocks(blocks, np.linspace(-0.01, 0.01, 3))  # curved 27-node elements
    vec = Basis(hm.mesh, ElementVector(ElementHex2()), intorder=4)
    ref = asm(linear_elasticity(*lame_parameters(E, NU)), vec)
    mine = fe.elasticity_matrix(Basis(hm.mesh, ElementHex2(), intorder=4), E, NU)
    assert abs(ref - mine).max() < 1e-12 * abs(ref).max()


def _cantilever(n_length, n_height, n_width, element, solver="auto"):
    length, h, w, force = 0.1, 0.01, 0.01, 1000.0
    hm = fe.extrude_blocks([fe.rectangle_block(length, h, n_length, n_height)],
                           np.linspace(0.0, w, 2 * n_width + 1))
    clamp = fe.boundary_facets_where(hm.mesh, lambda p: np.abs(p[0]) < 1e-12)
    tip = fe.boundary_facets_where(hm.mesh, lambda p: np.abs(p[0] - length) < 1e-12)
    model = fe.elastic_model(hm, E, NU, clamp, element, solver)
    quad = fe.facet_quadrature(model, tip, 4)
    S, dA = quad.S, quad.dA
    mean_uy = np.asarray(S[1] @ np.ones(dA.size)) / dA.sum()  # end-face average of u_y
    U = model.solve(-force * mean_uy[:, None])  # uniform shear traction, total −F along y
    deflection = -(mean_uy @ U[:, 0])
    # Timoshenko cantilever: FL³/(3EI) + FL/(κGA), Cowper's κ = 10(1+ν)/(12+11ν)
    inertia, area, shear = w * h**3 / 12, w * h, E / (2 * (1 + NU))
    kappa = 10 * (1 + NU) / (12 + 11 * NU)
    return deflection / (force * length**3 / (3 * E * inertia) + force * length / (kappa * shear * area))


def test_cantilever_matches_timoshenko_beam():
    # 27-node hexahedra: within 2 % (the fully clamped end face is slightly stiffer than beam theory)
    ratio = _cantilever(10, 2, 2, "hex27")
    assert ratio == pytest.approx(1.0, abs=0.02)
    # both direct solvers give the same answer
    assert _cantilever(10, 2, 2, "hex27", "superlu") == pytest.approx(ratio, rel=1e-9)
    # trilinear hexahedra lock in bending on the same mesh
    assert _cantilever(10, 2, 2, "hex8") < 0.9


@pytest.fixture(scope="module")
def pinion_case():
    pair = spur.load_case("config/cases/spur_verification.yaml")
    g = pair.pinion
    left, right = spur.tooth_outline(g, 16, 24, 6)
    grid = spur.flank_grid(g, "drive", 7, 5, r_start=pair.r_sap_pinion)
    return g, left, right, grid


@pytest.fixture(scope="module")
def refinements(pinion_case):
    g, left, right, grid = pinion_case
    spec = fe.SectorSpec(thickness=2, height=5, neck=1, rim=2, face=3, smoothing=100)
    return {ref: fe.compliance_for_grid(left, right, grid, z=g.z, face_width=g.b,
                                        bore_radius=g.bore_radius, module=g.m, E=g.E, nu=g.nu,
                                        refinement=ref, spec=spec, patch=(0.4, 1.0), intorder=6,
                                        full_gear_correction=0.0)  # the sector part alone
            for ref in (1.0, 1.5, 2.0, 3.0)}


def test_maxwell_reciprocity_and_definiteness(refinements):
    bc = refinements[1.0]
    assert list(bc.offsets) == [-1, 0, 1]
    total = bc.total[1]
    assert np.abs(total - total.T).max() < 1e-6 * np.abs(total).max()
    assert np.linalg.eigvalsh(0.5 * (total + total.T)).min() > 0
    assert np.all(np.diag(bc.block(0)) > 0)  # bulk part stays positive after the subtraction


def _mid_column_sum(bc, offset, grid_shape):
    j = np.ravel_multi_index((grid_shape[0] // 2, grid_shape[1] // 2), grid_shape)
    return bc.block(offset)[:, j].sum()


def test_neighbour_blocks_change_little_with_refinement(refinements, pinion_case):
    """The neighbour-tooth response to a mid-flank load changes by < 2 % per step over
    refinements 1, 1.5, 2, 3 (measured 0.06–1.5 %; not monotone: the cut faces of this 3-tooth
    sector are clamped next to the neighbour teeth; on the whole gear, without cut faces, the
    same sums converge monotonically)."""
    shape = pinion_case[3].shape
    levels = sorted(refinements)
    for offset in (-1, 1):
        c = np.array([_mid_column_sum(refinements[r], offset, shape) for r in levels])
        assert np.all(c > 0)
        assert np.all(np.abs(np.diff(c)) < 0.02 * np.abs(c[1:]))


def test_bulk_self_compliance_converges(refinements, pinion_case):
    """Successive changes of the bulk self-compliance over refinements 1, 1.5, 2, 3 shrink at
    every step (measured: 6.3 %, 3.4 %, 2.4 % of the value). With the 0/1 point-in-patch count of
    the facet quadrature the sequence was erratic (23 %, 3.2 %, 4.5 %)."""
    nu_, nv_ = pinion_case[3].shape
    d = {r: np.diag(refinements[r].block(0)).reshape(nu_, nv_)[:, nv_ // 2] for r in refinements}
    levels = sorted(d)
    change = [np.abs(d[b] - d[a]).mean() for a, b in itertools.pairwise(levels)]
    assert change[0] > change[1] > change[2]
    assert change[2] < 0.03 * np.abs(d[3.0]).mean()
    # the bulk part grows from root to tip (bending), the half-space part is ~uniform
    assert np.all(np.diff(d[3.0]) > 0)


def _plate_face(order):
    """Quadrature, tiles and extents of the top face y = 5 mm of a 100 × 10 × 10 mm plate."""
    hm = fe.extrude_blocks([fe.rectangle_block(0.1, 0.01, 10, 3)], np.linspace(0.0, 0.01, 7))
    clamp = fe.boundary_facets_where(hm.mesh, lambda p: np.abs(p[0]) < 1e-12)
    top = fe.boundary_facets_where(hm.mesh, lambda p: np.abs(p[1] - 0.005) < 1e-12)
    model = fe.elastic_model(hm, E, NU, clamp, "hex27")
    quad = fe.facet_quadrature(model, top, order)
    ext = [fe.tile_extent(lambda x, k=k: x[:, k], quad.x, quad.tiles) for k in (0, 2)]
    return quad.x, quad.dA, [(lo[:, None], hi[:, None]) for _, lo, hi in ext]


@pytest.mark.parametrize("order", [4, 8])
def test_patch_weights_see_the_patch_area(order):
    """The load patches are the rectangles whose half-space response is removed: the facet
    quadrature must see their area, for any position of their edges between the points."""
    xq, dA, (sx, sz) = _plate_face(order)
    assert dA.sum() == pytest.approx(1e-3, rel=1e-12)
    rng = np.random.default_rng(1)
    c = np.column_stack([rng.uniform(0.02, 0.08, 40), rng.uniform(0.003, 0.007, 40)])
    a_s, a_z = 0.0043, 0.0017  # edges fall anywhere between the quadrature points
    bounds = (c[:, 0] - a_s, c[:, 0] + a_s, c[:, 1] - a_z, c[:, 1] + a_z)
    W, area = fe.patch_weights(xq[:, :1], xq[:, 2:], sx, sz, bounds, dA)
    np.testing.assert_allclose(area, 4 * a_s * a_z, rtol=1e-7)
    np.testing.assert_allclose(W.T @ dA, 1.0, rtol=1e-12)  # 1 N on every patch
    # a rectangle reaching past the face's edge z = 10 mm: the facets end there, cut or not
    edge = (np.array([0.04]), np.array([0.05]), np.array([0.008]), np.array([0.012]))
    for cut in (None, (False, False, False, np.array([True]))):
        bounds = edge if cut is None else (*edge[:3], np.array([0.01]))
        _, area = fe.patch_weights(xq[:, :1], xq[:, 2:], sx, sz, bounds, dA, cut)
        assert area[0] == pytest.approx(0.01 * 0.002, rel=1e-7)


def test_bulk_self_compliance_hardly_depends_on_the_facet_quadrature(pinion_case):
    """The FE is loaded on the rectangles whose half-space response is removed, at any facet
    order, so the bulk self-compliance (the difference of the two) moves little between the
    production order 8 and order 16: measured 3.4 % in the median, 6.2 % at most; with a 0/1
    point-in-patch count 18.5 % and 68 %."""
    g, left, right, grid = pinion_case
    spec = fe.SectorSpec(thickness=2, height=5, neck=1, rim=2, face=3, smoothing=100)
    kw = dict(z=g.z, face_width=g.b, bore_radius=g.bore_radius, module=g.m, E=g.E, nu=g.nu, spec=spec,
              patch=(0.4, 1.0), full_gear_correction=0.0)
    d = [np.diag(fe.compliance_for_grid(left, right, grid, intorder=o, **kw).block(0)) for o in (8, 16)]
    change = np.abs(d[0] / d[1] - 1)
    assert np.median(change) < 0.05 and change.max() < 0.1


def test_whole_gear_blocks_are_reciprocal(pinion_case):
    """On the whole gear (no cut faces) tooth o's response to a load on tooth 0 is, by rotation
    and Maxwell–Betti, the transpose of tooth 0's response to a load on tooth −o: the load
    operators of the other teeth are the rotated copies of tooth 0's (C[+o] = C[−o]ᵀ)."""
    g, left, right, grid = pinion_case
    spec = fe.SectorSpec(thickness=2, height=5, neck=1, rim=2, face=3, smoothing=100)
    bc = fe.compliance_for_grid(left, right, grid, z=g.z, face_width=g.b, bore_radius=g.bore_radius,
                                module=g.m, E=g.E, nu=g.nu, n_teeth=g.z, spec=spec, patch=(0.4, 1.0),
                                intorder=6, full_gear_correction=0.0)
    for o in (1, 2):
        assert np.abs(bc.block(o) - bc.block(-o).T).max() < 1e-9 * np.abs(bc.block(o)).max()
    assert np.abs(bc.block(1) - bc.block(1).T).max() > 1e-3 * np.abs(bc.block(1)).max()  # not trivially


def test_dataset_round_trip(refinements, tmp_path):
    from hypoidlab.io import read_artefact, write_artefact

    bc = refinements[1.0]
    path = write_artefact(bc.to_dataset("pinion_"), tmp_path / "c.nc", title="t", stage="test",
                          kind="spur-compliance")
    back = fe.BulkCompliance.from_dataset(read_artefact(path), "pinion_")
    np.testing.assert_array_equal(back.matrix, bc.matrix)
    np.testing.assert_array_equal(back.offsets, bc.offsets)
    assert back.dof == bc.dof and back.grid_shape == bc.grid_shape
    assert back.timing["total"] == pytest.approx(bc.timing["total"])


def test_bad_layout_raises(pinion_case):
    g, left, right, _ = pinion_case
    with pytest.raises(ValueError, match="n_teeth must be odd"):
        fe.sector_blocks(left, right, g.z, g.bore_radius, g.m, fe.SectorSpec(n_teeth=2))
    with pytest.raises(ValueError, match="bore radius"):
        fe.sector_blocks(left, right, g.z, 0.95 * g.rf, g.m, fe.SectorSpec())
    with pytest.raises(ValueError, match="exceeds the gear's"):
        fe.sector_blocks(left, right, g.z, g.bore_radius, g.m, fe.SectorSpec(n_teeth=g.z + 2))
    from hypoidlab.config import ConfigError
    from hypoidlab.stages.spur_compliance import spec_from_params

    with pytest.raises(ConfigError, match="n_teeth"):
        spec_from_params({"n_teeth": 4})


def test_bad_material_raises_before_assembly():
    hm = fe.extrude_blocks([fe.rectangle_block(0.1, 0.01, 2, 1)], np.linspace(0.0, 0.01, 3))
    clamp = fe.boundary_facets_where(hm.mesh, lambda p: np.abs(p[0]) < 1e-12)
    for bad, match in (({"E": 0.0}, "Young's modulus E .* got 0.0"), ({"E": np.nan}, "got nan"),
                       ({"nu": 0.5}, r"Poisson's ratio nu .*\(-1, 0.5\), got 0.5")):
        kw = {"E": E, "nu": NU, **bad}
        with pytest.raises(ValueError, match=match):
            fe.elastic_model(hm, kw["E"], kw["nu"], clamp)


def test_grid_off_the_loaded_flank_raises(pinion_case):
    g, left, right, _ = pinion_case
    coast = spur.flank_grid(g, "coast", 5, 3)
    with pytest.raises(ValueError, match="not on the left"):
        fe.compliance_for_grid(left, right, coast, z=g.z, face_width=g.b, bore_radius=g.bore_radius,
                               module=g.m, E=g.E, nu=g.nu)


def test_stage_writes_both_members(tmp_path):
    """The spur-compliance CLI on the quick configuration: artefact content for the LTCA."""
    import json

    import yaml

    from hypoidlab.cli import main
    from hypoidlab.io import read_artefact

    geo = yaml.safe_load(open("config/quick.yaml"))["spur"]["geometry"]
    fe_params = yaml.safe_load(open("config/quick.yaml"))["spur"]["fe"]
    geometry = tmp_path / "geometry.nc"
    assert main(["spur-geometry", "--params", json.dumps(geo), "--case",
                 "config/cases/spur_verification.yaml", "--out", str(geometry)]) == 0
    out = tmp_path / "compliance.nc"
    assert main(["spur-compliance", "--params", json.dumps(fe_params), "--geometry", str(geometry),
                 "--out", str(out)]) == 0
    ds = read_artefact(out, kind="spur-compliance")
    grids = read_artefact(geometry)
    for tag in ("pinion", "gear"):
        var = ds[f"{tag}_bulk_compliance"]
        n = grids[f"{tag}_u"].size * grids[f"{tag}_v"].size
        assert var.dims == (f"{tag}_offset", f"{tag}_node_i", f"{tag}_node_j")
        assert var.shape == (3, n, n) and var.attrs["units"] == "m N-1"
        assert list(ds[f"{tag}_offset"].values) == [-1, 0, 1]
        assert int(ds[f"{tag}_fe_dof"]) > 1000
        assert np.all(np.isfinite(var.values))
    # an out-of-range override is refused before any work
    assert main(["spur-compliance", "--params", json.dumps(fe_params), "--geometry", str(geometry),
                 "--refinement", "9", "--out", str(tmp_path / "x.nc")]) == 2
    # so are a sector wider than the pinion and a neck down to the bore, naming the key
    from hypoidlab.config import ConfigError
    from hypoidlab.geometry.spur import load_pair
    from hypoidlab.stages.spur_compliance import check_members

    pair = load_pair(grids)
    full = {"n_teeth": 3, "neck_depth": 1.0}
    check_members(pair, full)
    with pytest.raises(ConfigError, match="'n_teeth' = 27 exceeds the 25 teeth of the pinion"):
        check_members(pair, dict(full, n_teeth=27))
    deep = (pair.pinion.rf - pair.pinion.bore_radius) / pair.pinion.m
    with pytest.raises(ConfigError, match=r"'neck_depth'.* pinion"):
        check_members(pair, dict(full, neck_depth=deep + 0.01))
    assert not (tmp_path / "x.nc").exists()


def test_whole_gear_correction_removes_sector_size_dependence(pinion_case):
    """Clamped cut faces stiffen a 3-tooth sector (the body rotation is suppressed); the coarse
    whole-gear correction makes 3- and 5-tooth sectors agree."""
    g, left, right, grid = pinion_case
    spec = fe.SectorSpec(thickness=2, height=5, neck=1, rim=2, face=3, smoothing=100)
    kw = dict(z=g.z, face_width=g.b, bore_radius=g.bore_radius, module=g.m, E=g.E, nu=g.nu,
              spec=spec, patch=(0.4, 1.0), intorder=6)
    raw3 = fe.compliance_for_grid(left, right, grid, n_teeth=3, full_gear_correction=0.0, **kw)
    cor3 = fe.compliance_for_grid(left, right, grid, n_teeth=3, full_gear_correction=0.5, **kw)
    cor5 = fe.compliance_for_grid(left, right, grid, n_teeth=5, full_gear_correction=0.5, **kw)
    shape = grid.shape
    for offset in (-1, 0, 1):
        a, b = _mid_column_sum(cor3, offset, shape), _mid_column_sum(cor5, offset, shape)
        assert a == pytest.approx(b, rel=0.02)
    # the sector supports had suppressed most of the neighbour coupling and part of tooth 0's
    assert _mid_column_sum(cor3, 1, shape) > 2 * _mid_column_sum(raw3, 1, shape)
    assert _mid_column_sum(cor3, 0, shape) > 1.1 * _mid_column_sum(raw3, 0, shape)
    total = cor3.total[1]
    assert np.abs(total - total.T).max() < 1e-6 * np.abs(total).max()
