"""Face-milling generation kinematics: cutter blade surfaces, cradle-type generators, the
equation of meshing and the generated tooth-surface points.

Model (Litvin & Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., 2004, ch. 20-21;
Fan Q., "Tooth surface generation and geometric properties of spiral bevel and hypoid gears
manufactured by Gleason face milling / face hobbing", ASME J. Mech. Des. 128 (2006) 1315-1327 and
129 (2007) 31-37; Shih Y.-P., Fong Z.-H., ASME J. Mech. Des. 129 (2007) 1294-1302):

* **Cutter** (frame S_c, axis z_c from the tip plane toward the cutter body). One blade
  generates a surface of revolution about z_c. Its axial profile in (ρ, ζ) is the blade line
  through (r_t, 0) at the blade angle α, ρ = r_t + σ ζ tan α, optionally crowned by a parabola
  (material removed a_p (s − s_0)² along the line's normal), with an edge radius r_e tangent to
  the tip plane ζ = 0 and to the line. σ = +1 for an outside blade (the slot wall facing the
  cutter axis), −1 for an inside blade; r_t is the point radius. The profile parameter s is the
  arc length from the end of the edge arc (s < 0 on the arc). The surface point at blade
  rotation θ is r_c = (ρ cos θ, ρ sin θ, ζ), the normal n_c = (n_ρ cos θ, n_ρ sin θ, n_ζ) points
  out of the cut material into the slot (n = (−σ cos α, sin α) on the straight part).
* **Ball tip** (:class:`BallTip`): when the cutter surface stands for the mating gear tooth (virtual
  generator of a pinion), the blade line is extended toward the pinion root and joined to the
  generating tooth's top surface — a cone about the cradle (gear) axis — by a rolling-ball blend
  of radius r_e: the edge radius of the real pinion cutter, which cuts the pinion root fillet.
* **Generator** (machine frame S_m). The cradle turns by ψ about z_m (right hand); the cutter is
  fixed on the cradle with pose ``T_cradle_cutter`` (4x4, at ψ = 0). The work turns about its
  body z axis (through ``work_origin``, direction ``work_R[:, 2]``) by the roll
  φ_w(ψ) = R_a (ψ − C (ψ − ψ_0)² − D (ψ − ψ_0)³) (modified roll about the cradle angle ψ_0 of
  the mean point, where the roll keeps its nominal value and rate: Litvin & Fuentes §21; Litvin
  et al., NASA CR-4342, 1991; ψ_0 = 0 unless the mean point lies off the cradle-0 contact line).
  ``work_R`` holds the work body axes in S_m at φ_w = 0.
* **Equation of meshing** (Litvin & Fuentes §6.1): the generated surface is the envelope of the
  cutter surface family; a cutter point (s, θ) is on it at cradle angle ψ iff

      f(s, θ, ψ) = n_m · v_m = 0,   v_m = e_z × r_m − φ_w'(ψ) a_w × (r_m − o_w)

  (relative velocity of the cutter with respect to the work per unit dψ, machine frame).
  The work-body point is r_b = R_w(−φ_w) work_Rᵀ (r_m − o_w).
* **Formate** (non-generated) members: ``ratio = None``; the work does not move, the tooth
  surface is the cutter surface copy r_b = work_Rᵀ(T r_c − o_w).

Everything here is vectorised numpy on arrays of surface parameters; Newton solves use
finite-difference Jacobians (their accuracy only affects the convergence rate, the residual is
evaluated exactly).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np


class GenerationError(ValueError):
    """A tooth-surface point could not be generated (Newton failed, undercut, bad settings)."""


@dataclass(frozen=True)
class Blade:
    """One cutting blade (lengths m, angles rad); see the module docstring for the profile.

    ``sigma`` +1 outside blade, −1 inside blade; ``r_t`` point radius; ``alpha`` blade angle
    (between the cutting edge and the cutter axis); ``r_e`` edge (tip) radius; ``a_p``
    parabolic profile coefficient (1/m, material removed a_p (s − s_0)² normal to the blade);
    ``s0`` the vertex of that parabola (m of blade length from the tip-plane point r_t).
    """

    sigma: int
    r_t: float
    alpha: float
    r_e: float = 0.0
    a_p: float = 0.0
    s0: float = 0.0

    def __post_init__(self):
        if self.sigma not in (1, -1):
            raise GenerationError(f"Blade.sigma must be +1 (outside) or -1 (inside), got {self.sigma}")
        if not 0.0 <= self.alpha < np.pi / 2:
            raise GenerationError(f"blade angle {np.degrees(self.alpha):.3f} deg outside [0, 90)")
        if self.r_e < 0 or self.r_t <= 0:
            raise GenerationError("blade point radius must be > 0 and edge radius >= 0")
        if self.r_e > 0 and self.a_p != 0.0 and self.s0 != 0.0:
            raise GenerationError("a parabolic blade profile with its vertex away from the edge-radius "
                                  "junction (s0 != 0) and an edge radius > 0 would not be tangent-continuous")

    # --- profile in the axial half-plane (ρ, ζ) ------------------------------------------
    def _edge(self):
        """Edge-arc centre (ρ_c, ζ_c), line parameter t of its tangency point, angular span.

        Blade line L(t) = (r_t + σ t sinα, t cosα), unit normal into the slot
        n_l = (−σ cosα, sinα). The arc of radius r_e is inscribed in the corner between the tip
        plane ζ = 0 and the line, on the blade side: centre C = L(t_c) + r_e n_l with
        t_c = r_e (1 − sinα)/cosα; its normal turns from (0, 1) (on the tip plane) to n_l.
        """
        sa, ca = np.sin(self.alpha), np.cos(self.alpha)
        t_c = self.r_e * (1.0 - sa) / ca
        rc = self.r_t + self.sigma * t_c * sa - self.sigma * self.r_e * ca
        zc = t_c * ca + self.r_e * sa
        return rc, zc, t_c, np.pi / 2 - self.alpha

    def profile(self, s):
        """(ρ, ζ, n_ρ, n_ζ) at blade parameter s (m): s ≥ 0 on the blade line measured from its
        tangency point with the edge radius (from r_t when r_e = 0), s < 0 on the edge arc.

        Parabolic crowning: P(t) = L(t) − a_p (s − s_0)² n_l, normal from the tangent
        T = τ − 2 a_p (s − s_0) n_l rotated by a quarter turn, n = σ (−T_ζ, T_ρ)/|T|.
        """
        s = np.asarray(s, dtype=float)
        sa, ca = np.sin(self.alpha), np.cos(self.alpha)
        sg = self.sigma
        rc, zc, t0, span = self._edge() if self.r_e > 0 else (0.0, 0.0, 0.0, 0.0)
        t = t0 + s
        nlr, nlz = -sg * ca, sa
        d = s - self.s0
        dev = self.a_p * d * d
        rho_l = self.r_t + sg * t * sa - dev * nlr
        zeta_l = t * ca - dev * nlz
        tr = sg * sa - 2.0 * self.a_p * d * nlr
        tz = ca - 2.0 * self.a_p * d * nlz
        norm = np.hypot(tr, tz)
        nr_l, nz_l = -sg * tz / norm, sg * tr / norm
        if self.r_e <= 0:
            return rho_l, zeta_l, nr_l, nz_l
        g = np.clip(span + s / self.r_e, 0.0, span)
        nr_a, nz_a = -sg * np.sin(g), np.cos(g)
        rho_a, zeta_a = rc - self.r_e * nr_a, zc - self.r_e * nz_a
        on_arc = s < 0
        return (np.where(on_arc, rho_a, rho_l), np.where(on_arc, zeta_a, zeta_l),
                np.where(on_arc, nr_a, nr_l), np.where(on_arc, nz_a, nz_l))

    def s_min(self) -> float:
        """Smallest blade parameter (the bottom of the edge arc, on the tip plane)."""
        if self.r_e <= 0:
            return 0.0
        return -self.r_e * (np.pi / 2 - self.alpha)

    def surface(self, s, theta):
        """Cutter-frame points (…, 3) and unit normals (…, 3) at (s, θ)."""
        rho, zeta, nr, nz = self.profile(s)
        c, sn = np.cos(theta), np.sin(theta)
        r = np.stack([rho * c, rho * sn, zeta + 0 * c], axis=-1)
        n = np.stack([nr * c, nr * sn, nz + 0 * c], axis=-1)
        return r, n


def cone_distance(x, apex, axis, angle):
    """Signed distance d = −z' sin δ + R' cos δ of points x (…, 3) from the cone of revolution
    (apex, unit axis, half-angle δ; z' along the axis from the apex, R' from the axis; d > 0
    outside) and its unit gradient −sin δ a + cos δ e_R'. Exact for points whose foot on the
    cone's generatrix lies on the apex's far side (the tooth region)."""
    w = x - apex
    z = w @ axis
    rv = w - z[..., None] * axis
    R = np.linalg.norm(rv, axis=-1)
    sd, cd = np.sin(angle), np.cos(angle)
    return -z * sd + R * cd, -sd * axis + cd * rv / R[..., None]


@dataclass(frozen=True)
class BallTip:
    """Blade extended by a rolling-ball blend of radius ``r_e`` into a top cone (cutter frame, m).

    The surface parameter is q: q ≤ 0 on the blade surface of ``base`` at s = s_c(θ) + q, where
    s_c(θ) is the blade parameter at which the ball touches the blade; q ∈ [0, 1] on the ball,
    from the blade (q = 0) to the top cone (q = 1). The top surface is the cone of revolution
    about ``axis`` through ``apex`` with half-angle ``angle`` (generatrix at ``angle`` from the
    axis), displaced by ``offset`` along its outward normal; with the signed distance
    d(x) = −z' sin δ + R' cos δ (z' along the axis from the apex, R' from the axis) it is
    d = ``offset``. The ball's centre (spine) lies at r_e inside both surfaces: at
    P(s) − r_e n(s) on the blade's axial profile, revolved by θ, with d = offset − r_e (Newton in
    s per θ). The ball touches the blade along n_b (blade normal at s_c) and the cone along
    n_k = ∇d; both are normal to the spine, so the blend's normal n(q) = slerp(n_b, n_k; q) and
    its point c + r_e n(q) lie on the ball's characteristic circle (canal surface, rolling-ball
    blend: Hoschek & Lasser, *Fundamentals of Computer Aided Geometric Design*, 1993). Normals
    point out of the generating material (as the blade's n_c). Only ``surface`` is provided: the
    envelope and the work points follow from :class:`Generator` unchanged.
    """

    base: Blade
    r_e: float
    apex: np.ndarray
    axis: np.ndarray
    angle: float
    offset: float

    def __post_init__(self):
        if not self.r_e > 0:
            raise GenerationError(f"ball tip radius r_e = {self.r_e} m must be > 0")
        from scipy.optimize import brentq

        def g(s):
            return float(self._gap(np.array(s), np.array(0.0)))

        lo = max(self.base.s_min(), 0.0)
        hi = lo + 0.2  # 200 mm of blade: far beyond any tooth depth
        if not g(lo) < 0.0 < g(hi):
            raise GenerationError(f"ball tip: a ball of radius {self.r_e * 1e3:.3f} mm does not fit between "
                                  "the blade line and the top cone above the blade's lower end")
        object.__setattr__(self, "_s0", brentq(g, lo, hi, xtol=1e-15))

    @property
    def sigma(self):
        return self.base.sigma

    def cone_distance(self, x):
        """Signed distance d (outward) of points (…, 3) from the cone and its gradient (unit)."""
        return cone_distance(x, self.apex, self.axis, self.angle)

    def _centre(self, s, theta):
        rho, zeta, nr, nz = self.base.profile(s)
        rc, zc = rho - self.r_e * nr, zeta - self.r_e * nz
        return np.stack([rc * np.cos(theta), rc * np.sin(theta), zc + 0.0 * theta], axis=-1)

    def _gap(self, s, theta):
        return self.cone_distance(self._centre(s, theta))[0] - (self.offset - self.r_e)

    def spine(self, theta):
        """Blade parameter s_c(θ) where the ball touches the blade (Newton, |gap| ≤ 1e-13 m)."""
        theta = np.asarray(theta, dtype=float)
        s = np.full(theta.shape, self._s0)
        h = 1e-7
        for _ in range(30):
            f = self._gap(s, theta)
            if np.all(np.abs(f) <= 1e-13):
                return s
            fp = (self._gap(s + h, theta) - f) / h
            s = s - f / fp
        raise GenerationError("ball tip: the spine of the edge ball did not converge")

    def sharp_corner(self, theta):
        """Blade parameter where the blade line itself meets the top cone (no ball)."""
        theta = np.asarray(theta, dtype=float)
        s = np.full(theta.shape, self._s0)
        h = 1e-7

        def gap(s):
            r, _ = self.base.surface(s, theta)
            return self.cone_distance(r)[0] - self.offset

        for _ in range(30):
            f = gap(s)
            if np.all(np.abs(f) <= 1e-13):
                return s
            s = s - f / ((gap(s + h) - f) / h)
        raise GenerationError("ball tip: the blade line does not meet the top cone")

    def surface(self, q, theta):
        """Cutter-frame points (…, 3) and unit normals (…, 3) at (q, θ), see the class docstring."""
        q, theta = np.broadcast_arrays(np.asarray(q, dtype=float), np.asarray(theta, dtype=float))
        s_c = self.spine(theta)
        r_l, n_l = self.base.surface(s_c + np.minimum(q, 0.0), theta)
        _, n_b = self.base.surface(s_c, theta)
        c = self._centre(s_c, theta)
        _, n_k = self.cone_distance(c)
        t = np.clip(q, 0.0, 1.0)[..., None]
        w = np.arccos(np.clip((n_b * n_k).sum(-1), -1.0, 1.0))[..., None]
        sw = np.sin(w)
        small = sw < 1e-12
        a = np.where(small, 1.0 - t, np.sin((1.0 - t) * w) / np.where(small, 1.0, sw))
        b = np.where(small, t, np.sin(t * w) / np.where(small, 1.0, sw))
        n = a * n_b + b * n_k
        n = n / np.linalg.norm(n, axis=-1, keepdims=True)
        on_line = (q <= 0.0)[..., None]
        return np.where(on_line, r_l, c + self.r_e * n), np.where(on_line, n_l, n)


def _rot(axis: np.ndarray, angle) -> np.ndarray:
    """Rotation matrices (…, 3, 3) about a unit axis by angle (right hand), Rodrigues' formula."""
    angle = np.asarray(angle, dtype=float)
    k = np.asarray(axis, dtype=float)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    c, s = np.cos(angle)[..., None, None], np.sin(angle)[..., None, None]
    return np.eye(3) + s * K + (1 - c) * (K @ K)


@dataclass(frozen=True)
class Generator:
    """Generating machine of one flank (see module docstring). Lengths m, angles rad.

    ``normal_sign`` = +1 when the work material is on the side of the cut material of the blade
    (the usual case: the blade cuts the slot); −1 when the cutter surface stands for a mating
    tooth surface (virtual generator of a pinion conjugate to a formate gear, the pinion tooth
    filling the gear's slot).
    """

    blade: Blade
    T_cradle_cutter: np.ndarray  # (4, 4)
    work_origin: np.ndarray  # (3,)
    work_R: np.ndarray  # (3, 3) columns: work body axes in the machine frame
    ratio: float | None = None  # R_a = dφ_w/dψ at ψ = 0; None = formate
    roll_C: float = 0.0
    roll_D: float = 0.0
    normal_sign: int = 1
    roll_centre: float = 0.0  # ψ_0 of the modified roll (rad of cradle)
    meta: dict = field(default_factory=dict, compare=False)

    @property
    def generated(self) -> bool:
        return self.ratio is not None

    def roll(self, psi):
        """φ_w(ψ) and dφ_w/dψ of the modified roll about ψ_0 = ``roll_centre``."""
        psi = np.asarray(psi, dtype=float)
        if self.ratio is None:
            return np.zeros_like(psi), np.zeros_like(psi)
        d = psi - self.roll_centre
        phi = self.ratio * (psi - self.roll_C * d**2 - self.roll_D * d**3)
        dphi = self.ratio * (1.0 - 2.0 * self.roll_C * d - 3.0 * self.roll_D * d**2)
        return phi, dphi

    def with_blade(self, **kw) -> Generator:
        return replace(self, blade=replace(self.blade, **kw))

    def cutter_in_machine(self, s, theta, psi=0.0):
        """Cutter point and normal in the machine frame at cradle angle ψ."""
        rc, nc = self.blade.surface(s, theta)
        T = self.T_cradle_cutter
        r0 = rc @ T[:3, :3].T + T[:3, 3]
        n0 = nc @ T[:3, :3].T
        Rz = _rot(np.array([0.0, 0.0, 1.0]), np.broadcast_to(psi, r0.shape[:-1]))
        r = np.einsum("...ij,...j->...i", Rz, r0)
        n = np.einsum("...ij,...j->...i", Rz, n0)
        return r, n

    def meshing(self, s, theta, psi):
        """Equation of meshing f = n·v (m per rad of cradle) and |v| (for relative residuals)."""
        r, n = self.cutter_in_machine(s, theta, psi)
        _, dphi = self.roll(psi)
        aw = self.work_R[:, 2]
        vc = np.cross(np.array([0.0, 0.0, 1.0]), r)
        vw = dphi[..., None] * np.cross(aw, r - self.work_origin)
        v = vc - vw
        return (n * v).sum(-1), np.linalg.norm(v, axis=-1)

    def work_point(self, s, theta, psi=0.0):
        """Point and unit normal (out of the work material) in the work body frame."""
        psi = np.broadcast_to(np.asarray(psi, dtype=float), np.broadcast(s, theta).shape)
        r, n = self.cutter_in_machine(s, theta, psi if self.generated else 0.0 * psi)
        phi, _ = self.roll(psi)
        rb = (r - self.work_origin) @ self.work_R
        nb = n @ self.work_R
        Rw = _rot(np.array([0.0, 0.0, 1.0]), -phi)
        rb = np.einsum("...ij,...j->...i", Rw, rb)
        nb = np.einsum("...ij,...j->...i", Rw, nb) * self.normal_sign
        return rb, nb


def newton(fun, x0: np.ndarray, *, tol: np.ndarray | float, steps: np.ndarray, max_iter: int = 40,
           max_step: np.ndarray | None = None, what: str = "Newton solve"):
    """Vectorised Newton: solve fun(x) = 0 for x of shape (..., n), residual of shape (..., n).

    Jacobian by forward differences with per-unknown steps ``steps`` (n,), its n columns
    evaluated in one call of ``fun`` on a stacked (n, ..., n) array (``fun`` must broadcast over
    leading axes). Converged when
    |residual_i| ≤ tol_i for every component. Raises :class:`GenerationError` naming ``what``.
    """
    x = np.array(x0, dtype=float)
    n = x.shape[-1]
    tol = np.broadcast_to(np.asarray(tol, dtype=float), (n,))
    F = fun(x)
    for _ in range(max_iter):
        if np.all(np.abs(F) <= tol):
            return x
        # all n forward-difference columns in one vectorised evaluation (leading axis = column)
        xp = np.broadcast_to(x, (n, *x.shape)).copy()
        for j in range(n):
            xp[j, ..., j] += steps[j]
        Fp = fun(xp)
        J = np.moveaxis((Fp - F) / steps.reshape((n,) + (1,) * F.ndim), 0, -1)
        try:
            dx = np.linalg.solve(J, -F[..., None])[..., 0]
        except np.linalg.LinAlgError as exc:
            raise GenerationError(f"{what}: singular Jacobian (undercut or degenerate surface)") from exc
        if max_step is not None:
            scale = np.max(np.abs(dx) / max_step, axis=-1, keepdims=True)
            dx = dx / np.maximum(scale, 1.0)
        # backtracking: halve the step of rows whose scaled residual grows
        f0 = np.max(np.abs(F) / tol, axis=-1)
        lam = np.ones(f0.shape)
        for _ in range(12):
            xn = x + lam[..., None] * dx
            Fn = fun(xn)
            f1 = np.max(np.abs(Fn) / tol, axis=-1)
            bad = (f1 > f0) & (f0 > 1.0)
            if not np.any(bad):
                break
            lam = np.where(bad, 0.5 * lam, lam)
        x, F = xn, Fn
    if np.all(np.abs(F) <= tol):
        return x
    worst = np.max(np.abs(F) / tol)
    raise GenerationError(f"{what}: Newton did not converge (worst residual {worst:.3g} x tolerance)")


def surface_point_at(gen: Generator, z_target, R_target, x0: np.ndarray, *, rel_tol: float = 1e-10,
                     what: str = "flank point"):
    """Surface parameters of the generated (or formate) flank at body axial coordinate z and
    radius R (m): unknowns (s, θ[, ψ]), equations z_b = z, |r_b|_⊥ = R [, f = 0 (meshing)].

    Returns the parameter array (…, 2 or 3). ``x0`` is the initial guess with the same shape.
    """
    z_target = np.asarray(z_target, dtype=float)
    R_target = np.asarray(R_target, dtype=float)
    scale = max(float(np.max(np.abs(R_target))), 1e-3)

    def fun(x):
        if gen.generated:
            s, th, psi = x[..., 0], x[..., 1], x[..., 2]
        else:
            s, th, psi = x[..., 0], x[..., 1], 0.0 * x[..., 0]
        rb, _ = gen.work_point(s, th, psi)
        res = [rb[..., 2] - z_target, np.hypot(rb[..., 0], rb[..., 1]) - R_target]
        if gen.generated:
            f, vn = gen.meshing(s, th, psi)
            res.append(f / vn * scale)
        return np.stack(res, axis=-1)

    n = 3 if gen.generated else 2
    steps = np.array([1e-7, 1e-9, 1e-9])[:n]
    tol = rel_tol * scale
    return newton(fun, x0, tol=tol, steps=steps, max_step=np.array([5e-3, 0.05, 0.05])[:n], what=what)


def meshing_residual(gen: Generator, params: np.ndarray) -> np.ndarray:
    """Relative residual |n·v| / |v| of the meshing equation at parameters (…, 3)."""
    f, vn = gen.meshing(params[..., 0], params[..., 1], params[..., 2])
    return np.abs(f) / vn
