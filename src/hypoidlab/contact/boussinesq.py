"""Half-space (Boussinesq) influence coefficients for the local contact deformation.

A uniform pressure p over the rectangle |x' − x_c| ≤ a, |y' − y_c| ≤ b on the surface of an
elastic half-space (E, ν) displaces the surface point (x, y) normally by (Love 1929; Johnson,
*Contact Mechanics*, 1985, §3.2, eqs. 3.20 and 3.25)

    u_z(x, y) = (1 − ν²)/(π E) · p · ∬ dx' dy' / √((x − x')² + (y − y')²).

The double integral has the closed primitive (Johnson eq. 3.25 written with corner sums)

    I = Σ_corners ± G(X, Y),   G(X, Y) = X asinh(Y/|X|) + Y asinh(X/|Y|),

with X = x' − x, Y = y' − y at the four corners (signs + for (x2, y2), (x1, y1), − for the
others). G is the form of X ln(Y + R) + Y ln(X + R) (R = √(X² + Y²)) from which the terms
X ln|X| and Y ln|Y|, which cancel in the corner sum, are removed; it is finite at X = 0 or Y = 0.

For two bodies in contact the normal approach of two surface points is the sum of both bodies'
displacements, so the combined compliance factor is

    K = (1 − ν1²)/(π E1) + (1 − ν2²)/(π E2)    (m²/N),

and the influence coefficient of a cell of total force 1 N is C_ij = K · I_ij / (dx_j dy_j) (m/N).
Hertz's point-contact solution (Johnson §4.2, eqs. 4.22–4.23) checks the discretisation in the
tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def compliance_factor(E1: float, nu1: float, E2: float = np.inf, nu2: float = 0.0) -> float:
    """K = (1 − ν1²)/(π E1) + (1 − ν2²)/(π E2) (m²/N); ``E2 = inf`` gives one body alone."""
    for name, E in (("E1", E1), ("E2", E2)):
        if not E > 0:
            raise ValueError(f"compliance_factor: {name} must be > 0 Pa, got {E}")
    for name, nu in (("nu1", nu1), ("nu2", nu2)):
        if not -1.0 < nu < 0.5:
            raise ValueError(f"compliance_factor: {name} must be in (−1, 0.5), got {nu}")
    k = (1.0 - nu1**2) / (np.pi * E1)
    if np.isfinite(E2):
        k += (1.0 - nu2**2) / (np.pi * E2)
    return float(k)


def _primitive(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """G(X, Y) = X asinh(Y/|X|) + Y asinh(X/|Y|), zero terms where X = 0 or Y = 0."""
    ax, ay = np.abs(X), np.abs(Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        g1 = np.where(ax > 0, X * np.arcsinh(Y / np.where(ax > 0, ax, 1.0)), 0.0)
        g2 = np.where(ay > 0, Y * np.arcsinh(X / np.where(ay > 0, ay, 1.0)), 0.0)
    return g1 + g2


def rectangle_integral(x, y, xc, yc, dx, dy) -> np.ndarray:
    """∬ over the rectangle (centre xc, yc; sides dx, dy) of 1/|r − r'| dA' at points (x, y) (m).

    Arguments broadcast against each other.
    """
    x, y, xc, yc, dx, dy = np.broadcast_arrays(*(np.asarray(a, dtype=float)
                                                 for a in (x, y, xc, yc, dx, dy)))
    x1, x2 = xc - 0.5 * dx - x, xc + 0.5 * dx - x
    y1, y2 = yc - 0.5 * dy - y, yc + 0.5 * dy - y
    return _primitive(x2, y2) - _primitive(x1, y2) - _primitive(x2, y1) + _primitive(x1, y1)



def patch_mean_integral(x, y, dx, dy, xs, ys, dxs, dys, order: int) -> np.ndarray:
    """Mean over the receiving rectangle (centre x, y; sides dx, dy) of :func:`rectangle_integral`
    of the source rectangle (xs, ys; dxs, dys), by ``order`` × ``order`` Gauss–Legendre points.

    Used for patch-averaged (load and read-out over the same cells) half-space influence numbers.
    """
    g, w = np.polynomial.legendre.leggauss(order)
    acc = np.zeros(np.broadcast(x, xs).shape)
    for ga, wa in zip(g, w):
        for gb, wb in zip(g, w):
            acc += 0.25 * wa * wb * rectangle_integral(x + 0.5 * ga * dx, y + 0.5 * gb * dy,
                                                       xs, ys, dxs, dys)
    return acc

def influence_matrix(xi, yi, xj, yj, dx, dy, E1: float, nu1: float, E2: float = np.inf,
                     nu2: float = 0.0) -> np.ndarray:
    """Normal surface displacement at points i per unit total force on rectangular cells j (m/N).

    ``xi, yi`` (m): receiving points (n_i,); ``xj, yj`` (m): cell centres (n_j,); ``dx, dy``
    (m): cell sides (scalars or (n_j,)), in local tangent-plane coordinates. Each cell carries a
    uniform pressure of total force 1 N. Returns C (n_i, n_j) = K I_ij / (dx_j dy_j) with K of
    :func:`compliance_factor` (both bodies when E2 is finite, one body for E2 = inf).
    """
    xi, yi = np.asarray(xi, float).ravel(), np.asarray(yi, float).ravel()
    xj, yj = np.asarray(xj, float).ravel(), np.asarray(yj, float).ravel()
    dx = np.broadcast_to(np.asarray(dx, float), xj.shape)
    dy = np.broadcast_to(np.asarray(dy, float), xj.shape)
    if np.any(dx <= 0) or np.any(dy <= 0):
        raise ValueError("influence_matrix: cell sides dx, dy must be > 0 m")
    k = compliance_factor(E1, nu1, E2, nu2)
    integral = rectangle_integral(xi[:, None], yi[:, None], xj[None, :], yj[None, :],
                                  dx[None, :], dy[None, :])
    return k * integral / (dx * dy)[None, :]


#: Gauss–Legendre order per direction used to average the displacement over a receiving patch.
PATCH_GAUSS_ORDER = 8


def patch_matrix(xc, yc, dx, dy, E1: float, nu1: float, E2: float = np.inf, nu2: float = 0.0,
                 order: int = PATCH_GAUSS_ORDER, near: float = 3.0) -> np.ndarray:
    """Patch-to-patch half-space compliance (m/N) of rectangles in one plane with parallel sides
    (centres ``xc, yc``, sides ``dx, dy``, all (n,)): :func:`patch_matrix_offsets` of the centre
    offsets X_ij = xc_j − xc_i, Y_ij = yc_j − yc_i."""
    xc, yc = np.asarray(xc, float).ravel(), np.asarray(yc, float).ravel()
    return patch_matrix_offsets(xc[None, :] - xc[:, None], yc[None, :] - yc[:, None], dx, dy, E1, nu1,
                                E2, nu2, order, near)


def patch_matrix_offsets(X, Y, dx, dy, E1: float, nu1: float, E2: float = np.inf, nu2: float = 0.0,
                         order: int = PATCH_GAUSS_ORDER, near: float = 3.0) -> np.ndarray:
    """Patch-to-patch half-space compliance (m/N), symmetric.

    Entry (i, j) is the normal displacement averaged over rectangle i due to a uniform pressure
    of total force 1 N over rectangle j; ``X[i, j], Y[i, j]`` (n, n) is the centre of rectangle j
    relative to that of rectangle i in i's tangent frame, ``dx, dy`` (n,) the sides (rectangles
    with parallel sides). By Betti's reciprocal theorem the exact matrix is symmetric. The
    average over rectangle i is integrated with an ``order``×``order`` Gauss–Legendre rule of
    the closed-form displacement (continuous, so the rule converges) for pairs closer than 1.5
    times the larger patch size in both directions, with a 3×3 rule for pairs closer than
    ``near`` sizes (smooth integrand there); farther pairs take the displacement at the centre of
    rectangle i, whose relative difference from the average is of order (size/distance)²/24
    (< 0.5 % for square patches at near = 3). The result is symmetrised.
    """
    X, Y = np.asarray(X, float), np.asarray(Y, float)
    n = X.shape[0]
    dx = np.broadcast_to(np.asarray(dx, float), (n,))
    dy = np.broadcast_to(np.asarray(dy, float), (n,))
    if np.any(dx <= 0) or np.any(dy <= 0):
        raise ValueError("patch_matrix: patch sides dx, dy must be > 0 m")
    k = compliance_factor(E1, nu1, E2, nu2)
    out = rectangle_integral(0.0, 0.0, X, Y, dx[None, :], dy[None, :])
    gap_x = np.abs(X) / np.maximum(dx[:, None], dx[None, :])
    gap_y = np.abs(Y) / np.maximum(dy[:, None], dy[None, :])
    close = (gap_x < near) & (gap_y < near)
    touching = (gap_x < 1.5) & (gap_y < 1.5)
    # adjacent/overlapping pairs: order×order; the rest of the near ones: 3×3 (smooth integrand)
    for mask, n_gauss in ((touching, order), (close & ~touching, min(order, 3))):
        rows, cols = np.nonzero(mask)
        out[rows, cols] = patch_mean_integral(0.0, 0.0, dx[rows], dy[rows], X[rows, cols], Y[rows, cols],
                                              dx[cols], dy[cols], n_gauss)
    out *= k / (dx * dy)[None, :]
    return 0.5 * (out + out.T)


@dataclass(frozen=True)
class FlankCells:
    """The cells of a flank grid as rectangles on the half-space, per node (arrays (N,), node
    order = C order of the (nu, nv) grid, as in ``grid.position.reshape(-1, 3)``).

    ``s``: arc length along the profile (u direction) from the first row, on each face column;
    ``t``: arc length across the face (v direction) from the first column, on each row; ``ds``,
    ``dt``: the cell sides along u and v, half the distance between the neighbouring nodes on
    either side (one-sided at the edges); ``cos``, ``sin``: of the angle γ between the u and v
    grid lines at the node (γ = 90° on the spur flanks, 55–80° on face-milled hypoid flanks).

    Locally the grid is affine: a node j lies at (x, y) = (Δs + Δt cos γ, Δt sin γ) in the
    tangent frame of node i (e_s along u, e_t normal to it in the tangent plane, toward +v),
    Δs = s_j − s_i, Δt = t_j − t_i (:meth:`relative`). A cell, the parallelogram ds × dt with
    angle γ, is taken as the rectangle of the same area and profile side, ``width`` = ds along e_s
    by ``height`` = dt sin γ along e_t. For an orthogonal grid these are the developed
    coordinates (Δs, Δt) and the rectangles ds × dt."""

    s: np.ndarray
    t: np.ndarray
    ds: np.ndarray
    dt: np.ndarray
    cos: np.ndarray
    sin: np.ndarray

    @property
    def width(self) -> np.ndarray:
        return self.ds

    @property
    def height(self) -> np.ndarray:
        return self.dt * self.sin

    def relative(self, s0, t0, cos0, sin0, j):
        """(x, y) of the nodes ``j`` in the tangent frame of a point (s0, t0) with grid angle γ0
        (arguments broadcast)."""
        d_s, d_t = self.s[j] - s0, self.t[j] - t0
        return d_s + d_t * cos0, d_t * sin0

    def offsets(self, i, j):
        """(x, y) of the nodes ``j`` in the tangent frames of the nodes ``i`` (index arrays,
        broadcast)."""
        return self.relative(self.s[i], self.t[i], self.cos[i], self.sin[i], j)


def flank_cells(grid) -> FlankCells:
    """:class:`FlankCells` of a :class:`~hypoidlab.geometry.grid.FlankGrid`: the cells of the LTCA
    and of the FE load patches on the half-space."""
    pos = np.asarray(grid.position)
    du = np.linalg.norm(np.diff(pos, axis=0), axis=-1)  # (nu-1, nv)
    dv = np.linalg.norm(np.diff(pos, axis=1), axis=-1)  # (nu, nv-1)
    s = np.concatenate([np.zeros((1, pos.shape[1])), np.cumsum(du, axis=0)], axis=0)
    t = np.concatenate([np.zeros((pos.shape[0], 1)), np.cumsum(dv, axis=1)], axis=1)

    def sides(d, axis):
        pad = [(0, 0), (0, 0)]
        pad[axis] = (1, 0)
        lo = np.pad(d, pad)
        pad[axis] = (0, 1)
        hi = np.pad(d, pad)
        return 0.5 * (lo + hi)

    ru = np.gradient(pos, axis=0)
    rv = np.gradient(pos, axis=1)
    cos = np.einsum("ijk,ijk->ij", ru, rv) / (np.linalg.norm(ru, axis=-1) * np.linalg.norm(rv, axis=-1))
    cos = np.clip(cos, -1.0, 1.0)
    return FlankCells(s.ravel(), t.ravel(), sides(du, 0).ravel(), sides(dv, 1).ravel(), cos.ravel(),
                      np.sqrt(1.0 - cos**2).ravel())


def flank_influence(grid, E1: float, nu1: float, E2: float = np.inf, nu2: float = 0.0,
                    order: int = PATCH_GAUSS_ORDER) -> np.ndarray:
    """Half-space compliance between the cells of one flank grid (N×N, m/N, N = nu·nv).

    Cells of :func:`flank_cells` (node order = C order of the (nu, nv) grid); the entries are
    patch-to-patch averages (:func:`patch_matrix_offsets`). With both moduli this is the local
    contact compliance of a contacting pair; with E2 = inf, that of one member alone.
    """
    cells = flank_cells(grid)
    idx = np.arange(cells.s.size)
    X, Y = cells.offsets(idx[:, None], idx[None, :])
    return patch_matrix_offsets(X, Y, cells.width, cells.height, E1, nu1, E2, nu2, order)
