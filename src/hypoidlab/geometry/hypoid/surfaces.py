"""Tooth-flank grids of the hypoid members bounded by the blank (face cone, root cone, toe, heel).

The grid of a flank lives on the member's projected tooth plane (axial coordinate z of the body
frame, radius R): v = L runs along the pitch-cone generatrix from the toe (L = −b_toe) to the heel
(L = +b_heel), measured from the calculation point P; for each L the profile line is the normal
to the pitch generatrix in the axial plane, and u ∈ [u_0, 1] is the fraction of the way from the
root cone to the face cone along it (u_0 > 0 keeps the first row just above the root line, where
the fillet of the edge radius becomes tangent to the root cone). Each node (z, R) is mapped to
the flank by solving z_b = z, |r_b|_⊥ = R [and the equation of meshing] for the surface
parameters with Newton's method, marching outward from P (generation.surface_point_at).

The result is a :class:`hypoidlab.geometry.grid.FlankGrid` in the body frame (tooth 0 symmetric
about body +y) with exact positions and normals, tributary areas and finite-difference principal
curvatures. Errors: an undercut flank (the generated surface folds: the orientation of
r_u × r_v relative to n changes sign, Litvin & Fuentes §6.3-6.4) or pointed teeth (the drive and
coast flanks cross below the face cone) raise :class:`GenerationError`.

The root fillets below the flank grids (the gear's formate copy of its blade edge radius, the
pinion's envelope of its cutter's tip edge arc) are separate grids, :func:`fillet_grid`.
"""

from __future__ import annotations

import warnings

import numpy as np

from ..grid import FlankGrid, principal_curvatures, tributary_area
from .generation import BallTip, GenerationError, Generator, newton, surface_point_at
from .machine import MemberBlank

#: default top row of the pinion flank grid (config ``hypoid.geometry.pinion_top_fraction``): the
#: modelled top-land edge of the pinion, a fraction of the depth from the lower boundary to the
#: face cone (stored per flank as ``pinion_{side}_u_tip`` in the surfaces artefact)
PINION_TOP_FRACTION = 0.97


def _cone_hit(Q, nu, apex_z, angle):
    """h with Q + h ν on the cone line (apex_z, 0) + t (cos angle, sin angle) (axial plane)."""
    d = np.array([np.cos(angle), np.sin(angle)])
    A = np.array([[nu[0], -d[0]], [nu[1], -d[1]]])
    rhs = np.array([apex_z, 0.0]) - Q
    return np.linalg.solve(A, rhs)[0]


def _profile_lines(mb: MemberBlank, v: np.ndarray):
    g = np.array([np.cos(mb.delta), np.sin(mb.delta)])
    ν = np.array([-np.sin(mb.delta), np.cos(mb.delta)])
    Pm = np.array([mb.z_m, mb.r_m])
    return Pm + v[:, None] * g, ν


def tip_heights(gen: Generator, mb: MemberBlank, v: np.ndarray) -> np.ndarray:
    """Height h (along the profile line of each column L = v) of the lower end of the straight
    (or parabolic) blade part of a formate (non-generated) member, where the edge-radius fillet
    begins (s = 0). The tip plane touches the root cone only in the axial plane of P, elsewhere the
    cut slot bottom lies above the root cone. The fillet itself is left out of the flank grid: its
    curvature 1/r_e would spoil the smooth interpolation that the contact analysis relies on. (A
    generated member's lower boundary is the clearance line of the mating tip instead.)"""
    if gen.generated:
        raise ValueError("tip_heights: formate generators only")
    Q, ν = _profile_lines(mb, v)
    s_tip = 0.0  # end of the edge-radius arc: the fillet below is excluded from the flank grid

    def point(x):
        rb, _ = gen.work_point(np.full(x.shape[:-1], s_tip), x[..., 0], 0.0 * x[..., 0])
        return np.stack([rb[..., 2], np.hypot(rb[..., 0], rb[..., 1])], axis=-1)

    def fun(x, Qj):
        d = point(x) - Qj
        return (d[..., 0] * ν[1] - d[..., 1] * ν[0])[..., None]

    h = np.empty(v.size)
    j0 = int(np.argmin(np.abs(v)))
    x0 = np.array([gen.meta.get("theta_P", 0.0)])
    sol = {}
    for order in (range(j0, v.size), range(j0, -1, -1)):
        x = sol.get(j0, x0)
        for j in order:
            x = newton(lambda y, j=j: fun(y, Q[j]), x, tol=1e-10 * mb.r_m, steps=np.array([1e-9]),
                       max_step=np.array([0.05]), what="blade-tip boundary")
            sol[j] = x
            h[j] = (point(x) - Q[j]) @ ν
    return h


def projected_nodes(mb: MemberBlank, nu: int, nv: int, u0: float = 0.03,
                    width: tuple[float, float] | None = None, gen: Generator | None = None,
                    root_lift: float = 0.0, u1: float = 1.0):
    """Target nodes (z, R) of shape (nu, nv) on the projected tooth plane, the u and v arrays
    and the lower/face heights per column. ``width`` = (toe, heel) extent from P (m). With
    ``gen`` the lower boundary is the higher of the root cone and the slot bottom cut by the
    blade tip (:func:`tip_heights`)."""
    toe, heel = width if width is not None else (mb.b_toe, mb.b_heel)
    v = np.linspace(-toe, heel, nv)
    Qs, ν = _profile_lines(mb, v)
    u = np.linspace(u0, u1, nu)
    z = np.empty((nu, nv))
    R = np.empty((nu, nv))
    h_root, h_face = np.empty(nv), np.empty(nv)
    h_tip = tip_heights(gen, mb, v) if gen is not None else np.full(nv, -np.inf)
    for j, L in enumerate(v):
        Q = Qs[j]
        hr = max(_cone_hit(Q, ν, mb.z_root_apex, mb.delta_f) + root_lift, h_tip[j])
        hf = _cone_hit(Q, ν, mb.z_face_apex, mb.delta_a)
        if not hf > hr:
            raise GenerationError(f"blank: face cone below the root cone at L = {L * 1e3:.2f} mm")
        h_root[j], h_face[j] = hr, hf
        h = hr + u * (hf - hr)
        z[:, j] = Q[0] + h * ν[0]
        R[:, j] = Q[1] + h * ν[1]
    return z, R, u, v, h_root, h_face


def _step(gen, z0, R0, x0, z1, R1, what, depth=0):
    """Continuation from a solved node (z0, R0, x0) to the targets (z1, R1); the step is halved
    (up to 6 times) when Newton fails."""
    try:
        return surface_point_at(gen, z1, R1, x0, what=what)
    except GenerationError:
        if depth >= 6:
            raise
        zm, Rm = 0.5 * (z0 + z1), 0.5 * (R0 + R1)
        xm = _step(gen, z0, R0, x0, zm, Rm, what, depth + 1)
        return _step(gen, zm, Rm, xm, z1, R1, what, depth + 1)


def solve_grid(gen: Generator, z: np.ndarray, R: np.ndarray, x_mean: np.ndarray, zP: float,
               RP: float, what: str) -> np.ndarray:
    """Surface parameters (nu, nv, n) at every target node, marching from P outward."""
    nu, nv = z.shape
    n = 3 if gen.generated else 2
    X = np.empty((nu, nv, n))
    d = (z - zP) ** 2 + (R - RP) ** 2
    i0, j0 = np.unravel_index(np.argmin(d), d.shape)
    x = surface_point_at(gen, zP, RP, np.array(x_mean[:n], dtype=float), what=what)
    X[i0, j0] = _step(gen, zP, RP, x, z[i0, j0], R[i0, j0], what)
    for rng in (range(i0 + 1, nu), range(i0 - 1, -1, -1)):
        prev = i0
        for i in rng:
            X[i, j0] = _step(gen, z[prev, j0], R[prev, j0], X[prev, j0], z[i, j0], R[i, j0], what)
            prev = i
    for rng in (range(j0 + 1, nv), range(j0 - 1, -1, -1)):
        prev = j0
        for j in rng:
            X[:, j] = _step(gen, z[:, prev], R[:, prev], X[:, prev], z[:, j], R[:, j], what)
            prev = j
    return X


def flank_grid(gen: Generator, mb: MemberBlank, member: str, side: str, nu: int, nv: int,
               width: tuple[float, float] | None = None, u0: float = 0.03, u1: float = 1.0,
               root_lift: float = 0.0, depth_for_lift: float = 0.0, max_lifts: int = 0):
    """FlankGrid of one flank, its surface parameters (nu, nv, 2|3) and the root lift used (m).

    Formate members start where the edge-radius fillet meets the flank (the fillet is not part of
    the grid, see :func:`tip_heights`); generated members at ``root_lift`` (m) above the root
    cone. For a pinion of a
    virtual generator (cradle = the gear) that is the clearance, the lowest point the mating tip
    reaches; if the envelope is singular there (the generating cone extended beyond the gear's
    tip cannot cut that region), the lower boundary is raised by 5 % of ``depth_for_lift`` up to
    ``max_lifts`` times and the lift used is returned (the real pinion cutter's tip cuts the
    region below: its fillet is sampled separately by :func:`fillet_grid`). Each retry also moves
    the top row down by 1 % of the depth and shrinks the face width by 2 % (envelope singular near
    the tip corners). A retried grid is announced by a RuntimeWarning naming the reductions and
    the first failure (an undercut among them); ``info`` records them.
    """
    toe, heel = width if width is not None else (mb.b_toe, mb.b_heel)
    first_failure = ""
    for attempt in range(max_lifts + 1):
        lift = root_lift + 0.05 * depth_for_lift * attempt
        wk = 1.0 - 0.02 * attempt
        z, R, u, v, hlo, hfa = projected_nodes(mb, nu, nv, u0=u0, u1=u1 - 0.01 * attempt,
                                           width=(wk * toe, wk * heel),
                                           gen=None if gen.generated else gen, root_lift=lift)
        x_mean = np.array([gen.meta.get(k, 0.0) for k in ("s_P", "theta_P", "psi_P")])
        try:
            X = solve_grid(gen, z, R, x_mean, mb.z_m, mb.r_m, what=f"{member} {side} flank")
            psi = X[..., 2] if gen.generated else 0.0 * X[..., 0]
            pos, nor = gen.work_point(X[..., 0], X[..., 1], psi)
            check_regular(pos, nor, u, v, f"{member} {side} flank")
            break
        except GenerationError as exc:
            if attempt == max_lifts:
                raise
            first_failure = first_failure or str(exc)
    if attempt:
        raised = 0.05 * depth_for_lift * attempt
        warnings.warn(f"{member} {side} flank: grid reduced after {attempt} retries (lower boundary "
                      f"+{raised * 1e3:.2f} mm, top row u = {u1 - 0.01 * attempt:.2f}, face width "
                      f"x{1.0 - 0.02 * attempt:.2f}) because {first_failure}", RuntimeWarning, stacklevel=2)
    k1, k2 = principal_curvatures(pos, nor, u, v)
    grid = FlankGrid(position=pos, normal=nor, area=tributary_area(pos), kappa1=k1, kappa2=k2,
                     u=u, v=v, member=member, side=side)
    ut = u1 - 0.01 * attempt
    info = {"root_lift": lift, "u_top": ut, "width_factor": wk, "v": v,
            "h_low": hlo + u0 * (hfa - hlo), "h_top": hlo + ut * (hfa - hlo)}
    return grid, X, info


def check_regular(pos: np.ndarray, nor: np.ndarray, u: np.ndarray, v: np.ndarray, what: str) -> None:
    """Undercut check: (r_u × r_v)·n keeps one sign over the grid (no fold of the surface)."""
    ru = np.gradient(pos, u, axis=0)
    rv = np.gradient(pos, v, axis=1)
    orient = (np.cross(ru, rv) * nor).sum(-1)
    ref = np.median(orient)
    if np.any(orient * ref <= 0):
        i, j = np.argwhere(orient * ref <= 0)[0]
        raise GenerationError(f"{what}: undercut (the generated surface folds) near grid node "
                              f"u = {u[i]:.3f}, v = {v[j] * 1e3:.2f} mm")


def check_not_pointed(drive: FlankGrid, coast: FlankGrid, what: str) -> float:
    """Smallest top-land angular thickness (rad) of tooth 0 from the two flank grids (same nodes);
    raises :class:`GenerationError` when the flanks cross (pointed tooth)."""
    th_d = np.arctan2(drive.position[..., 1], drive.position[..., 0])
    th_c = np.arctan2(coast.position[..., 1], coast.position[..., 0])
    # thickness sign at the lowest row (the thickest), then required everywhere
    sgn = np.sign(np.median((th_c - th_d)[0]))
    thick = sgn * (th_c - th_d)
    if np.any(thick <= 0):
        raise GenerationError(f"{what}: pointed tooth (drive and coast flanks cross below the face cone)")
    return float(thick.min())


def flank_bounds(gen: Generator, mb: MemberBlank, nv: int = 31, u0: float = 0.03, u1: float = 1.0,
                 root_lift: float = 0.0) -> dict:
    """Projected-plane boundary (v, h_low, h_top) of a flank without solving its grid."""
    _, _, _, v, hlo, hfa = projected_nodes(mb, 2, nv, u0=u0, u1=u1,
                                           gen=None if gen.generated else gen, root_lift=root_lift)
    return {"v": v, "h_low": hlo + u0 * (hfa - hlo), "h_top": hlo + u1 * (hfa - hlo)}


def working_bounds(pair, gear_gen: Generator, pin_gen: Generator, root_margin: float = 0.03,
                   pinion_top: float = PINION_TOP_FRACTION) -> dict:
    """Projected-plane bounds {"gear", "pinion"} of the working flanks as the surfaces stage grids
    them (:func:`flank_bounds`): the gear from ``root_margin`` of its depth above its lower
    boundary (config ``hypoid.geometry.root_margin``, default 0.03), the pinion from the clearance
    line the gear tip reaches (u0 = 0, root lift h_fm1 − h_am2) up to ``pinion_top`` of its depth.
    (The stage may lift the pinion boundary further where the flank is not reached there.)"""
    clearance = pair.pinion.h_fm - pair.gear.h_am
    return {"gear": flank_bounds(gear_gen, pair.gear, u0=root_margin),
            "pinion": flank_bounds(pin_gen, pair.pinion, u0=0.0, u1=pinion_top, root_lift=clearance)}


class SlotBottomError(GenerationError):
    """The working flank of a generated member reaches below the slot bottom cut by its blade tip, or
    into the fillet of its edge radius (the flank grid's lower boundary is set by the mating tip)."""


#: rows of a fillet grid: on the blade-line extension below the flank grid (including the junction
#: row) and on the edge arc (including its end on the slot bottom); the arc-start row is shared
FILLET_ROWS = (5, 9)


def fillet_grid(gen: Generator, mb: MemberBlank, X_low: np.ndarray, v: np.ndarray,
                rows: tuple[int, int] = FILLET_ROWS, what: str = "fillet") -> dict:
    """Root fillet of one flank, sampled column by column of the flank grid (same v = L).

    Rows run in the surface parameter from the flank grid's lowest row (``X_low`` (nv, 2|3), its
    surface parameters: the junction, u = 0) along the blade line to the start of the edge radius
    (u = 0.5) and over it to its end on the slot bottom (u = 1). Formate gear: the edge arc of the
    gear blade (blade parameter s from 0 down to ``Blade.s_min``), the fillet is the cutter-surface
    copy. Generated pinion: the ball tip of the pinion cutter (``generation.BallTip``, parameter q
    from q_low < 0 on the blade to 0 at the ball and 1 on the top cone), every node an envelope
    point of the cutter family. Each node (parameter fixed) solves, by Newton's method, the
    position on the profile line of its column (projected tooth plane) and, for a generated
    member, the equation of meshing (Litvin & Fuentes 2004 §6.1), marching down the rows from the
    junction with step halving.

    Returns {"u", "s" (nf, nv: s or q), "params" (nf, nv, 3), "position", "normal" (nf, nv, 3), "h"
    (nf, nv, height along the profile line from the pitch-cone point), "h_root" (nv, root cone)}.
    """
    bl = gen.blade
    if gen.generated:
        if not isinstance(bl, BallTip):
            raise GenerationError(f"{what}: the generated blade has no tip (machine.pinion_fillet_generator)")
        s_arc, s_end = 0.0, 1.0
    else:
        if bl.r_e <= 0:
            raise GenerationError(f"{what}: the formate blade has no edge radius")
        s_arc, s_end = 0.0, bl.s_min()
    n_line, n_arc = rows
    u = np.concatenate([np.linspace(0.0, 0.5, n_line), np.linspace(0.5, 1.0, n_arc)[1:]])
    s_low = np.asarray(X_low[:, 0], dtype=float)
    if gen.generated:  # ball-tip parameter q of the junction: q = s − s_c(θ) on the blade
        s_low = s_low - bl.spine(X_low[:, 1])
    bad = (s_low - s_arc) * (s_end - s_arc) >= 0
    if np.any(bad):
        j = int(np.argmax(bad))
        if gen.generated and bl.sharp_corner(X_low[j, 1]) <= X_low[j, 0]:
            raise SlotBottomError(f"{what}: at L = {v[j] * 1e3:.2f} mm the lowest row of the working "
                                  "flank lies below the slot bottom cut by the blade tip even without an "
                                  "edge radius")
        err = SlotBottomError if gen.generated else GenerationError
        raise err(f"{what}: the edge arc reaches above the lowest row of the working flank at "
                  f"L = {v[j] * 1e3:.2f} mm (edge radius too large for the depth below the flank)")
    frac_line = np.clip(u / 0.5, 0.0, 1.0)
    frac_arc = np.clip((u - 0.5) / 0.5, 0.0, 1.0)
    S = np.where(u[:, None] <= 0.5, s_low[None, :] + (s_arc - s_low[None, :]) * frac_line[:, None],
                 s_arc + (s_end - s_arc) * frac_arc[:, None])
    S[0] = s_low
    Q, nu_ = _profile_lines(mb, v)
    n = 2 if gen.generated else 1

    def point(s, x):
        psi = x[..., 1] if gen.generated else 0.0 * x[..., 0]
        return gen.work_point(s, x[..., 0], psi)

    def fun(x, s):
        rb, _ = point(s, x)
        d = np.stack([rb[..., 2], np.hypot(rb[..., 0], rb[..., 1])], axis=-1) - Q
        res = [d[..., 0] * nu_[1] - d[..., 1] * nu_[0]]
        if gen.generated:
            f, vn = gen.meshing(s, x[..., 0], x[..., 1])
            res.append(f / vn * mb.r_m)
        return np.stack(res, axis=-1)

    def solve(s, x0):
        return newton(lambda y: fun(y, s), x0, tol=1e-10 * mb.r_m, steps=np.array([1e-9, 1e-9])[:n],
                      max_step=np.array([0.05, 0.05])[:n], what=what)

    def step(s0, x0, s1, depth=0):
        try:
            return solve(s1, x0)
        except GenerationError:
            if depth >= 6:
                raise
            sm = 0.5 * (s0 + s1)
            return step(sm, step(s0, x0, sm, depth + 1), s1, depth + 1)

    X = np.empty((u.size, v.size, n))
    x = np.asarray(X_low[:, 1:1 + n], dtype=float)
    X[0] = x = solve(S[0], x)
    for i in range(1, u.size):
        X[i] = x = step(S[i - 1], x, S[i])
    pos, nor = point(S, X)
    zR = np.stack([pos[..., 2], np.hypot(pos[..., 0], pos[..., 1])], axis=-1)
    h = ((zR - Q) * nu_).sum(-1)
    h_root = np.array([_cone_hit(Q[j], nu_, mb.z_root_apex, mb.delta_f) for j in range(v.size)])
    full = np.concatenate([S[..., None], X], axis=-1) if gen.generated else \
        np.concatenate([S[..., None], X, 0.0 * X], axis=-1)
    check_regular(pos, nor, u, v, what)
    return {"u": u, "s": S, "params": full, "position": pos, "normal": nor, "h": h, "h_root": h_root}
