"""Hypoid pair frames, the mean (calculation) point, and face-milling machine settings.

Frames (docs/hypoid_geometry.md): the fixed frame of the pair has the gear axis along Y through
the origin (the gear's crossing point) and the pinion axis along X through (0, 0, ε a), ε = ±1
(the sign of the offset follows from the hand of spiral, see :func:`pair_geometry`). Body frames
(docs/conventions.md): z along the member's axis from the apex toward the heel (pinion z = +X,
gear z = +Y), origin at the member's crossing point, tooth 0 symmetric about body +y.

The calculation point P (ISO 23509:2016 clause 6) is placed from the blank: along the pinion axis
at t_zm1, along the gear axis at t_zm2, at radii d_m1/2 and d_m2/2. The pitch plane at P is
spanned by the two circumferential directions (its normal is e_θ1 × e_θ2), and the tooth trace
at P is the direction of the relative velocity of the members (Wildhaber's condition for the pitch
point of hypoid gears; Litvin & Fuentes 2004, §13.5): both are recomputed here and compared with
the blank's pitch angles and spiral angles (``checks`` of :class:`PairGeometry`).

Settings:

* gear, formate (non-generated, Litvin & Fuentes §21.2): the cutter axis is normal to the root
  plane (the plane tangent to the root cone along the generatrix in the axial plane of P), its
  tip plane lies in the root plane, and the blade cone passes through P with the design flank
  normal (spiral angle β_m2 and generated normal pressure angle α_nD / α_nC) — closed form in
  :func:`formate_gear_generator`. Blade radii at P: r_c0 ∓ e_mn2/2 (inside blade on the convex
  drive flank, outside blade on the concave coast flank; e_mn2 = π m_mn − s_mn2 the gear's mean
  normal slot width). Each flank is placed for its own P (a single-side cut): the two flanks of
  one slot do not share a cutter centre as in a completing (spread-blade) cut (docs).
* pinion, generated: the virtual generator whose cradle is the gear itself (cradle axis = gear
  axis, cutter = the gear's blade, roll ratio z2/z1) cuts the exact conjugate of the gear
  (:func:`conjugate_pinion_generator`); local synthesis (module ``synthesis``) mismatches the
  cutter radius, the blade profile and the modified roll from there. Explicit settings come as a
  Gleason-style summary (:class:`MachineSummary`), converted exactly to and from a generator.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

import numpy as np

from ...config import ConfigError
from .generation import BallTip, Blade, GenerationError, Generator, cone_distance

SIDES = ("drive", "coast")


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _frame4(R: np.ndarray, t: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T


def _inv4(T: np.ndarray) -> np.ndarray:
    R, t = T[:3, :3], T[:3, 3]
    return _frame4(R.T, -R.T @ t)


@dataclass(frozen=True)
class MemberBlank:
    """Blank data of one member in SI (m, rad), from ISO 23509 quantities."""

    z: int
    r_m: float  # mean pitch radius
    z_m: float  # axial position of P from the crossing point (body z)
    delta: float  # pitch angle
    delta_a: float  # face angle
    delta_f: float  # root angle
    z_face_apex: float  # body z of the face-cone apex
    z_root_apex: float  # body z of the root-cone apex
    z_pitch_apex: float
    R_m: float  # mean cone distance
    b_toe: float  # face width from P to the toe along the pitch generatrix
    b_heel: float  # face width from P to the heel
    h_am: float  # mean addendum
    h_fm: float  # mean dedendum
    s_mn: float  # mean normal circular thickness
    beta_m: float  # mean spiral angle
    hand: int  # +1 right hand, −1 left hand


@dataclass(frozen=True)
class PairGeometry:
    """The assembled pair at the calculation point, all SI, pair frame."""

    pinion: MemberBlank
    gear: MemberBlank
    offset: float  # a (m)
    eps: int  # pinion axis at Z = eps * a
    P: np.ndarray  # calculation point, pair frame
    n_pitch: np.ndarray  # pitch-plane normal pointing out of the gear toward the pinion
    trace: np.ndarray  # tooth trace unit tangent at P, toe -> heel
    m_n: float  # mean normal module
    alpha_n: dict  # {"drive": α_nD, "coast": α_nC}
    r_c0: float  # nominal cutter radius
    checks: dict  # recomputed minus blank values (rad / m)

    @property
    def o1(self):
        return np.array([0.0, 0.0, self.eps * self.offset])

    @property
    def o2(self):
        return np.zeros(3)


_AX1, _AX2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])


def _circ(axis, origin, P):
    d = P - origin
    d = d - (d @ axis) * axis
    return _unit(np.cross(axis, d)), _unit(d)


def require_offset(data) -> None:
    """Stop with :class:`ConfigError` unless the case or blank ``data`` has a hypoid offset a > 0.

    The frames below take the pitch-plane normal from e_θ1 × e_θ2 and the tooth trace from the
    sliding velocity at P; without offset the two circumferential directions coincide and the
    pitch cones roll at P, so neither exists. A spiral bevel case (Method 0) is therefore a case
    of the blank stage only."""
    a = float(data.get("a", 0.0))
    if not a > 0.0:
        raise ConfigError(f"key 'a' = {a:g} mm: the machine settings, tooth surfaces and everything "
                          "after them need a hypoid offset a > 0 (Method 1); a spiral bevel case "
                          "(Method 0, a = 0) is computed by `hypoidlab blank` only")


def pair_geometry(blank: dict) -> PairGeometry:
    """Pair frames and calculation point from an ISO 23509 blank (mm/deg dict of ``design_blank``).

    Checks that the blank is a consistent hypoid/bevel pitch design: the recomputed pitch angles
    and spiral angles must agree with the blank's within 0.01° (else :class:`ConfigError`).
    """
    need = ["z1", "z2", "a", "Sigma", "dm1", "dm2", "tzm1", "tzm2", "delta1", "delta2", "beta_m1",
            "beta_m2", "delta_a1", "delta_f1", "delta_a2", "delta_f2", "tzF1", "tzF2", "tzR1", "tzR2",
            "tz1", "tz2", "Rm1", "Rm2", "be1", "bi1", "be2", "bi2", "ham1", "ham2", "hfm1", "hfm2",
            "smn1", "smn2", "alpha_nD", "alpha_nC", "rc0", "m_mn", "hand1"]
    missing = [k for k in need if k not in blank]
    if missing:
        raise ConfigError(f"hypoid blank lacks the quantities {missing}")
    require_offset(blank)
    if abs(float(blank["Sigma"]) - 90.0) > 1e-9:
        raise ConfigError(f"key 'Sigma': only a shaft angle of 90 deg is supported, got {blank['Sigma']}")
    mm, deg = 1e-3, np.pi / 180
    a = float(blank["a"]) * mm
    rm1, rm2 = float(blank["dm1"]) / 2 * mm, float(blank["dm2"]) / 2 * mm
    X, Y = float(blank["tzm1"]) * mm, float(blank["tzm2"]) * mm
    h1 = -1 if blank["hand1"] == "left" else 1
    z1, z2 = int(blank["z1"]), int(blank["z2"])
    best = None
    for eps in (1, -1):
        for sz in (1, -1):
            if rm2 < abs(X):
                raise ConfigError("blank: tzm1 exceeds the gear mean radius dm2/2")
            Z = sz * np.sqrt(rm2**2 - X**2)
            P = np.array([X, Y, Z])
            o1 = np.array([0.0, 0.0, eps * a])
            r1 = np.linalg.norm((P - o1) - ((P - o1) @ _AX1) * _AX1)
            if abs(r1 - rm1) > 1e-6 * rm2:
                continue
            et1, er1 = _circ(_AX1, o1, P)
            et2, er2 = _circ(_AX2, np.zeros(3), P)
            n = _unit(np.cross(et1, et2))
            if n @ er2 < 0:
                n = -n
            d2 = np.arcsin(np.clip(-n @ _AX2, -1, 1))
            d1 = np.arcsin(np.clip(n @ _AX1, -1, 1))
            # relative velocity (pinion running at unit speed, gear at z1/z2), senses chosen so
            # that the pitch-line velocities agree (rolling)
            s2 = 1.0 if et1 @ et2 > 0 else -1.0
            v12 = rm1 * et1 - s2 * (z1 / z2) * rm2 * et2
            t = _unit(v12 - (v12 @ n) * n)
            g2 = np.sin(d2) * er2 + np.cos(d2) * _AX2
            g1 = np.sin(d1) * er1 + np.cos(d1) * _AX1
            if t @ g2 < 0:
                t = -t
            b2_ = np.arccos(np.clip(t @ g2, -1, 1))
            b1_ = np.arccos(np.clip(t @ g1, -1, 1))
            hand1 = 1 if t @ et1 > 0 else -1
            hand2 = 1 if t @ et2 > 0 else -1
            if hand1 != h1 or hand2 != -h1:
                continue
            err = abs(b1_ - float(blank["beta_m1"]) * deg) + abs(b2_ - float(blank["beta_m2"]) * deg)
            cand = (err, eps, P, n, t, d1, d2, b1_, b2_)
            if best is None or err < best[0]:
                best = cand
    if best is None:
        raise ConfigError("blank: no pair frame reproduces the calculation point with the given hand")
    _, eps, P, n, t, d1, d2, b1_, b2_ = best
    checks = {"delta1": d1 - float(blank["delta1"]) * deg, "delta2": d2 - float(blank["delta2"]) * deg,
              "beta_m1": b1_ - float(blank["beta_m1"]) * deg,
              "beta_m2": b2_ - float(blank["beta_m2"]) * deg}
    bad = {k: np.degrees(v) for k, v in checks.items() if abs(v) > 0.01 * deg}
    if bad:
        raise ConfigError(f"blank pitch data inconsistent with the pair geometry (deg): {bad}")

    def member(i, hand, z, rm, zm, delta, beta):
        gi = str(i)
        return MemberBlank(
            z=z, r_m=rm, z_m=zm, delta=delta, delta_a=float(blank["delta_a" + gi]) * deg,
            delta_f=float(blank["delta_f" + gi]) * deg, z_face_apex=-float(blank["tzF" + gi]) * mm,
            z_root_apex=-float(blank["tzR" + gi]) * mm, z_pitch_apex=-float(blank["tz" + gi]) * mm,
            R_m=float(blank["Rm" + gi]) * mm, b_toe=float(blank["bi" + gi]) * mm,
            b_heel=float(blank["be" + gi]) * mm, h_am=float(blank["ham" + gi]) * mm,
            h_fm=float(blank["hfm" + gi]) * mm, s_mn=float(blank["smn" + gi]) * mm, beta_m=beta,
            hand=hand)

    pin = member(1, h1, z1, rm1, X, d1, b1_)
    gear = member(2, -h1, z2, rm2, Y, d2, b2_)
    return PairGeometry(pinion=pin, gear=gear, offset=a, eps=eps, P=P, n_pitch=n, trace=t,
                        m_n=float(blank["m_mn"]) * mm,
                        alpha_n={"drive": float(blank["alpha_nD"]) * deg,
                                 "coast": float(blank["alpha_nC"]) * deg},
                        r_c0=float(blank["rc0"]) * mm, checks=checks)


def member_axis(pair: PairGeometry, member: str):
    """(origin, body z axis) of a member in the pair frame."""
    return (pair.o1, _AX1) if member == "pinion" else (pair.o2, _AX2)


def _local_frame(pair: PairGeometry, member: str):
    """e_θ, e_R, generatrix g (apex → heel) of a member at P, pair frame."""
    o, ax = member_axis(pair, member)
    et, er = _circ(ax, o, pair.P)
    mb = pair.pinion if member == "pinion" else pair.gear
    g = np.sin(mb.delta) * er + np.cos(mb.delta) * ax
    return et, er, g


def cutter_side_vector(pair: PairGeometry, member: str) -> np.ndarray:
    """m = −sin β g + h cos β e_θ: unit vector in the pitch plane from P toward the centre of the
    lengthwise curvature of the tooth (the face-mill cutter centre), see docs."""
    et, _, g = _local_frame(pair, member)
    mb = pair.pinion if member == "pinion" else pair.gear
    return _unit(-np.sin(mb.beta_m) * g + mb.hand * np.cos(mb.beta_m) * et)


def design_normal(pair: PairGeometry, side: str) -> np.ndarray:
    """Unit normal at P of the gear flank of ``side`` pointing out of the gear material.

    n = cos α_n (∓m) + sin α_n n_p: the convex (drive) flank faces away from the cutter centre
    (−m), the concave (coast) flank toward it (+m); n_p the pitch-plane normal out of the gear.
    """
    m = cutter_side_vector(pair, "gear")
    al = pair.alpha_n[side]
    sgn = -1.0 if side == "drive" else 1.0
    return _unit(np.cos(al) * sgn * m + np.sin(al) * pair.n_pitch)


def running_senses(pair: PairGeometry, side: str) -> tuple[np.ndarray, np.ndarray]:
    """Running-sense unit axes a1, a2 (pair frame) for contact on ``side``: the force along the
    pinion normal n1 = −n_gear brakes the pinion and drives the gear, λ_i > 0 (conventions)."""
    n1 = -design_normal(pair, side)
    a1 = _AX1 if np.cross(_AX1, pair.P - pair.o1) @ n1 > 0 else -_AX1
    a2 = _AX2 if np.cross(_AX2, pair.P - pair.o2) @ n1 > 0 else -_AX2
    return a1, a2


def body_pose(pair: PairGeometry, member: str, side: str) -> np.ndarray:
    """4x4 body → pair transform at running angle 0 for contact on ``side``: P lies on the
    ``side`` flank of tooth 0 at angular half-thickness ψ = s_mt/(2 r_m), s_mt = s_mn/cos β_m."""
    o, ax = member_axis(pair, member)
    et, er, _ = _local_frame(pair, member)
    mb = pair.pinion if member == "pinion" else pair.gear
    face = design_normal(pair, side) * (1.0 if member == "gear" else -1.0)  # flank normal
    psi = mb.s_mn / np.cos(mb.beta_m) / (2 * mb.r_m)
    th = np.pi / 2 + np.sign(face @ et) * psi
    xb = np.cos(th) * er - np.sin(th) * et
    yb = np.sin(th) * er + np.cos(th) * et
    return _frame4(np.column_stack([xb, yb, ax]), o)


# --------------------------------------------------------------------------------------------
# Gear: formate cutter placement
# --------------------------------------------------------------------------------------------

def formate_gear_generator(pair: PairGeometry, side: str, edge_radius: float = 0.0) -> Generator:
    """Formate gear flank of ``side``: the blade cone through P with the design normal.

    k = cutter axis = root-plane normal (axial plane of P, out of the gear):
    k = cos δ_f e_R − sin δ_f e_z. With the design normal n_d: sin α_b = n_d·k, the radial
    direction of the cutter at P e_ρ = −σ (n_d − (n_d·k)k)/|·|, the height of P above the tip
    (root) plane ζ_P = (P − Q_f)·k (Q_f a root-cone point in the axial plane of P), the tip-plane
    centre O_c = P − ρ_P e_ρ − ζ_P k and the point radius r_t = ρ_P − σ ζ_P tan α_b.
    Returned in the gear body frame (machine frame = work frame, no motion).
    """
    gb = pair.gear
    T_pg = body_pose(pair, "gear", side)
    R, o = T_pg[:3, :3], T_pg[:3, 3]
    P = R.T @ (pair.P - o)
    n_d = R.T @ design_normal(pair, side)
    ez = np.array([0.0, 0.0, 1.0])
    eR = _unit(np.array([P[0], P[1], 0.0]))
    k = np.cos(gb.delta_f) * eR - np.sin(gb.delta_f) * ez
    sigma = -1 if side == "drive" else 1  # inside blade on the convex drive flank
    slot = np.pi * pair.m_n - gb.s_mn
    if slot <= 0:
        raise ConfigError("blank: gear mean normal slot width pi m_mn - smn2 <= 0")
    rho_P = pair.r_c0 + sigma * slot / 2
    sa = float(n_d @ k)
    alpha_b = np.arcsin(sa)
    if not 0 < alpha_b < np.pi / 2:
        raise ConfigError(f"gear {side} flank: blade angle {np.degrees(alpha_b):.2f} deg outside (0, 90)")
    e_rho = -sigma * _unit(n_d - sa * k)
    Qf = gb.z_root_apex * ez + 0.0
    zeta_P = float((P - Qf) @ k)
    if zeta_P <= 0:
        raise ConfigError("blank: calculation point below the gear root plane")
    Oc = P - rho_P * e_rho - zeta_P * k
    r_t = rho_P - sigma * zeta_P * np.tan(alpha_b)
    T = _frame4(np.column_stack([e_rho, np.cross(k, e_rho), k]), Oc)
    blade = Blade(sigma=sigma, r_t=float(r_t), alpha=float(alpha_b), r_e=edge_radius)
    s_P = _blade_param_at_height(blade, zeta_P)
    return Generator(blade=blade, T_cradle_cutter=T, work_origin=np.zeros(3), work_R=np.eye(3),
                     ratio=None, meta={"member": "gear", "side": side, "s_P": s_P, "theta_P": 0.0,
                                       "rho_P": rho_P, "zeta_P": zeta_P})


def _blade_param_at_height(blade: Blade, zeta: float) -> float:
    """Blade parameter s of the straight part at height ζ (m)."""
    if blade.r_e > 0:
        _, _, t0, _ = blade._edge()
    else:
        t0 = 0.0
    return zeta / np.cos(blade.alpha) - t0


def conjugate_pinion_generator(pair: PairGeometry, gear_gen: Generator, side: str) -> Generator:
    """Virtual generator of the pinion flank exactly conjugate to the formate gear flank.

    Machine frame = gear body frame, cradle = gear rotation about its axis, the cutter = the gear
    blade at its gear pose, the work = pinion at its assembly pose, roll ratio R_a = s1 s2 z2/z1
    (s_i the signs of the running senses along the body axes), normal_sign −1 (the pinion tooth
    fills the gear slot). Litvin & Fuentes §21.3 (generation of the pinion by the imaginary
    generating gear).
    """
    if gear_gen.generated:
        raise GenerationError("conjugate_pinion_generator needs a formate gear")
    T_pg = body_pose(pair, "gear", side)
    T_pp = body_pose(pair, "pinion", side)
    T_gp = _inv4(T_pg) @ T_pp  # pinion body -> gear body
    a1, a2 = running_senses(pair, side)
    s1 = float(np.sign(a1 @ T_pp[:3, 2]))
    s2 = float(np.sign(a2 @ T_pg[:3, 2]))
    ratio = s1 * s2 * pair.gear.z / pair.pinion.z
    meta = dict(gear_gen.meta)
    meta.update(member="pinion", side=side)
    return Generator(blade=gear_gen.blade, T_cradle_cutter=gear_gen.T_cradle_cutter,
                     work_origin=T_gp[:3, 3], work_R=T_gp[:3, :3], ratio=ratio, normal_sign=-1,
                     meta=meta)


def flank_band(pair: PairGeometry, L) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper end (h_lo, h_hi, m) of the gear's working-depth band at face position L
    (gear projected tooth plane, docs/hypoid_geometry.md): h_hi on the gear face cone, h_lo the
    lowest line the pinion tip reaches, the gear root cone raised by the clearance
    c = h_fm2 − h_am1. At L = 0: h_hi = h_am2, h_lo = −h_am1 (the working depth h_am1 + h_am2)."""
    gb = pair.gear
    L = np.asarray(L, dtype=float)
    g = np.array([np.cos(gb.delta), np.sin(gb.delta)])
    nu = np.array([-np.sin(gb.delta), np.cos(gb.delta)])
    Q = np.array([gb.z_m, gb.r_m]) + L[..., None] * g

    def hit(apex_z, angle):
        # h with Q + h nu on the cone line (apex_z, 0) + t (cos angle, sin angle)
        d = np.array([np.cos(angle), np.sin(angle)])
        w = np.array([apex_z, 0.0]) - Q
        det = nu[0] * (-d[1]) - nu[1] * (-d[0])
        return (w[..., 0] * (-d[1]) - w[..., 1] * (-d[0])) / det

    clearance = gb.h_fm - pair.pinion.h_am
    return hit(gb.z_root_apex, gb.delta_f) + clearance, hit(gb.z_face_apex, gb.delta_a)


def mean_point_target(pair: PairGeometry, face: float, profile: float) -> tuple[float, float]:
    """(L, h) of the mean contact point requested by the fractions of the gear flank (m):
    ``face`` from the toe (0) to the heel (1) of the gear face width along the pitch generatrix,
    L = −b_toe + face (b_toe + b_heel) (toe and heel are the profile lines through the ends of
    the face width, normal to the pitch generatrix, as the flank grids); ``profile`` from the
    lowest line the pinion tip reaches (0) to the gear tip (1) at that L (:func:`flank_band`)."""
    if not 0.0 < face < 1.0:
        raise ConfigError(f"design_targets.mean_contact_point.face = {face} outside (0, 1)")
    if not 0.0 < profile < 1.0:
        raise ConfigError(f"design_targets.mean_contact_point.profile = {profile} outside (0, 1)")
    gb = pair.gear
    L = -gb.b_toe + face * (gb.b_toe + gb.b_heel)
    lo, hi = flank_band(pair, L)
    return float(L), float(lo + profile * (hi - lo))


def flank_fractions(pair: PairGeometry, L, h):
    """Inverse of :func:`mean_point_target`: (face, profile) fractions of gear-plane points."""
    gb = pair.gear
    L, h = np.asarray(L, dtype=float), np.asarray(h, dtype=float)
    lo, hi = flank_band(pair, L)
    return (L + gb.b_toe) / (gb.b_toe + gb.b_heel), (h - lo) / (hi - lo)


def mean_contact_point(pair: PairGeometry, gear_gen: Generator, conj_gen: Generator,
                       profile: float = 0.5, face: float | None = None) -> dict:
    """Mean contact point M of a localized-contact design at the fractions ``face`` (toe 0 to
    heel 1) and ``profile`` (0: lowest point the pinion tip reaches, 1: gear tip) of the gear
    flank (:func:`mean_point_target`), and the phase of the members when the exact conjugate
    pair is in contact there.

    M is the gear-flank point (s_M, θ_M) of the formate cutter surface at the target (L, h) on
    the gear's projected tooth plane (Newton on the two position equations). Litvin & Fuentes
    2004 §9.5 / §21.6 choose M inside the flank so that the localized contact path stays on the
    active flank over the whole meshing cycle; with the small gear addendum of a hypoid
    (c_ham < 0.5) the pitch-cone point P lies near the gear tip. The conjugate pair touches M
    at the cradle angle ψ_M of the virtual generator (= gear rotation about its body axis) that
    solves the equation of meshing f(s_M, θ_M, ψ_M) = 0; the members' running angles there are
    φ2_M = s2 ψ_M and φ1_M = s1 R_a ψ_M (s_i = ±1: running sense along the body axis), which the
    placements add so that φ1 = φ2 = 0 is the mean contact. ``face=None``: M on the conjugate
    contact line of the assembly position (ψ_M = 0) at the given depth only (the older rule).
    Returns {"s_P", "theta_P", "zeta_P", "psi_P", "phi1", "phi2", "L", "h"} (m, rad)."""
    from scipy.optimize import brentq

    from .generation import newton
    from .tca import projected_coordinates

    gb = pair.gear
    L_t, h_t = mean_point_target(pair, 0.5 if face is None else face, profile)
    if face is None:
        L_t = None

    def fun(x):
        rb, _ = gear_gen.work_point(x[..., 0], x[..., 1])
        Lh = projected_coordinates(gb, rb)
        if L_t is None:
            f, vn = conj_gen.meshing(x[..., 0], x[..., 1], 0.0 * x[..., 0])
            first = f / vn * gb.r_m
        else:
            first = Lh[..., 0] - L_t
        return np.stack([first, Lh[..., 1] - h_t], axis=-1)

    x0 = np.array([gear_gen.meta["s_P"] - (gb.h_am - h_t) / np.cos(gear_gen.blade.alpha),
                   gear_gen.meta.get("theta_P", 0.0)])
    try:
        x = newton(fun, x0, tol=1e-12, steps=np.array([1e-7, 1e-9]), max_step=np.array([2e-3, 0.02]),
                   what="mean contact point")
    except GenerationError as exc:
        raise ConfigError(f"design_targets.mean_contact_point = (face {face}, profile {profile}): no "
                          "point of the gear flank there") from exc
    s_M, th_M = float(x[0]), float(x[1])
    if s_M < 0.0:
        raise ConfigError(f"design_targets.mean_contact_point.profile = {profile}: the point lies on "
                          "the gear fillet (below the straight blade)")
    if L_t is None:
        psi_M = 0.0
    else:
        f = lambda p: float(conj_gen.meshing(np.array(s_M), np.array(th_M), np.array(p))[0])  # noqa: E731
        try:
            psi_M = brentq(f, -0.3, 0.3, xtol=1e-15)
        except ValueError as exc:
            raise ConfigError(f"design_targets.mean_contact_point = (face {face}, profile {profile}): "
                              "the conjugate pair never touches there") from exc
    side = conj_gen.meta.get("side", "drive")
    a1, a2 = running_senses(pair, side)
    s1 = float(np.sign(a1 @ body_pose(pair, "pinion", side)[:3, 2]))
    s2 = float(np.sign(a2 @ body_pose(pair, "gear", side)[:3, 2]))
    rb, _ = gear_gen.work_point(np.array(s_M), np.array(th_M))
    L, h = projected_coordinates(gb, rb)
    zeta = float(gear_gen.blade.profile(np.array(s_M))[1])
    return {"s_P": s_M, "theta_P": th_M, "zeta_P": zeta, "psi_P": float(psi_M),
            "phi1": s1 * conj_gen.ratio * psi_M, "phi2": s2 * psi_M, "L": float(L), "h": float(h)}


def mismatch_cutter(gen: Generator, d_radius: float, a_p: float = 0.0) -> Generator:
    """The cutter radius changed by ``d_radius`` at the calculation point keeping the blade's
    generating line through P (the cutter axis moves by −Δr along the radial direction of P),
    plus a parabolic profile of coefficient ``a_p`` with its vertex at P (Litvin & Fuentes §21.6;
    Litvin et al., NASA CR-4342)."""
    th = gen.meta.get("theta_P", 0.0)
    e_rho = np.array([np.cos(th), np.sin(th), 0.0])
    T = gen.T_cradle_cutter.copy()
    T[:3, 3] = T[:3, 3] - d_radius * (T[:3, :3] @ e_rho)
    # the edge radius of the gear blade (gear fillet) is dropped: the pinion flank never meets it
    blade = replace(gen.blade, r_t=gen.blade.r_t + d_radius, a_p=a_p, r_e=0.0)
    blade = replace(blade, s0=_blade_param_at_height(blade, gen.meta["zeta_P"]) if "zeta_P" in gen.meta
                    else gen.meta.get("s_P", 0.0))
    meta = dict(gen.meta, s_P=blade.s0)
    if blade.r_t <= 0:
        raise ConfigError("pinion cutter radius after mismatch <= 0")
    return replace(gen, blade=blade, T_cradle_cutter=T, meta=meta)


def pinion_root_slot_width(pair: PairGeometry, alpha: dict) -> float:
    """Mean normal slot width of the pinion at its root (m): the point width of the pinion cutter,
    W = π m_mn − s_mn1 − h_fm1 (tan α_D + tan α_C) (straight-sided normal profile from the pitch
    line to the root, the usual point-width relation of face-mill cutters, cf. Stadtfeld, *Handbook
    of Bevel and Hypoid Gears*, 1993; ``alpha`` = blade angles per side)."""
    pb = pair.pinion
    return float(np.pi * pair.m_n - pb.s_mn - pb.h_fm * (np.tan(alpha["drive"]) + np.tan(alpha["coast"])))


def check_pinion_edge_radius(pair: PairGeometry, alpha: dict, edge_radius: float) -> float:
    """Raise :class:`ConfigError` when the pinion blade edge radius (m) does not fit the point
    width: the two edge radii, tangent to the top of the generating tooth at r_e (1 − sin α)/cos α
    from the sharp corners of the drive and coast blades (an arc inscribed in the corner of angle
    90° + α), must leave a positive flat. Returns the flat (m)."""
    W = pinion_root_slot_width(pair, alpha)
    need = sum(edge_radius * (1.0 - np.sin(a)) / np.cos(a) for a in alpha.values())
    if not edge_radius > 0:
        raise ConfigError(f"machine_settings.pinion.edge_radius = {edge_radius * 1e3:.4g} mm: must be > 0")
    if need >= W:
        r_max = W / sum((1.0 - np.sin(a)) / np.cos(a) for a in alpha.values())
        raise ConfigError(f"machine_settings.pinion.edge_radius = {edge_radius * 1e3:.4g} mm is too large "
                          f"for the pinion slot: the edge arcs need {need * 1e3:.3f} mm of the point width "
                          f"{W * 1e3:.3f} mm (allowed range (0, {r_max * 1e3:.3f}) mm)")
    return float(W - need)


def pinion_root_point(pair: PairGeometry, gen: Generator, side: str) -> np.ndarray:
    """Machine-frame point (m) of the blank's pinion root cone under the calculation point: on the
    pinion profile line through P (projected tooth plane, normal to the pitch generatrix), in the
    axial plane of P, at the assembly pose (zero roll) of a pinion virtual generator."""
    pb = pair.pinion
    P_b = _inv4(body_pose(pair, "pinion", side)) @ np.append(pair.P, 1.0)
    nu = np.array([-np.sin(pb.delta), np.cos(pb.delta)])
    d = np.array([np.cos(pb.delta_f), np.sin(pb.delta_f)])
    Q = np.array([pb.z_m, pb.r_m])
    h = np.linalg.solve(np.array([[nu[0], -d[0]], [nu[1], -d[1]]]), np.array([pb.z_root_apex, 0.0]) - Q)[0]
    z, R = Q + h * nu
    th = np.arctan2(P_b[1], P_b[0])
    return gen.work_origin + gen.work_R @ np.array([R * np.cos(th), R * np.sin(th), z])


def pinion_fillet_generator(pair: PairGeometry, gen: Generator, side: str, edge_radius: float) -> Generator:
    """The pinion virtual generator with the tip of the real pinion cutter blade (``BallTip``).

    The generating tooth is the gear tooth of the virtual generator (cradle = gear): its flank is
    the blade surface, extended toward the pinion root; its top is the gear face cone displaced
    outward by the clearance (a cone about the cradle axis with the face angle δ_a2) through the
    blank's pinion root-cone point under P (:func:`pinion_root_point`): turning with the cradle
    about the gear axis it is invariant, and its envelope on the pinion is the pinion root (the
    blank's pinion root cone is laid at the clearance from the gear face cone, ISO 23509).
    Blade and top are joined by a rolling-ball blend of radius ``edge_radius`` (m), the pinion
    cutter's edge radius. The working flank is the same blade (q ≤ 0 is the blade surface)."""
    if not gen.generated or gen.normal_sign != -1:
        raise GenerationError("pinion_fillet_generator needs a pinion virtual generator (normal sign -1)")
    T = gen.T_cradle_cutter
    Rc, oc = T[:3, :3], T[:3, 3]
    # cone about the cradle axis (machine z through the machine origin, = the gear axis) with the
    # gear face angle; a cone displaced along its axis is a parallel cone, so the apex may be any
    # point of the axis and the offset places it through the root point, whatever the frame origin
    apex = Rc.T @ (np.zeros(3) - oc)
    axis = Rc.T @ np.array([0.0, 0.0, 1.0])
    offset = float(cone_distance(Rc.T @ (pinion_root_point(pair, gen, side) - oc), apex, axis,
                                 pair.gear.delta_a)[0])
    key = "machine_settings.pinion.edge_radius"
    try:
        tip = BallTip(base=gen.blade, r_e=float(edge_radius), apex=apex, axis=axis, angle=pair.gear.delta_a,
                      offset=offset)
    except GenerationError as exc:
        raise ConfigError(f"{key} = {edge_radius * 1e3:.4g} mm ({side}): {exc}") from exc
    return replace(gen, blade=tip)


# --------------------------------------------------------------------------------------------
# Gleason-style summary <-> generator
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class MachineSummary:
    """Gleason-style machine-setting summary of one flank (m, rad), see docs/hypoid_geometry.md.

    Machine frame S_m: z_m = cradle axis (pointing from the work toward the cutter), origin the
    machine centre, plane z_m = 0 the cutter tip plane at zero sliding base; the work axis lies
    in the plane y_m = E_m, pointing (cos γ_m, 0, −sin γ_m) from apex to heel, and passes through
    (0, E_m, −X_B). The work body origin (crossing point) is at X_D along the work axis from that
    point. Cutter: tip centre at S_r (cos q, sin q, 0) on the cradle, axis tilted by i in the
    direction q + j. ``phase``: rotation of the work body about its axis from the reference
    orientation x_b ∝ y_m × a_w at zero roll.
    """

    radial_setting: float  # S_r
    cradle_angle: float  # q
    tilt: float  # i
    swivel: float  # j
    machine_root_angle: float  # γ_m
    blank_offset: float  # E_m
    sliding_base: float  # X_B
    machine_centre_to_back: float  # X_D
    ratio_of_roll: float | None  # R_a (None = formate)
    roll_C: float
    roll_D: float
    phase: float
    normal_sign: int
    sigma: int  # blade: +1 outside, −1 inside
    point_radius: float
    blade_angle: float
    edge_radius: float
    profile_parabola: float
    profile_vertex: float
    blade_phase: float = 0.0  # parametrisation only: angle of the blade-angle origin
    roll_centre: float = 0.0  # ψ_0: cradle angle about which the modified roll is expanded

    def as_dict(self) -> dict:
        return {k: (None if v is None else float(v)) for k, v in asdict(self).items()}


def summary_from_generator(gen: Generator) -> MachineSummary:
    """Decompose a generator into the Gleason-style summary (exact, see :class:`MachineSummary`).

    For a formate generator the cradle axis is taken parallel to the cutter axis (zero tilt)
    through the point of the work axis nearest to it."""
    T = gen.T_cradle_cutter
    k, Oc = T[:3, 2], T[:3, 3]
    aw, ow = gen.work_R[:, 2], gen.work_origin
    if gen.generated:
        zc, base = np.array([0.0, 0.0, 1.0]), np.zeros(3)
    else:
        zc = k
        # point of the work axis closest to the cutter axis
        w = ow - Oc
        b = aw @ zc
        d, e = aw @ w, zc @ w
        tpar = (b * e - d) / (1 - b * b) if abs(1 - b * b) > 1e-12 else 0.0
        base = ow + tpar * aw
        base = Oc + ((base - Oc) - ((base - Oc) @ zc) * zc)  # project into the tip plane (through Oc, ⟂ zc)
    M = base + ((Oc - base) @ zc) * zc  # machine centre on the cradle axis, in the tip plane
    xm = aw - (aw @ zc) * zc
    if np.linalg.norm(xm) < 1e-9:
        raise GenerationError("work axis parallel to the cradle axis: no machine root angle")
    xm = _unit(xm)
    ym = np.cross(zc, xm)
    Rm = np.column_stack([xm, ym, zc])
    gamma = np.arctan2(-(aw @ zc), aw @ xm)
    oc = Rm.T @ (Oc - M)
    Sr, q = np.hypot(oc[0], oc[1]), np.arctan2(oc[1], oc[0])
    kc = Rm.T @ k
    tilt = np.arccos(np.clip(kc[2], -1, 1))
    swivel = (np.arctan2(kc[1], kc[0]) - q) if tilt > 1e-12 else 0.0
    owm = Rm.T @ (ow - M)
    awm = Rm.T @ aw
    t0 = -owm[0] / awm[0]
    W0 = owm + t0 * awm
    xb_ref = _unit(np.cross(np.array([0.0, 1.0, 0.0]), awm))
    xb = Rm.T @ gen.work_R[:, 0]
    yb_ref = np.cross(awm, xb_ref)
    phase = np.arctan2(xb @ yb_ref, xb @ xb_ref)
    bl = gen.blade
    xr = np.array([np.cos(q), np.sin(q), 0.0])
    xr = _unit(xr - (xr @ kc) * kc)
    xc = Rm.T @ T[:3, 0]
    blade_phase = np.arctan2(np.cross(xr, xc) @ kc, xr @ xc)
    return MachineSummary(
        radial_setting=Sr, cradle_angle=q, tilt=tilt, swivel=swivel, machine_root_angle=gamma,
        blank_offset=W0[1], sliding_base=-W0[2], machine_centre_to_back=-t0,
        ratio_of_roll=gen.ratio, roll_C=gen.roll_C, roll_D=gen.roll_D, phase=phase,
        normal_sign=gen.normal_sign, sigma=bl.sigma, point_radius=bl.r_t, blade_angle=bl.alpha,
        edge_radius=bl.r_e, profile_parabola=bl.a_p, profile_vertex=bl.s0, blade_phase=blade_phase,
        roll_centre=gen.roll_centre)


def generator_from_summary(s: MachineSummary) -> Generator:
    """Generator of a Gleason-style summary (inverse of :func:`summary_from_generator`)."""
    q, i, j = s.cradle_angle, s.tilt, s.swivel
    Oc = np.array([s.radial_setting * np.cos(q), s.radial_setting * np.sin(q), 0.0])
    k = np.array([np.sin(i) * np.cos(q + j), np.sin(i) * np.sin(q + j), np.cos(i)])
    xr = np.array([np.cos(q), np.sin(q), 0.0])
    xr = _unit(xr - (xr @ k) * k)
    yr = np.cross(k, xr)
    xc = np.cos(s.blade_phase) * xr + np.sin(s.blade_phase) * yr
    T = _frame4(np.column_stack([xc, np.cross(k, xc), k]), Oc)
    g = s.machine_root_angle
    aw = np.array([np.cos(g), 0.0, -np.sin(g)])
    W0 = np.array([0.0, s.blank_offset, -s.sliding_base])
    ow = W0 + s.machine_centre_to_back * aw
    xb_ref = _unit(np.cross(np.array([0.0, 1.0, 0.0]), aw))
    yb_ref = np.cross(aw, xb_ref)
    xb = np.cos(s.phase) * xb_ref + np.sin(s.phase) * yb_ref
    Rw = np.column_stack([xb, np.cross(aw, xb), aw])
    blade = Blade(sigma=s.sigma, r_t=s.point_radius, alpha=s.blade_angle, r_e=s.edge_radius,
                  a_p=s.profile_parabola, s0=s.profile_vertex)
    return Generator(blade=blade, T_cradle_cutter=T, work_origin=ow, work_R=Rw,
                     ratio=s.ratio_of_roll, roll_C=s.roll_C, roll_D=s.roll_D,
                     normal_sign=s.normal_sign, roll_centre=s.roll_centre)


SUMMARY_UNITS = {
    "radial_setting": ("m", "radial setting S_r"), "cradle_angle": ("rad", "cradle angle q"),
    "tilt": ("rad", "cutter tilt i"), "swivel": ("rad", "cutter swivel j"),
    "machine_root_angle": ("rad", "machine root angle gamma_m"),
    "blank_offset": ("m", "blank offset E_m"), "sliding_base": ("m", "sliding base X_B"),
    "machine_centre_to_back": ("m", "machine centre to back X_D"),
    "ratio_of_roll": ("1", "ratio of roll R_a (NaN = formate)"),
    "roll_C": ("rad-1", "modified roll, 2nd-order coefficient C"),
    "roll_D": ("rad-2", "modified roll, 3rd-order coefficient D"),
    "phase": ("rad", "work phase angle about its axis"),
    "normal_sign": ("1", "+1 blade cuts the flank, -1 virtual generator of a mating flank"),
    "sigma": ("1", "blade: +1 outside, -1 inside"), "point_radius": ("m", "blade point radius"),
    "blade_angle": ("rad", "blade angle"),
    "edge_radius": ("m", "blade edge radius of the generator (the pinion fillets are generated "
                         "with pinion_fillet_edge_radius)"),
    "profile_parabola": ("m-1", "parabolic blade profile coefficient"),
    "profile_vertex": ("m", "blade parameter of the parabola vertex"),
    "blade_phase": ("rad", "origin of the blade rotation parameter (parametrisation only)"),
    "roll_centre": ("rad", "cradle angle psi_0 about which the modified roll is expanded"),
}


def settings_dataset(pair: PairGeometry, design: dict):
    """xarray Dataset of the settings (dims side x generator), SI, with the pair geometry."""
    import xarray as xr

    gens = ("gear", "pinion", "pinion_conjugate")
    data = {k: np.full((len(SIDES), len(gens)), np.nan) for k in SUMMARY_UNITS}
    s_mean = np.zeros((len(SIDES), len(gens)))
    th_mean = np.zeros((len(SIDES), len(gens)))
    psi_mean = np.zeros((len(SIDES), len(gens)))
    phi_mean = np.zeros((len(SIDES), len(gens)))
    for i, side in enumerate(SIDES):
        for j, name in enumerate(gens):
            g = design[side][name]
            summ = summary_from_generator(g).as_dict()
            for k, v in summ.items():
                data[k][i, j] = np.nan if v is None else v
            s_mean[i, j] = g.meta.get("s_P", 0.0)
            th_mean[i, j] = g.meta.get("theta_P", 0.0)
            psi_mean[i, j] = g.meta.get("psi_P", 0.0)
            phi_mean[i, j] = g.meta.get("phi_mean", 0.0)
    ds = xr.Dataset(
        {k: (("side", "generator"), v, {"units": SUMMARY_UNITS[k][0], "long_name": SUMMARY_UNITS[k][1]})
         for k, v in data.items()},
        coords={"side": ("side", np.array(SIDES), {"units": "1", "long_name": "flank pair (drive, coast)"}),
                "generator": ("generator", np.array(gens),
                              {"units": "1",
                               "long_name": "gear (formate), pinion, exact conjugate pinion"}),
                "xyz": ("xyz", np.array(["x", "y", "z"]),
                        {"units": "1", "long_name": "Cartesian component"})})
    ds["s_mean"] = (("side", "generator"), s_mean,
                    {"units": "m", "long_name": "blade parameter of the mean point"})
    ds["theta_mean"] = (("side", "generator"), th_mean,
                        {"units": "rad", "long_name": "blade rotation of the mean point"})
    ds["psi_mean"] = (("side", "generator"), psi_mean,
                      {"units": "rad", "long_name": "cradle angle of the mean point (generated members)"})
    ds["phi_mean"] = (("side", "generator"), phi_mean,
                      {"units": "rad", "long_name": "running angle of the member at the mean contact "
                       "(rotation of the placements: phi = 0 is the mean contact)"})
    ds["mean_point"] = (("xyz",), pair.P, {"units": "m", "long_name": "calculation point P, pair frame"})
    ds["pitch_normal"] = (("xyz",), pair.n_pitch,
                          {"units": "1", "long_name": "pitch-plane normal at P (out of the gear)"})
    ds["tooth_trace"] = (("xyz",), pair.trace,
                         {"units": "1", "long_name": "tooth trace tangent at P (toe to heel)"})
    for k, v in pair.checks.items():
        ds[f"check_{k}"] = ((), v, {"units": "rad", "long_name": f"recomputed minus blank {k}"})
    ds.attrs["offset_sign"] = int(pair.eps)
    return ds


def generators_from_dataset(ds) -> dict:
    """{(side, generator): Generator} from a settings artefact (inverse of settings_dataset)."""
    out = {}
    for side in ds["side"].values:
        for name in ds["generator"].values:
            row = {k: float(ds[k].sel(side=side, generator=name)) for k in SUMMARY_UNITS if k in ds}
            ra = row["ratio_of_roll"]
            row["ratio_of_roll"] = None if not np.isfinite(ra) else ra
            for k in ("normal_sign", "sigma"):
                row[k] = round(row[k])
            g = generator_from_summary(MachineSummary(**row))
            opt = {k: float(ds[v].sel(side=side, generator=name))
                   for k, v in (("psi_P", "psi_mean"), ("phi_mean", "phi_mean")) if v in ds}
            g = replace(g, meta={"s_P": float(ds["s_mean"].sel(side=side, generator=name)),
                                 "theta_P": float(ds["theta_mean"].sel(side=side, generator=name)), **opt,
                                 "side": str(side), "member": "gear" if name == "gear" else "pinion"})
            out[(str(side), str(name))] = g
    return out
