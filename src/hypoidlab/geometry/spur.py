"""Spur gear geometry: involute flanks with the true trochoidal root fillet of rack generation.

Everything here is SI (m, rad, Pa, kg) and pure: frozen dataclasses and functions on arrays.

Frames (docs/conventions.md, docs/geometry_spur.md): each member has a body frame with z along its
axis (parallel to the fixed z of the pair), origin on the axis; tooth 0 is symmetric about +y.
The *left* flank (x < 0) of tooth 0 is the **drive** flank of both members when the pinion turns
about +z and drives; the *right* flank (x > 0) is the coast flank. (The gear is placed in the
fixed frame by a rotation about +z of about π, which maps its body −x side onto the side the
pinion pushes.)

Generation (Litvin & Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., 2004, ch. 10 "Spur
involute gears" and the rack-cutter generation of ch. 6/10; ISO 21771:2007 §5 for the
basic rack and profile shift; ISO 6336-3:2019 §6 for the fillet of a rack with tip radius ρ_a0):
the gear blank turns by φ while the rack cutter, whose datum line lies x·m outside the pitch
circle, translates by r·φ. The straight rack flank envelopes the involute; the tip round of radius
ρ_a0 envelopes the root fillet, which is the equidistant (offset by ρ_a0) of the trochoid traced
by the tip-round centre.

Symbols (per member): m module, z teeth, α pressure angle of the basic rack, x profile-shift
coefficient, h_a* addendum coefficient, c* clearance coefficient, ρ_a0 rack tip radius, b face
width; r = m z / 2 pitch radius, r_b = r cos α base radius, r_f = r − (h_a* + c* − x) m root
radius, r_a = r + (h_a* + x + k) m tip radius (k tip alteration coefficient, ISO 21771 §5, zero for
x1 + x2 = 0).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..config import ConfigError, load_yaml, validate
from .grid import FlankGrid, tributary_area

#: Default minimum normal tooth thickness at the tip circle, as a multiple of the module.
#: Common design guidance in the gear literature (e.g. Niemann/Winter, Maschinenelemente II;
#: Roloff/Matek, Maschinenelemente): s_a ≥ 0.2 m for through-hardened teeth, about 0.4 m for
#: case-hardened ones. The case file may change it
#: (``min_tip_thickness_coefficient``).
MIN_TIP_THICKNESS_COEFFICIENT = 0.2


# ----------------------------------------------------------------------------------------------
# involute function and its inverse
# ----------------------------------------------------------------------------------------------
def inv(alpha):
    """Involute function inv α = tan α − α (rad)."""
    return np.tan(alpha) - alpha


def inv_inverse(value: float) -> float:
    """α with inv α = value, 0 ≤ α < π/2, by Newton iteration on d(inv α)/dα = tan² α.

    Starting value from the small-angle expansion inv α ≈ α³/3, i.e. α ≈ (3 v)^{1/3};
    converges to machine precision in a few steps for α ≤ 60°.
    """
    if value < 0:
        raise ValueError(f"inv_inverse: negative argument {value}")
    if value == 0:
        return 0.0
    a = (3.0 * value) ** (1.0 / 3.0)
    a = min(a, 1.3)
    for _ in range(60):
        f = math.tan(a) - a - value
        step = f / math.tan(a) ** 2
        a -= step
        if abs(step) < 1e-15:
            break
    return a


# ----------------------------------------------------------------------------------------------
# one member
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SpurGear:
    """One external spur gear cut by a basic rack with tip radius (all SI).

    Attributes: ``m`` module (m), ``z`` teeth, ``alpha`` pressure angle (rad), ``x`` profile-shift
    coefficient, ``ha`` addendum coefficient h_a*, ``c`` clearance coefficient c*, ``rho_a0``
    rack tip radius (m), ``b`` face width (m), ``bore_radius`` (m), ``E`` Young's modulus (Pa),
    ``nu`` Poisson ratio, ``density`` (kg/m³), ``k`` tip alteration coefficient (ra reduced by
    −k·m, k ≤ 0; set by :class:`SpurPair` construction in :func:`load_case`), ``name``.
    """

    m: float
    z: int
    alpha: float
    x: float = 0.0
    ha: float = 1.0
    c: float = 0.25
    rho_a0: float = 0.0
    b: float = 0.02
    bore_radius: float = 0.0
    E: float = 206e9
    nu: float = 0.3
    density: float = 7850.0
    k: float = 0.0
    name: str = field(default="pinion")

    # -- circles ---------------------------------------------------------------------------
    @property
    def r(self) -> float:
        """Reference (pitch) radius r = m z / 2 (ISO 21771 eq. 3)."""
        return 0.5 * self.m * self.z

    @property
    def rb(self) -> float:
        """Base radius r_b = r cos α."""
        return self.r * math.cos(self.alpha)

    @property
    def ra(self) -> float:
        """Tip radius r_a = r + (h_a* + x + k) m."""
        return self.r + (self.ha + self.x + self.k) * self.m

    @property
    def rf(self) -> float:
        """Root radius r_f = r − (h_a* + c*) m + x m (rack tip line at r_f)."""
        return self.r - (self.ha + self.c) * self.m + self.x * self.m

    @property
    def pitch(self) -> float:
        """Circular pitch p = π m."""
        return math.pi * self.m

    @property
    def base_pitch(self) -> float:
        """Base pitch p_b = π m cos α."""
        return math.pi * self.m * math.cos(self.alpha)

    @property
    def s(self) -> float:
        """Tooth thickness (arc) on the reference circle s = m (π/2 + 2 x tan α) (ISO 21771)."""
        return self.m * (0.5 * math.pi + 2.0 * self.x * math.tan(self.alpha))

    @property
    def psi0(self) -> float:
        """Half tooth angle of the involute at the base circle: ψ_b = s/(2r) + inv α (rad)."""
        return self.s / (2.0 * self.r) + float(inv(self.alpha))

    def half_angle(self, radius):
        """Half angular tooth thickness of the involute at ``radius`` (rad).

        ψ_y = s/(2 r) + inv α − inv α_y, cos α_y = r_b / r_y (Litvin & Fuentes §10.4)."""
        radius = np.asarray(radius, dtype=float)
        alpha_y = np.arccos(np.clip(self.rb / radius, -1.0, 1.0))
        return self.psi0 - inv(alpha_y)

    def thickness(self, radius):
        """Arc (not chordal) tooth thickness s_y = 2 r_y ψ_y at ``radius`` (m)."""
        return 2.0 * np.asarray(radius) * self.half_angle(radius)

    @property
    def sa(self) -> float:
        """Arc tooth thickness on the tip circle s_a = 2 r_a ψ_a (m)."""
        return float(self.thickness(self.ra))

    @property
    def rim_thickness(self) -> float:
        """Radial rim thickness under the teeth, r_f − bore radius (m)."""
        return self.rf - self.bore_radius

    # -- generating rack ------------------------------------------------------------------
    @property
    def h_a0(self) -> float:
        """Addendum of the generating rack h_a0 = (h_a* + c*) m (m)."""
        return (self.ha + self.c) * self.m

    @property
    def rack_round_centre(self) -> tuple[float, float]:
        """Tip-round centre of the rack tooth that cuts the space right of tooth 0, at φ = 0.

        Rack datum line at y_d = r + x m; tip line at y = r_f; centre (x_c, y_c) with
        y_c = r_f + ρ_a0 and x_c = π m/4 + (h_a0 − ρ_a0) tan α + ρ_a0 / cos α (the centre lies ρ_a0
        from both the tip line and the straight flank, which crosses the datum at x = π m/4).
        """
        t = math.tan(self.alpha)
        xc = 0.25 * math.pi * self.m + (self.h_a0 - self.rho_a0) * t + self.rho_a0 / math.cos(self.alpha)
        return xc, self.rf + self.rho_a0

    @property
    def rho_a0_max(self) -> float:
        """Largest rack tip radius that still leaves a (zero-length) flat rack tip (m).

        From x_c ≤ p/2: ρ_max = (π m/4 − h_a0 tan α) cos α / (1 − sin α)."""
        a = self.alpha
        return (0.25 * math.pi * self.m - self.h_a0 * math.tan(a)) * math.cos(a) / (1.0 - math.sin(a))

    @property
    def phi_root(self) -> float:
        """Generating angle at which the tip-round bottom touches the root circle, x_c / r (rad)."""
        return self.rack_round_centre[0] / self.r

    @property
    def phi_form(self) -> float:
        """Generating angle at which the round meets the straight rack flank (rad).

        φ_F = (x_c + (r − y_c) cot α) / r: there the round's normal through the pitch point is the
        flank normal, so the fillet joins the involute."""
        xc, yc = self.rack_round_centre
        return (xc + (self.r - yc) / math.tan(self.alpha)) / self.r

    @property
    def undercut_margin(self) -> float:
        """Distance (m) by which the lowest point of the straight rack flank stays outside the
        generating interference point; < 0 means undercut.

        Undercut-free iff h_a0 − ρ_a0 (1 − sin α) − x m ≤ r sin²α (ISO 21771 §5.4; Litvin & Fuentes
        §10.6, the rack's limiting point on the line of action must not pass the tangency point
        of the line of action with the base circle)."""
        return (0.5 * self.z * self.m * math.sin(self.alpha) ** 2
                - (self.h_a0 - self.rho_a0 * (1.0 - math.sin(self.alpha)) - self.x * self.m))

    @property
    def x_min_undercut(self) -> float:
        """Smallest profile-shift coefficient without undercut:
        x_min = (h_a0 − ρ_a0 (1 − sin α))/m − (z/2) sin²α."""
        return ((self.h_a0 - self.rho_a0 * (1.0 - math.sin(self.alpha))) / self.m
                - 0.5 * self.z * math.sin(self.alpha) ** 2)

    @property
    def r_form(self) -> float:
        """Form (start-of-involute) radius generated by the rack, r_Ff (m).

        r_Ff = sqrt(r_b² + (r sin α − (h_a0 − x m − ρ_a0 (1 − sin α)) / sin α)²) (ISO 21771 §5,
        form diameter d_Ff); equals r_b where the straight flank just reaches the interference point."""
        a = self.alpha
        h = self.h_a0 - self.x * self.m - self.rho_a0 * (1.0 - math.sin(a))
        return math.hypot(self.rb, self.r * math.sin(a) - h / math.sin(a))

    # -- curves ----------------------------------------------------------------------------
    def involute_right(self, radius) -> tuple[np.ndarray, np.ndarray]:
        """Points and outward unit normals of the right (x > 0) involute of tooth 0 at ``radius``.

        Position r_y (sin β, cos β) with β = ψ_y measured from +y toward +x; the normal is the line
        of action of that point, tangent to the base circle: n = (cos τ, −sin τ), τ = β − α_y
        (Litvin & Fuentes §10.2)."""
        radius = np.asarray(radius, dtype=float)
        beta = self.half_angle(radius)
        alpha_y = np.arccos(np.clip(self.rb / radius, -1.0, 1.0))
        tau = beta - alpha_y
        pts = np.stack([radius * np.sin(beta), radius * np.cos(beta)], axis=-1)
        nrm = np.stack([np.cos(tau), -np.sin(tau)], axis=-1)
        return pts, nrm

    def fillet_right(self, phi) -> tuple[np.ndarray, np.ndarray]:
        """Trochoidal fillet of the right flank of tooth 0 at generating angles ``phi``.

        Fixed (rack) frame: pitch point I = (0, r); the rack has moved by −r φ, so the tip-round
        centre is C = (x_c − r φ, y_c). The generated point is where the round's normal passes
        through I (law of gearing, Litvin & Fuentes §6.1): P = C + ρ_a0 (C − I)/|C − I|. The body
        frame point is R(−φ) P; the curve traced by R(−φ) C is the trochoid, P its equidistant.
        Valid for φ_root ≤ φ ≤ φ_form. Returns points and outward (into the space) unit normals.
        """
        phi = np.asarray(phi, dtype=float)
        xc, yc = self.rack_round_centre
        cx = xc - self.r * phi
        cy = np.full_like(phi, yc)
        dx, dy = cx, cy - self.r
        dn = np.hypot(dx, dy)
        dx, dy = dx / dn, dy / dn
        px, py = cx + self.rho_a0 * dx, cy + self.rho_a0 * dy
        c, s = np.cos(phi), np.sin(phi)
        pts = np.stack([px * c + py * s, -px * s + py * c], axis=-1)
        # outward normal of the gear surface = inward normal of the round = −d
        nrm = np.stack([-(dx * c + dy * s), -(-dx * s + dy * c)], axis=-1)
        return pts, nrm

    def trochoid_right(self, phi) -> np.ndarray:
        """The trochoid traced by the rack tip-round centre in the body frame, R(−φ) C(φ)."""
        phi = np.asarray(phi, dtype=float)
        xc, yc = self.rack_round_centre
        cx = xc - self.r * phi
        c, s = np.cos(phi), np.sin(phi)
        return np.stack([cx * c + yc * s, -cx * s + yc * c], axis=-1)


def fillet_tangent_point(gear: SpurGear, angle: float = math.pi / 6) -> tuple[np.ndarray, float]:
    """Point of the right fillet of tooth 0 whose tangent makes ``angle`` with the tooth centre
    line (+y), and the fillet's radius of curvature there (m).

    With angle = 30° this is the critical root section of ISO 6336-3:2019 (method B): the root
    chord is s_Fn = 2 x_P and ρ_F the fillet radius there, here taken from the generated fillet
    itself (tests compare them with the closed-form ISO expressions). Curvature from central
    differences of the analytic fillet, κ = |x'y'' − y'x''| / |r'|³.
    """
    from scipy.optimize import brentq

    h = 1e-6 * (gear.phi_form - gear.phi_root)

    def point(p):
        return gear.fillet_right(np.array([p]))[0][0]

    def tangent_angle(p):
        t = point(p + h) - point(p - h)
        return math.atan2(abs(t[0]), abs(t[1])) - angle

    lo, hi = gear.phi_root + 2 * h, gear.phi_form - 2 * h
    if tangent_angle(lo) * tangent_angle(hi) > 0:
        raise ValueError(f"fillet_tangent_point: no fillet point with tangent angle {angle} rad")
    ph = brentq(tangent_angle, lo, hi, xtol=1e-15, rtol=1e-15)
    hc = 1e-4 * (gear.phi_form - gear.phi_root)
    pm, p0, pp = point(ph - hc), point(ph), point(ph + hc)
    d1, d2 = (pp - pm) / (2 * hc), (pp - 2 * p0 + pm) / hc**2
    kappa = abs(d1[0] * d2[1] - d1[1] * d2[0]) / np.linalg.norm(d1) ** 3
    return p0, 1.0 / kappa


def _resample(curve_fn, t0: float, t1: float, n: int, dense: int = 4001) -> np.ndarray:
    """Parameter values giving ``n`` points equally spaced in arc length along curve_fn(t)."""
    t = np.linspace(t0, t1, dense)
    p = curve_fn(t)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    return np.interp(np.linspace(0.0, s[-1], n), s, t)


def outline_right(gear: SpurGear, n_fillet: int = 24, n_involute: int = 32,
                  n_root: int | None = None) -> np.ndarray:
    """Right (x > 0, coast) outline of tooth 0 from the space centre on r_f to the tip corner."""
    if n_root is None:
        n_root = max(2, n_fillet // 3)
    if min(n_fillet, n_involute) < 2 or n_root < 2:
        raise ValueError("tooth_outline: n_root, n_fillet and n_involute must be >= 2")
    # root arc: from the space centre (angle π/z) down to φ_root, on the root circle
    th = np.linspace(math.pi / gear.z, gear.phi_root, n_root)
    root = np.stack([gear.rf * np.sin(th), gear.rf * np.cos(th)], axis=-1)
    if gear.rho_a0 > 0:
        ph = _resample(lambda t: gear.fillet_right(t)[0], gear.phi_root, gear.phi_form, n_fillet)
        fil = gear.fillet_right(ph)[0]
    else:  # sharp rack tip: the fillet degenerates to the trochoid of the tip corner
        ph = _resample(gear.trochoid_right, gear.phi_root, gear.phi_form, n_fillet)
        fil = gear.trochoid_right(ph)
    rr = _resample(lambda t: gear.involute_right(t)[0], gear.r_form, gear.ra, n_involute)
    invo = gear.involute_right(rr)[0]
    return np.concatenate([root, fil[1:], invo[1:]], axis=0)


def tooth_outline(gear: SpurGear, n_fillet: int = 24, n_involute: int = 32,
                  n_root: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Transverse outline of tooth 0 in the body frame: ``(left, right)``, each (n, 2) in m.

    Each runs from the root circle at the middle of the adjacent space (angle ∓π/z from +y)
    along the root arc (``n_root`` points, default max(2, n_fillet // 3)), the trochoidal
    fillet (``n_fillet`` points) and the involute (``n_involute`` points, from the form radius
    r_Ff to r_a) to the tip corner; junction points are not repeated, so
    n = n_root + n_fillet + n_involute − 2. Fillet and involute points are equally spaced in
    arc length. ``left`` (x < 0) is the drive flank, ``right`` = ``left`` mirrored (x → −x), the
    coast flank. The outline ignores the tip chamfer (none) and assumes no undercut (checked
    by :func:`check_gear`).
    """
    if gear.undercut_margin < 0:
        raise ValueError(f"tooth_outline: {gear.name} (z = {gear.z}, x = {gear.x}) is undercut; "
                         f"the outline needs x >= {gear.x_min_undercut:.4f}")
    right = outline_right(gear, n_fillet, n_involute, n_root)
    left = right * np.array([-1.0, 1.0])
    return left, right


# ----------------------------------------------------------------------------------------------
# the pair
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SpurPair:
    """External spur gear pair; the pinion drives (line of action and path of contact for that).

    Formulas: ISO 21771:2007 §5 (working pressure angle, centre distance), ISO 6336-1:2019 and
    Litvin & Fuentes §10.8 (path of contact, transverse contact ratio)."""

    pinion: SpurGear
    gear: SpurGear

    @property
    def alpha(self) -> float:
        return self.pinion.alpha

    @property
    def m(self) -> float:
        return self.pinion.m

    @property
    def ratio(self) -> float:
        """Gear ratio u = z2 / z1."""
        return self.gear.z / self.pinion.z

    @property
    def alpha_w(self) -> float:
        """Working pressure angle: inv α_w = inv α + 2 tan α (x1 + x2)/(z1 + z2)."""
        p, g = self.pinion, self.gear
        v = float(inv(self.alpha)) + 2.0 * math.tan(self.alpha) * (p.x + g.x) / (p.z + g.z)
        return inv_inverse(v)

    @property
    def a(self) -> float:
        """Reference centre distance a = m (z1 + z2)/2."""
        return 0.5 * self.m * (self.pinion.z + self.gear.z)

    @property
    def a_w(self) -> float:
        """Working centre distance a_w = a cos α / cos α_w."""
        return self.a * math.cos(self.alpha) / math.cos(self.alpha_w)

    @property
    def rw1(self) -> float:
        """Working pitch radius of the pinion r_w1 = a_w z1/(z1 + z2)."""
        return self.a_w * self.pinion.z / (self.pinion.z + self.gear.z)

    @property
    def rw2(self) -> float:
        """Working pitch radius of the gear r_w2 = a_w z2/(z1 + z2)."""
        return self.a_w * self.gear.z / (self.pinion.z + self.gear.z)

    @property
    def base_pitch(self) -> float:
        """Transverse base pitch p_b = π m cos α (m)."""
        return self.pinion.base_pitch

    @property
    def line_of_action_length(self) -> float:
        """Length T1T2 = a_w sin α_w of the line of action between the base-circle tangency points."""
        return self.a_w * math.sin(self.alpha_w)

    @property
    def xi_start(self) -> float:
        """Start of contact A, measured along the line of action from T1 (pinion tangency):
        ξ_A = a_w sin α_w − sqrt(r_a2² − r_b2²) (gear tip meets the pinion root)."""
        g = self.gear
        return self.line_of_action_length - math.sqrt(g.ra**2 - g.rb**2)

    @property
    def xi_end(self) -> float:
        """End of contact E from T1: ξ_E = sqrt(r_a1² − r_b1²) (pinion tip)."""
        p = self.pinion
        return math.sqrt(p.ra**2 - p.rb**2)

    @property
    def xi_pitch(self) -> float:
        """Pitch point C from T1: ξ_C = r_b1 tan α_w."""
        return self.pinion.rb * math.tan(self.alpha_w)

    @property
    def approach_length(self) -> float:
        """Length of approach g_f = ξ_C − ξ_A (m)."""
        return self.xi_pitch - self.xi_start

    @property
    def recess_length(self) -> float:
        """Length of recess g_a = ξ_E − ξ_C (m)."""
        return self.xi_end - self.xi_pitch

    @property
    def path_length(self) -> float:
        """Length of the path of contact g_α = ξ_E − ξ_A (m)."""
        return self.xi_end - self.xi_start

    @property
    def contact_ratio(self) -> float:
        """Transverse contact ratio ε_α = g_α / p_b (ISO 6336-1, transverse contact ratio)."""
        return self.path_length / self.base_pitch

    @property
    def r_sap_pinion(self) -> float:
        """Start-of-active-profile radius of the pinion, r_N1 = sqrt(r_b1² + ξ_A²)."""
        return math.hypot(self.pinion.rb, self.xi_start)

    @property
    def r_sap_gear(self) -> float:
        """Start-of-active-profile radius of the gear, r_N2 = sqrt(r_b2² + (T1T2 − ξ_E)²)."""
        return math.hypot(self.gear.rb, self.line_of_action_length - self.xi_end)

    def summary(self) -> dict[str, float]:
        """Pair data (SI) for artefact attributes and reports."""
        p, g = self.pinion, self.gear
        out = {
            "module": self.m, "pressure_angle": self.alpha, "working_pressure_angle": self.alpha_w,
            "centre_distance_reference": self.a, "centre_distance": self.a_w,
            "base_pitch": self.base_pitch, "line_of_action_length": self.line_of_action_length,
            "contact_start": self.xi_start, "contact_end": self.xi_end, "pitch_point": self.xi_pitch,
            "approach_length": self.approach_length, "recess_length": self.recess_length,
            "path_of_contact_length": self.path_length, "contact_ratio": self.contact_ratio,
            "working_pitch_radius_pinion": self.rw1, "working_pitch_radius_gear": self.rw2,
            "face_width": min(p.b, g.b),
        }
        for tag, mem, sap in (("pinion", p, self.r_sap_pinion), ("gear", g, self.r_sap_gear)):
            out.update({
                f"{tag}_teeth": mem.z, f"{tag}_profile_shift": mem.x,
                f"{tag}_tip_alteration": mem.k,
                f"{tag}_pitch_radius": mem.r, f"{tag}_base_radius": mem.rb,
                f"{tag}_tip_radius": mem.ra, f"{tag}_root_radius": mem.rf,
                f"{tag}_form_radius": mem.r_form, f"{tag}_sap_radius": sap,
                f"{tag}_tooth_thickness": mem.s, f"{tag}_tip_thickness": mem.sa,
                f"{tag}_face_width": mem.b, f"{tag}_bore_radius": mem.bore_radius,
                f"{tag}_rack_tip_radius": mem.rho_a0,
                f"{tag}_youngs_modulus": mem.E, f"{tag}_poisson_ratio": mem.nu,
                f"{tag}_density": mem.density,
            })
        return out


def mesh_placement(pair: SpurPair, phi1: float) -> tuple[float, float]:
    """Rigid (conjugate, unloaded) placement of both bodies in the fixed frame of the pair.

    Returns the rotation angles about +z (rad, right-hand) of the pinion body about O1 = (0, 0, 0)
    and of the gear body about O2 = (0, a_w, 0) at pinion roll angle ``phi1``:
    θ1 = φ1 and θ2 = π − π/z2 − (z1/z2) φ1. At φ1 = 0 pinion tooth 0 points at the gear (+y)
    and sits in the gear space between gear tooth 0 (on the −x side) and gear tooth 1; the left
    (drive) flank of pinion tooth 0 touches the left (drive) flank of gear tooth 0, and the two
    stay in contact on the line of action through the pitch point with direction
    (−cos α_w, sin α_w) (docs/geometry_spur.md; Litvin & Fuentes §10.8). At the zero-backlash
    a_w the coast flanks (pinion tooth 0 right, gear tooth 1 right) touch as well.
    A body-frame point p maps to R(θ) p + O."""
    z1, z2 = pair.pinion.z, pair.gear.z
    return float(phi1), math.pi - math.pi / z2 - (z1 / z2) * float(phi1)


# ----------------------------------------------------------------------------------------------
# case file → pair, with the design checks
# ----------------------------------------------------------------------------------------------
def check_gear(gear: SpurGear, key: str, min_tip: float = MIN_TIP_THICKNESS_COEFFICIENT) -> None:
    """Raise :class:`ConfigError` for a rack tip radius too large, undercut, pointed teeth or a
    bore that leaves no rim. ``key`` names the case section (``pinion``/``gear``)."""
    mm = 1e3
    if gear.rho_a0 > gear.rho_a0_max + 1e-15:
        raise ConfigError(
            f"spur case: tip_radius_coefficient = {gear.rho_a0 / gear.m:.4g} is too large for "
            f"pressure_angle {math.degrees(gear.alpha):.4g} deg and h_a0 = {gear.h_a0 / gear.m:.4g} m "
            f"(allowed: <= {gear.rho_a0_max / gear.m:.4g})")
    if gear.undercut_margin < 0:
        raise ConfigError(
            f"spur case: {key} z = {gear.z} with {key}.profile_shift x = {gear.x:.4g} gives undercut "
            f"(the rack's tip round cuts the involute below the base circle); need "
            f"{key}.profile_shift >= {gear.x_min_undercut:.4f} or more teeth")
    sa_min = min_tip * gear.m
    if gear.sa < sa_min:
        x_max = _x_max_pointed(gear, sa_min)
        raise ConfigError(
            f"spur case: {key} z = {gear.z} with {key}.profile_shift x = {gear.x:.4g} gives a pointed "
            f"tooth: tip thickness s_a = {gear.sa * mm:.4g} mm < {min_tip:g} m = {sa_min * mm:.4g} mm; "
            f"need {key}.profile_shift <= {x_max:.4f}")
    if gear.rim_thickness < gear.m:
        raise ConfigError(
            f"spur case: {key}.bore_radius = {gear.bore_radius * mm:.4g} mm leaves a rim of "
            f"{gear.rim_thickness * mm:.4g} mm under the root circle r_f = {gear.rf * mm:.4g} mm "
            f"(allowed: bore_radius <= r_f - m = {(gear.rf - gear.m) * mm:.4g} mm)")


def _x_max_pointed(gear: SpurGear, sa_min: float) -> float:
    """Largest x with s_a(x) ≥ sa_min (bisection; s_a decreases monotonically with x)."""
    from dataclasses import replace

    lo, hi = -2.0, 3.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if replace(gear, x=mid).sa >= sa_min:
            lo = mid
        else:
            hi = mid
    return lo


def check_pair(pair: SpurPair) -> None:
    """Raise :class:`ConfigError` for a pair that cannot mesh properly: contact beyond the base
    tangency points, mating tip reaching the fillet (SAP below the form radius), ε_α < 1."""
    mm = 1e3
    if pair.xi_start <= 0:
        raise ConfigError("spur case: gear tip circle passes the pinion's interference point T1 "
                          "(contact would start below the pinion base circle); increase "
                          "pinion.profile_shift or reduce gear teeth")
    if pair.line_of_action_length - pair.xi_end <= 0:
        raise ConfigError("spur case: pinion tip circle passes the gear's interference point T2; "
                          "increase gear.profile_shift")
    for key, mem, sap in (("pinion", pair.pinion, pair.r_sap_pinion), ("gear", pair.gear, pair.r_sap_gear)):
        if sap < mem.r_form - 1e-12:
            raise ConfigError(
                f"spur case: the mating tip reaches the {key} fillet: start of active profile "
                f"r_N = {sap * mm:.4f} mm is below the form radius r_Ff = {mem.r_form * mm:.4f} mm; "
                f"increase {key}.profile_shift")
    if pair.contact_ratio < 1.0:
        raise ConfigError(f"spur case: transverse contact ratio {pair.contact_ratio:.4f} < 1 "
                          "(no continuous mesh); allowed: >= 1")


def load_case(source: str | Path | Mapping) -> SpurPair:
    """Spur pair from a case YAML file (or its dict), validated against ``spur_case``.

    Converts the trade units of the file (mm, degrees, GPa) to SI, sets the tip alteration
    k = (a_w − a)/m − (x1 + x2) (ISO 21771 §5.5, keeps the clearance c*·m at a_w), and runs
    :func:`check_gear` on both members and :func:`check_pair`.
    """
    if isinstance(source, Mapping):
        data, where = dict(source), "spur case"
    else:
        data, where = load_yaml(source), f"spur case {Path(source).name}"
    data = validate(data, "spur_case", where=where)
    mm = 1e-3
    m = data["module"] * mm
    alpha = math.radians(data["pressure_angle"])
    mat = data["material"]
    common = dict(m=m, alpha=alpha, ha=data["addendum_coefficient"], c=data["clearance_coefficient"],
                  rho_a0=data["tip_radius_coefficient"] * m, b=data["face_width"] * mm,
                  E=mat["youngs_modulus"] * 1e9, nu=mat["poisson_ratio"], density=mat["density"])
    members = {key: SpurGear(z=int(data[key]["teeth"]), x=float(data[key]["profile_shift"]),
                             bore_radius=data[key]["bore_radius"] * mm, name=key, **common)
               for key in ("pinion", "gear")}
    pair0 = SpurPair(members["pinion"], members["gear"])
    k = (pair0.a_w - pair0.a) / m - (members["pinion"].x + members["gear"].x)
    k = 0.0 if abs(k) < 1e-12 else k
    from dataclasses import replace

    pair = SpurPair(replace(members["pinion"], k=k), replace(members["gear"], k=k))
    min_tip = data["min_tip_thickness_coefficient"]
    for key in ("pinion", "gear"):
        check_gear(getattr(pair, key), key, min_tip)
    check_pair(pair)
    return pair


def case_json(source: str | Path | Mapping) -> str:
    """The validated case (defaults filled, trade units) as canonical JSON text."""
    data = dict(source) if isinstance(source, Mapping) else load_yaml(source)
    return json.dumps(validate(data, "spur_case", where="spur case"), sort_keys=True)


# ----------------------------------------------------------------------------------------------
# flank grid, inertia
# ----------------------------------------------------------------------------------------------
def flank_grid(gear: SpurGear, side: str = "drive", n_profile: int = 41, n_face: int = 11,
               member: str | None = None, r_start: float | None = None,
               r_end: float | None = None) -> FlankGrid:
    """Sampled involute flank of tooth 0 in the body frame.

    ``u`` = involute roll angle ε = sqrt(r²/r_b² − 1) (rad), uniformly spaced from ``r_start``
    (default: the form radius r_Ff; pass the SAP radius or slightly less for LTCA) to ``r_end``
    (default r_a); ``v`` = z (m) from −b/2 to +b/2. ``side`` "drive" = left (x < 0) flank, "coast"
    = right. Normals point out of the material (into the space); principal curvatures are
    analytic: κ1 = 1/ρ with ρ = r_b ε the involute's radius of curvature (convex), κ2 = 0 along
    the face (Litvin & Fuentes §10.3). Areas by :func:`tributary_area`.
    """
    if side not in ("drive", "coast"):
        raise ValueError(f"flank_grid: side must be 'drive' or 'coast', got {side!r}")
    r0 = gear.r_form if r_start is None else float(r_start)
    r1 = gear.ra if r_end is None else float(r_end)
    if not (gear.rb < r0 < r1 <= gear.ra * (1 + 1e-12)):
        raise ValueError(f"flank_grid: need r_b < r_start < r_end <= r_a, got r_start = {r0}, "
                         f"r_end = {r1} (r_b = {gear.rb}, r_a = {gear.ra})")
    if r0 < gear.r_form - 1e-12:
        raise ValueError(f"flank_grid: r_start = {r0} m is below the form radius {gear.r_form} m")
    eps = np.linspace(math.sqrt((r0 / gear.rb) ** 2 - 1), math.sqrt((r1 / gear.rb) ** 2 - 1), n_profile)
    radius = gear.rb * np.sqrt(1 + eps**2)
    pts, nrm = gear.involute_right(radius)
    if side == "drive":
        pts = pts * np.array([-1.0, 1.0])
        nrm = nrm * np.array([-1.0, 1.0])
    zf = np.linspace(-0.5 * gear.b, 0.5 * gear.b, n_face)
    position = np.empty((n_profile, n_face, 3))
    position[..., 0] = pts[:, None, 0]
    position[..., 1] = pts[:, None, 1]
    position[..., 2] = zf[None, :]
    normal = np.zeros_like(position)
    normal[..., 0] = nrm[:, None, 0]
    normal[..., 1] = nrm[:, None, 1]
    kappa1 = np.repeat((1.0 / (gear.rb * eps))[:, None], n_face, axis=1)
    kappa2 = np.zeros_like(kappa1)
    return FlankGrid(position, normal, tributary_area(position), kappa1, kappa2, eps, zf,
                     member or gear.name, side)


def section_polygon(gear: SpurGear, n: int = 400) -> np.ndarray:
    """Closed polygon (counter-clockwise) of one tooth sector of the transverse section:
    origin → left space centre → left flank → tip arc → right flank → right space centre."""
    left, right = tooth_outline(gear, n_fillet=n, n_involute=n, n_root=max(2, n // 4))
    psi_a = float(gear.half_angle(gear.ra))
    th = np.linspace(psi_a, -psi_a, max(8, n // 8))[1:-1]  # tip arc from left corner to right
    tip = np.stack([-gear.ra * np.sin(th), gear.ra * np.cos(th)], axis=-1)
    # orientation: left flank goes from (−, y) upward, tip arc left→right, right flank downward:
    poly = np.concatenate([[[0.0, 0.0]], left, tip, right[::-1]], axis=0)
    return poly[::-1]  # counter-clockwise (left outline moves clockwise about +z)


def _polygon_moments(poly: np.ndarray) -> tuple[float, float]:
    """Area and polar second moment about the origin of a closed polygon (shoelace formulas)."""
    x, y = poly[:, 0], poly[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    cr = x * y1 - x1 * y
    area = 0.5 * cr.sum()
    jz = (cr * (x * x + x * x1 + x1 * x1 + y * y + y * y1 + y1 * y1)).sum() / 12.0
    return float(area), float(jz)


def member_inertia(gear: SpurGear, n: int = 400) -> tuple[float, float]:
    """Mass (kg) and polar moment of inertia about the own axis (kg m²) of the gear as a solid
    prism of face width b: z tooth sectors (outline polygon incl. fillets) minus the bore.

    m = ρ b (z A_sector − π r_bore²),  J = ρ b (z J_sector − π r_bore⁴ / 2)."""
    area, jz = _polygon_moments(section_polygon(gear, n))
    a_tot = gear.z * area - math.pi * gear.bore_radius**2
    j_tot = gear.z * jz - 0.5 * math.pi * gear.bore_radius**4
    return gear.density * gear.b * a_tot, gear.density * gear.b * j_tot


# ----------------------------------------------------------------------------------------------
# the spur geometry artefact: builder and readers
# ----------------------------------------------------------------------------------------------
GEOMETRY_KIND = "spur-geometry"


def grid_start_radius(pair: SpurPair, member: str, sap_margin: float) -> float:
    """Radius where the LTCA flank grid of ``member`` starts: the start of active profile moved
    ``sap_margin`` base pitches down the line of action, but not below the form radius."""
    delta = sap_margin * pair.base_pitch
    if member == "pinion":
        mem, xi = pair.pinion, pair.xi_start - delta
    elif member == "gear":
        mem, xi = pair.gear, pair.line_of_action_length - pair.xi_end - delta
    else:
        raise ValueError(f"member must be 'pinion' or 'gear', got {member!r}")
    return max(math.hypot(mem.rb, max(xi, 0.0)), mem.r_form)


def geometry_dataset(pair: SpurPair, params: Mapping, case: Mapping):
    """xarray Dataset of the spur geometry artefact (see docs/geometry_spur.md).

    ``params`` is the validated ``spur.geometry`` section, ``case`` the validated case dict (its
    JSON is stored so :func:`load_pair` rebuilds the identical pair)."""
    import xarray as xr

    n_root, n_fil, n_inv = params["n_root"], params["n_fillet"], params["n_involute"]
    data_vars, coords = {}, {}
    attrs = dict(pair.summary())
    for tag in ("pinion", "gear"):
        mem = getattr(pair, tag)
        left, right = tooth_outline(mem, n_fil, n_inv, n_root)
        data_vars[f"{tag}_outline"] = (
            ("outline_point", "flank", "xy"), np.stack([left, right], axis=1),
            {"units": "m", "long_name": f"transverse outline of {tag} tooth 0, body frame "
             "(space centre on root circle -> fillet -> involute -> tip corner)"})
        r0 = grid_start_radius(pair, tag, params["sap_margin"])
        grid = flank_grid(mem, "drive", params["n_profile"], params["n_face"], tag, r_start=r0)
        gds = grid.to_dataset(prefix=f"{tag}_")
        gds[f"{tag}_u"].attrs.update(units="rad", long_name=f"involute roll angle of the {tag} "
                                     "drive flank, sqrt(r^2/r_b^2 - 1)")
        gds[f"{tag}_v"].attrs.update(units="m", long_name="axial position z (face width)")
        data_vars.update({k: v for k, v in gds.data_vars.items()})
        for c in (f"{tag}_u", f"{tag}_v"):
            coords[c] = gds[c]
        mass, inertia = member_inertia(mem, params["inertia_points"])
        attrs.update({f"{tag}_mass": mass, f"{tag}_inertia": inertia, f"{tag}_grid_start_radius": r0})
    coords["xyz"] = ("xyz", np.array(["x", "y", "z"]), {"units": "1", "long_name": "Cartesian component"})
    coords["xy"] = ("xy", np.array(["x", "y"]), {"units": "1", "long_name": "Cartesian component"})
    coords["flank"] = ("flank", np.array(["left", "right"]),
                       {"units": "1", "long_name": "flank of tooth 0 (left x<0 = drive, right = coast)"})
    attrs.update(
        gear_kind="spur", z_pinion=pair.pinion.z, z_gear=pair.gear.z,
        drive_flank="left (x < 0) flank of tooth 0 in each body frame",
        profile_parameter="u = involute roll angle (rad), v = z (m)",
        spur_case_json=json.dumps(dict(case), sort_keys=True),
    )
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def load_pair(ds) -> SpurPair:
    """Rebuild the :class:`SpurPair` from a spur geometry artefact (from its stored case JSON,
    re-validated and re-checked exactly as :func:`load_case`)."""
    from ..io import ArtefactError

    if "spur_case_json" not in ds.attrs:
        raise ArtefactError("spur geometry artefact lacks the 'spur_case_json' attribute")
    return load_case(json.loads(ds.attrs["spur_case_json"]))


def load_grids(ds) -> dict[str, FlankGrid]:
    """Drive-flank grids ``{"pinion": FlankGrid, "gear": FlankGrid}`` of a spur geometry artefact."""
    return {tag: FlankGrid.from_dataset(ds, prefix=f"{tag}_") for tag in ("pinion", "gear")}


def load_outlines(ds) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Tooth outlines ``{"pinion": (left, right), "gear": (left, right)}``, each (n, 2) in m."""
    out = {}
    for tag in ("pinion", "gear"):
        v = ds[f"{tag}_outline"].values
        out[tag] = (v[:, 0, :].copy(), v[:, 1, :].copy())
    return out
