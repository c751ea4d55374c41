"""3-D finite-element compliance of a gear sector (scikit-fem), for the LTCA influence matrices.

Model (docs/compliance.md):

* **Mesh.** A sector of ``n_teeth`` (odd) teeth centred on tooth 0, plus the rim down to the
  bore. The transverse section is split into structured blocks: one annular *rim* block from the
  bore radius r_i to r_c = r_f − h_n (below the root circle) over the whole sector, and one
  *tooth* block per tooth between the arc r_c (one pitch wide) and the tooth outline. A tooth
  block's four sides are: the bottom arc, the two sides (radial segment at the space centre from
  r_c to r_f, then the outline root arc, trochoidal fillet and involute up to the tip corner —
  both at matched arc-length parameters), and the tip arc. Interior nodes come from transfinite
  (Coons) interpolation of the four sides, then Laplace-smoothed. The 2-D blocks are generated
  at twice the element resolution, so every node of the 27-node (triquadratic, isoparametric)
  hexahedra lies on the exact mapping, and extruded in z over the face width.
* **Material.** Linear isotropic elasticity, σ = λ tr(ε) I + 2 μ ε (small strain).
* **Supports.** All displacements are zero on the bore and on the two radial cut faces of the
  sector (the faces through the axis at ±n_teeth·π/z). The cut faces suppress the rotation of
  the gear body; the optional two-level correction adds C_whole gear − C_sector computed on a
  coarse mesh (whole gear clamped at the bore only).
* **Solve.** The stiffness matrix of the free DOF is factorised once — sparse Cholesky by MKL
  PARDISO (optional package ``pypardiso``, mtype 2) or LU by SuperLU
  (``scipy.sparse.linalg.splu``) — and the load cases are solved as right-hand-side blocks.

Element choice: trilinear hexahedra lock in bending; 27-node hexahedra (``ElementHex2``) are
used (the 8-node option exists for comparison).

Loads and readout (influence numbers): the unit load at flank node j is a uniform traction of
total force 1 N in the direction of the node's normal (into the material: the contact force of
the mating flank) over a fixed physical *patch* — the rectangle |s − s_j| ≤ a_s, |z − z_j| ≤ a_z
of the developed flank (s arc length along the transverse outline), clipped at the tip corner and
the face ends. The displacement "at node i along n_i" is read as the average of u·(−n_i) (into
the material) over the same patch of node i (on tooth o, rotated by 2πo/z), so the load and the
readout operators are the same matrix L and C[0] = Lᵀ K⁻¹ L is symmetric (Maxwell–Betti).

Near field: the patch response contains the local half-space deformation, which the LTCA adds
again (Boussinesq, both members, its own cells). The *bulk* compliance returned is therefore
C_bulk[0] = C_FE[0] − C_hs(patch), with C_hs the single-body half-space patch-to-patch
compliance of the same patches (:func:`hypoidlab.contact.boussinesq.patch_matrix`) in the
developed flank coordinates (s, z); the neighbour blocks (o ≠ 0) are FE responses alone.
G_body − G_half-space is regular at the load point, so C_bulk converges with mesh refinement
while a point-load FE self-compliance would grow without bound.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import xarray as xr
from scipy.interpolate import CubicSpline
from scipy.sparse.linalg import splu
from skfem import Basis, ElementHex1, ElementHex2, ElementVector, FacetBasis, MeshHex1, MeshHex2
from skfem.assembly import Dofs
from skfem.models.elasticity import lame_parameters

from . import boussinesq

#: skfem reference-hexahedron corner order (local X, Y, Z in {0, 1}); matches MeshHex1.
HEX_CORNERS = np.array([[0, 0, 0], [0, 0, 1], [0, 1, 0], [1, 0, 0],
                     [0, 1, 1], [1, 0, 1], [1, 1, 0], [1, 1, 1]])

ELEMENTS = {"hex27": ElementHex2, "hex8": ElementHex1}


# ----------------------------------------------------------------------------------------------
# structured block meshes
# ----------------------------------------------------------------------------------------------
@dataclass
class Block:
    """One structured 2-D block of the transverse section.

    ``points`` (2 n_rows + 1, 2 n_cols + 1, 2) m: node positions at twice the element resolution
    (the corner, mid-edge and centre nodes of the quadratic quadrilaterals); ``ids``
    (n_rows + 1, n_cols + 1): global 2-D numbers of the element corner nodes (shared corners of
    adjacent blocks carry the same number). Rows run along the block's local X, columns along Y;
    (X, Y, z) must be right-handed (checked).
    """

    points: np.ndarray
    ids: np.ndarray
    name: str = ""

    def __post_init__(self):
        nr, nc = self.ids.shape[0] - 1, self.ids.shape[1] - 1
        if nr < 1 or nc < 1 or self.points.shape != (2 * nr + 1, 2 * nc + 1, 2):
            raise ValueError(f"Block {self.name}: points {self.points.shape} do not match ids "
                             f"{self.ids.shape} (need (2r+1, 2c+1, 2))")


@dataclass
class HexMesh:
    """A quadratic hexahedral mesh extruded from blocks, with the block index of each element."""

    mesh: MeshHex2
    block: np.ndarray  # (n_elements,) block index
    row: np.ndarray  # (n_elements,) element row in its block
    col: np.ndarray  # (n_elements,) element column in its block
    layer: np.ndarray  # (n_elements,) element layer in z
    z: np.ndarray  # (2 n_layers + 1,) fine z levels (m)
    ids2d: list[np.ndarray] = field(default_factory=list)  # per block, 2-D corner ids
    n2d: int = 0  # number of 2-D corner nodes


def block_corner_points(blocks: Sequence[Block], what: str) -> np.ndarray:
    """(n, 2) corner points of the blocks' shared node numbering ``Block.ids``; ``what`` names the
    caller in the error raised when the numbering has gaps."""
    n2d = 1 + max(int(b.ids.max()) for b in blocks)
    p2d = np.full((n2d, 2), np.nan)
    for b in blocks:
        p2d[b.ids.ravel()] = b.points[::2, ::2].reshape(-1, 2)
    if np.isnan(p2d).any():
        raise ValueError(f"{what}: 2-D corner numbering has gaps")
    return p2d


def extrude_blocks(blocks: Sequence[Block], z_fine: np.ndarray) -> HexMesh:
    """27-node hexahedral mesh of ``blocks`` extruded over ``z_fine`` (2 n_layers + 1 levels)."""
    z_fine = np.asarray(z_fine, dtype=float)
    nl2 = z_fine.size - 1
    if nl2 < 2 or nl2 % 2 or np.any(np.diff(z_fine) <= 0):
        raise ValueError("extrude_blocks: z_fine must be increasing with 2 n_layers + 1 values")
    nl = nl2 // 2
    p2d = block_corner_points(blocks, "extrude_blocks")
    n2d = p2d.shape[0]
    p = np.concatenate([np.column_stack([p2d, np.full(n2d, z_fine[2 * k])]) for k in range(nl + 1)])
    t, eb, er, ec, el = [], [], [], [], []
    for bi, b in enumerate(blocks):
        nr, nc = b.ids.shape[0] - 1, b.ids.shape[1] - 1
        r, c, layer = np.meshgrid(np.arange(nr), np.arange(nc), np.arange(nl), indexing="ij")
        r, c, layer = r.ravel(), c.ravel(), layer.ravel()
        t.append(np.stack([b.ids[r + X, c + Y] + n2d * (layer + Z) for X, Y, Z in HEX_CORNERS]))
        eb.append(np.full(r.size, bi))
        er.append(r)
        ec.append(c)
        el.append(layer)
    t = np.concatenate(t, axis=1)
    eb, er, ec, el = (np.concatenate(a) for a in (eb, er, ec, el))
    mesh1 = MeshHex1(p.T, t)
    dofs = Dofs(mesh1, ElementHex2())
    ref = local_dof_positions()  # (27, 3) local positions of the 27 nodes, in halves
    doflocs = np.zeros((3, dofs.N))
    for j, (X, Y, Z) in enumerate(ref):
        xy = np.empty((t.shape[1], 2))
        for bi, b in enumerate(blocks):
            sel = eb == bi
            xy[sel] = b.points[2 * er[sel] + X, 2 * ec[sel] + Y]
        doflocs[:2, dofs.element_dofs[j]] = xy.T
        doflocs[2, dofs.element_dofs[j]] = z_fine[2 * el + Z]
    mesh = MeshHex2(doflocs, t)
    hm = HexMesh(mesh, eb, er, ec, el, z_fine, [b.ids for b in blocks], n2d)
    check_jacobian(mesh)
    return hm


def local_dof_positions() -> np.ndarray:
    """Positions (in half-element units, local X, Y, Z of :data:`HEX_CORNERS`) of the 27 nodes of
    ``ElementHex2`` in skfem's dof order, found by mapping its reference nodes through the unit
    cube whose corners are numbered as in :data:`HEX_CORNERS`."""
    cube = MeshHex1(HEX_CORNERS.T.astype(float), np.arange(8)[:, None])
    loc = cube._mapping().F(ElementHex2.doflocs.T)[:, 0, :].T
    return np.rint(2 * loc).astype(int)


def reference_orientation() -> float:
    cube = MeshHex1(HEX_CORNERS.T.astype(float), np.arange(8)[:, None])
    return float(np.sign(cube._mapping().detDF(np.full((3, 1), 0.5))[0, 0]))


def check_jacobian(mesh: MeshHex2) -> None:
    """Raise if the isoparametric map of any element is inverted or degenerate at a 3×3×3 Gauss
    point (det J of the sign of a right-handed unit cube required everywhere)."""
    mapping = mesh._mapping()
    g = np.polynomial.legendre.leggauss(3)[0] * 0.5 + 0.5
    X = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1)
    det = mapping.detDF(X) * reference_orientation()
    if np.any(det <= 0):
        bad = np.unique(np.nonzero(det <= 0)[0])
        raise ValueError(f"hexahedral mesh has {bad.size} inverted/degenerate elements "
                         f"(first: {bad[:5].tolist()}); refine or change the block layout")


def rectangle_block(length: float, height: float, n_length: int, n_height: int,
                    ids_offset: int = 0) -> Block:
    """Rectangular block [0, length] × [−height/2, height/2]: rows along x, columns along y."""
    x = np.linspace(0.0, length, 2 * n_length + 1)
    y = np.linspace(-0.5 * height, 0.5 * height, 2 * n_height + 1)
    pts = np.stack(np.meshgrid(x, y, indexing="ij"), axis=-1)
    ids = ids_offset + np.arange((n_length + 1) * (n_height + 1)).reshape(n_length + 1, n_height + 1)
    return Block(pts, ids, "rectangle")


# ----------------------------------------------------------------------------------------------
# the gear sector
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class SectorSpec:
    """Element counts of the sector mesh (before ``refinement``) and its layout.

    ``thickness``: elements across a tooth (tooth block columns); ``height``: elements along each
    outline from the space centre to the tip corner; ``neck``: elements on the radial segment
    between r_c and r_f; ``rim``: radial elements from the bore to r_c; ``face``: elements over
    the face width; ``neck_depth``: r_f − r_c in modules; ``refinement``: factor applied to every
    count (rounded up); ``smoothing``: Laplace smoothing sweeps of the tooth blocks.
    """

    thickness: int = 4
    height: int = 10
    neck: int = 2
    rim: int = 4
    face: int = 8
    n_teeth: int = 3
    neck_depth: float = 1.0
    refinement: float = 1.0
    smoothing: int = 200

    def counts(self) -> dict[str, int]:
        f = self.refinement
        return {k: max(1, math.ceil(getattr(self, k) * f - 1e-9))
                for k in ("thickness", "height", "neck", "rim", "face")}


def _psi(xy: np.ndarray) -> np.ndarray:
    """Angle measured counter-clockwise from the body +y axis (rad)."""
    return np.arctan2(-xy[..., 0], xy[..., 1])


def _polar(r, psi) -> np.ndarray:
    return np.stack([-r * np.sin(psi), r * np.cos(psi)], axis=-1)


def _resample_polyline(curve: np.ndarray, n: int) -> np.ndarray:
    """``n`` points equally spaced in arc length along a C¹ cubic spline through ``curve``."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    spline = CubicSpline(s, curve, axis=0)
    dense = np.linspace(0.0, s[-1], 20 * len(curve))
    pd = spline(dense)
    sd = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pd, axis=0), axis=1))])
    return spline(np.interp(np.linspace(0.0, sd[-1], n), sd, dense))


def _coons(bottom, top, right, left) -> np.ndarray:
    """Transfinite interpolation; bottom/top (m,2) along s, right/left (n,2) along t."""
    n, m = right.shape[0], bottom.shape[0]
    t = np.linspace(0.0, 1.0, n)[:, None, None]
    s = np.linspace(0.0, 1.0, m)[None, :, None]
    B, T = bottom[None], top[None]
    Rt, Lt = right[:, None], left[:, None]
    return ((1 - s) * Rt + s * Lt + (1 - t) * B + t * T
            - (1 - s) * (1 - t) * bottom[0] - s * (1 - t) * bottom[-1]
            - (1 - s) * t * top[0] - s * t * top[-1])


def _smooth(points: np.ndarray, sweeps: int) -> np.ndarray:
    """Jacobi Laplace smoothing of the interior nodes (boundary nodes fixed)."""
    p = points.copy()
    for _ in range(sweeps):
        p[1:-1, 1:-1] = 0.25 * (p[2:, 1:-1] + p[:-2, 1:-1] + p[1:-1, 2:] + p[1:-1, :-2])
    return p


def _quad_area_ok(points: np.ndarray) -> bool:
    """All fine sub-quads of a block have positive orientation at all four corners."""
    def cross(a, b):
        return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]

    p00, p10, p01, p11 = points[:-1, :-1], points[1:, :-1], points[:-1, 1:], points[1:, 1:]
    return bool(np.all(cross(p10 - p00, p01 - p00) > 0) and np.all(cross(p11 - p10, p00 - p10) > 0)
                and np.all(cross(p01 - p11, p10 - p11) > 0) and np.all(cross(p00 - p01, p11 - p01) > 0))


def sector_blocks(left: np.ndarray, right: np.ndarray, z: int, bore_radius: float, module: float,
                  spec: SectorSpec) -> tuple[list[Block], dict]:
    """Transverse blocks (rim + one per tooth) of a sector of ``spec.n_teeth`` teeth.

    ``left``/``right``: outline of tooth 0 (body frame, m) from the space centre on the root
    circle to the tip corner (``hypoidlab.geometry.spur.tooth_outline``); any outline of that
    form works (tooth 0 symmetric about +y is not required, only left at ψ > 0, right at ψ < 0).
    ``spec.n_teeth == z`` meshes the whole gear (the rim and the first/last tooth blocks close
    on each other; no cut faces).
    Returns the blocks and a dict with the layout: ``teeth`` (tooth index of each tooth block),
    ``flank_rows`` (element rows of the outline on the tooth-block sides), ``r_c``, ``psi_cut``.
    """
    n = spec.counts()
    nt, nh, nn, nr = n["thickness"], n["height"], n["neck"], n["rim"]
    if spec.n_teeth < 1 or (spec.n_teeth % 2 == 0 and spec.n_teeth != z):
        raise ValueError(f"sector: n_teeth must be odd and >= 1 (or = z), got {spec.n_teeth}")
    if spec.n_teeth > z:
        raise ValueError(f"sector: n_teeth = {spec.n_teeth} exceeds the gear's {z} teeth")
    pitch = 2 * math.pi / z
    r_f = 0.5 * (np.hypot(*left[0]) + np.hypot(*right[0]))
    r_c = r_f - spec.neck_depth * module
    if not bore_radius < r_c - 1e-9:
        raise ValueError(f"sector: bore radius {bore_radius} m must be below r_c = r_f − "
                         f"neck_depth·m = {r_c} m")
    for name, curve, sign in (("left", left, 1.0), ("right", right, -1.0)):
        if abs(_psi(curve[0]) - sign * pitch / 2) > 1e-6 * pitch:
            raise ValueError(f"sector: {name} outline must start at the space centre ψ = "
                             f"{sign}·π/z, starts at ψ = {_psi(curve[0])}")
    # sides of the tooth block at fine resolution: neck segment then outline
    rn = np.linspace(r_c, r_f, 2 * nn + 1)
    side = {}
    for name, curve, sign in (("left", left, 1.0), ("right", right, -1.0)):
        neck = _polar(rn, np.full_like(rn, sign * pitch / 2))
        outl = _resample_polyline(np.asarray(curve, float), 2 * nh + 1)
        side[name] = np.concatenate([neck[:-1], outl], axis=0)
    psi_b = np.linspace(-pitch / 2, pitch / 2, 2 * nt + 1)
    bottom = _polar(np.full_like(psi_b, r_c), psi_b)
    tip_r = 0.5 * (np.hypot(*side["left"][-1]) + np.hypot(*side["right"][-1]))
    top = _polar(np.full_like(psi_b, tip_r),
                 np.linspace(_psi(side["right"][-1]), _psi(side["left"][-1]), 2 * nt + 1))
    top[0], top[-1] = side["right"][-1], side["left"][-1]
    tooth0 = _coons(bottom, top, side["right"], side["left"])
    if spec.smoothing:
        smoothed = _smooth(tooth0, spec.smoothing)
        if _quad_area_ok(smoothed):
            tooth0 = smoothed
    # rim: rows radial (bore → r_c), columns ccw angular over the sector
    half = spec.n_teeth * pitch / 2
    ncol = spec.n_teeth * nt
    teeth = list(range(-((spec.n_teeth - 1) // 2), spec.n_teeth // 2 + 1))
    rr = np.linspace(bore_radius, r_c, 2 * nr + 1)
    pp = np.linspace((teeth[0] - 0.5) * pitch, (teeth[-1] + 0.5) * pitch, 2 * ncol + 1)
    R, P = np.meshgrid(rr, pp, indexing="ij")
    rim_pts = _polar(R, P)
    full = spec.n_teeth == z  # the whole gear: the sector closes on itself, no cut faces
    if full:
        rim_ids = np.arange((nr + 1) * ncol).reshape(nr + 1, ncol)
        rim_ids = np.concatenate([rim_ids, rim_ids[:, :1]], axis=1)
    else:
        rim_ids = np.arange((nr + 1) * (ncol + 1)).reshape(nr + 1, ncol + 1)
    blocks = [Block(rim_pts, rim_ids, "rim")]
    next_id = int(rim_ids.max()) + 1
    rows = nn + nh
    prev_left = None
    for i, k in enumerate(teeth):
        ang = k * pitch
        c, s = math.cos(ang), math.sin(ang)
        pts = tooth0 @ np.array([[c, s], [-s, c]])
        ids = np.full((rows + 1, nt + 1), -1)
        ids[0] = rim_ids[-1, i * nt:(i + 1) * nt + 1]
        pts[0] = rim_pts[-1, 2 * i * nt:2 * (i + 1) * nt + 1]
        if prev_left is not None:  # shared neck segment with the previous tooth
            ids[1:nn + 1, 0] = prev_left
        if full and i == len(teeth) - 1:  # closes on the first tooth's neck
            ids[1:nn + 1, -1] = blocks[1].ids[1:nn + 1, 0]
        free = ids < 0
        ids[free] = next_id + np.arange(free.sum())
        next_id += int(free.sum())
        prev_left = ids[1:nn + 1, -1]
        blocks.append(Block(pts, ids, f"tooth{k}"))
    layout = {"teeth": teeth, "flank_rows": (nn, nn + nh), "r_c": r_c, "r_f": r_f,
              "psi_cut": None if full else half, "counts": n, "tip_radius": tip_r, "full": full}
    return blocks, layout


# ----------------------------------------------------------------------------------------------
# stiffness, supports, solve
# ----------------------------------------------------------------------------------------------
@dataclass
class ElasticModel:
    """Assembled and factorised linear elastic FE model."""

    hexmesh: HexMesh
    basis: Basis  # scalar basis; vector DOF 3 d + c = component c of scalar DOF d
    element: str
    free: np.ndarray  # free DOF numbers
    lu: object  # factor of K[free][:, free] (SuperLU or a factorised PyPardisoSolver)
    ndof: int
    timing: dict
    solver: str = "superlu"
    matrix: sp.csr_matrix | None = None  # K[free][:, free] upper triangle (pardiso only)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        """Displacements (ndof, m) for loads ``rhs`` (ndof, m) in one block solve."""
        rhs = np.asarray(rhs)
        out = np.zeros((self.ndof, rhs.shape[1]))
        if self.solver == "pardiso":  # PARDISO takes column-major right-hand sides: gather into one
            b = np.take(rhs, self.free, axis=0, out=np.empty((self.free.size, rhs.shape[1]), order="F"))
            out[self.free] = self.lu.solve(self.matrix, b).reshape(b.shape)
        else:
            out[self.free] = self.lu.solve(np.ascontiguousarray(rhs[self.free]))
        return out


def elasticity_matrix(basis: Basis, E: float, nu: float, chunk: int = 1024) -> sp.csr_matrix:
    """Global stiffness matrix of linear isotropic elasticity (N/m) on the vector field whose
    components use the scalar ``basis``; DOF 3 d + c is component c of scalar DOF d (the
    numbering of skfem's ``ElementVector``).

    K_(a i)(b j) = ∫ [λ ∂_i N_a ∂_j N_b + μ (δ_ij ∇N_a·∇N_b + ∂_j N_a ∂_i N_b)] dV
    (the weak form of σ = λ tr ε I + 2 μ ε, e.g. Hughes, *The Finite Element Method*, 2000,
    §2.7), with λ = Eν/((1+ν)(1−2ν)), μ = E/(2(1+ν)). It equals skfem's
    ``asm(linear_elasticity(λ, μ), vector_basis)`` (checked in the tests) but is computed with
    vectorised element kernels from the shape-function gradients at the quadrature points,
    which is much faster than skfem's generic form loop for 81-DOF elements.
    """
    lam, mu = lame_parameters(E, nu)
    na = basis.Nbfun
    n = 3 * basis.N
    idx = np.arange(3)
    K = sp.csr_matrix((n, n))
    ne_all = basis.element_dofs.shape[1]
    for e0 in range(0, ne_all, chunk):  # element chunks bound the memory of the dense kernels
        sel = slice(e0, min(ne_all, e0 + chunk))
        G = np.stack([basis.basis[a][0].grad[:, sel] for a in range(na)], axis=0)  # (na, 3, ne, nq)
        G = np.transpose(G, (2, 3, 0, 1))  # (ne, nq, na, 3)
        Gw = G * basis.dx[sel][..., None, None]
        t1 = np.einsum("eqai,eqbj->eaibj", Gw, G, optimize=True)  # (ne, na, 3, nb, 3)
        lap = np.einsum("eaibi->eab", t1)
        ke = lam * t1 + mu * np.transpose(t1, (0, 1, 4, 3, 2))
        ke[:, :, idx, :, idx] += mu * lap[None]
        ne = ke.shape[0]
        ke = ke.reshape(ne, 3 * na, 3 * na)
        dofs = (3 * basis.element_dofs.T[sel][:, :, None] + idx[None, None, :]).reshape(ne, 3 * na)
        rows = np.repeat(dofs[:, :, None], 3 * na, axis=2)
        cols = np.repeat(dofs[:, None, :], 3 * na, axis=1)
        K = K + sp.coo_matrix((ke.ravel(), (rows.ravel(), cols.ravel())), shape=(n, n)).tocsr()
    return 0.5 * (K + K.T)


def _locate_mkl() -> None:
    """Point pypardiso at the MKL runtime of this environment (its own search walks the whole
    environment tree, seconds per solver instance)."""
    import glob
    import os
    import sys

    if "PYPARDISO_MKL_RT" not in os.environ:
        found = sorted(glob.glob(os.path.join(sys.prefix, "lib", "libmkl_rt.so*")), key=len)
        if found:
            os.environ["PYPARDISO_MKL_RT"] = found[0]


def available_solver(solver: str = "auto") -> str:
    """``"pardiso"`` (MKL PARDISO, sparse Cholesky for SPD, through the optional ``pypardiso``)
    or ``"superlu"`` (scipy); ``"auto"`` takes PARDISO when it is installed."""
    if solver not in ("auto", "pardiso", "superlu"):
        raise ValueError(f"solver must be 'auto', 'pardiso' or 'superlu', got {solver!r}")
    if solver == "superlu":
        return solver
    _locate_mkl()
    try:
        import pypardiso  # noqa: F401
    except ImportError:
        if solver == "pardiso":
            raise ValueError("solver 'pardiso' needs the optional package pypardiso") from None
        return "superlu"
    return "pardiso"


def elastic_model(hexmesh: HexMesh, E: float, nu: float, clamped_facets: np.ndarray,
                  element: str = "hex27", solver: str = "auto") -> ElasticModel:
    """Assemble K (linear isotropic elasticity), clamp the DOF of ``clamped_facets``, factorise
    once (PARDISO sparse Cholesky, mtype 2, or SuperLU LU)."""
    if not (np.isfinite(E) and E > 0):
        raise ValueError(f"elastic model: Young's modulus E must be a finite value > 0 Pa, got {E}")
    if not -1.0 < nu < 0.5:
        raise ValueError(f"elastic model: Poisson's ratio nu must lie in (-1, 0.5), got {nu}")
    solver = available_solver(solver)
    if element not in ELEMENTS:
        raise ValueError(f"element must be one of {sorted(ELEMENTS)}, got {element!r}")
    t0 = time.perf_counter()
    basis = Basis(hexmesh.mesh, ELEMENTS[element](), intorder=4)
    K = elasticity_matrix(basis, E, nu)
    t1 = time.perf_counter()
    fixed_scalar = basis.get_dofs(clamped_facets).all()
    fixed = (3 * fixed_scalar[:, None] + np.arange(3)[None, :]).ravel()
    free = np.setdiff1d(np.arange(3 * basis.N), fixed)
    Kff = K[free][:, free]
    upper = None
    if solver == "pardiso":
        import pypardiso

        upper = sp.triu(Kff, format="csr")
        lu = pypardiso.PyPardisoSolver(mtype=2)
        lu.factorize(upper)
        lu.set_iparm(8, 0)  # no iterative refinement: Cholesky of SPD K is backward stable
    else:
        lu = splu(Kff.tocsc(), permc_spec="MMD_AT_PLUS_A")
    t2 = time.perf_counter()
    return ElasticModel(hexmesh, basis, element, free, lu, 3 * basis.N,
                        {"assembly": t1 - t0, "factorisation": t2 - t1}, solver, upper)


def facet_load_operators(fb, ndof: int) -> list[sp.csr_matrix]:
    """Consistent nodal loads of point forces at the quadrature points of a vector FacetBasis
    ``fb``: one sparse (ndof, nq) matrix per direction c with S_c[a, q] = φ_a,c(x_q) w_q (the
    weight w_q being the facet measure dA or ds of point q)."""
    nf, nq = fb.dx.shape
    dim = int(np.asarray(fb.basis[0][0]).shape[0])
    cols = np.arange(nf * nq).reshape(nf, nq).ravel()
    S = []
    for c in range(dim):
        rows_, cols_, data = [], [], []
        for i in range(fb.Nbfun):
            val = np.asarray(fb.basis[i][0])[c]  # (nf, nq)
            if not np.any(val):
                continue
            rows_.append(np.repeat(fb.element_dofs[i][:, None], nq, axis=1).ravel())
            cols_.append(cols)
            data.append((val * fb.dx).ravel())
        S.append(sp.csr_matrix((np.concatenate(data), (np.concatenate(rows_), np.concatenate(cols_))),
                               shape=(ndof, nf * nq)))
    return S


@dataclass
class FacetQuadrature:
    """Quadrature of traction loads on a set of facets (:func:`facet_quadrature`)."""

    S: list  # three sparse (ndof, nq): S_c[a, q] = φ_a,c(x_q) dA_q, the load of a point force e_c at x_q
    x: np.ndarray  # (nq, 3) m, the points
    dA: np.ndarray  # (nq,) m², the weights
    tiles: np.ndarray  # (2, 2, nq, 3) m, the tile of every point (facet_tiles)

    def operator(self, W, normals) -> sp.csr_matrix:
        """Load/readout operator L (ndof, N) of tractions along −n_j (into the material, ``normals``
        (N, 3)) with the weights W (nq, N) of :func:`patch_weights` (Σ_q W_qj dA_q = 1): column j
        is the consistent nodal load Σ_q W_qj dA_q φ(x_q)·(−n_j)."""
        W = sp.csr_matrix(W)
        return sp.csr_matrix(sum(self.S[c] @ W.multiply(-normals[:, c][None]).tocsr() for c in range(3)))


def facet_quadrature(model: ElasticModel, facets: np.ndarray, intorder: int = 8) -> FacetQuadrature:
    """Quadrature of the traction load on ``facets`` (tensor Gauss rule exact to ``intorder``):
    the consistent nodal loads of point forces at the points (:func:`facet_load_operators`), the
    points, the weights and the tiles (:func:`facet_tiles`)."""
    fb = FacetBasis(model.hexmesh.mesh, ElementVector(ELEMENTS[model.element]()), facets=facets,
                    intorder=intorder)
    xq = np.asarray(fb.global_coordinates()).reshape(3, -1).T
    return FacetQuadrature(facet_load_operators(fb, model.ndof), xq, fb.dx.ravel(), facet_tiles(fb))


def facet_tiles(fb, eps: float = 0.25) -> np.ndarray:
    """The tile of every point of a tensor Gauss rule on quadrilateral facets, (2, 2, nq, 3) m.

    The 1-D rules whose product is the tensor rule split each reference side at the cumulative
    weights, c_{i−1} ≤ ξ_i ≤ c_i (w_i = c_i − c_{i−1}); the tiles [c_{i−1}, c_i] × [c_{j−1}, c_j]
    cover the facet and each has its point's weight as area. Mapped with the facet tangents T_k
    at the point (central differences of step ``eps`` on the reference square: exact for the
    polynomial facet maps of Lagrange hexahedra, which are at most quadratic in each coordinate), tile q spans
    x_q + Σ_k τ_k T_k with τ_k ∈ [c_{k,lo} − ξ_k, c_{k,hi} − ξ_k]; returned are the vectors
    ``tiles[k, 0]`` = (c_{k,lo} − ξ_k) T_k and ``tiles[k, 1]`` = (c_{k,hi} − ξ_k) T_k."""
    X = np.asarray(fb.X, float)
    W = np.asarray(fb.W, float)
    if not (abs(W.sum() - 1.0) < 1e-12 and X.min() > 0.0 and X.max() < 1.0):
        raise ValueError("facet_tiles: expects a Gauss rule on the unit reference square")
    out = np.empty((X.shape[0], 2, fb.find.size * X.shape[1], 3))
    for k in range(X.shape[0]):
        step = np.zeros_like(X)
        step[k] = eps
        T = (np.asarray(fb.mapping.G(X + step, find=fb.find))
             - np.asarray(fb.mapping.G(X - step, find=fb.find))) / (2 * eps)  # (3, nf, nq)
        _, which = np.unique(np.round(X[k], 12), return_inverse=True)
        w1 = np.bincount(which, weights=W)  # 1-D weights (the other direction's sum to 1)
        hi = np.cumsum(w1)
        lo = hi - w1
        for e, c in enumerate((lo, hi)):
            out[k, e] = (T * (c[which] - X[k])[None, None, :]).reshape(3, -1).T
    return out


def tile_extent(coordinate, x: np.ndarray, tiles: np.ndarray):
    """(c, lo, hi): a patch coordinate c = ``coordinate(x)`` of the points x (nq, 3) and its
    offsets over each point's tile (:func:`facet_tiles`), from its values at the ends of the tile
    sides: the tile spans c + [lo, hi] (bounding box, first order in the tile)."""
    c0 = coordinate(x)
    lo = hi = 0.0
    for side in tiles:
        d = [coordinate(x + v) - c0 for v in side]
        lo = lo + np.minimum(*d)
        hi = hi + np.maximum(*d)
    return c0, lo, hi


def patch_weights(s, t, s_tile, t_tile, bounds, dA, cut=None):
    """Load/readout weights W (nq, N) of unit uniform tractions over patch rectangles, and the
    patch areas (N,) that the quadrature sees.

    ``s``, ``t`` (nq, N), or broadcastable: the patch coordinates of the quadrature points;
    ``s_tile``, ``t_tile`` = (lo, hi) offsets of the coordinates over each point's tile
    (:func:`tile_extent`); ``bounds`` = (s_lo, s_hi, t_lo, t_hi) (N,) the rectangles; ``dA``
    (nq,) the weights. A point counts with the share of its tile inside the rectangle (per
    direction, the overlap of the tile's extent with the bounds), not with a 0/1
    point-in-rectangle test: the patch area Σ f dA is then exact for edges along the tile sides,
    and second order otherwise, where the 0/1 count was first order (patches two or three points
    across saw 0.6–1.4 times their area). The share of a tile that a patch edge divides still
    acts at the tile's point. ``cut`` = four (N,) bool masks: sides where the rectangle was
    clipped at the flank's boundary; the facets end there, so a point on the inside counts with
    its whole tile (0/1 test on the point)."""
    s_lo, s_hi, t_lo, t_hi = bounds
    cut = (False, False, False, False) if cut is None else cut
    inf = np.inf

    def share(c, ext, lo, hi, cut_lo, cut_hi):
        a, b = c + ext[0], c + ext[1]
        lo_, hi_ = np.where(cut_lo, -inf, lo), np.where(cut_hi, inf, hi)
        first, last = np.maximum(a, lo_), np.minimum(b, hi_)
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(b > a, np.clip((last - first) / (b - a), 0.0, 1.0),
                            (c >= lo_) & (c <= hi_))  # a tile without extent: its point decides
        return frac * ((c >= np.where(cut_lo, lo, -inf)) & (c <= np.where(cut_hi, hi, inf)))

    f = share(s, s_tile, s_lo, s_hi, cut[0], cut[1]) * share(t, t_tile, t_lo, t_hi, cut[2], cut[3])
    area = (f * np.asarray(dA)[:, None]).sum(axis=0)
    if np.any(area <= 0):
        raise ValueError("flank patches too small for the facet quadrature: increase the patch size "
                         "or refine the mesh")
    return f / area[None], area


def boundary_facets_where(mesh, predicate) -> np.ndarray:
    """Boundary facets whose corner nodes all satisfy ``predicate(p (3, n)) -> bool (n,)``."""
    bf = mesh.boundary_facets()
    ok = predicate(mesh.p[:, mesh.facets[:, bf].ravel()]).reshape(mesh.facets.shape[0], -1)
    return bf[ok.all(axis=0)]


def facets_by_nodes(mesh, corner_sets: np.ndarray) -> np.ndarray:
    """Facet numbers of quadrilaterals given by their corner node numbers (n, 4), in that order."""
    key = {tuple(sorted(f)): i for i, f in enumerate(mesh.facets.T.tolist())}
    try:
        return np.array([key[tuple(sorted(c))] for c in np.asarray(corner_sets).tolist()])
    except KeyError as exc:
        raise ValueError(f"facet with corners {exc} not in the mesh") from exc


# ----------------------------------------------------------------------------------------------
# the sector model and the flank influence numbers
# ----------------------------------------------------------------------------------------------
@dataclass
class SectorModel:
    model: ElasticModel
    layout: dict
    z: int
    face_width: float
    left: np.ndarray  # outline of tooth 0 (loaded side)


def sector_model(left: np.ndarray, right: np.ndarray, z: int, face_width: float, bore_radius: float,
                 module: float, E: float, nu: float, spec: SectorSpec = SectorSpec(),
                 element: str = "hex27", solver: str = "auto",
                 clamp_cut_faces: bool = True) -> SectorModel:
    """Mesh, assemble, clamp (the bore, and the radial cut faces unless ``clamp_cut_faces`` is
    false) and factorise a gear sector."""
    t0 = time.perf_counter()
    blocks, layout = sector_blocks(left, right, z, bore_radius, module, spec)
    nz = spec.counts()["face"]
    hm = extrude_blocks(blocks, np.linspace(-0.5 * face_width, 0.5 * face_width, 2 * nz + 1))
    t_mesh = time.perf_counter() - t0
    tol = 1e-7 * bore_radius + 1e-12
    psi_cut = layout["psi_cut"]

    def clamped(p):
        r = np.hypot(p[0], p[1])
        psi = np.arctan2(-p[0], p[1])
        bore = np.abs(r - bore_radius) < tol
        if not clamp_cut_faces or psi_cut is None:
            return bore
        return bore | (np.abs(np.abs(psi) - psi_cut) < 1e-7)

    facets = boundary_facets_where(hm.mesh, clamped)
    model = elastic_model(hm, E, nu, facets, element, solver)
    model.timing["mesh"] = t_mesh
    return SectorModel(model, layout, z, face_width, np.asarray(left, float))


def project_arclength(points: np.ndarray, curve: np.ndarray, return_distance: bool = False):
    """Arc-length coordinate along the polyline ``curve`` of the nearest point to each point."""
    a, b = curve[:-1], curve[1:]
    seg = b - a
    L = np.linalg.norm(seg, axis=1)
    s0 = np.concatenate([[0.0], np.cumsum(L)])
    d = points[:, None, :] - a[None]
    tt = np.clip((d * seg[None]).sum(-1) / (L**2)[None], 0.0, 1.0)
    foot = a[None] + tt[..., None] * seg[None]
    dist = np.linalg.norm(points[:, None, :] - foot, axis=-1)
    k = np.argmin(dist, axis=1)
    rows = np.arange(points.shape[0])
    s = s0[k] + tt[rows, k] * L[k]
    return (s, dist[rows, k]) if return_distance else s


def _check_grid_on_outline(grid, left: np.ndarray) -> np.ndarray:
    """Developed profile coordinate of the grid nodes; raise if they are off the left outline."""
    pos = grid.position.reshape(-1, 3)
    s, off = project_arclength(pos[:, :2], np.asarray(left, float), return_distance=True)
    scale = float(np.hypot(*left[-1]))
    if off.max() > 1e-3 * scale:  # polyline chord error is far below this
        raise ValueError(f"flank grid is not on the left (loaded) outline of tooth 0: a node lies "
                         f"{off.max():.3g} m from it (grid member {grid.member!r}, side {grid.side!r})")
    return s


def _flank_facets(sm: SectorModel, tooth: int) -> np.ndarray:
    """Facets of the loaded (left, ψ > 0) outline of a tooth, rows of the outline × layers."""
    hm = sm.model.hexmesh
    bi = 1 + sm.layout["teeth"].index(tooth)
    r0, r1 = sm.layout["flank_rows"]
    ids = hm.ids2d[bi]
    nl = (hm.z.size - 1) // 2
    rows, layers = np.meshgrid(np.arange(r0, r1), np.arange(nl), indexing="ij")
    rows, layers = rows.ravel(), layers.ravel()
    col = ids.shape[1] - 1
    corners = np.stack([ids[rows, col] + hm.n2d * layers, ids[rows + 1, col] + hm.n2d * layers,
                        ids[rows, col] + hm.n2d * (layers + 1),
                        ids[rows + 1, col] + hm.n2d * (layers + 1)], axis=1)
    return facets_by_nodes(hm.mesh, corners)


def _patches(s_node, z_node, s_max, half_b, a_s, a_z):
    """Clipped patch rectangles (centres and sides) in developed flank coordinates (s, z)."""
    s_lo, s_hi = np.maximum(s_node - a_s, 0.0), np.minimum(s_node + a_s, s_max)
    z_lo, z_hi = np.maximum(z_node - a_z, -half_b), np.minimum(z_node + a_z, half_b)
    return 0.5 * (s_lo + s_hi), 0.5 * (z_lo + z_hi), s_hi - s_lo, z_hi - z_lo


@dataclass
class BulkCompliance:
    """Bulk (FE, near field removed) influence numbers of one member's flank grid.

    ``matrix`` (n_offsets, N, N) m/N: C[o, i, j] = normal displacement (along n_i, positive into
    the material) of node i of tooth ``offsets[o]`` due to a unit normal load at node j of
    tooth 0; nodes in C order of the grid (``grid.position.reshape(-1, 3)``). For offset 0 the
    single-body half-space patch compliance ``halfspace`` (N, N) has been subtracted.
    """

    matrix: np.ndarray
    offsets: np.ndarray
    halfspace: np.ndarray
    dof: int
    n_elements: int
    timing: dict
    grid_shape: tuple[int, int]
    patch: tuple[float, float]
    element: str = "hex27"
    member: str = "pinion"

    @property
    def total(self) -> np.ndarray:
        """C_FE of the patch loads (bulk + half-space of the centre tooth), m/N."""
        out = self.matrix.copy()
        out[list(self.offsets).index(0)] += self.halfspace
        return out

    def block(self, offset: int) -> np.ndarray:
        return self.matrix[list(self.offsets).index(offset)]

    def to_dataset(self, prefix: str = "") -> xr.Dataset:
        """Variables ``{prefix}bulk_compliance`` (offset, node_i, node_j) etc., SI units."""
        o, ni, nj = f"{prefix}offset", f"{prefix}node_i", f"{prefix}node_j"
        attrs = {"element": self.element, "member": self.member, "grid_nu": self.grid_shape[0],
                 "grid_nv": self.grid_shape[1], "dof": self.dof, "n_elements": self.n_elements}
        ds = xr.Dataset(
            {
                f"{prefix}bulk_compliance": ((o, ni, nj), self.matrix, {
                    "units": "m N-1", "long_name": "bulk FE compliance, near field removed: normal "
                    "displacement of node i of tooth offset per unit normal load at node j of tooth 0",
                    **attrs}),
                f"{prefix}halfspace_compliance": ((ni, nj), self.halfspace, {
                    "units": "m N-1", "long_name": "single-body half-space patch compliance "
                    "subtracted from the centre-tooth FE block"}),
                f"{prefix}patch_half_width": ((f"{prefix}patch_dim",), np.asarray(self.patch), {
                    "units": "m", "long_name": "load/readout patch half widths (profile, face)"}),
                f"{prefix}fe_dof": ((), self.dof, {"units": "1", "long_name": "FE degrees of freedom"}),
                f"{prefix}fe_elements": ((), self.n_elements, {"units": "1",
                                                                "long_name": "FE hexahedra"}),
            },
            coords={o: (o, np.asarray(self.offsets), {"units": "1",
                                                      "long_name": "tooth offset from tooth 0"}),
                    ni: (ni, np.arange(self.matrix.shape[1]), {"units": "1",
                                                               "long_name": "flank node (response)"}),
                    nj: (nj, np.arange(self.matrix.shape[2]), {"units": "1",
                                                               "long_name": "flank node (load)"})},
        )
        for k, v in self.timing.items():
            if isinstance(v, float):
                ds[f"{prefix}time_{k}"] = xr.Variable((), v, {"units": "s",
                                                              "long_name": f"wall time: {k}"})
        return ds

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, prefix: str = "") -> BulkCompliance:
        var = ds[f"{prefix}bulk_compliance"]
        timing = {name[len(prefix) + 5:]: float(ds[name]) for name in ds.data_vars
                  if name.startswith(f"{prefix}time_")}
        return cls(var.values, ds[f"{prefix}offset"].values, ds[f"{prefix}halfspace_compliance"].values,
                   int(var.attrs["dof"]), int(var.attrs["n_elements"]), timing,
                   (int(var.attrs["grid_nu"]), int(var.attrs["grid_nv"])),
                   tuple(float(v) for v in ds[f"{prefix}patch_half_width"].values),
                   str(var.attrs["element"]), str(var.attrs["member"]))


def flank_operator(sm: SectorModel, grid, tooth: int, a_s: float, a_z: float, intorder: int = 8):
    """Load/readout operator L (ndof, N) of the grid patches on ``tooth`` (grid rotated there).

    Column j is the consistent nodal load of a uniform traction of total 1 N along −n_j (into
    the material) over patch j; u·(−n_j) averaged over the patch = L[:, j]·U. Also returns the
    clipped patch rectangles (centres, sides) in developed coordinates.
    """
    facets = _flank_facets(sm, tooth)
    quad = facet_quadrature(sm.model, facets, intorder)
    ang = -2 * math.pi * tooth / sm.z
    c, s = math.cos(ang), math.sin(ang)
    back = np.array([[c, s], [-s, c]])  # back to tooth 0
    # the points and their tiles in the developed coordinates (s along the outline, z)
    def developed_s(x):
        return project_arclength(x[:, :2] @ back, sm.left)

    sq, s_lo_q, s_hi_q = tile_extent(developed_s, quad.x, quad.tiles)
    zq, z_lo_q, z_hi_q = tile_extent(lambda x: x[:, 2], quad.x, quad.tiles)
    pos = grid.position.reshape(-1, 3)
    nrm = grid.normal.reshape(-1, 3)
    sn = _check_grid_on_outline(grid, sm.left)
    s_max = float(np.sum(np.linalg.norm(np.diff(sm.left, axis=0), axis=1)))
    # the rectangles unclipped: the flank facets end at the tip and at the face ends, where the
    # clipped rectangles of the near-field removal (_patches) end
    W, _ = patch_weights(sq[:, None], zq[:, None], (s_lo_q[:, None], s_hi_q[:, None]),
                         (z_lo_q[:, None], z_hi_q[:, None]),
                         (sn - a_s, sn + a_s, pos[:, 2] - a_z, pos[:, 2] + a_z), quad.dA)
    cb, sb = math.cos(-ang), math.sin(-ang)
    nrot = np.column_stack([cb * nrm[:, 0] - sb * nrm[:, 1], sb * nrm[:, 0] + cb * nrm[:, 1], nrm[:, 2]])
    L = quad.operator(W, nrot)
    return L, _patches(sn, pos[:, 2], s_max, 0.5 * sm.face_width, a_s, a_z)


def block_influence(operator, solve, offsets, chunk: int, say=None):
    """FE influence blocks C[o] = L_oᵀ K⁻¹ L_0 (m/N) for the tooth ``offsets``.

    ``operator(o)`` returns (L_o, patches): the load/read-out operator of the flank of tooth
    offset o (DOF × flank nodes) and the load patches; ``solve(F)`` returns K⁻¹ F for a dense
    block of right-hand sides. The load cases (columns of L_0) are solved in blocks of ``chunk``
    so the dense displacements never exceed DOF × chunk. Returns (C, patches of tooth 0, solve
    time, the rest of the time) in s."""
    say = say or (lambda i, msg: None)
    t1 = time.perf_counter()
    L0, patches = operator(0)
    ops = {int(o): (L0 if o == 0 else operator(int(o))[0]).T.tocsr() for o in offsets}
    n = L0.shape[1]
    L0c = L0.tocsc()
    C = np.empty((len(offsets), n, n))
    t_solve = 0.0
    for j0 in range(0, n, chunk):
        cols = slice(j0, min(n, j0 + chunk))
        ts = time.perf_counter()
        U = solve(L0c[:, cols].toarray())
        t_solve += time.perf_counter() - ts
        for k, o in enumerate(offsets):
            C[k][:, cols] = ops[int(o)] @ U
        say(2, f"solved load cases {cols.stop}/{n}")
    return C, patches, t_solve, time.perf_counter() - t1 - t_solve


def _fe_influence(sm: SectorModel, grid, offsets, a_s: float, a_z: float, intorder: int, chunk: int,
                  say=None):
    """:func:`block_influence` of a spur sector model (patch rectangles of tooth 0)."""
    return block_influence(lambda o: flank_operator(sm, grid, o, a_s, a_z, intorder), sm.model.solve,
                           offsets, chunk, say)


def compliance_for_grid(left: np.ndarray, right: np.ndarray, grid, *, z: int, face_width: float,
                        bore_radius: float, module: float, E: float, nu: float, n_teeth: int = 3,
                        refinement: float = 1.0, spec: SectorSpec | None = None,
                        patch: tuple[float, float] = (0.25, 0.5), element: str = "hex27",
                        intorder: int = 8, solver: str = "auto", chunk: int = 256,
                        clamp_cut_faces: bool = True, full_gear_correction: float = 0.5,
                        progress=None) -> BulkCompliance:
    """Bulk influence numbers of ``grid`` (the loaded, left flank of tooth 0 of this member).

    ``left, right``: outline of tooth 0 (``tooth_outline``), m; ``z`` teeth; ``face_width``,
    ``bore_radius``, ``module`` in m; ``E`` (Pa), ``nu``; ``spec`` element counts (its
    ``n_teeth``/``refinement`` are replaced by the arguments); ``patch`` = (a_s, a_z) patch
    half widths along the profile and the face in modules. Offsets −(n_teeth−1)/2 … +. The grid
    must lie on the left outline (ψ > 0) of tooth 0. Load cases are solved in blocks of
    ``chunk``. ``progress(i, message)`` optional.

    ``full_gear_correction`` > 0 adds the two-level correction of the sector's artificial
    supports: C += C_FE,whole gear,coarse − C_FE,sector,coarse, both computed with the element
    counts of ``spec`` times this factor (same tooth meshes, so their local errors cancel), the
    whole gear clamped only at the bore (docs/compliance.md).
    """
    from dataclasses import replace

    spec = replace(spec or SectorSpec(), n_teeth=n_teeth, refinement=refinement)
    _check_grid_on_outline(grid, left)  # before the long work
    if not 0.0 <= full_gear_correction <= 1.0:
        raise ValueError(f"full_gear_correction must be in [0, 1], got {full_gear_correction}")
    say = progress or (lambda i, msg: None)
    t0 = time.perf_counter()
    sm = sector_model(left, right, z, face_width, bore_radius, module, E, nu, spec, element, solver,
                      clamp_cut_faces)
    say(1, f"mesh + assembly + factorisation: {sm.model.ndof} DOF")
    a_s, a_z = patch[0] * module, patch[1] * module
    offsets = np.array(sm.layout["teeth"])
    C, (sc, zc, ds, dz), t_solve, t_ops = _fe_influence(sm, grid, offsets, a_s, a_z, intorder, chunk, say)
    timing = {k: float(v) for k, v in sm.model.timing.items()}
    timing.update(solve=t_solve, loads_and_readout=t_ops)
    if full_gear_correction > 0 and n_teeth < z:  # a sector of all z teeth is the whole gear
        t4 = time.perf_counter()
        coarse = replace(spec, refinement=spec.refinement * full_gear_correction)
        diff = 0.0
        for sign, nt, clamp in ((1.0, z, False), (-1.0, n_teeth, clamp_cut_faces)):
            cm = sector_model(left, right, z, face_width, bore_radius, module, E, nu,
                              replace(coarse, n_teeth=nt), element, solver, clamp)
            diff = diff + sign * _fe_influence(cm, grid, offsets, a_s, a_z, intorder, chunk)[0]
            say(2, f"correction model ({nt} teeth, {cm.model.ndof} DOF)")
        C += diff
        timing["full_gear_correction"] = time.perf_counter() - t4
    t2 = time.perf_counter()
    hs = boussinesq.patch_matrix(sc, zc, ds, dz, E, nu)
    k0 = list(offsets).index(0)
    C[k0] -= hs
    t3 = time.perf_counter()
    say(3, "influence matrices")
    timing.update(halfspace=t3 - t2, total=t3 - t0)
    return BulkCompliance(C, offsets, hs, sm.model.ndof, sm.model.hexmesh.mesh.nelements, timing,
                          grid.shape, (a_s, a_z), element, grid.member)
