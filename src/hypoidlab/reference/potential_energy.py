"""Potential-energy (analytical) mesh stiffness of an external spur gear pair.

Independent reference for the FE-based LTCA: each tooth is a non-uniform cantilever on its body,
loaded at the contact point by the normal force F along the line of action. The strain energies
of bending, shear and axial compression of the tooth, of the fillet-foundation (gear body) and of
the Hertzian contact give compliances that add in series (Yang & Lin 1987; Tian 2004; Chaari,
Fakhfakh & Haddar 2009; review: Ma et al. 2015):

    1/k_pair = 1/k_h + Σ_{i=1,2} (1/k_b,i + 1/k_s,i + 1/k_a,i + 1/k_f,i)

References
----------
* Yang D.C.H., Lin J.Y. (1987) Hertzian damping, tooth friction and bending elasticity in gear
  impact dynamics. J. Mech. Transm. Autom. Des. 109:189–196 (energy method, Hertz term).
* Tian X. (2004) Dynamic simulation for system response of gearbox including localized gear
  faults. MSc thesis, University of Alberta (bending, shear, axial integrals over the involute).
* Chaari F., Fakhfakh T., Haddar M. (2009) Analytical modelling of spur gear tooth crack and
  influence on gearmesh stiffness. Eur. J. Mech. A/Solids 28:461–468.
* Sainsot P., Velex P., Duverger O. (2004) Contribution of gear body to tooth deflections — a new
  bidimensional analytical formula. J. Mech. Des. 126(4):748–752, Table 1 (coefficients of the
  fillet-foundation term; the same table is reproduced in Chaari et al. 2009 and in many later
  papers, e.g. the open implementation in the ROSS rotordynamics package,
  ``ross/gear_element.py``, where the values were cross-checked).
* Ma H., Zeng J., Feng R., Pang X., Wang Q., Wen B. (2015) Review on dynamics of cracked gear
  systems. Eng. Fail. Anal. 55:224–245 (treatment of a root circle below the base circle:
  straight tooth segment of base-circle thickness between the two circles).

Tooth frame and involute parametrisation
----------------------------------------
Tooth centreline along +y, origin at the gear centre, flank on x > 0. θ_b is the half tooth angle
at the base circle, θ_b = π/(2z) + 2 x tan α / z + inv α. A point of the involute whose normal
(the line of action through it) makes the angle τ with the x axis (τ = roll angle − θ_b):

    x(τ) = r_b [(τ + θ_b) cos τ − sin τ]       (half tooth thickness of the section)
    y(τ) = r_b [(τ + θ_b) sin τ + cos τ]       (height of the section on the centreline)
    dy/dτ = r_b (τ + θ_b) cos τ

τ runs from −θ_b (base circle) to the contact value τ_c = ξ/r_b − θ_b, where ξ is the distance of
the contact point from the base-circle tangency point of this member along the line of action
(ξ/r_b = tan of the profile angle = involute roll angle). With the section A = 2 x b,
I = (2x)³ b / 12, G = E / (2(1 + ν)) and the force angle τ_c:

    1/k_b = ∫ [cos τ_c (y_c − y) − x_c sin τ_c]² / (E I) dy
    1/k_s = ∫ 1.2 cos² τ_c / (G A) dy
    1/k_a = ∫ sin² τ_c / (E A) dy

(these are Tian's integrals, with his variable α = −τ). For ``plane_strain=True`` E is replaced by
E/(1 − ν²) in the bending and axial terms (wide-face limit); the literature default is plane stress.

Root circle below the base circle (r_f < r_b, the usual case for z ≲ 41 on a 20° rack, e.g. the
z = 25 pinion of the verification pair): between the root circle and the base circle the tooth is
taken as a straight segment of constant half thickness h_b = r_b sin θ_b from y_f = r_f cos α_3
(sin α_3 = h_b / r_f, where that segment meets the root circle) to y_b = r_b cos θ_b (Ma et al. 2015,
Chen & Shao 2011); its energy is integrated in closed form. When r_f ≥ r_b the involute integral
starts at the root circle instead (τ_f = sqrt(r_f²/r_b² − 1) − θ_b) and there is no straight
segment.

Fillet foundation (Sainsot et al. 2004):

    1/k_f = cos² τ_c / (E b) [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² τ_c)]

with X* = A/θ_f² + B h_fi² + C h_fi/θ_f + D/θ_f + E h_fi + F for X* ∈ {L*, M*, P*, Q*}, where
h_fi = r_f / r_int (r_int the bore radius), θ_f the half angle of the tooth foot on the root circle
(between the points where the two fillets meet the root circle), S_f = 2 r_f θ_f the foot arc,
and u_f the distance along the centreline from the root circle to the point where the line of
action through the contact point crosses the centreline, u_f = y_c − x_c tan τ_c − r_f (so that the
root moment of the bending component is F cos τ_c u_f). θ_f follows from the rack-cutter
generation: the root circle is cut by the flat part of the cutter tip, whose width is
e_flat = π m/2 − 2 h_a0 tan α − 2 ρ_a0 (1 − sin α)/cos α; the rest of the pitch, π m − e_flat, is
the tooth foot at the generating (reference) circle, so θ_f = (π m − e_flat)/(m z).

Hertzian contact (Yang & Lin 1987), constant along the path, line contact of width b:

    k_h = π b E* / 2,   1/E* = (1 − ν_1²)/E_1 + (1 − ν_2²)/E_2   (= π E b / (4 (1 − ν²)) for equal materials)

Mesh stiffness: the sum of the single-pair stiffnesses of the pairs in contact (each pair with its
own foundation, i.e. independent pairs; :func:`mesh_stiffness`). This is the classical model the
spur acceptance uses. It ignores that a load on one tooth also deflects its loaded neighbour
through the shared body. :func:`mesh_stiffness_shared_disc` is a diagnostic estimate (not a
published model, not used for acceptance) of the part of that coupling that follows from the
torsion of the solid disc between bore and root circle alone (:func:`disc_torsion_compliance`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config import ConfigError

#: Sainsot, Velex & Duverger (2004) Table 1: rows L*, M*, P*, Q*; columns A, B, C, D, E, F of
#: X* = A/θ_f² + B h_fi² + C h_fi/θ_f + D/θ_f + E h_fi + F.
SAINSOT_COEFFICIENTS = np.array([
    [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],     # L*
    [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],     # M*
    [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],      # P*
    [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],    # Q*
])

#: Shear correction factor of a rectangular section used by Tian (2004) and Yang & Lin (1987).
SHEAR_FACTOR = 1.2

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(64)


def involute_function(alpha):
    """inv α = tan α − α (rad)."""
    return np.tan(alpha) - alpha


def _inverse_involute(value: float) -> float:
    """α with inv α = value (Newton iteration, start (3 v)^{1/3})."""
    if value <= 0:
        raise ValueError(f"inverse involute of a non-positive value {value}")
    a = min((3.0 * value) ** (1.0 / 3.0), 1.3)
    for _ in range(100):
        step = (math.tan(a) - a - value) / math.tan(a) ** 2
        a -= step
        if abs(step) < 1e-15:
            break
    return a


@dataclass(frozen=True)
class ToothData:
    """The numbers of one gear that the analytical references need (SI, plain floats).

    ``m`` module (m), ``z`` teeth, ``alpha`` rack pressure angle (rad), ``x`` profile shift,
    ``ha`` addendum coefficient, ``c`` clearance coefficient, ``rho_a0`` rack tip radius (m),
    ``b`` face width (m), ``E`` (Pa), ``nu``, ``bore_radius`` (m), ``k`` tip alteration
    coefficient (tip radius r + (h_a* + x + k) m).
    """

    m: float
    z: int
    alpha: float
    b: float
    E: float
    nu: float
    bore_radius: float
    x: float = 0.0
    ha: float = 1.0
    c: float = 0.25
    rho_a0: float = 0.0
    k: float = 0.0

    def __post_init__(self):
        checks = [("m", self.m > 0, "> 0"), ("z", self.z >= 5, ">= 5"),
                  ("alpha", 0.1 < self.alpha < 0.7, "in (0.1, 0.7) rad"), ("b", self.b > 0, "> 0"),
                  ("E", self.E > 0, "> 0"), ("nu", 0 <= self.nu < 0.5, "in [0, 0.5)"),
                  ("bore_radius", 0 < self.bore_radius < self.rf, f"in (0, r_f = {self.rf:.6g} m)"),
                  ("rho_a0", self.rho_a0 >= 0, ">= 0")]
        for name, ok, allowed in checks:
            if not ok:
                raise ConfigError(f"reference tooth data: {name} = {getattr(self, name)!r} "
                                  f"(allowed: {allowed})")

    @classmethod
    def from_gear(cls, gear) -> ToothData:
        """From any object with the attributes of :class:`hypoidlab.geometry.spur.SpurGear`."""
        return cls(m=float(gear.m), z=int(gear.z), alpha=float(gear.alpha), b=float(gear.b),
                   E=float(gear.E), nu=float(gear.nu), bore_radius=float(gear.bore_radius),
                   x=float(gear.x), ha=float(gear.ha), c=float(gear.c), rho_a0=float(gear.rho_a0),
                   k=float(getattr(gear, "k", 0.0)))

    @property
    def r(self) -> float:
        """Reference radius m z / 2."""
        return 0.5 * self.m * self.z

    @property
    def rb(self) -> float:
        """Base radius r cos α."""
        return self.r * math.cos(self.alpha)

    @property
    def rf(self) -> float:
        """Root radius r − (h_a* + c* − x) m."""
        return self.r - (self.ha + self.c - self.x) * self.m

    @property
    def ra(self) -> float:
        """Tip radius r + (h_a* + x + k) m."""
        return self.r + (self.ha + self.x + self.k) * self.m

    @property
    def theta_b(self) -> float:
        """Half tooth angle at the base circle, π/(2z) + 2 x tan α / z + inv α (rad)."""
        return (math.pi / (2 * self.z) + 2 * self.x * math.tan(self.alpha) / self.z
                + float(involute_function(self.alpha)))

    @property
    def theta_f(self) -> float:
        """Half angle of the tooth foot on the root circle from rack generation (rad).

        θ_f = (π m − e_flat)/(m z), e_flat = π m/2 − 2 h_a0 tan α − 2 ρ_a0 (1 − sin α)/cos α."""
        a = self.alpha
        h_a0 = (self.ha + self.c) * self.m
        e_flat = (0.5 * math.pi * self.m - 2 * h_a0 * math.tan(a)
                  - 2 * self.rho_a0 * (1 - math.sin(a)) / math.cos(a))
        return (math.pi * self.m - e_flat) / (self.m * self.z)

    @property
    def sainsot_coefficients(self) -> np.ndarray:
        """(L*, M*, P*, Q*) of Sainsot et al. (2004) for this gear's h_fi and θ_f."""
        h, t = self.rf / self.bore_radius, self.theta_f
        basis = np.array([1 / t**2, h**2, h / t, 1 / t, h, 1.0])
        return SAINSOT_COEFFICIENTS @ basis


def _section(tooth: ToothData, tau):
    """x (half thickness) and y (height) of the involute section at normal angle τ."""
    rb, tb = tooth.rb, tooth.theta_b
    return rb * ((tau + tb) * np.cos(tau) - np.sin(tau)), rb * ((tau + tb) * np.sin(tau) + np.cos(tau))


def tooth_compliances(tooth: ToothData, xi, *, plane_strain: bool = False) -> dict[str, np.ndarray]:
    """Compliances (m/N) of one tooth loaded on its involute at roll distance ``xi`` (m).

    ``xi``: distance of the contact point from this member's base-circle tangency point along the
    line of action (array). Returns ``bending``, ``shear``, ``axial``, ``foundation`` and their
    sum ``tooth`` (same shape as ``xi``); equations in the module docstring.
    """
    xi = np.asarray(xi, dtype=float)
    shape = xi.shape
    xi = xi.ravel()
    rb, tb, b = tooth.rb, tooth.theta_b, tooth.b
    xi_tip = math.sqrt(tooth.ra**2 - rb**2)
    if np.any(xi <= 0) or np.any(xi > xi_tip * (1 + 1e-9)):
        raise ValueError(f"contact roll distance outside the involute (0, {xi_tip:.6g}] m")
    e_bend = tooth.E / (1 - tooth.nu**2) if plane_strain else tooth.E
    g_mod = tooth.E / (2 * (1 + tooth.nu))
    tau_c = xi / rb - tb
    xc, yc = _section(tooth, tau_c)
    cos_c, sin_c = np.cos(tau_c), np.sin(tau_c)

    # involute part: τ from the lower end to τ_c (Gauss–Legendre, vectorised over contacts)
    if tooth.rf < rb:
        tau_0 = np.full_like(tau_c, -tb)
    else:
        tau_0 = np.full_like(tau_c, math.sqrt((tooth.rf / rb) ** 2 - 1) - tb)
    half = 0.5 * (tau_c - tau_0)
    tau = tau_0[:, None] + half[:, None] * (_GAUSS_NODES[None, :] + 1)
    w = _GAUSS_WEIGHTS[None, :] * half[:, None]
    xs, ys = _section(tooth, tau)
    dy = rb * (tau + tb) * np.cos(tau)
    area = 2 * xs * b
    inertia = (2 * xs) ** 3 * b / 12
    moment = cos_c[:, None] * (yc[:, None] - ys) - (xc * sin_c)[:, None]
    bending = np.sum(w * moment**2 / (e_bend * inertia) * dy, axis=1)
    shear = np.sum(w * SHEAR_FACTOR * cos_c[:, None] ** 2 / (g_mod * area) * dy, axis=1)
    axial = np.sum(w * sin_c[:, None] ** 2 / (e_bend * area) * dy, axis=1)

    # straight segment of constant half thickness h_b between root and base circle (r_f < r_b)
    if tooth.rf < rb:
        hb = rb * math.sin(tb)
        yb = rb * math.cos(tb)
        yf = math.sqrt(tooth.rf**2 - hb**2)
        length = yb - yf
        a_seg, i_seg = 2 * hb * b, (2 * hb) ** 3 * b / 12
        # ∫_{yf}^{yb} [cos τ_c (y_c − y) − x_c sin τ_c]² dy in closed form
        d_hi = cos_c * (yc - yf) - xc * sin_c
        d_lo = cos_c * (yc - yb) - xc * sin_c
        bending = bending + (d_hi**3 - d_lo**3) / (3 * cos_c) / (e_bend * i_seg)
        shear = shear + SHEAR_FACTOR * cos_c**2 * length / (g_mod * a_seg)
        axial = axial + sin_c**2 * length / (e_bend * a_seg)

    lstar, mstar, pstar, qstar = tooth.sainsot_coefficients
    s_f = 2 * tooth.rf * tooth.theta_f
    u_f = yc - xc * np.tan(tau_c) - tooth.rf
    ratio = u_f / s_f
    foundation = cos_c**2 / (tooth.E * b) * (lstar * ratio**2 + mstar * ratio
                                             + pstar * (1 + qstar * np.tan(tau_c) ** 2))
    out = {"bending": bending, "shear": shear, "axial": axial, "foundation": foundation,
           "tooth": bending + shear + axial + foundation}
    return {name: value.reshape(shape) for name, value in out.items()}


def hertz_stiffness(b: float, E1: float, nu1: float, E2: float | None = None,
                    nu2: float | None = None) -> float:
    """Hertzian contact stiffness of the line contact (Yang & Lin 1987), N/m.

    k_h = π b E*/2 with 1/E* = (1 − ν1²)/E1 + (1 − ν2²)/E2; equal materials: π E b/(4 (1 − ν²))."""
    E2 = E1 if E2 is None else E2
    nu2 = nu1 if nu2 is None else nu2
    e_star = 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)
    return 0.5 * math.pi * b * e_star


@dataclass(frozen=True)
class PairData:
    """Kinematics of the external pair along the line of action (own formulas, SI).

    inv α_w = inv α + 2 tan α (x1 + x2)/(z1 + z2); a_w = m (z1 + z2) cos α / (2 cos α_w);
    T1T2 = a_w sin α_w; start of contact ξ_A = T1T2 − sqrt(r_a2² − r_b2²), end ξ_E = sqrt(r_a1² − r_b1²)
    (ξ from the pinion tangency point T1); base pitch p_b = π m cos α; ε_α = (ξ_E − ξ_A)/p_b.
    """

    pinion: ToothData
    gear: ToothData

    @classmethod
    def from_pair(cls, pair) -> PairData:
        """From any object with ``pinion`` and ``gear`` SpurGear-like attributes."""
        return cls(ToothData.from_gear(pair.pinion), ToothData.from_gear(pair.gear))

    @property
    def alpha_w(self) -> float:
        p, g = self.pinion, self.gear
        v = float(involute_function(p.alpha)) + 2 * math.tan(p.alpha) * (p.x + g.x) / (p.z + g.z)
        return p.alpha if abs(p.x + g.x) < 1e-15 else _inverse_involute(v)

    @property
    def a_w(self) -> float:
        p, g = self.pinion, self.gear
        return 0.5 * p.m * (p.z + g.z) * math.cos(p.alpha) / math.cos(self.alpha_w)

    @property
    def t1t2(self) -> float:
        return self.a_w * math.sin(self.alpha_w)

    @property
    def xi_start(self) -> float:
        return self.t1t2 - math.sqrt(self.gear.ra**2 - self.gear.rb**2)

    @property
    def xi_end(self) -> float:
        return math.sqrt(self.pinion.ra**2 - self.pinion.rb**2)

    @property
    def base_pitch(self) -> float:
        return math.pi * self.pinion.m * math.cos(self.pinion.alpha)

    @property
    def contact_ratio(self) -> float:
        return (self.xi_end - self.xi_start) / self.base_pitch

    @property
    def face_width(self) -> float:
        return min(self.pinion.b, self.gear.b)

    @property
    def k_hertz(self) -> float:
        p, g = self.pinion, self.gear
        return hertz_stiffness(self.face_width, p.E, p.nu, g.E, g.nu)


def single_pair_stiffness(pair: PairData, xi, *, plane_strain: bool = False,
                          components: bool = False):
    """Stiffness (N/m) of one tooth pair in contact at ``xi`` (m from T1 along the line of action).

    1/k = 1/k_h + Σ over pinion (at ξ) and gear (at T1T2 − ξ) of the tooth compliances. With
    ``components=True`` also returns the dict of compliances per member (``pinion``, ``gear``)
    and ``hertz``.
    """
    xi = np.asarray(xi, dtype=float)
    cp = tooth_compliances(pair.pinion, xi, plane_strain=plane_strain)
    cg = tooth_compliances(pair.gear, pair.t1t2 - xi, plane_strain=plane_strain)
    c_h = 1.0 / pair.k_hertz
    k = 1.0 / (c_h + cp["tooth"] + cg["tooth"])
    if components:
        return k, {"pinion": cp, "gear": cg, "hertz": c_h}
    return k


def contact_positions(pair: PairData, roll, n_pairs: int = 3, roll_offset: float = 0.0):
    """Positions ξ (m from T1) of ``n_pairs`` consecutive tooth pairs at pinion roll angles ``roll``.

    Roll angle origin: ``roll = 0`` when pair 0 is at the start of contact A. Pair j entered the
    mesh j base pitches earlier, ξ_j = ξ_A + r_b1 φ + j p_b; a pair is in contact where
    ξ_A ≤ ξ_j ≤ ξ_E. ``roll_offset`` (rad) shifts the origin: φ → φ + roll_offset. Returns ``xi``
    (shape roll × pair) and the boolean ``in_contact``.
    """
    roll = np.asarray(roll, dtype=float)
    j = np.arange(n_pairs)
    xi = pair.xi_start + pair.pinion.rb * (roll[:, None] + roll_offset) + j[None, :] * pair.base_pitch
    tol = 1e-12 * pair.base_pitch
    in_contact = (xi >= pair.xi_start - tol) & (xi <= pair.xi_end + tol)
    return xi, in_contact


def mesh_stiffness(pair: PairData, xi, in_contact, *, plane_strain: bool = False):
    """Mesh stiffness (N/m) = Σ over pairs in contact of the single-pair stiffness.

    ``xi``, ``in_contact``: arrays (roll × pair) as from :func:`contact_positions`. Returns
    ``(k_mesh, k_pairs)`` with ``k_pairs`` zero where a pair is out of contact.
    """
    xi = np.asarray(xi, dtype=float)
    k_pairs = np.zeros_like(xi)
    mask = np.asarray(in_contact, dtype=bool)
    if mask.any():
        xi_c = np.clip(xi[mask], pair.xi_start, pair.xi_end)
        k_pairs[mask] = single_pair_stiffness(pair, xi_c, plane_strain=plane_strain)
    return k_pairs.sum(axis=-1), k_pairs


def disc_torsion_compliance(tooth: ToothData) -> float:
    """Line-of-action compliance (m/N) of the twist of the solid disc between bore and root circle.

    Plane stress in an annulus r_int ≤ r ≤ r_f of width b transmitting the torque T = F r_b (stress
    function φ = Cθ of the plane problem in polar coordinates, Timoshenko & Goodier, Theory of
    Elasticity, 3rd ed. 1970, ch. 4): τ_rθ = T/(2π b r²), the only stress. With γ_rθ = r dω/dr =
    τ_rθ/G and the bore fixed, the root circle turns by ω = T (1/r_int² − 1/r_f²)/(4π G b), so the
    rigid-body displacement of every tooth along the line of action is r_b ω per unit F:

        c_t = r_b² (1/r_int² − 1/r_f²) / (4π G b),   G = E/(2(1 + ν)).

    This is the axisymmetric (torque) part of the body's response to a load on one tooth; the
    rest decays around the circumference. For the adjacent teeth it is a lower bound of the
    tooth-to-tooth coupling compliance: the whole-gear plane FE (:mod:`hypoidlab.reference.plane_fe`)
    moves the adjacent tooth of the verification pair by 2.1–2.2 times it, the opposite tooth by
    only 0.3–0.4 times it (docs/verification_spur.md).
    """
    g_mod = tooth.E / (2 * (1 + tooth.nu))
    return tooth.rb**2 * (1 / tooth.bore_radius**2 - 1 / tooth.rf**2) / (4 * math.pi * g_mod * tooth.b)


def mesh_stiffness_shared_disc(pair: PairData, xi, in_contact, *, plane_strain: bool = False):
    """Mesh stiffness (N/m) with the disc twist of each member shared by its loaded teeth (estimate).

    Diagnostic of the coupling the classical sum of :func:`mesh_stiffness` leaves out (not a
    published model, not an acceptance reference). The pair compliances 1/k_j of
    :func:`single_pair_stiffness` are kept on the diagonal (the Sainsot foundation of a loaded
    tooth already contains the twist of its body); between two loaded pairs the compliance is
    c_t,pinion + c_t,gear (:func:`disc_torsion_compliance`), because the load on either pair turns
    both discs. With a common line-of-action displacement δ of all loaded pairs, F = 1ᵀ C⁻¹ 1 δ:

        k_mesh = 1ᵀ C⁻¹ 1,   C_jj = 1/k_j,   C_jl = c_t,pinion + c_t,gear (j ≠ l).

    Arguments as :func:`mesh_stiffness`; single contact gives the single-pair stiffness.
    """
    _, k_pairs = mesh_stiffness(pair, xi, in_contact, plane_strain=plane_strain)
    mask = np.asarray(in_contact, dtype=bool)
    shared = disc_torsion_compliance(pair.pinion) + disc_torsion_compliance(pair.gear)
    out = np.zeros(k_pairs.shape[:-1])
    for idx in np.ndindex(out.shape):
        k = k_pairs[idx][mask[idx]]
        if k.size == 0:
            continue
        comp = np.full((k.size, k.size), shared)
        np.fill_diagonal(comp, 1.0 / k)
        out[idx] = float(np.linalg.solve(comp, np.ones(k.size)).sum())
    return out
