"""Whole-gear plane FE (reference/plane_fe.py) and the coupled potential energy method."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from hypoidlab.config import ConfigError
from hypoidlab.geometry.spur import load_case, mesh_placement
from hypoidlab.reference import plane_fe as pf
from hypoidlab.reference import potential_energy as pe

CASE = "config/cases/spur_verification.yaml"


@pytest.fixture(scope="module")
def spur():
    return load_case(CASE)


@pytest.fixture(scope="module")
def data(spur):
    return pe.PairData.from_pair(spur)


@pytest.fixture(scope="module")
def pinion_model(spur):
    return pf.gear_model(spur.pinion, plane="stress", refinement=1.0)


def _outer_facets(model, radius):
    bf = model.mesh.boundary_facets()
    pts = model.mesh.p[:, model.mesh.facets[:, bf]]
    return bf[np.all(np.abs(np.hypot(pts[0], pts[1]) - radius) < 1e-9 * radius, axis=0)]


@pytest.mark.parametrize("plane", ["stress", "strain"])
def test_annulus_torsion_against_timoshenko_goodier(plane):
    """Annulus a ≤ r ≤ b clamped at r = a, uniform tangential traction of total force F (per unit
    thickness) at r = b: τ_rθ = T/(2π r²), T = F b, so the outer circle turns by
    ω = T (1/a² − 1/b²)/(4π G) (Timoshenko & Goodier 1970, ch. 4; the formula of
    potential_energy.disc_torsion_compliance), the same in plane stress and plane strain."""
    a, b, E, nu = 0.015, 0.035, 206e9, 0.3
    model = pf.plane_model(pf.annulus_blocks(a, b, 4, 48), E, nu, a, plane)
    S, xq, _ = pf.facet_load_matrix(model, _outer_facets(model, b))
    e_t = np.column_stack([-xq[:, 1], xq[:, 0]]) / np.hypot(xq[:, 0], xq[:, 1])[:, None]
    force = 1.0
    tau = force / (2 * math.pi * b)
    u = model.solve((S[0] @ (tau * e_t[:, 0]) + S[1] @ (tau * e_t[:, 1]))[:, None])[:, 0]
    u_theta = float(((S[0].T @ u) * e_t[:, 0] + (S[1].T @ u) * e_t[:, 1]).sum()) / (2 * math.pi * b)
    G = E / (2 * (1 + nu))
    exact = force * b * b * (1 / a**2 - 1 / b**2) / (4 * math.pi * G)
    assert u_theta == pytest.approx(exact, rel=2e-4)


def test_maxwell_betti_and_sign(pinion_model, data):
    """c_{+1}(r_a, r_b) = c_{−1}(r_b, r_a) (reciprocity and the rotational periodicity of the mesh);
    the neighbours move away from their mates (c > 0) by more than the twist of the disc between
    bore and root circle alone, and less than the loaded tooth itself."""
    radii = pf.active_radii(data, "pinion", 5)
    cc = pf.cross_compliance(pinion_model, radii, offsets=(-1, 1, 2))
    plus, minus = cc.values[1], cc.values[0]
    assert np.allclose(plus, minus.T, rtol=1e-9, atol=0)
    assert not np.allclose(plus, plus.T, rtol=1e-3, atol=0)  # a real test: the table is not symmetric itself
    twist = pe.disc_torsion_compliance(data.pinion) * data.pinion.b  # per unit line load, m²/N
    assert np.all(plus > 1.5 * twist)
    assert np.all(cc.values[2] < plus)
    L0 = pf.flank_operator(pinion_model, radii[[2]], 0, 0.25 * data.pinion.m)
    own = float((L0.T @ pinion_model.solve(L0.toarray()))[0, 0])
    assert own > 3 * plus[2, 2]


def test_far_tooth_sees_less_than_the_twist(spur, data):
    """A single mesh force is a torque plus a force through the bore: the diametrically opposite
    tooth reads the twist minus the body's translation, so it moves less than the disc twist."""
    model = pf.gear_model(spur.pinion, refinement=0.75)
    r = pf.active_radii(data, "pinion", 5)[[2]]
    far = pf.cross_compliance(model, r, offsets=(12,)).values[0, 0, 0]
    twist = pe.disc_torsion_compliance(data.pinion) * data.pinion.b
    assert 0 < far < 0.6 * twist


def test_cross_compliance_converges(spur, data):
    r = pf.active_radii(data, "pinion", 5)[[0, 2, 4]]
    vals = [pf.cross_compliance(pf.gear_model(spur.pinion, refinement=f), r, (1,)).values[0]
            for f in (1.0, 1.5, 2.0)]
    for fine in vals[1:]:
        assert np.max(np.abs(fine / vals[0] - 1)) < 1e-3
    coarse = pf.cross_compliance(pf.gear_model(spur.pinion, refinement=0.5), r, (1,)).values[0]
    assert np.max(np.abs(coarse / vals[0] - 1)) > 1e-3  # the check resolves a coarse-mesh error


def test_plane_states_and_table_interpolation(spur, data, pinion_model):
    radii = pf.active_radii(data, "pinion", 7)
    stress = pf.cross_compliance(pinion_model, radii, (1,))
    strain = pf.cross_compliance(pf.gear_model(spur.pinion, plane="strain"), radii, (1,))
    # the neighbour response is mostly the in-plane shear of the disc (independent of λ): the two
    # states differ by a few per cent, plane strain stiffer on average (a cross compliance has no
    # energy bound, so not at every point)
    ratio = strain.values / stress.values
    assert np.all(np.abs(ratio - 1.0) < 0.03)
    assert ratio.mean() < 0.995
    assert float(stress.at(1, radii[2], radii[4])) == pytest.approx(stress.values[0, 2, 4], rel=1e-12)
    r_a, r_b = 0.5 * (radii[1] + radii[2]), 0.5 * (radii[4] + radii[5])
    direct = pf.cross_compliance(pinion_model, [r_a, r_b], (1,)).values[0, 0, 1]
    assert float(stress.at(1, r_a, r_b)) == pytest.approx(direct, rel=1e-3)


def test_bad_input_is_rejected(spur, pinion_model):
    with pytest.raises(ConfigError, match="plane FE state"):
        pf.gear_model(spur.pinion, plane="shell")
    with pytest.raises(ConfigError, match="refinement"):
        pf.gear_model(spur.pinion, refinement=20.0)
    with pytest.raises(ValueError, match="involute"):
        pf.flank_operator(pinion_model, [spur.pinion.rb * 0.99], 0, 1e-3)
    with pytest.raises(ValueError, match="offset 0"):
        pf.cross_compliance(pinion_model, [spur.pinion.r], (0,))


def test_pinion_tooth_plus_one_meets_gear_tooth_minus_one(spur):
    """The gear offset of the coupled PEM is minus the pinion one: the gear space that pinion
    tooth k sits in (mesh_placement, docs/conventions.md) moves by −1 per pinion tooth."""
    z1, z2 = spur.pinion.z, spur.gear.z
    phi1 = 0.01
    th1, th2 = mesh_placement(spur, phi1)
    space = []
    for k in (-1, 0, 1):
        a = th1 + 2 * math.pi * k / z1
        p = np.array([-spur.pinion.r * math.sin(a), spur.pinion.r * math.cos(a) - spur.a_w])
        c, s = math.cos(-th2), math.sin(-th2)
        pb = np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])
        space.append(math.atan2(-pb[0], pb[1]) / (2 * math.pi / z2))
    assert np.allclose(np.diff(np.floor(space)), -1.0)


class _Recorder:
    """A cross compliance that records its calls and returns a fixed value."""

    def __init__(self, value):
        self.value, self.calls = value, []

    def at(self, offset, r_load, r_read):
        self.calls.append((offset, float(r_load), float(r_read)))
        return self.value


def test_coupled_pem_limits(data):
    roll = np.linspace(0.0, 2 * math.pi / data.pinion.z, 40, endpoint=False)
    xi, inside = pe.contact_positions(data, roll, n_pairs=3)
    k_classic, k_pairs = pe.mesh_stiffness(data, xi, inside)
    zero = SimpleNamespace(at=lambda o, a, b: 0.0)
    k0, f0 = pf.mesh_stiffness_coupled(data, xi, inside, zero, zero)
    assert np.allclose(k0, k_classic, rtol=1e-12, atol=0)
    assert np.allclose(f0, k_pairs, rtol=1e-12, atol=0)
    # constant cross compliance = the disc twists: the shared-disc estimate
    b = data.face_width
    tp = _Recorder(pe.disc_torsion_compliance(data.pinion) * b)
    tg = _Recorder(pe.disc_torsion_compliance(data.gear) * b)
    k_disc, _ = pf.mesh_stiffness_coupled(data, xi, inside, tp, tg)
    assert np.allclose(k_disc, pe.mesh_stiffness_shared_disc(data, xi, inside), rtol=1e-12, atol=0)
    # 2 × 2 closed form with a cross term c: k = (a + d − 2c)/(a d − c²)
    c = 0.9e-9
    cp, cg = _Recorder(0.5 * c * b), _Recorder(0.5 * c * b)
    k2, _ = pf.mesh_stiffness_coupled(data, xi, inside, cp, cg)
    two = inside.sum(axis=1) == 2
    assert two.any() and (~two).any()
    comp = 1.0 / np.where(inside, k_pairs, np.inf)
    for i in np.flatnonzero(two):
        a, d = comp[i][inside[i]]
        assert k2[i] == pytest.approx((a + d - 2 * c) / (a * d - c * c), rel=1e-12)
    assert np.allclose(k2[~two], k_classic[~two], rtol=1e-12)
    # offsets and radii: response pair j, load pair l; pinion offset k_j − k_l, gear the negative,
    # the pinion radius of the pair further along the path larger, the gear radius smaller
    i = int(np.flatnonzero(two)[0])
    cp.calls.clear()
    cg.calls.clear()
    pf.mesh_stiffness_coupled(data, xi[[i]], inside[[i]], cp, cg)
    (o_a, load_a, read_a), (o_b, _, _) = cp.calls
    assert {o_a, o_b} == {1, -1}
    assert [o for o, _, _ in cg.calls] == [-o_a, -o_b]
    assert (read_a > load_a) == (o_a == 1)
    g_load, g_read = cg.calls[0][1:]
    assert (g_read < g_load) == (o_a == 1)
