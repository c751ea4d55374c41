"""Hexahedral sector mesh and FE compliance of a bevel/hypoid member from its tooth-flank grids.

Geometry input (docs/compliance_hypoid.md):

* the loaded ("drive") and the other ("coast") :class:`~hypoidlab.geometry.grid.FlankGrid` of
  tooth 0, body frame (z = member axis, tooth 0 about +y), sampled on common profile lines of the
  projected tooth plane (axial z × radius R), as written by
  :mod:`hypoidlab.geometry.hypoid.surfaces`: v = L runs toe → heel along the pitch generatrix, and
  u ∈ [u_0, u_1] is the fraction of the way from the grid's lower boundary (``root_lift`` above
  the root cone) to the face cone along a straight profile line of the axial plane. The
  projection (z, R)(u) is therefore affine on every column; it is extrapolated exactly to the
  root line (u_root = −root_lift/ℓ, ℓ the projected length per unit u) and to the face line u = 1.
* the support surface of the member body (:class:`Support`): pinion — a cylinder R = r_s (shaft
  seat / bore); gear — the mounting plane z = z_m (bolted flange), bounded by the bore radius.

Mesh (cylindrical coordinates z, R, ψ with ψ = atan2(−x, y) measured from +y, right-hand about z):

* **Tooth blocks**, one per tooth of the sector: rows along the depth w (0 on the root line, 1 on
  the face cone = top land), columns across the tooth from the low-ψ flank to the high-ψ flank,
  layers along L from toe to heel. At each (w, L) the flank angles come from a bicubic spline of
  each grid's ψ(u, v); above u_1 and beyond the end columns each flank is continued along its
  tangent. Below u_0 the side follows the generated root fillet of the surfaces artefact (same
  profile lines, :class:`Fillet`) down to the point where the fillet leans ``fillet_max_slope``
  from the profile line, then straight along that tangent to the root line, which is then the
  slot bottom (the fillet's last row); a side without a fillet is continued along its tangent to
  the root line of its ``root_lift``. Node ψ across the tooth is linear between the two sides.
* **Rim block** below the root cone, over the whole sector: rows from the support surface
  (w = 0) up to the root line (w = 1) along the straight profile lines of the projected plane
  (continued below the root: for the gear the front and back cones, for the pinion the lines
  normal to the pitch cone), columns at the same ψ(L) distribution as the root row (tooth bases
  and tooth spaces; the sector cuts lie at the space centres), layers along L. The rim top row is
  the tooth blocks' bottom row (shared nodes).
* 27-node triquadratic hexahedra (skfem ``ElementHex2``); every block is generated at twice the
  element resolution so every node lies on the mapping (as :func:`hypoidlab.contact.fe.extrude_blocks`
  does for the spur sector). Jacobians are checked positive at the 3×3×3 Gauss points.

Supports: pinion clamped on its shaft-seat cylinder R = r_s; gear clamped on its mounting plane
z = z_m; the two sector cut faces are clamped as in the spur model (:mod:`hypoidlab.contact.fe`):
the material beyond the cut is as stiff as the ring itself, and a free cut would turn the ring
segment into a cantilevered arc far softer than the closed ring. Toe and heel faces are free.

Compliance: assembly, clamping, LU factorisation, facet load quadrature and the near-field
removal are those of :mod:`hypoidlab.contact.fe` (``elastic_model``, ``facet_quadrature``,
``facets_by_nodes``, :class:`~hypoidlab.contact.fe.BulkCompliance`) and
:meth:`hypoidlab.contact.boussinesq.FlankCells.influence`. Only the load patch differs: the flank
is not developable, so patch j is the set of flank points whose coordinates in the tangent plane of
node j (e_s along the grid's u, e_t = n × e_s) satisfy |s| ≤ a_s, |t| ≤ a_z; the rectangle is
clipped at the mesh flank's edges (tip, toe, heel, root) and seen, for the half-space, at its
centre projected on each receiving patch's tangent plane
(:class:`hypoidlab.contact.boussinesq.FlankCells`). Load and readout use the same operator, so
C[0] = Lᵀ K⁻¹ L is symmetric (Maxwell–Betti).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import PchipInterpolator, RectBivariateSpline
from scipy.optimize import brentq
from skfem import ElementHex2, MeshHex1, MeshHex2
from skfem.assembly import Dofs

from . import boussinesq
from .fe import (
    HEX_CORNERS,
    BulkCompliance,
    ElasticModel,
    HexMesh,
    block_influence,
    check_jacobian,
    elastic_model,
    facet_quadrature,
    facets_by_nodes,
    local_dof_positions,
    patch_weights,
    reference_orientation,
    tile_extent,
)


# ----------------------------------------------------------------------------------------------
# input geometry
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Support:
    """Clamped support surface of the member body.

    ``kind`` = ``"cylinder"`` (pinion shaft seat / bore: R = ``value``, m) or ``"plane"`` (gear
    mounting face: z = ``value``, m, the plane reached from the root cone along the profile lines
    continued below the root); ``bore`` (m) is the smallest radius the body may reach (plane
    support only; the mesh is rejected if a profile line meets the bore before the plane).
    """

    kind: str
    value: float
    bore: float = 0.0

    def __post_init__(self):
        if self.kind not in ("cylinder", "plane"):
            raise ValueError(f"Support.kind must be 'cylinder' or 'plane', got {self.kind!r}")


@dataclass(frozen=True)
class MeshSpec:
    """Element counts of the hypoid sector mesh (before ``refinement``).

    ``thickness``: elements across a tooth; ``height``: along the profile, root line → face cone;
    ``space``: across each half tooth space at the root; ``rim``: from the support to the root line;
    ``face``: along the face width; ``n_teeth``: teeth in the sector (odd); ``fillet_max_slope``:
    cap angle (rad) of the root fillets (:class:`Fillet`); ``refinement``: factor on every count
    (rounded up).
    """

    thickness: int = 3
    height: int = 8
    space: int = 1
    rim: int = 3
    face: int = 8
    n_teeth: int = 3
    fillet_max_slope: float = math.radians(75.0)
    refinement: float = 1.0

    def counts(self) -> dict[str, int]:
        f = self.refinement
        return {k: max(1, math.ceil(getattr(self, k) * f - 1e-9))
                for k in ("thickness", "height", "space", "rim", "face")}


def _psi(p: np.ndarray) -> np.ndarray:
    """ψ = atan2(−x, y): angle from body +y, counter-clockwise about +z (rad)."""
    return np.arctan2(-p[..., 0], p[..., 1])


def _cyl_to_xyz(z, R, psi) -> np.ndarray:
    z, R, psi = np.broadcast_arrays(z, R, psi)
    return np.stack([-R * np.sin(psi), R * np.cos(psi), z], axis=-1)


@dataclass
class Fillet:
    """Root fillet below one flank grid, as the mesher uses it: per grid column j the fillet's
    ψ as a function of the grid u on the flank's profile line (from the slot bottom up to the
    flank junction), and the point where it is capped.

    The generated fillet turns from the flank into tangency with the slot bottom; a hexahedral
    tooth block cannot follow it there (the corner element at the root line would close to a
    zero angle). It is followed down to the point where its tangent leans ``max_slope`` from the
    profile line (lateral arc R dψ against the profile length ℓ du: tan β = R |dψ/du| / ℓ); below
    that point (u < ``u_cap``) the tooth side continues straight along that tangent to the root
    line, which is the slot bottom (the fillet's lowest point on the profile line, ``zr_bottom``).
    ``deviation`` (nv,): largest lateral distance (m, arc R Δψ) between the real fillet and the
    capped side at the fillet nodes below the cap (the sliver of material the mesh leaves out
    where the fillet bends into the slot bottom).
    """

    splines: list  # per column: PCHIP ψ(u) through the fillet nodes, u ascending
    v: np.ndarray  # (nv,)
    u_bottom: np.ndarray  # (nv,) grid u of the slot bottom
    zr_bottom: np.ndarray  # (nv, 2) (z, R) of the slot bottom
    u_cap: np.ndarray  # (nv,)
    psi_cap: np.ndarray  # (nv,)
    slope_cap: np.ndarray  # (nv,) dψ/du below the cap
    deviation: np.ndarray  # (nv,)

    def psi_at(self, ug: np.ndarray, L: np.ndarray) -> np.ndarray:
        """ψ of the capped fillet at grid u ``ug`` (≤ the flank's first row) and face position L
        (clipped to the grid's columns): monotone cubic through the fillet nodes above the cap,
        straight below it; linear between the two neighbouring columns."""
        Lc = np.clip(L, self.v[0], self.v[-1])
        j = np.clip(np.searchsorted(self.v, Lc) - 1, 0, self.v.size - 2)
        t = (Lc - self.v[j]) / (self.v[j + 1] - self.v[j])
        out = np.zeros_like(ug, dtype=float)
        for col in np.unique(np.concatenate([j.ravel(), j.ravel() + 1])):
            w = np.where(j == col, 1.0 - t, 0.0) + np.where(j + 1 == col, t, 0.0)
            sel = w > 0
            x = ug[sel]
            val = np.where(x >= self.u_cap[col], self.splines[col](np.maximum(x, self.u_cap[col])),
                           self.psi_cap[col] + (x - self.u_cap[col]) * self.slope_cap[col])
            out[sel] += w[sel] * val
        return out


def fillet_profile(grid, position, max_slope: float, what: str = "fillet", tol: float = 1e-6) -> Fillet:
    """:class:`Fillet` of the fillet grid ``position`` (m rows from the flank junction down to
    the slot bottom, the grid's columns, 3) below FlankGrid ``grid``; ``max_slope`` (rad) the cap
    angle. Checks that the fillet nodes lie on the grid's profile lines and start at its first row
    (ValueError naming ``what`` otherwise). Where the fillet's last nodes rise again along the
    profile line (the edge arc passes the lowest point of a slanted slot bottom by nanometres) it
    is cut at its lowest point."""
    if not 0.0 < max_slope < 0.5 * math.pi:
        raise ValueError(f"hypoid mesh: fillet max_slope must be in (0, 90°), got {math.degrees(max_slope)}°")
    pos = np.asarray(position, float)
    gp = np.asarray(grid.position, float)
    if pos.ndim != 3 or pos.shape[1:] != gp.shape[1:] or pos.shape[0] < 3:
        raise ValueError(f"hypoid mesh: {what} must have >= 3 rows and the flank grid's "
                         f"{gp.shape[1]} columns, got shape {pos.shape}")
    zr_root, zr_face, _ = _profile_lines(grid, 0.0, what.split()[0])
    d = zr_face - zr_root  # per column, u from 0 to 1
    zr = np.stack([pos[..., 2], np.hypot(pos[..., 0], pos[..., 1])], -1)  # (m, nv, 2)
    rel = zr - zr_root[None]
    uf = (rel * d[None]).sum(-1) / (d * d).sum(-1)[None]
    off = np.linalg.norm(rel - uf[..., None] * d[None], axis=-1).max()
    scale = float(np.hypot(gp[..., 0], gp[..., 1]).max())
    if off > tol * scale:
        raise ValueError(f"hypoid mesh: the {what} nodes are off the flank's profile lines by "
                         f"{off:.3g} m (> {tol:.0e} of the radius)")
    u0 = float(grid.u[0])
    low = np.argmin(uf, axis=0)
    rise = np.max(uf - uf.min(axis=0), axis=0, where=np.arange(uf.shape[0])[:, None] > low[None], initial=0.0)
    if (np.abs(uf[0] - u0).max() > 1e-6 or np.any(low < 2)
            or np.any(rise > 0.01 * (u0 - uf.min(axis=0)))):
        raise ValueError(f"hypoid mesh: the {what} must start at the flank grid's first row (u = {u0:.4g}) "
                         "and run down the profile lines (u decreasing)")
    psi_flank = np.unwrap(_psi(gp), axis=1)[0]
    psi = psi_flank[None] + np.angle(np.exp(1j * (_psi(pos) - psi_flank[None])))
    ell = np.linalg.norm(d, axis=-1)  # projected profile length per unit u
    tan_c = math.tan(max_slope)
    nv = pos.shape[1]
    u_cap, psi_cap, slope_cap, dev = (np.zeros(nv) for _ in range(4))
    splines = []
    for j in range(nv):
        uu, pp, RR = uf[low[j]::-1, j], psi[low[j]::-1, j], zr[low[j]::-1, j, 1]  # ascending u
        if np.any(np.diff(uu) <= 0):
            raise ValueError(f"hypoid mesh: the {what} runs back up the profile line at column {j}")
        spl = PchipInterpolator(uu, pp)
        dpsi = spl(uu, 1)
        tan_b = RR * np.abs(dpsi) / ell[j]
        steep = np.nonzero(tan_b >= tan_c)[0]
        k = steep.max() if steep.size else -1  # highest node (largest u) at or beyond the cap
        if k < 0:  # never that steep: the whole fillet is followed
            u_cap[j], slope_cap[j] = uu[0], dpsi[0]
        elif k == uu.size - 1:  # already the flank is that steep: straight from the junction
            u_cap[j], slope_cap[j] = uu[-1], dpsi[-1]
        else:  # the cap between nodes k and k + 1, where tan β of the interpolant crosses tan β_c
            def excess(x, j=j, spl=spl, uu=uu, RR=RR):
                return np.interp(x, uu, RR) * abs(float(spl(x, 1))) / ell[j] - tan_c

            u_cap[j] = brentq(excess, uu[k], uu[k + 1], xtol=1e-14)
            slope_cap[j] = float(spl(u_cap[j], 1))  # C¹ with the fillet at the cap
        psi_cap[j] = float(spl(u_cap[j]))
        below = uu < u_cap[j]
        straight = psi_cap[j] + (uu[below] - u_cap[j]) * slope_cap[j]
        dev[j] = float(np.max(RR[below] * np.abs(straight - pp[below]), initial=0.0))
        splines.append(spl)
    zr_bottom = zr[low, np.arange(nv)]
    return Fillet(splines, np.asarray(grid.v, float), uf[low, np.arange(nv)], zr_bottom, u_cap, psi_cap,
                  slope_cap, dev)


@dataclass
class _Side:
    """One flank as a function of the common depth fraction w (0 root line, 1 face cone)."""

    u: np.ndarray  # grid u (root lift → face cone fraction of this grid)
    v: np.ndarray  # grid v (face position L, m)
    u_root: np.ndarray  # (nv,) grid u of the root line (≤ u[0])
    spl: RectBivariateSpline  # ψ(u, v)
    fillet: Fillet | None = None  # below u[0]; None: the flank continued along its tangent


@dataclass
class FlankPair:
    """Drive and coast flank of tooth 0 on common profile lines of the projected plane.

    Mesh depth coordinate w ∈ [0, 1]: w = 0 on the root line (grid u = u_root = −lift/ℓ, with
    ℓ = |∂(z, R)/∂u| the projected profile length per unit u and ``lift`` the height of the grid's
    lower boundary above the root cone), w = 1 on the face cone (u = 1). ``sign_drive`` = +1 if
    the drive flank is the high-ψ side of tooth 0, −1 otherwise.
    """

    drive: object
    coast: object
    v: np.ndarray
    zr_root: np.ndarray  # (nv, 2) (z, R) of the root line per grid column
    zr_face: np.ndarray  # (nv, 2) (z, R) of the face-cone line per grid column
    sign_drive: int
    hi: _Side
    lo: _Side
    root_mismatch: float = 0.0  # largest distance (m) between the two grids' own root lines

    def zr(self, w, L) -> tuple[np.ndarray, np.ndarray]:
        """(z, R) at mesh depth w and face position L: affine in w between root and face lines."""
        w = np.asarray(w, float)
        zr0 = np.stack([np.interp(L, self.v, self.zr_root[:, k]) for k in range(2)], -1)
        zr1 = np.stack([np.interp(L, self.v, self.zr_face[:, k]) for k in range(2)], -1)
        p = zr0 + w[..., None] * (zr1 - zr0)
        return p[..., 0], p[..., 1]

    def _side_psi(self, side: _Side, w, L):
        u_root = np.interp(L, side.v, side.u_root)  # affine in L outside: the end slopes continue it
        if side.v.size > 1:
            k0 = (side.u_root[1] - side.u_root[0]) / (side.v[1] - side.v[0])
            k1 = (side.u_root[-1] - side.u_root[-2]) / (side.v[-1] - side.v[-2])
            u_root = u_root + np.where(L < side.v[0], (L - side.v[0]) * k0, 0.0) \
                + np.where(L > side.v[-1], (L - side.v[-1]) * k1, 0.0)
        ug = u_root + w * (1.0 - u_root)
        u0, u1 = float(side.u[0]), float(side.u[-1])
        uc = np.clip(ug, u0, u1)
        Lc = np.clip(L, float(side.v[0]), float(side.v[-1]))
        val = side.spl.ev(uc, Lc)
        # tangent continuation below the first / above the last row and beyond the end columns
        along_v = (L - Lc) * side.spl.ev(uc, Lc, dy=1)
        val = val + (ug - uc) * side.spl.ev(uc, Lc, dx=1) + along_v
        if side.fillet is not None:
            below = ug < u0
            if np.any(below):
                val = np.where(below, side.fillet.psi_at(np.minimum(ug, u0), L) + along_v, val)
        return val

    def psi_sides(self, w, L) -> tuple[np.ndarray, np.ndarray]:
        """(ψ_lo, ψ_hi) of tooth 0 at mesh depth w and face position L (arrays of one shape):
        bicubic spline inside the grid, tangent continuation above it and beyond the end columns;
        below the first grid row the side's :class:`Fillet` (or the tangent continuation if the
        side has none)."""
        w, L = np.broadcast_arrays(np.asarray(w, float), np.asarray(L, float))
        return self._side_psi(self.lo, w, L), self._side_psi(self.hi, w, L)


def _fit_line(u: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares line y = a + b u per column (y (nu, nv)) → (a, b)."""
    A = np.column_stack([np.ones_like(u), u])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    return coef[0], coef[1]


def _profile_lines(grid, lift: float, what: str):
    """(zr_root (nv, 2), zr_face (nv, 2), u_root (nv,)) of one grid; checks straight profile lines."""
    pos = np.asarray(grid.position, float)
    u = np.asarray(grid.u, float)
    if u.size < 2 or np.any(np.diff(u) <= 0) or not (-1e-12 <= u[0] and u[-1] <= 1 + 1e-12):
        raise ValueError(f"hypoid mesh: {what} grid u must increase within [0, 1] (lower boundary → "
                         f"face cone), got [{u[0]}, {u[-1]}]")
    z, R = pos[..., 2], np.hypot(pos[..., 0], pos[..., 1])
    scale = float(R.max())
    z0, dz = _fit_line(u, z)
    R0, dR = _fit_line(u, R)
    resid = max(np.abs(z0[None] + u[:, None] * dz[None] - z).max(),
                np.abs(R0[None] + u[:, None] * dR[None] - R).max()) / scale
    if resid > 1e-6:
        raise ValueError(f"hypoid mesh: the {what} grid nodes are not on straight profile lines "
                         f"(relative residual {resid:.2e}); u must be the depth fraction to the face cone")
    ell = np.hypot(dz, dR)
    u_root = -float(lift) / ell
    zr_root = np.column_stack([z0 + u_root * dz, R0 + u_root * dR])
    zr_face = np.column_stack([z0 + dz, R0 + dR])
    return zr_root, zr_face, u_root


def flank_pair(drive, coast, root_lift: tuple[float, float] = (0.0, 0.0), tol: float = 1e-6,
               fillets: tuple = (None, None), max_slope: float = math.radians(75.0)) -> FlankPair:
    """Check the two grids lie on common profile lines (same face line and directions; the face
    stations v may differ, the mesh spans the drive grid's) and build the flank splines. The
    root line of the mesh is the mean of the two sides' root lines (``root_mismatch`` records
    their largest distance).

    ``root_lift`` = (drive, coast) heights (m) of each grid's lower boundary (u = 0) above the root
    cone, measured along the profile line: a side's root line without a fillet. ``fillets`` =
    (drive, coast) fillet grids (m, nv, 3) from the flank junction down to the slot bottom, or None;
    a side with a fillet has the slot bottom (the fillet's lowest point) as its root line and follows
    the fillet down to the cap angle ``max_slope`` (:class:`Fillet`). ``tol``: allowed mismatch of
    the root/face lines relative to the grid's radial size. Raises ValueError naming the mismatch,
    or if the flanks cross.
    """
    v = np.asarray(drive.v, float)
    vc = np.asarray(coast.v, float)
    for name, vv in (("drive", v), ("coast", vc)):
        if vv.size < 2 or np.any(np.diff(vv) <= 0):
            raise ValueError(f"hypoid mesh: {name} grid v must be increasing with at least 2 values")
    if min(root_lift) < 0:
        raise ValueError(f"hypoid mesh: root lift must be >= 0 m, got {root_lift}")
    rd, fd, urd = _profile_lines(drive, root_lift[0], "drive")
    rc, fc, urc = _profile_lines(coast, root_lift[1], "coast")
    profiles = []
    for name, grid, fil in (("drive", drive, fillets[0]), ("coast", coast, fillets[1])):
        profiles.append(None if fil is None else fillet_profile(grid, fil, max_slope, f"{name} fillet"))
    if profiles[0] is not None:  # the slot bottom (lowest fillet point) is that side's root line
        rd, urd = profiles[0].zr_bottom, profiles[0].u_bottom
    if profiles[1] is not None:
        rc, urc = profiles[1].zr_bottom, profiles[1].u_bottom
    scale = float(np.hypot(*np.asarray(drive.position)[..., :2].transpose(2, 0, 1)).max())

    def lines_at(lines, v_from, v_to):  # linear interpolation; beyond the ends the mean slope
        k = (lines[-1] - lines[0]) / (v_from[-1] - v_from[0])
        base = np.stack([np.interp(v_to, v_from, lines[:, c]) for c in range(2)], -1)
        out = np.where((v_to < v_from[0])[:, None], lines[0] + (v_to - v_from[0])[:, None] * k, base)
        return np.where((v_to > v_from[-1])[:, None], lines[-1] + (v_to - v_from[-1])[:, None] * k, out)

    rc_v, fc_v = lines_at(rc, vc, v), lines_at(fc, vc, v)
    dir_d = (fd - rd) / np.linalg.norm(fd - rd, axis=1, keepdims=True)
    dir_c = (fc_v - rc_v) / np.linalg.norm(fc_v - rc_v, axis=1, keepdims=True)
    mis = max(np.abs(fd - fc_v).max() / scale, np.abs(dir_d - dir_c).max())
    if mis > tol:
        raise ValueError(f"hypoid mesh: drive and coast grids are not on the same profile lines "
                         f"(relative face line / direction mismatch {mis:.2e} > {tol:.0e})")
    # one root line for both flanks: the mean of the two (they differ where the slot bottom is cut
    # by two blade tips at slightly different depths); each grid's u of that line
    root_d = 0.5 * (rd + rc_v)
    root_c = 0.5 * (lines_at(rd, v, vc) + rc)
    root_mismatch = float(np.linalg.norm(rd - rc_v, axis=1).max())

    def u_at(point, root, face, u_root):
        d = face - root
        return u_root + (1.0 - u_root) * ((point - root) * d).sum(1) / (d * d).sum(1)

    urd = u_at(root_d, rd, fd, urd)
    urc = u_at(root_c, rc, fc, urc)
    sides = {}
    for name, grid, u_root, prof in (("drive", drive, urd, profiles[0]), ("coast", coast, urc, profiles[1])):
        u, vv = np.asarray(grid.u, float), np.asarray(grid.v, float)
        psi = np.unwrap(_psi(np.asarray(grid.position, float)), axis=1)
        kx, ky = min(3, u.size - 1), min(3, vv.size - 1)
        spl = RectBivariateSpline(u, vv, psi, kx=kx, ky=ky, s=0)
        sides[name] = (_Side(u, vv, u_root, spl, prof), psi)
    gap = np.median(sides["drive"][1]) - np.median(sides["coast"][1])
    sign = 1 if gap > 0 else -1
    hi, lo = (sides["drive"][0], sides["coast"][0]) if sign > 0 else (sides["coast"][0], sides["drive"][0])
    pair = FlankPair(drive, coast, v, root_d, 0.5 * (fd + fc_v), sign, hi, lo, root_mismatch)
    W, LL = np.meshgrid(np.linspace(0.0, 1.0, 21), v, indexing="ij")
    plo, phi = pair.psi_sides(W, LL)
    if np.any(phi - plo <= 0):
        raise ValueError("hypoid mesh: drive and coast flanks cross (pointed tooth)")
    return pair


# ----------------------------------------------------------------------------------------------
# structured 3-D blocks → one 27-node hexahedral mesh
# ----------------------------------------------------------------------------------------------
@dataclass
class Block3:
    """Structured block: ``points`` (2 nI + 1, 2 nJ + 1, 2 nK + 1, 3) fine nodes (m), ``ids``
    (nI + 1, nJ + 1, nK + 1) global corner numbers."""

    points: np.ndarray
    ids: np.ndarray
    name: str = ""


def assemble_blocks(blocks: list[Block3], origin=(0.0, 0.0, 0.0)) -> tuple[MeshHex2, np.ndarray, np.ndarray]:
    """27-node hexahedral mesh of structured 3-D blocks (shared corners carry the same id).

    Returns the mesh, the block index of each element and the element's (I, J, K) in its block.
    The orientation of the (I, J, K) index space is detected and the corner order is mirrored if
    needed, so that every element is right-handed. The mesh coordinates are the block points
    minus ``origin`` (m): a point near the sector keeps the coordinates small against the element
    size, which the inverse isoparametric map of the facet quadrature (Newton, absolute
    tolerance) needs on small curved elements far from the axis.
    """
    origin = np.asarray(origin, float)
    n = 1 + max(int(b.ids.max()) for b in blocks)
    p = np.full((n, 3), np.nan)
    for b in blocks:
        p[b.ids.ravel()] = b.points[::2, ::2, ::2].reshape(-1, 3) - origin
    if np.isnan(p).any():
        raise ValueError("hypoid mesh: corner numbering has gaps")
    ref = local_dof_positions()
    for flip in (False, True):
        corners = HEX_CORNERS[:, [0, 2, 1]] if flip else HEX_CORNERS
        locs = ref[:, [0, 2, 1]] if flip else ref
        t, eb, eijk = [], [], []
        for bi, b in enumerate(blocks):
            nI, nJ, nK = (s - 1 for s in b.ids.shape)
            ii, jj, kk = (a.ravel() for a in np.meshgrid(np.arange(nI), np.arange(nJ), np.arange(nK),
                                                           indexing="ij"))
            t.append(np.stack([b.ids[ii + X, jj + Y, kk + Z] for X, Y, Z in corners]))
            eb.append(np.full(ii.size, bi))
            eijk.append(np.column_stack([ii, jj, kk]))
        t = np.concatenate(t, axis=1)
        eb = np.concatenate(eb)
        eijk = np.concatenate(eijk)
        mesh1 = MeshHex1(np.ascontiguousarray(p.T), np.ascontiguousarray(t))
        dofs = Dofs(mesh1, ElementHex2())
        doflocs = np.zeros((3, dofs.N))
        for j, (X, Y, Z) in enumerate(locs):
            xyz = np.empty((t.shape[1], 3))
            for bi, b in enumerate(blocks):
                sel = eb == bi
                e = eijk[sel]
                xyz[sel] = b.points[2 * e[:, 0] + X, 2 * e[:, 1] + Y, 2 * e[:, 2] + Z] - origin
            doflocs[:, dofs.element_dofs[j]] = xyz.T
        mesh = MeshHex2(doflocs, np.ascontiguousarray(t))
        det = mesh._mapping().detDF(np.full((3, 1), 0.5))[:, 0] * reference_orientation()
        if np.all(det > 0):
            break
        if flip or np.any(det > 0):
            raise ValueError(f"hypoid mesh: {np.count_nonzero(det <= 0)} of {det.size} elements are "
                             "inverted at their centre; refine or check the geometry")
    check_jacobian(mesh)
    return mesh, eb, eijk


# ----------------------------------------------------------------------------------------------
# the hypoid sector
# ----------------------------------------------------------------------------------------------
@dataclass
class HypoidSector:
    """Mesh of a sector plus what the compliance needs to find flanks and supports."""

    hexmesh: HexMesh
    blocks: list[Block3]
    teeth: list[int]
    z_teeth: int
    pair: FlankPair
    spec: MeshSpec
    support: Support
    clamped_facets: np.ndarray
    cut_facets: np.ndarray
    u_fine: np.ndarray  # (2 n_height + 1,) tooth rows
    L_fine: np.ndarray  # (2 n_face + 1,) layers
    timing: dict
    origin: np.ndarray  # body-frame position (m) of the mesh coordinate origin
    model: ElasticModel | None = None  # set by :func:`hypoid_compliance`
    correction: np.ndarray | None = None  # full-ring correction added by :func:`hypoid_compliance`

    @property
    def mesh(self) -> MeshHex2:
        """The FE mesh; its coordinates are body-frame positions minus :attr:`origin`."""
        return self.hexmesh.mesh

    def flank_side_col(self) -> int:
        """Column index (corner level) of the drive flank in a tooth block."""
        return self.blocks[1].ids.shape[1] - 1 if self.pair.sign_drive > 0 else 0

    def drive_facets(self, tooth: int) -> np.ndarray:
        """Boundary facets of the drive flank (root line to tip) of ``tooth``."""
        b = self.blocks[1 + self.teeth.index(tooth)]
        ids = b.ids[:, self.flank_side_col(), :]
        nI, nK = ids.shape[0] - 1, ids.shape[1] - 1
        i, k = (a.ravel() for a in np.meshgrid(np.arange(nI), np.arange(nK), indexing="ij"))
        corners = np.stack([ids[i, k], ids[i + 1, k], ids[i, k + 1], ids[i + 1, k + 1]], axis=1)
        return facets_by_nodes(self.mesh, corners)

    def drive_surface(self, tooth: int = 0) -> np.ndarray:
        """Fine nodes (2 nI + 1, 2 nK + 1, 3) of the drive flank of ``tooth``."""
        b = self.blocks[1 + self.teeth.index(tooth)]
        col = b.points.shape[1] - 1 if self.pair.sign_drive > 0 else 0
        return b.points[:, col, :, :]

    def volume(self) -> float:
        """Sum of the element volumes (m³), by 3×3×3 Gauss quadrature of det J."""
        mapping = self.mesh._mapping()
        g, w = np.polynomial.legendre.leggauss(3)
        g, w = 0.5 * g + 0.5, 0.5 * w
        X = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1)
        W = np.einsum("i,j,k->ijk", w, w, w).ravel()
        det = np.abs(mapping.detDF(X))
        return float((det * W[None]).sum())


def _support_points(pair: FlankPair, L: np.ndarray, support: Support):
    """(z, R) where the profile lines at L, continued below the root line, meet the support."""
    z0, R0 = pair.zr(np.zeros_like(L), L)
    z1, R1 = pair.zr(np.ones_like(L), L)
    dz, dR = z1 - z0, R1 - R0  # root → face direction of the profile line
    if support.kind == "cylinder":
        if np.any(dR <= 0):
            raise ValueError("hypoid mesh: profile lines do not rise in R; a cylindrical support "
                             "cannot be reached below the root")
        if np.any(R0 <= support.value):
            raise ValueError(f"hypoid mesh: support radius {support.value:.4g} m must be below the "
                             f"root line (smallest root radius {R0.min():.4g} m)")
        t = (R0 - support.value) / dR
    else:
        if np.any(dz >= 0):
            raise ValueError("hypoid mesh: profile lines do not run towards −z; the mounting plane "
                             "cannot be reached below the root")
        if np.any(z0 >= support.value):
            raise ValueError(f"hypoid mesh: mounting plane z = {support.value:.4g} m must lie behind "
                             f"the root line (largest root z {z0.max():.4g} m)")
        t = (z0 - support.value) / dz
    zs, Rs = z0 - t * dz, R0 - t * dR
    if support.kind == "plane" and np.any(Rs <= max(support.bore, 0.0)):
        raise ValueError(f"hypoid mesh: the body reaches the bore radius {support.bore:.4g} m before "
                         f"the mounting plane (smallest radius {Rs.min():.4g} m); move the mounting "
                         "plane closer to the root or reduce the bore")
    return zs, Rs


def hypoid_sector(drive, coast, z_teeth: int, support: Support, spec: MeshSpec = MeshSpec(),
                  root_lift: tuple[float, float] = (0.0, 0.0), fillets: tuple = (None, None)) -> HypoidSector:
    """Hexahedral (27-node) mesh of a sector of ``spec.n_teeth`` teeth of a bevel/hypoid member.

    ``drive``, ``coast``: FlankGrids of tooth 0 on common projected nodes (see the module
    docstring); ``z_teeth``: number of teeth of the member; ``support``: clamped surface;
    ``root_lift`` (drive, coast): height (m) of each grid's lower boundary above the root cone;
    ``fillets`` (drive, coast): root fillet grids below the flank grids or None (:func:`flank_pair`).
    With ``spec.n_teeth == z_teeth`` the mesh is the closed ring (no cut faces; any z).
    """
    t0 = time.perf_counter()
    ring = spec.n_teeth == z_teeth
    if spec.n_teeth < 1 or (spec.n_teeth % 2 == 0 and not ring):
        raise ValueError(f"hypoid mesh: n_teeth must be odd and >= 1 (or all {z_teeth} teeth), "
                         f"got {spec.n_teeth}")
    if spec.n_teeth > z_teeth:
        raise ValueError(f"hypoid mesh: n_teeth = {spec.n_teeth} exceeds the member's {z_teeth} teeth")
    pair = flank_pair(drive, coast, root_lift, fillets=fillets, max_slope=spec.fillet_max_slope)
    n = spec.counts()
    nt, nh, ns, nr, nf = n["thickness"], n["height"], n["space"], n["rim"], n["face"]
    pitch = 2 * math.pi / z_teeth
    L = np.linspace(pair.v[0], pair.v[-1], 2 * nf + 1)
    u = np.linspace(0.0, 1.0, 2 * nh + 1)
    U, LL = np.meshgrid(u, L, indexing="ij")  # (2nh+1, 2nf+1)
    lo, hi = pair.psi_sides(U, LL)
    if np.any(hi - lo <= 0):
        raise ValueError("hypoid mesh: tooth thickness vanishes on the mesh rows (pointed tooth or "
                         "crossing flank continuations)")
    space = lo[0] + pitch - hi[0]  # angular width of the tooth space on the root line
    if np.any(space <= 0):
        raise ValueError("hypoid mesh: the continued flanks of neighbouring teeth overlap on the root "
                         f"line (smallest space {space.min():.3g} rad): fillets or flank continuations "
                         "wider than the slot")
    zt, Rt = pair.zr(U, LL)
    c = np.linspace(0.0, 1.0, 2 * nt + 1)
    half = (spec.n_teeth - 1) // 2
    teeth = list(range(-half, spec.n_teeth - half))  # symmetric for odd n; the full ring for n = z
    # root-row angular distribution over the sector: per pitch half space, base, half space
    h = np.linspace(0.0, 1.0, 2 * ns + 1)
    cols = []
    for k in teeth:
        s_before = 0.5 * (lo[0] + hi[0] - pitch)  # space centre before tooth 0 (per L)
        s_after = s_before + pitch
        left = s_before[None] + h[:-1, None] * (lo[0] - s_before)[None]
        base = lo[0][None] + c[:-1, None] * (hi[0] - lo[0])[None]
        right = hi[0][None] + h[:, None] * (s_after - hi[0])[None]
        cell = np.concatenate([left, base, right if k == teeth[-1] else right[:-1]], axis=0)
        cols.append(cell + k * pitch)
    psi_root = np.concatenate(cols, axis=0)  # (n_cols_fine, 2nf+1)
    ncol_cell = 2 * ns + nt  # corner columns per pitch cell
    # rim block
    zs, Rs = _support_points(pair, L, support)
    z0, R0 = zt[0], Rt[0]
    w = np.linspace(0.0, 1.0, 2 * nr + 1)[:, None]
    zr_rim = (zs[None] + w * (z0 - zs)[None], Rs[None] + w * (R0 - Rs)[None])  # (2nr+1, 2nf+1)
    rim_pts = _cyl_to_xyz(zr_rim[0][:, None, :], zr_rim[1][:, None, :], psi_root[None, :, :])
    nJ = spec.n_teeth * ncol_cell
    if ring:  # closed ring: the last column is the first one turned by 2π (same nodes)
        rim_ids = np.arange((nr + 1) * nJ * (nf + 1)).reshape(nr + 1, nJ, nf + 1)
        rim_ids = np.concatenate([rim_ids, rim_ids[:, :1]], axis=1)
    else:
        rim_ids = np.arange((nr + 1) * (nJ + 1) * (nf + 1)).reshape(nr + 1, nJ + 1, nf + 1)
    blocks = [Block3(rim_pts, rim_ids, "rim")]
    next_id = int(rim_ids.max()) + 1
    psi_tooth = lo[:, None, :] + c[None, :, None] * (hi - lo)[:, None, :]  # (2nh+1, 2nt+1, 2nf+1)
    for i, k in enumerate(teeth):
        pts = _cyl_to_xyz(zt[:, None, :], Rt[:, None, :], psi_tooth + k * pitch)
        j0 = i * ncol_cell + ns  # corner column of the tooth base in the rim
        pts[0] = rim_pts[-1, 2 * j0:2 * (j0 + nt) + 1]
        ids = np.full((nh + 1, nt + 1, nf + 1), -1)
        ids[0] = rim_ids[-1, j0:j0 + nt + 1]
        free = ids < 0
        ids[free] = next_id + np.arange(np.count_nonzero(free))
        next_id += int(np.count_nonzero(free))
        blocks.append(Block3(pts, ids, f"tooth{k}"))
    origin = blocks[1 + teeth.index(0)].points.reshape(-1, 3).mean(axis=0)  # centre of tooth 0
    mesh, eb, eijk = assemble_blocks(blocks, origin)
    hm = HexMesh(mesh, eb, eijk[:, 0], eijk[:, 1], eijk[:, 2], L)
    # supports: rim bottom (I = 0) and the cut faces (J = 0, J = nJ) of the rim
    def face_corners(ids2):  # (a+1, b+1) corner ids of a block face → (a*b, 4) facets
        a, b = ids2.shape[0] - 1, ids2.shape[1] - 1
        i, j = (x.ravel() for x in np.meshgrid(np.arange(a), np.arange(b), indexing="ij"))
        return np.stack([ids2[i, j], ids2[i + 1, j], ids2[i, j + 1], ids2[i + 1, j + 1]], axis=1)

    bottom = facets_by_nodes(mesh, face_corners(rim_ids[0]))
    cut = np.zeros(0, dtype=int) if ring else facets_by_nodes(
        mesh, np.concatenate([face_corners(rim_ids[:, 0]), face_corners(rim_ids[:, -1])]))
    timing = {"mesh": time.perf_counter() - t0}
    return HypoidSector(hm, blocks, teeth, z_teeth, pair, spec, support, bottom, cut, u, L, timing, origin)


# ----------------------------------------------------------------------------------------------
# flank load patches and influence numbers
# ----------------------------------------------------------------------------------------------
def _crossing(x: np.ndarray, y: np.ndarray, default: float) -> float:
    """y interpolated where the edge coordinate x crosses 0 (``default`` when it does not). An end
    of the edge within round-off of 0 (a node on the flank's corner) counts as a crossing."""
    tol = 1e-9 * float(np.abs(x).max())
    if not (x.min() <= tol and x.max() >= -tol):
        return default
    o = np.argsort(x)
    return float(np.interp(0.0, x[o], y[o]))


def _edge_clip(surface: np.ndarray, p: np.ndarray, es: np.ndarray, et: np.ndarray,
               a_s: float, a_z: float):
    """Clip each node's patch |s| ≤ a_s, |t| ≤ a_z (tangent plane of the node) at the edges of the
    mesh flank ``surface`` (nI, nK, 3): root (first row), tip (last row), toe, heel.

    Returns (s_lo, s_hi, t_lo, t_hi) per node (m, local coordinates)."""
    N = p.shape[0]
    s_lo, s_hi = np.full(N, -a_s), np.full(N, a_s)
    t_lo, t_hi = np.full(N, -a_z), np.full(N, a_z)
    for j in range(N):
        d = surface - p[j]
        s = d @ es[j]
        t = d @ et[j]
        # tip / root edges: s where t crosses 0; heel / toe edges: t where s crosses 0
        s_hi[j] = min(s_hi[j], max(_crossing(t[-1], s[-1], s_hi[j]), 0.0))
        s_lo[j] = max(s_lo[j], min(_crossing(t[0], s[0], s_lo[j]), 0.0))
        t_hi[j] = min(t_hi[j], max(_crossing(s[:, -1], t[:, -1], t_hi[j]), 0.0))
        t_lo[j] = max(t_lo[j], min(_crossing(s[:, 0], t[:, 0], t_lo[j]), 0.0))
    return s_lo, s_hi, t_lo, t_hi


def flank_operator(sector: HypoidSector, model: ElasticModel, grid, tooth: int, a_s: float,
                   a_z: float, intorder: int = 8):
    """Load/readout operator L (ndof, N, sparse CSR) of the patches of ``grid`` (drive flank of
    tooth 0) moved to ``tooth``: column j = consistent nodal load of a uniform traction of total
    1 N along −n_j over patch j (same convention as :func:`hypoidlab.contact.fe.flank_operator`).

    Also returns the clipped patch rectangles (s_lo, s_hi, t_lo, t_hi) in the node tangent planes.
    """
    quad, W, _, n, rects = flank_patches(sector, model, grid, tooth, a_s, a_z, intorder)
    return quad.operator(W, n), rects


def flank_patches(sector: HypoidSector, model: ElasticModel, grid, tooth: int, a_s: float,
                  a_z: float, intorder: int = 8):
    """The patches of :func:`flank_operator`: (facet quadrature, weights W (nq, N), the patch
    areas the quadrature sees (N,), the normals n (N, 3) of the grid on ``tooth``, the clipped
    rectangles (s_lo, s_hi, t_lo, t_hi))."""
    facets = sector.drive_facets(tooth)
    # The inverse isoparametric map of the facet quadrature (Newton, absolute tolerance on the
    # reference coordinates summed over a facet's points) needs coordinates that are small against
    # the element size: the quadrature of tooth o runs on a copy of the mesh translated to the
    # centre of that tooth (same topology and DOF numbers; weights and shape values are
    # translation invariant).
    move = np.zeros(3)
    qmodel = model
    if tooth:
        block = sector.blocks[1 + sector.teeth.index(tooth)]
        move = block.points.reshape(-1, 3).mean(axis=0) - sector.origin
        mesh = sector.mesh
        moved = MeshHex2(np.ascontiguousarray(mesh.doflocs - move[:, None]), mesh.t)
        qmodel = replace(model, hexmesh=replace(model.hexmesh, mesh=moved))
    try:
        quad = facet_quadrature(qmodel, facets, intorder)
    except Exception as exc:  # skfem's inverse isoparametric map (Newton) on curved facets
        raise ValueError(f"hypoid compliance: facet quadrature of order {intorder} failed on the "
                         f"flank of tooth {tooth} ({exc}); refine the mesh along the face so that a "
                         "lower order suffices") from exc
    xq = quad.x + move + sector.origin  # mesh coordinates → body frame
    ang = 2 * math.pi * tooth / sector.z_teeth
    g = grid.rotated(ang) if tooth else grid
    pos = np.asarray(g.position, float).reshape(-1, 3)
    n, es, et = boussinesq.tangent_frames(g)
    # every point and its tile in every patch's tangent coordinates (x − r_j)·e_j, (nq, N)
    ps, pt = np.einsum("jk,jk->j", pos, es), np.einsum("jk,jk->j", pos, et)
    s, *s_tile = tile_extent(lambda x: x @ es.T - ps, xq, quad.tiles)
    t, *t_tile = tile_extent(lambda x: x @ et.T - pt, xq, quad.tiles)
    surf = sector.drive_surface(tooth)
    s_lo, s_hi, t_lo, t_hi = _edge_clip(surf, pos, es, et, a_s, a_z)
    clipped = (s_lo > -a_s, s_hi < a_s, t_lo > -a_z, t_hi < a_z)
    try:
        W, area = patch_weights(s, t, s_tile, t_tile, (s_lo, s_hi, t_lo, t_hi), quad.dA, clipped)
    except ValueError as exc:
        raise ValueError(f"hypoid compliance: {exc}") from None
    return quad, W, area, n, (s_lo, s_hi, t_lo, t_hi)


def patch_quadrature_order(sector: HypoidSector, a_s: float, a_z: float, minimum: int = 8) -> int:
    """Gauss order of the facet quadrature so that the points on a drive-flank facet are at most
    a_s apart along the profile and a_z along the face (at least two points across every patch):
    n = max(⌈h_s/a_s⌉, ⌈h_t/a_z⌉) points per direction with h_s, h_t the longest element edges of
    the flank along the profile and along the face; order 2n − 1, never below ``minimum``."""
    surf = sector.drive_surface(0)[::2, ::2]  # element corners (rows, layers, 3)
    h_s = np.linalg.norm(np.diff(surf, axis=0), axis=-1).max()
    h_t = np.linalg.norm(np.diff(surf, axis=1), axis=-1).max()
    n = max(math.ceil(h_s / a_s - 1e-9), math.ceil(h_t / a_z - 1e-9))
    return int(max(minimum, 2 * n - 1))


def support_facets(sector: HypoidSector, clamp_cut_faces: bool = True) -> np.ndarray:
    """Clamped facets: the support surface, plus the sector cut faces if ``clamp_cut_faces``."""
    if clamp_cut_faces:
        return np.union1d(sector.clamped_facets, sector.cut_facets)
    return sector.clamped_facets


def _influence(sector: HypoidSector, model: ElasticModel, drive, offsets, a_s: float, a_z: float,
               intorder: int, chunk: int = 128):
    """FE blocks C[o] (m/N, no near-field removal) of :func:`hypoidlab.contact.fe.block_influence`
    for ``offsets``, the clipped patch rectangles of tooth 0 and the solve time (s)."""
    C, rects, t_solve, _ = block_influence(
        lambda o: flank_operator(sector, model, drive, o, a_s, a_z, intorder), model.solve, offsets, chunk)
    return C, rects, t_solve


def hypoid_compliance(drive, coast, *, z_teeth: int, support: Support, E: float, nu: float,
                      module: float, spec: MeshSpec = MeshSpec(), patch: tuple[float, float] = (0.25, 0.5),
                      clamp_cut_faces: bool = True, element: str = "hex27", intorder: int = 8,
                      member: str = "pinion", root_lift: tuple[float, float] = (0.0, 0.0),
                      max_offset: int | None = None, full_ring_correction: float = 0.0,
                      fillets: tuple = (None, None), progress=None) -> tuple[BulkCompliance, HypoidSector]:
    """Bulk influence numbers C[o, i, j] of the drive-flank grid of a bevel/hypoid member.

    ``drive``/``coast``: FlankGrids of tooth 0 (matched projected nodes); ``z_teeth``;
    ``support``; ``E`` (Pa), ``nu``; ``module`` (m, scales ``patch`` = (a_s, a_z) half widths along
    the profile and the face, in modules); ``root_lift`` (drive, coast) m, see
    :func:`hypoid_sector`; ``fillets`` (drive, coast) root fillet grids or None
    (:func:`flank_pair`); ``max_offset``: largest |offset| read out (None: every tooth of the
    sector); offsets −(n_teeth − 1)/2 … +(n_teeth − 1)/2.
    C[o] = L_oᵀ K⁻¹ L_0 (m/N, displacement along n_i positive into the material); the
    single-body half-space patch matrix (Boussinesq, :meth:`boussinesq.FlankCells.influence`) of the same
    clipped rectangles is subtracted from C[0], exactly as :func:`hypoidlab.contact.fe.compliance_for_grid`.

    ``full_ring_correction`` > 0 (sector models only) adds the two-level correction of the
    sector's artificial cut-face supports that the spur model uses
    (:func:`hypoidlab.contact.fe.compliance_for_grid`): C += C_ring,coarse − C_sector,coarse, both
    meshed with the element counts of ``spec`` times this factor (same tooth meshes, so their
    local discretisation errors cancel and the difference is the far-field response of the
    closed ring that the clamped cuts suppress). The correction is stored in
    ``sector.correction`` (offset, node_i, node_j, m/N).
    """
    if not 0.0 <= full_ring_correction <= 1.0:
        raise ValueError(f"full_ring_correction must be in [0, 1], got {full_ring_correction}")
    say = progress or (lambda i, msg: None)
    t0 = time.perf_counter()
    sector = hypoid_sector(drive, coast, z_teeth, support, spec, root_lift, fillets)
    say(1, f"mesh: {sector.mesh.nelements} hexahedra")
    model = elastic_model(sector.hexmesh, E, nu, support_facets(sector, clamp_cut_faces), element)
    model.timing["mesh"] = sector.timing["mesh"]
    sector.model = model
    say(2, f"assembly + factorisation: {model.ndof} DOF")
    a_s, a_z = patch[0] * module, patch[1] * module
    order = patch_quadrature_order(sector, a_s, a_z, intorder)
    offsets = np.array([o for o in sector.teeth if max_offset is None or abs(o) <= max_offset])
    t1 = time.perf_counter()
    C, (s_lo, s_hi, t_lo, t_hi), t_solve = _influence(sector, model, drive, offsets, a_s, a_z, order)
    t2 = time.perf_counter()
    say(3, f"solved {C.shape[1]} load cases")
    timing = {k: float(v) for k, v in model.timing.items() if k != "lu_nnz"}
    timing.update(solve=t_solve, readout=t2 - t1 - t_solve)
    if full_ring_correction > 0 and spec.n_teeth < z_teeth:
        tc = time.perf_counter()
        coarse = replace(spec, refinement=spec.refinement * full_ring_correction)
        diff = np.zeros_like(C)
        for sign, nt, clamp in ((1.0, z_teeth, False), (-1.0, spec.n_teeth, clamp_cut_faces)):
            cs = hypoid_sector(drive, coast, z_teeth, support, replace(coarse, n_teeth=nt), root_lift,
                               fillets)
            cm = elastic_model(cs.hexmesh, E, nu, support_facets(cs, clamp), element)
            co = patch_quadrature_order(cs, a_s, a_z, intorder)
            diff += sign * _influence(cs, cm, drive, offsets, a_s, a_z, co)[0]
            say(3, f"ring correction model ({nt} teeth, {cm.ndof} DOF)")
            del cm
        C += diff
        sector.correction = diff
        timing["full_ring_correction"] = time.perf_counter() - tc
    t3 = time.perf_counter()
    # the clipped patches at their centres, seen in each receiving patch's tangent frame
    _, es, et = boussinesq.tangent_frames(drive)
    centre = (drive.position.reshape(-1, 3) + (0.5 * (s_lo + s_hi))[:, None] * es
              + (0.5 * (t_lo + t_hi))[:, None] * et)
    patches = boussinesq.FlankCells(centre, es, et, s_hi - s_lo, t_hi - t_lo)
    hs = patches.influence(E, nu)
    k0 = list(offsets).index(0)
    C[k0] -= hs
    t4 = time.perf_counter()
    say(4, "influence matrices")
    timing["readout"] += t4 - t3
    timing["total"] = t4 - t0
    sector.timing["facet_quadrature_order"] = order
    bc = BulkCompliance(C, offsets, hs, model.ndof, sector.mesh.nelements, timing, drive.shape,
                        (a_s, a_z), element, member)
    return bc, sector


def reciprocity_measures(blocks, offsets, halfspace=None) -> dict:
    """Maxwell–Betti checks of one member's influence blocks (dimensionless).

    ``blocks`` (n_offsets, N, N) m/N with C[o, i, j] = response of node i on tooth o to a unit
    load at node j on tooth 0, ``offsets`` the tooth offsets, ``halfspace`` (N, N) the near field
    subtracted from the centre block (added back: the FE block Lᵀ K⁻¹ L is the one that the
    reciprocal theorem makes symmetric).

    * ``centre_asymmetry`` = max|C₀ − C₀ᵀ| / max|C₀| of the FE centre block.
    * ``cross_tooth_mismatch[o]`` (o = 1 … max offset present on both sides) =
      max|C[+o] − C[−o]ᵀ| / max|C[+o]|. By Maxwell–Betti, C[−o]ᵀ[i, j] is the response of node i
      on tooth 0 to a load at node j on tooth −o, which is C[+o][i, j] of the model turned by o
      pitches. A closed ring is unchanged by that turn, so C[+o] = C[−o]ᵀ to round-off; on a
      sector the mismatch measures how much the cut faces break the rotational symmetry seen by
      the loaded tooth pair.
    * ``cross_tooth_mismatch_rms[o]`` = ‖C[+o] − C[−o]ᵀ‖_F / ‖C[+o]‖_F (the same, in the mean).

    Reference: Maxwell–Betti reciprocal theorem, e.g. Timoshenko & Goodier, Theory of Elasticity
    (1970) §93.
    """
    blocks = np.asarray(blocks, float)
    offsets = [int(o) for o in np.asarray(offsets)]
    if blocks.ndim != 3 or blocks.shape[0] != len(offsets) or blocks.shape[1] != blocks.shape[2]:
        raise ValueError(f"reciprocity_measures: blocks must be (n_offsets, N, N) with one block per "
                         f"offset, got {blocks.shape} for {len(offsets)} offsets")
    if 0 not in offsets:
        raise ValueError("reciprocity_measures: the offsets must contain the centre block 0")
    c0 = blocks[offsets.index(0)] + (0.0 if halfspace is None else np.asarray(halfspace, float))
    out = {"centre_asymmetry": float(np.abs(c0 - c0.T).max() / np.abs(c0).max())}
    pairs = sorted(o for o in offsets if o > 0 and -o in offsets)
    mis, rms = [], []
    for o in pairs:
        cp, cm = blocks[offsets.index(o)], blocks[offsets.index(-o)]
        mis.append(float(np.abs(cp - cm.T).max() / np.abs(cp).max()))
        rms.append(float(np.linalg.norm(cp - cm.T) / np.linalg.norm(cp)))
    out.update(offset=np.array(pairs, int), cross_tooth_mismatch=np.array(mis),
               cross_tooth_mismatch_rms=np.array(rms))
    return out


# ----------------------------------------------------------------------------------------------
# synthetic straight/skew bevel member (tests, benchmarks, documentation)
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SyntheticBevel:
    """A bevel member with straight-sided teeth scaled along the cone (all cones share the apex at
    z = 0; body z from the apex to the back). Lengths m, angles rad.

    Pitch cone angle ``delta``, mean cone distance ``R_m``, face width ``b`` (along the pitch
    generatrix, centred on R_m), mean addendum ``h_a`` and dedendum ``h_f`` (at R_m, scaled with
    the cone distance: standard depth taper), mean circular tooth thickness ``s_m``, pressure
    angle ``alpha`` of the straight sides, ``twist`` (rad per m of L: ψ of the tooth centre moves
    by twist·L, a skew tooth standing in for a spiral one), teeth ``z``. At cone distance
    ρ = R_m + L and height y above the pitch line (along the profile line ν normal to the pitch
    generatrix), the half arc thickness is s(y) = (ρ/R_m) s_m/2 − y tan α.
    """

    delta: float = math.radians(25.0)
    R_m: float = 0.060
    b: float = 0.020
    h_a: float = 0.0035
    h_f: float = 0.0045
    s_m: float = 0.0055
    alpha: float = math.radians(20.0)
    twist: float = 0.0
    z: int = 12

    def theta(self) -> tuple[float, float]:
        """(θ_f, θ_a) dedendum and addendum angles (rad)."""
        return math.atan(self.h_f / self.R_m), math.atan(self.h_a / self.R_m)

    def heights(self, L) -> tuple[np.ndarray, np.ndarray]:
        """(h_root, h_face) heights of root and face cones above the pitch line at L (m)."""
        th_f, th_a = self.theta()
        rho = self.R_m + np.asarray(L, float)
        return -rho * math.tan(th_f), rho * math.tan(th_a)

    def zr(self, u, L):
        g = np.array([math.cos(self.delta), math.sin(self.delta)])
        nu_ = np.array([-math.sin(self.delta), math.cos(self.delta)])
        hr, hf = self.heights(L)
        h = hr + np.asarray(u, float) * (hf - hr)
        rho = self.R_m + np.asarray(L, float)
        return rho * g[0] + h * nu_[0], rho * g[1] + h * nu_[1], h

    def point(self, u, L, side: int) -> np.ndarray:
        """Flank point (…, 3) of tooth 0; ``side`` +1 = high-ψ flank, −1 = low-ψ flank."""
        z, R, h = self.zr(u, L)
        s = (self.R_m + np.asarray(L, float)) / self.R_m * 0.5 * self.s_m - h * math.tan(self.alpha)
        psi = side * s / R + self.twist * np.asarray(L, float)
        return _cyl_to_xyz(z, R, psi)

    def flank(self, side: int, nu: int, nv: int, u0: float = 0.0, member: str = "pinion",
              name: str = "drive", lift: float = 0.0, u1: float = 1.0):
        """FlankGrid of one side on u ∈ [u0, u1] × L ∈ [−b/2, b/2]; exact normals (out of the
        tooth). u is the depth fraction from the lower boundary, ``lift`` (m) above the root cone
        along the profile line, to the face cone (the convention of the surfaces artefact)."""
        from ..geometry.grid import FlankGrid, principal_curvatures, tributary_area

        u = np.linspace(u0, u1, nu)
        v = np.linspace(-0.5 * self.b, 0.5 * self.b, nv)
        U, V = np.meshgrid(u, v, indexing="ij")

        def at(uu, LL):
            hr, hf = self.heights(LL)
            ul = lift / (hf - hr)
            return self.point(ul + uu * (1.0 - ul), LL, side)

        pos = at(U, V)
        eps_u, eps_v = 1e-6, 1e-6 * self.b
        ru = (at(U + eps_u, V) - at(U - eps_u, V)) / (2 * eps_u)
        rv = (at(U, V + eps_v) - at(U, V - eps_v)) / (2 * eps_v)
        n = np.cross(ru, rv)
        n /= np.linalg.norm(n, axis=-1, keepdims=True)
        psi = _psi(pos)
        e_psi = np.stack([-np.cos(psi), -np.sin(psi), np.zeros_like(psi)], axis=-1)
        n *= side * np.sign((n * e_psi).sum(-1, keepdims=True))
        k1, k2 = principal_curvatures(pos, n, u, v)
        return FlankGrid(pos, n, tributary_area(pos), k1, k2, u, v, member, name)

    def fillet_point(self, t, u0: float, L, side: int, widening: float, lift: float = 0.0) -> np.ndarray:
        """Point (…, 3) of a synthetic root fillet below the flank grid of :meth:`flank` (first row
        u0, ``lift``): in the profile plane (height h along the profile line, half arc thickness s)
        the quadratic Bézier from the flank point at u0 (tangent along the flank) through the flank
        tangent's crossing with the root cone to that crossing widened by ``widening`` (m) along
        the root cone (tangent to it there): h(t) = h_r + (h_0 − h_r)(1 − t)², t ∈ [0, 1]."""
        L = np.asarray(L, float)
        hr, hf = self.heights(L)
        ul = lift / (hf - hr)
        h0 = hr + (ul + u0 * (1.0 - ul)) * (hf - hr)
        rho = self.R_m + L
        s0 = rho / self.R_m * 0.5 * self.s_m - h0 * math.tan(self.alpha)
        s1 = s0 + (h0 - hr) * math.tan(self.alpha)
        t = np.asarray(t, float)
        h = hr + (h0 - hr) * (1.0 - t) ** 2
        s = (1.0 - t) ** 2 * s0 + 2 * t * (1.0 - t) * s1 + t**2 * (s1 + widening)
        z, R, _ = self.zr((h - hr) / (hf - hr), L)
        return _cyl_to_xyz(z, R, side * s / R + self.twist * L)

    def fillet(self, side: int, rows: int, nv: int, u0: float, widening: float, lift: float = 0.0):
        """Fillet grid (rows, nv, 3) from the flank junction (t = 0) to the root cone (t = 1) at
        the face stations of :meth:`flank` (:meth:`fillet_point`)."""
        t = np.linspace(0.0, 1.0, rows)
        L = np.linspace(-0.5 * self.b, 0.5 * self.b, nv)
        T, LL = np.meshgrid(t, L, indexing="ij")
        return self.fillet_point(T, u0, LL, side, widening, lift)

    def flanks(self, nu: int, nv: int, u0: float = 0.0, drive_side: int = 1, member: str = "pinion",
               lift: float = 0.0, u1: float = 1.0):
        """(drive, coast) FlankGrids on common projected nodes."""
        return (self.flank(drive_side, nu, nv, u0, member, "drive", lift, u1),
                self.flank(-drive_side, nu, nv, u0, member, "coast", lift, u1))
