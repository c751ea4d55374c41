"""Independent spur stiffness references (potential energy, ISO 6336-1, Kuang & Yang) and the
verification numbers of the spur-verify stage, on their own numbers and on synthetic data."""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import quad

from hypoidlab.config import ConfigError, validate
from hypoidlab.reference import iso6336
from hypoidlab.reference import kuang_yang as ky
from hypoidlab.reference import potential_energy as pe
from hypoidlab.stages import spur_verify as sv

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "config" / "cases" / "spur_verification.yaml"


def tooth(z, x=0.0, m=3e-3, b=0.02, bore=None):
    r_f = 0.5 * m * z - 1.25 * m + x * m
    return pe.ToothData(m=m, z=z, alpha=math.radians(20), b=b, E=206e9, nu=0.3,
                        bore_radius=0.45 * r_f if bore is None else bore, x=x, rho_a0=0.38 * m)


@pytest.fixture(scope="module")
def pair():
    return pe.PairData(tooth(25, bore=15e-3), tooth(35, bore=20e-3))


# ----------------------------------------------------------------------------------------------
# potential energy method
# ----------------------------------------------------------------------------------------------
def test_hertz_stiffness_is_yang_lin_formula():
    E, nu, b = 206e9, 0.3, 0.02
    assert pe.hertz_stiffness(b, E, nu) == pytest.approx(math.pi * E * b / (4 * (1 - nu**2)), rel=1e-14)
    # dissimilar materials: symmetric, between the two equal-material values
    k12 = pe.hertz_stiffness(b, 206e9, 0.3, 110e9, 0.34)
    assert k12 == pytest.approx(pe.hertz_stiffness(b, 110e9, 0.34, 206e9, 0.3), rel=1e-14)
    assert pe.hertz_stiffness(b, 110e9, 0.34) < k12 < pe.hertz_stiffness(b, 206e9, 0.3)


def test_pair_kinematics_match_closed_forms(pair):
    # unshifted pair: α_w = α, a_w = m (z1+z2)/2; ε_α from the textbook formula
    m, a = 3e-3, math.radians(20)
    rb1, rb2 = 0.5 * m * 25 * math.cos(a), 0.5 * m * 35 * math.cos(a)
    ra1, ra2 = 0.5 * m * 25 + m, 0.5 * m * 35 + m
    eps = (math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - 0.5 * m * 60 * math.sin(a)) / (
        math.pi * m * math.cos(a))
    assert pair.alpha_w == pytest.approx(a, abs=1e-14)
    assert pair.contact_ratio == pytest.approx(eps, rel=1e-12)
    # shifted pair: inverse involute solves inv α_w = inv α + 2 tan α (x1+x2)/(z1+z2)
    sp = pe.PairData(tooth(25, x=0.3), tooth(35, x=0.1))
    lhs = math.tan(sp.alpha_w) - sp.alpha_w
    assert lhs == pytest.approx(math.tan(a) - a + 2 * math.tan(a) * 0.4 / 60, rel=1e-12)


def test_involute_integrals_against_adaptive_quadrature():
    t = tooth(25, bore=15e-3)
    xi = 0.5 * (math.sqrt(t.ra**2 - t.rb**2) + 0.3 * t.rb)
    got = pe.tooth_compliances(t, np.array([xi]))
    rb, tb, b, E = t.rb, t.theta_b, t.b, t.E
    G = E / 2.6
    tc = xi / rb - tb

    def sec(tau):
        return (rb * ((tau + tb) * math.cos(tau) - math.sin(tau)),
                rb * ((tau + tb) * math.sin(tau) + math.cos(tau)))

    def arm(y):
        return math.cos(tc) * (yc - y) - xc * math.sin(tc)

    xc, yc = sec(tc)

    def f_bend(tau):
        x, y = sec(tau)
        return arm(y) ** 2 / (E * (2 * x) ** 3 * b / 12) * rb * (tau + tb) * math.cos(tau)

    def f_shear(tau):
        x, _ = sec(tau)
        return 1.2 * math.cos(tc) ** 2 / (G * 2 * x * b) * rb * (tau + tb) * math.cos(tau)

    # straight segment of the root below the base circle, by quadrature as well
    hb, yb = rb * math.sin(tb), rb * math.cos(tb)
    yf = math.sqrt(t.rf**2 - hb**2)
    seg_b = quad(lambda y: arm(y) ** 2 / (E * (2 * hb) ** 3 * b / 12), yf, yb)[0]
    bend = quad(f_bend, -tb, tc, epsabs=0, epsrel=1e-12)[0] + seg_b
    seg_s = 1.2 * math.cos(tc) ** 2 * (yb - yf) / (G * 2 * hb * b)
    shear = quad(f_shear, -tb, tc, epsabs=0, epsrel=1e-12)[0] + seg_s
    assert got["bending"][0] == pytest.approx(bend, rel=1e-9)
    assert got["shear"][0] == pytest.approx(shear, rel=1e-9)

    def f_axial(tau):
        x, _ = sec(tau)
        return math.sin(tc) ** 2 / (E * 2 * x * b) * rb * (tau + tb) * math.cos(tau)

    seg_a = math.sin(tc) ** 2 * (yb - yf) / (E * 2 * hb * b)
    axial = quad(f_axial, -tb, tc, epsabs=0, epsrel=1e-12)[0] + seg_a
    assert got["axial"][0] == pytest.approx(axial, rel=1e-9)
    # fillet foundation (Sainsot et al. 2004, eq. for 1/k_f): u_f from the root circle to where
    # the line of action crosses the tooth centreline, found geometrically: the line through the
    # contact point tangent to the base circle at the polar angle π/2 − θ_b + ξ/r_b
    a_t = math.pi / 2 - tb + xi / rb
    T = (rb * math.cos(a_t), rb * math.sin(a_t))
    assert math.hypot(xc - T[0], yc - T[1]) == pytest.approx(xi, rel=1e-12)  # the roll distance
    y_cross = T[1] + (yc - T[1]) * (0.0 - T[0]) / (xc - T[0])
    u, s_f = y_cross - t.rf, 2 * t.rf * t.theta_f
    L, M, P, Q = t.sainsot_coefficients
    found = math.cos(tc) ** 2 / (E * b) * (L * (u / s_f) ** 2 + M * (u / s_f)
                                           + P * (1 + Q * math.tan(tc) ** 2))
    assert got["foundation"][0] == pytest.approx(found, rel=1e-12)
    assert got["tooth"][0] == pytest.approx(bend + shear + axial + found, rel=1e-9)


def test_plane_strain_option_scales_bending_and_compression_only():
    """``plane_strain=True`` (config spur.verify.plane_strain) takes E/(1 − ν²) for bending and
    axial compression; shear (G) and the Sainsot foundation (fitted with E) stay."""
    t = tooth(25, bore=15e-3)
    xi = np.linspace(0.3 * t.rb, math.sqrt(t.ra**2 - t.rb**2), 5)
    stress, strain = pe.tooth_compliances(t, xi), pe.tooth_compliances(t, xi, plane_strain=True)
    for name in ("bending", "axial"):
        np.testing.assert_allclose(strain[name], (1 - t.nu**2) * stress[name], rtol=1e-12)
    for name in ("shear", "foundation"):
        np.testing.assert_array_equal(strain[name], stress[name])


def test_sainsot_coefficients_inside_the_fitted_ranges(pair):
    # ranges of L*, M*, P*, Q* over the parameter field fitted by Sainsot et al. (2004)
    ranges = [(6.82, 6.94), (1.08, 3.29), (2.56, 13.47), (0.141, 0.62)]
    for t in (pair.pinion, pair.gear):
        for value, (lo, hi) in zip(t.sainsot_coefficients, ranges):
            assert lo <= value <= hi
    # θ_f from the rack: the tooth foot is wider than the tooth at the base circle
    assert pair.pinion.theta_f > pair.pinion.theta_b
    # pinned values of this implementation (θ_f from the rack, h_a* + c*; the coefficient table
    # checked against its transcription in the open-source ROSS package, whose own θ_f uses h_a*
    # only and gives 0.1132 for the pinion): a changed coefficient or argument fails here
    assert pair.pinion.theta_f == pytest.approx(0.12052, abs=1e-5)
    assert pair.gear.theta_f == pytest.approx(0.08608, abs=1e-5)
    for t, ref in ((pair.pinion, (6.8868, 1.2195, 2.9214, 0.4583)),   # h_fi = 2.25
                   (pair.gear, (6.9001, 1.2010, 3.2820, 0.4566))):    # h_fi = 2.4375
        assert np.allclose(t.sainsot_coefficients, ref, rtol=0, atol=1.5e-4)


def test_root_below_and_above_base_circle_join_continuously():
    # z = 41 has r_f < r_b, z = 42 has r_f > r_b on the 20°, 1.25 m dedendum rack
    t41, t42 = tooth(41), tooth(42)
    assert t41.rf < t41.rb and t42.rf > t42.rb
    k = []
    for t in (t41, t42):
        xi = t.rb * math.tan(math.radians(20))  # pitch point
        k.append(1.0 / pe.tooth_compliances(t, xi)["tooth"])
    assert k[1] == pytest.approx(k[0], rel=0.03)


def test_single_pair_stiffness_shape_and_iso_band(pair):
    xi = np.linspace(pair.xi_start, pair.xi_end, 201)
    k = pe.single_pair_stiffness(pair, xi)
    i_max = int(np.argmax(k))
    # softest at the ends of the path, stiffest inside, near the middle
    assert k[0] < 0.8 * k[i_max] and k[-1] < 0.8 * k[i_max]
    assert 0.3 < (xi[i_max] - pair.xi_start) / (pair.xi_end - pair.xi_start) < 0.7
    iso = iso6336.from_pair(pair)
    assert abs(k.max() / iso.single - 1) < 0.20
    # per unit face width in the usual range of steel spur gears, N/(mm µm)
    assert 10 < k.max() / pair.face_width / 1e9 < 20


def test_mesh_stiffness_is_sum_over_pairs_and_alternates(pair):
    period = 2 * math.pi / 25
    roll = np.arange(200) * period / 200
    xi, inside = pe.contact_positions(pair, roll, 3)
    km, kp = pe.mesh_stiffness(pair, xi, inside)
    n = inside.sum(axis=1)
    assert set(np.unique(n)) == {1, 2}
    assert np.mean(n == 2) == pytest.approx(pair.contact_ratio - 1, abs=0.01)
    assert np.allclose(km, kp.sum(axis=1))
    assert km[n == 2].min() > km[n == 1].max()
    assert abs(km.mean() / iso6336.from_pair(pair).mesh - 1) < 0.15


def test_disc_torsion_compliance_thin_ring_limit_and_magnitude(pair):
    """c_t against the thin-ring limit (shear strain τ/G over a ring of radial thickness t: the
    rotation is T t/(2π G b r³)) and against the Sainsot foundation compliance it is part of."""
    t = pair.pinion
    for eps in (1e-3, 1e-4):
        ring = replace(t, bore_radius=t.rf / (1 + eps))
        g_mod = t.E / (2 * (1 + t.nu))
        thickness = t.rf - ring.bore_radius
        expected = t.rb**2 * thickness / (2 * math.pi * g_mod * t.b * ring.bore_radius**3)
        assert pe.disc_torsion_compliance(ring) == pytest.approx(expected, rel=3 * eps)
    # a smaller bore twists more (the shear stress grows as 1/r²); the twist is a fraction of the
    # whole foundation compliance
    small_bore = replace(t, bore_radius=0.5 * t.bore_radius)
    assert pe.disc_torsion_compliance(small_bore) > pe.disc_torsion_compliance(t)
    xi_c = t.rb * math.tan(pair.alpha_w)
    found = float(pe.tooth_compliances(t, np.array([xi_c]))["foundation"][0])
    assert 0.05 < pe.disc_torsion_compliance(t) / found < 0.6


def test_mesh_stiffness_with_shared_disc_twist(pair):
    period = 2 * math.pi / 25
    roll = np.arange(120) * period / 120
    xi, inside = pe.contact_positions(pair, roll, 3)
    km, kp = pe.mesh_stiffness(pair, xi, inside)
    kc = pe.mesh_stiffness_shared_disc(pair, xi, inside)
    n = inside.sum(axis=1)
    assert np.allclose(kc[n == 1], km[n == 1], rtol=1e-12)
    # two pairs: closed form of the 2×2 compliance, 1ᵀC⁻¹1 = (a + b − 2c)/(ab − c²)
    c = pe.disc_torsion_compliance(pair.pinion) + pe.disc_torsion_compliance(pair.gear)
    j = np.flatnonzero(n == 2)
    k2 = np.sort(kp[j], axis=1)[:, -2:]
    a, b = 1 / k2[:, 0], 1 / k2[:, 1]
    assert np.allclose(kc[j], (a + b - 2 * c) / (a * b - c**2), rtol=1e-12)
    assert np.all(kc[j] < km[j])


def test_bad_tooth_data_is_refused():
    with pytest.raises(ConfigError, match="bore_radius"):
        tooth(25, bore=0.05)
    with pytest.raises(ValueError, match="outside the involute"):
        pe.tooth_compliances(tooth(25), np.array([1.0]))


# ----------------------------------------------------------------------------------------------
# ISO 6336-1
# ----------------------------------------------------------------------------------------------
def test_iso_q_prime_and_factors():
    q = iso6336.flexibility_q(25, 35)
    assert q == pytest.approx(0.04723 + 0.15551 / 25 + 0.25791 / 35, rel=1e-14)
    assert q == pytest.approx(0.0608193, abs=1e-7)  # pinned, independent evaluation of ISO 6336-1 (C1-C9)
    assert iso6336.flexibility_q(25, 35, 0.3, -0.2) == pytest.approx(
        0.04723 + 0.15551 / 25 + 0.25791 / 35 - 0.00635 * 0.3 - 0.11654 * 0.3 / 25
        - 0.00193 * -0.2 - 0.24188 * -0.2 / 35 + 0.00529 * 0.09 + 0.00182 * 0.04, rel=1e-12)
    # infinitely many teeth, no shift: c'_th = 1/C1
    assert 1 / iso6336.flexibility_q(1e12, 1e12) == pytest.approx(1 / 0.04723, rel=1e-9)
    assert iso6336.basic_rack_factor(1.2, math.radians(20)) == pytest.approx(1.0)
    assert iso6336.basic_rack_factor(1.25, math.radians(20)) == pytest.approx(0.975)
    assert iso6336.basic_rack_factor(1.25, math.radians(25)) == pytest.approx(0.975 * 1.1)
    assert iso6336.blank_factor() == 1.0
    assert iso6336.blank_factor(0.5, 2.0) == pytest.approx(1 + math.log(0.5) / (5 * math.exp(0.4)))


def test_iso_single_and_mesh_stiffness():
    r = iso6336.single_stiffness(25, 35, 0.0, 0.0, math.radians(20), 0.02, 1.649)
    c_th = 1 / (0.04723 + 0.15551 / 25 + 0.25791 / 35)
    assert r.c_th / 1e9 == pytest.approx(c_th, rel=1e-12)
    assert r.c_prime / 1e9 == pytest.approx(c_th * 0.8 * 0.975, rel=1e-12)
    assert r.c_gamma_alpha == pytest.approx(r.c_prime * (0.75 * 1.649 + 0.25), rel=1e-14)
    assert r.mesh == pytest.approx(r.c_gamma_alpha * 0.02)
    # low line load: (F_t K_A/b / 100 N/mm)^0.25
    low = iso6336.single_stiffness(25, 35, 0, 0, math.radians(20), 0.02, 1.649, line_load=50e3)
    assert low.c_prime == pytest.approx(r.c_prime * 0.5**0.25)
    # helical: z_n = z/cos³β in q′ and the factor cos β on c′
    beta = math.radians(20)
    hel = iso6336.single_stiffness(25, 35, 0, 0, math.radians(20), 0.02, 1.649, beta=beta)
    zn1, zn2 = 25 / math.cos(beta) ** 3, 35 / math.cos(beta) ** 3
    q_hel = 0.04723 + 0.15551 / zn1 + 0.25791 / zn2
    assert hel.q_prime == pytest.approx(q_hel, rel=1e-14)
    assert hel.c_prime / 1e9 == pytest.approx(0.8 * 0.975 * math.cos(beta) / q_hel, rel=1e-12)
    # inputs outside the formulas' domain are refused, naming them
    for kw, match in (({"line_load": -5e3}, "line load"), ({"line_load": 0.0}, "line load"),
                      ({"h_fp_over_m": -3.0}, "h_fP1/m_n"), ({"h_fp2_over_m": 2.5}, "h_fP2/m_n"),
                      ({"beta": math.radians(50)}, "helix angle 50 deg")):
        with pytest.raises(ConfigError, match=match):
            iso6336.single_stiffness(25, 35, 0, 0, math.radians(20), 0.02, 1.649, **kw)
    with pytest.raises(ConfigError, match="tooth numbers"):
        iso6336.single_stiffness(0, 35, 0, 0, math.radians(20), 0.02, 1.649)
    with pytest.raises(ConfigError, match="x1 >= x2"):
        iso6336.single_stiffness(25, 35, 0.0, 0.3, math.radians(20), 0.02, 1.6)
    with pytest.raises(ConfigError, match="x1 \\+ x2"):
        iso6336.single_stiffness(25, 35, 1.5, 1.0, math.radians(20), 0.02, 1.6)


def test_iso_mesh_stiffness_warns_below_its_contact_ratio_range():
    # c_γα = c′(0.75 ε_α + 0.25) is stated for ε_α >= 1.2; below it the rule is an upper estimate
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        iso6336.single_stiffness(25, 35, 0, 0, math.radians(20), 0.02, 1.2)
    with pytest.warns(iso6336.IsoRangeWarning, match="ε_α = 1.1 < 1.2"):
        low = iso6336.single_stiffness(25, 35, 0, 0, math.radians(20), 0.02, 1.1)
    assert low.c_gamma_alpha == pytest.approx(low.c_prime * (0.75 * 1.1 + 0.25), rel=1e-14)


# ----------------------------------------------------------------------------------------------
# Kuang & Yang
# ----------------------------------------------------------------------------------------------
def test_kuang_yang_coefficients_and_formula():
    # all four rows typed out from the published fit (Kuang & Yang 1992; module docstring)
    for z in (20, 35):
        a0, a1, a2, a3 = ky.coefficients(z)
        assert a0 == pytest.approx(3.867 + 1.612 * z - 0.02916 * z**2 + 0.0001553 * z**3, rel=1e-12)
        assert a1 == pytest.approx(17.060 + 0.7289 * z - 0.01728 * z**2 + 0.00009993 * z**3, rel=1e-12)
        assert a2 == pytest.approx(2.637 - 1.222 * z + 0.02217 * z**2 - 0.0001179 * z**3, rel=1e-12)
        assert a3 == pytest.approx(-6.330 - 1.033 * z + 0.02068 * z**2 - 0.0001130 * z**3, rel=1e-12)
    a0, a1, a2, a3 = ky.coefficients(20)
    m = 3e-3
    # at the pitch radius only A0 + A1 X remains; one module above it A2 + A3 X is added
    assert ky.tooth_stiffness(20, 0.2, m, 0.03) / 1e9 == pytest.approx(a0 + 0.2 * a1)
    r = 0.03 + 1.2 * m
    assert ky.tooth_stiffness(20, 0.2, m, r) / 1e9 == pytest.approx(a0 + 0.2 * a1 + a2 + 0.2 * a3)
    with pytest.raises(ConfigError, match="fitted range"):
        ky.tooth_stiffness(8, 0.0, m, 0.012)
    # a contact radius off the tooth (beyond the tip, inside the base circle) is refused
    with pytest.raises(ValueError, match="outside the tooth"):
        ky.tooth_stiffness(20, 0.0, m, 0.5)
    with pytest.raises(ValueError, match="outside the tooth"):
        ky.tooth_stiffness(20, 0.0, m, 0.9 * 0.03 * math.cos(math.radians(20)))


@pytest.mark.parametrize("z", [18, 25, 35, 60])
def test_kuang_yang_tooth_stiffness_matches_potential_energy_magnitude(z):
    # Independent check of the unit reading of the fit: the bending+shear+axial+foundation tooth
    # stiffness of the energy method agrees with Kuang & Yang at the pitch point within 20 %.
    t = tooth(z)
    xi = t.rb * math.tan(math.radians(20))
    k_pe = 1.0 / pe.tooth_compliances(t, xi)["tooth"]
    k_ky = ky.tooth_stiffness(z, 0.0, t.m, t.r, t.b)
    assert abs(k_ky / k_pe - 1) < 0.20


def test_kuang_yang_pair_curve_follows_energy_method(pair):
    xi = np.linspace(pair.xi_start, pair.xi_end, 101)
    k_ky = ky.pair_stiffness(pair, xi)
    k_pe = pe.single_pair_stiffness(pair, xi)
    assert sv.pearson(k_ky, k_pe) > 0.99
    assert abs(k_ky.mean() / k_pe.mean() - 1) < 0.15
    # the fit is for 20° teeth only
    t25 = pe.ToothData(**{**tooth(25, bore=15e-3).__dict__, "alpha": math.radians(25)})
    with pytest.raises(ConfigError, match="20 deg teeth only"):
        ky.pair_stiffness(pe.PairData(t25, tooth(35, bore=20e-3)), xi[:1])


# ----------------------------------------------------------------------------------------------
# verification numbers on synthetic data
# ----------------------------------------------------------------------------------------------
def test_pearson_and_circular_distance():
    x = np.linspace(0, 1, 11)
    assert sv.pearson(x, 3 * x + 2) == pytest.approx(1.0)
    assert sv.pearson(x, -x) == pytest.approx(-1.0)
    assert sv.pearson(np.sin(2 * np.pi * x[:-1]), np.cos(2 * np.pi * x[:-1])) == pytest.approx(0, abs=1e-12)
    assert sv.circular_distance(0.05, 0.95, 1.0) == pytest.approx(0.1)
    assert sv.relative_difference(1.1, 1.0) == pytest.approx(0.1)


def test_count_boundaries_and_errors():
    period, n = 1.0, 100
    roll = np.arange(n) / n
    counts = np.where((roll >= 0.30) & (roll < 0.75), 2, 1)
    b = sv.count_boundaries(roll, counts, period)
    assert b["in"] == pytest.approx([0.295]) and b["out"] == pytest.approx([0.745])
    errs = sv.boundary_errors(b, {"in": np.array([0.3]), "out": np.array([0.75])}, period)
    assert errs["in"][0] == pytest.approx(0.005) and errs["out"][0] == pytest.approx(0.005)
    # a share ramping linearly through the threshold is located exactly, also across the wrap
    share = np.zeros((n, 2))
    share[:, 0] = np.clip((roll - 0.295) * 2, 0, 1)
    share[:, 1] = 1 - share[:, 0]
    got = sv.share_crossings(roll, share, 0.02, period)
    assert got["in"] == pytest.approx([0.305], abs=1e-12)
    assert got["out"] == pytest.approx([0.785], abs=1e-12)
    const = np.column_stack([np.full(n, 0.6), np.full(n, 0.4)])  # pair 0 = tooth 1, pair 1 = tooth 0
    assert sv.share_crossings(roll, const, 0.5, period)["in"].size == 0
    got = sv.share_crossings(roll, const, 0.5, period, teeth=np.array([1, 0]))
    assert got["in"] == pytest.approx([0.995], abs=1e-12) and got["out"].size == 0
    none = sv.boundary_errors({"in": np.array([]), "out": np.array([])}, {"in": [0.3], "out": [0.7]}, 1)
    assert np.isinf(none["in"]).all()
    # a spurious FE entry far from any theoretical one is an error, not hidden by the good one
    extra = sv.boundary_errors({"in": np.array([0.305, 0.6]), "out": np.array([0.745])},
                               {"in": np.array([0.3]), "out": np.array([0.75])}, period)
    assert extra["in"].max() == pytest.approx(0.3) and extra["out"].max() == pytest.approx(0.005)


def _synthetic_meshing(pair, roll, scale=1.0, shift=0.0):
    """Meshing-like dataset whose FE curves are the energy-method curves times ``scale``, with the
    contact pattern shifted by ``shift`` (rad)."""
    base = pair.pinion.rb * (roll + shift + pair.pinion.theta_b + pair.alpha_w)
    xi, inside = sv.theoretical_contacts(base, pair.xi_start, pair.xi_end, pair.base_pitch)
    cols = np.flatnonzero(inside.any(axis=0))
    xi, inside = xi[:, cols], inside[:, cols]
    kp = np.where(inside, pe.single_pair_stiffness(pair, np.clip(xi, pair.xi_start, pair.xi_end)), 0.0)
    km = kp.sum(axis=1)
    force = 1000.0 * kp / km[:, None]
    ds = xr.Dataset(
        {"tvms": (("load", "roll"), scale * km[None]),
         "pair_force": (("load", "roll", "pair"), force[None]),
         "pair_stiffness": (("load", "roll", "pair"), scale * kp[None]),
         "contact_ratio": (("load",), [pair.contact_ratio]),
         "line_load": (("load",), [100.0 / (pair.face_width * pair.gear.r)])},  # T2 = w b d2/2
        coords={"load": [100.0], "roll": roll})
    ds.attrs.update(z_pinion=pair.pinion.z, z_gear=pair.gear.z)
    return ds, xi, inside


def test_assign_pair_positions_recovers_the_teeth(pair):
    period = 2 * math.pi / 25
    roll = 0.0123 + np.arange(48) * period / 48
    _, xi, inside = _synthetic_meshing(pair, roll)
    base = pair.pinion.rb * (roll + pair.pinion.theta_b + pair.alpha_w)
    got, _ = sv.assign_pair_positions(base, inside, pair.xi_start, pair.xi_end, pair.base_pitch)
    assert np.allclose(got[inside], xi[inside], rtol=0, atol=1e-12)
    assert np.isnan(got[~inside]).all()


def test_verify_on_synthetic_meshing(pair):
    period = 2 * math.pi / 25
    roll = 0.0123 + np.arange(64) * period / 64
    params = validate({"path_points": 21}, "spur_verify")
    base, _, _ = _synthetic_meshing(pair, roll, scale=1.05)
    refined, _, _ = _synthetic_meshing(pair, roll, scale=1.05 * 1.02)
    ds = sv.verify(pair, base, refined, params)
    assert float(ds["mesh_difference_pem"]) == pytest.approx(0.05, rel=1e-9)
    assert float(ds["ky_correlation"]) > 0.99
    assert float(ds["convergence_difference"]) == pytest.approx(0.02, rel=1e-9)
    assert float(ds["alternation_error"]) <= float(ds["alternation_resolution"]) + 1e-12
    for flag in ("passed_mesh_pem", "passed_mesh_iso", "passed_ky_correlation", "passed_ky_mean",
                 "passed_alternation", "passed_convergence"):
        assert int(ds[flag]) == 1, flag
    assert "FE vs PEM" in sv.table(ds)
    # diagnostics: superposed FE pairs 5 % above the PEM, per pair too, no coupling (tvms = Σ pairs)
    assert float(ds["mesh_difference_pem_independent_pairs"]) == pytest.approx(0.05, rel=1e-9)
    assert float(ds["pair_difference_pem"]) == pytest.approx(0.05, rel=1e-9)
    assert float(ds["double_contact_coupling"]) == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(ds["fe_mesh_by_count"].values, 1.05 * ds["pem_mesh_by_count"].values, rtol=1e-12)
    assert float(ds["pem_mean_mesh_stiffness_shared_disc"]) < float(ds["pem_mean_mesh_stiffness"])
    # a contact pattern shifted by 5 % of the mesh period and a 20 % too stiff FE are caught
    bad, _, _ = _synthetic_meshing(pair, roll, scale=1.2, shift=0.05 * period)
    ds_bad = sv.verify(pair, bad, refined, params)
    resolution = float(ds_bad["alternation_resolution"])
    assert float(ds_bad["alternation_error"]) == pytest.approx(0.05, abs=resolution)
    assert int(ds_bad["passed_alternation"]) == 0
    assert int(ds_bad["passed_mesh_pem"]) == 0
    assert int(ds_bad["passed_convergence"]) == 0


def test_references_accept_the_project_spur_pair():
    from hypoidlab.geometry import spur as geometry
    sp = geometry.load_case(CASE)
    data = pe.PairData.from_pair(sp)
    assert data.contact_ratio == pytest.approx(sp.contact_ratio, rel=1e-12)
    assert data.pinion.rf < data.pinion.rb  # the z = 25 pinion: root circle below the base circle
    assert replace(data.pinion, x=0.0).theta_b == pytest.approx(sp.pinion.psi0, rel=1e-12)


def _write_meshing(pair, path, scale, geometry_ds):
    """A schema-valid meshing artefact whose curves are the energy-method ones times ``scale``."""
    from hypoidlab.io import write_artefact
    from hypoidlab.meshing import build_meshing

    period = 2 * math.pi / pair.pinion.z
    roll = 0.0123 + np.arange(64) * period / 64  # a step of 1/64 < 2 %: the alternation check can pass
    core, _, inside = _synthetic_meshing(pair, roll, scale)
    n, npair = inside.shape
    loads = np.array([60.0, 120.0])
    lam = pair.gear.rb
    emf = loads[:, None] / lam * np.ones((1, n))
    km = core["tvms"].values[0]
    kp = core["pair_stiffness"].values[0]
    ced = emf / km[None]
    pf = emf[..., None] * kp[None] / km[None, :, None]
    nu, nv = geometry_ds["pinion_position"].shape[:2]
    fmap = np.zeros((2, n, npair, nu, nv))
    fmap[..., nu // 2, :] = pf[..., None] / nv
    data = {"emf": emf, "emf_vector": emf[..., None] * np.array([1.0, 0, 0]), "emp": np.zeros((2, n, 3)),
            "loa": np.tile([1.0, 0, 0], (2, n, 1)), "lambda_pinion": np.full((2, n), pair.pinion.rb),
            "lambda_gear": np.full((2, n), lam), "ute": np.zeros(n), "lte": -ced / lam, "ced": ced,
            "tvms": emf / ced, "tvms_tangent": emf / ced, "pair_force": pf,
            "contact_ratio": np.full(2, pair.contact_ratio),
            "pair_stiffness": np.broadcast_to(kp, (2, n, npair)).copy()}
    extra = {"cell_force": (("load", "roll", "pair", "pinion_u", "pinion_v"), fmap, "N", "cell force"),
             "line_load": (("load",), loads / (pair.face_width * pair.gear.r), "N m-1",
                           "nominal line load F_t/b (T2 = w b d2/2)")}
    omega = 100.0
    attrs = dict(z_pinion=pair.pinion.z, z_gear=pair.gear.z, pinion_axis=[0.0, 0, 1], gear_axis=[0.0, 0, -1],
                 pinion_centre=[0.0, 0, 0], gear_centre=[0.0, pair.a_w, 0], reference_pinion_speed=omega,
                 mesh_frequency=pair.pinion.z * omega / (2 * math.pi), gear_kind="spur", pinion_mass=1.0,
                 gear_mass=2.0, pinion_inertia=1e-3, gear_inertia=2e-3)
    ds = build_meshing(loads, roll, data, attrs, extra)
    write_artefact(ds, path, title="synthetic meshing", stage="test", kind="meshing")


def test_stage_cli_and_figures_on_synthetic_artefacts(tmp_path):
    import json

    import matplotlib

    matplotlib.use("Agg")
    from hypoidlab.cli import main
    from hypoidlab.config import load_yaml
    from hypoidlab.geometry import spur as geometry
    from hypoidlab.io import read_artefact, write_artefact
    from hypoidlab.plotting import save_figure
    from hypoidlab.plotting import spur as splot

    gparams = validate(load_yaml(ROOT / "config/quick.yaml")["spur"]["geometry"],
                       "spur_geometry")
    sp = geometry.load_case(CASE)
    case = json.loads(geometry.case_json(CASE))
    gds = geometry.geometry_dataset(sp, gparams, case)
    write_artefact(gds, tmp_path / "geometry.nc", title="g", stage="test", kind=geometry.GEOMETRY_KIND)
    data = pe.PairData.from_pair(sp)
    _write_meshing(data, tmp_path / "meshing.nc", 0.97, gds)
    _write_meshing(data, tmp_path / "refined.nc", 0.97 * 0.99, gds)
    out = tmp_path / "verification.nc"
    # the compared torque must be one of the stored loads (60, 120 N m here)
    params = json.dumps(dict(load_yaml(ROOT / "config/quick.yaml")["spur"]["verify"], torque=120.0))
    rc = main(["spur-verify", "--params", params, "--geometry", str(tmp_path / "geometry.nc"),
               "--meshing", str(tmp_path / "meshing.nc"), "--meshing-refined", str(tmp_path / "refined.nc"),
               "--out", str(out)])
    assert rc == 0
    ver = read_artefact(out, kind=sv.KIND)
    assert float(ver["torque"]) == 120.0
    assert float(ver["mesh_difference_pem"]) == pytest.approx(-0.03, rel=1e-6)
    assert float(ver["convergence_difference"]) == pytest.approx(-0.01, rel=1e-6)
    assert all(row[3] for row in splot.acceptance_table(ver))
    diagnosis = dict(splot.diagnosis_table(ver))
    assert len(diagnosis) == 6
    assert diagnosis["FE single pairs added vs potential energy, mean mesh (rel.)"] == pytest.approx(
        float(ver["mesh_difference_pem_independent_pairs"]), rel=1e-12)
    mesh = read_artefact(tmp_path / "meshing.nc")
    for name, fig in (("spur_stiffness", splot.stiffness_figure(ver)),
                      ("spur_meshing_force", splot.meshing_force_figure(mesh, gds))):
        paths = save_figure(fig, name, tmp_path / "figures")
        assert all(p.stat().st_size > 1000 for p in paths)
    # a bad parameter is refused before any work, naming the key
    assert main(["spur-verify", "--params", '{"min_load_share": 0.5}', "--geometry", "x", "--meshing", "y",
                 "--meshing-refined", "z", "--out", str(tmp_path / "v2.nc")]) == 2


def test_contact_kinematics_agree_with_the_rigid_tooth_contact_analysis():
    """ξ_k(φ1) = r_b1 (φ1 + θ_b1 + α_w) + k p_b, used to place the FE pairs on the path of contact,
    against the project's rigid TCA (unloaded gaps of the flank grids): a pinion tooth inside the
    path has a gap of at most a micrometre (grid discretisation), one outside it clearly more."""
    from hypoidlab.config import load_yaml
    from hypoidlab.contact import separation
    from hypoidlab.geometry import spur as geometry

    sp = geometry.load_case(CASE)
    gparams = validate(load_yaml(ROOT / "config/config.yaml")["spur"]["geometry"],
                       "spur_geometry")
    gds = geometry.geometry_dataset(sp, gparams, {})
    grids = geometry.load_grids(gds)
    pin, gear, phi2_ref = separation.spur_placements(sp.a_w, sp.pinion.z, sp.gear.z)
    tca = separation.PairGeometry(grids["pinion"], grids["gear"], pin, gear)
    data = pe.PairData.from_pair(sp)
    period = 2 * math.pi / sp.pinion.z
    teeth = [-1, 0, 1, 2]
    checked = 0
    for phi1 in np.linspace(-0.5 * period, 0.5 * period, 7):
        _, gaps = tca.rigid_gear_angle(teeth, phi1, phi2_ref + phi1 * sp.pinion.z / sp.gear.z)
        base = data.pinion.rb * (phi1 + data.pinion.theta_b + data.alpha_w)
        for k, gap in zip(teeth, gaps):
            xi = base + k * data.base_pitch
            smallest = float(np.min(gap.s))
            margin = min(xi - data.xi_start, data.xi_end - xi)
            if margin > 0.3e-3:       # well inside the path: in contact
                assert smallest < 2e-6
                checked += 1
            elif margin < -0.3e-3:    # well outside: open
                assert smallest > 5e-6
                checked += 1
    assert checked >= 14
