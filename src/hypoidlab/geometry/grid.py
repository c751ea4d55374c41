"""FlankGrid: the one representation of a sampled tooth flank, shared by spur and hypoid.

A flank is sampled on a structured (u, v) grid in its member's body frame (docs/conventions.md):
``u`` runs along the profile (root → tip), ``v`` along the face width (toe/−b/2 → heel/+b/2).
Each node carries its position, the unit normal pointing out of the material, the tributary
surface area (the LTCA cell), and the principal curvatures (positive = convex).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr


@dataclass(frozen=True)
class FlankGrid:
    position: np.ndarray  # (nu, nv, 3) m, body frame
    normal: np.ndarray  # (nu, nv, 3) unit, out of the material
    area: np.ndarray  # (nu, nv) m², tributary area of each node
    kappa1: np.ndarray  # (nu, nv) 1/m, larger principal curvature (convex > 0)
    kappa2: np.ndarray  # (nu, nv) 1/m, smaller principal curvature
    u: np.ndarray  # (nu,) profile parameter (its meaning in attrs of the stage artefact)
    v: np.ndarray  # (nv,) face parameter
    member: str = "pinion"  # "pinion" | "gear"
    side: str = "drive"  # "drive" | "coast"

    def __post_init__(self):
        nu, nv = self.u.size, self.v.size
        for name, shape in (("position", (nu, nv, 3)), ("normal", (nu, nv, 3)),
                            ("area", (nu, nv)), ("kappa1", (nu, nv)), ("kappa2", (nu, nv))):
            if getattr(self, name).shape != shape:
                raise ValueError(f"FlankGrid.{name} has shape {getattr(self, name).shape}, "
                                 f"expected {shape}")

    @property
    def shape(self) -> tuple[int, int]:
        return self.u.size, self.v.size

    def rotated(self, angle: float, axis: str = "z") -> FlankGrid:
        """The same flank rotated rigidly by ``angle`` (rad, right-hand) about a body axis."""
        rot = rotation_matrix(angle, axis)
        return FlankGrid(self.position @ rot.T, self.normal @ rot.T, self.area, self.kappa1,
                         self.kappa2, self.u, self.v, self.member, self.side)

    def to_dataset(self, prefix: str = "") -> xr.Dataset:
        """Variables ``{prefix}position`` etc. on dims ``{prefix}u``, ``{prefix}v``, ``xyz``."""
        du, dv = f"{prefix}u", f"{prefix}v"
        a = {"member": self.member, "side": self.side}
        return xr.Dataset(
            {
                f"{prefix}position": ((du, dv, "xyz"), self.position,
                                      {"units": "m", "long_name": "flank point, body frame", **a}),
                f"{prefix}normal": ((du, dv, "xyz"), self.normal,
                                    {"units": "1", "long_name": "outward unit normal", **a}),
                f"{prefix}area": ((du, dv), self.area,
                                  {"units": "m2", "long_name": "tributary area of the node", **a}),
                f"{prefix}kappa1": ((du, dv), self.kappa1,
                                    {"units": "m-1", "long_name": "larger principal curvature"}),
                f"{prefix}kappa2": ((du, dv), self.kappa2,
                                    {"units": "m-1", "long_name": "smaller principal curvature"}),
            },
            coords={
                du: (du, self.u, {"units": "1", "long_name": "profile parameter (root to tip)"}),
                dv: (dv, self.v, {"units": "1", "long_name": "face parameter (toe to heel)"}),
                "xyz": ("xyz", np.array(["x", "y", "z"]), {"units": "1",
                                                            "long_name": "Cartesian component"}),
            },
        )

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, prefix: str = "") -> FlankGrid:
        pos = ds[f"{prefix}position"]
        return cls(pos.values, ds[f"{prefix}normal"].values, ds[f"{prefix}area"].values,
                   ds[f"{prefix}kappa1"].values, ds[f"{prefix}kappa2"].values,
                   ds[f"{prefix}u"].values, ds[f"{prefix}v"].values,
                   pos.attrs.get("member", "pinion"), pos.attrs.get("side", "drive"))


def rotation_matrix(angle: float, axis: str = "z") -> np.ndarray:
    """Right-hand rotation matrix about a body axis ``x``, ``y`` or ``z``."""
    c, s = np.cos(angle), np.sin(angle)
    i = "xyz".index(axis)
    j, k = (i + 1) % 3, (i + 2) % 3
    rot = np.eye(3)
    rot[j, j], rot[j, k], rot[k, j], rot[k, k] = c, -s, s, c
    return rot


def tributary_interval(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper ends of each grid parameter's tributary interval (halfway to the
    neighbours, the grid's own ends at the edges)."""
    x = np.asarray(x, float)
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[x[0]], mid]), np.concatenate([mid, [x[-1]]])


def tributary_area(position: np.ndarray) -> np.ndarray:
    """Area assigned to each node of a structured surface grid (m²).

    Each grid quad's area (half the cross product of its diagonals) is split equally among its
    four corners, so the areas sum to the surface area of the sampled patch.
    """
    d1 = position[1:, 1:] - position[:-1, :-1]
    d2 = position[:-1, 1:] - position[1:, :-1]
    quad = 0.5 * np.linalg.norm(np.cross(d1, d2), axis=-1)
    area = np.zeros(position.shape[:2])
    for su in (slice(1, None), slice(None, -1)):
        for sv in (slice(1, None), slice(None, -1)):
            area[su, sv] += 0.25 * quad
    return area


def principal_curvatures(position: np.ndarray, normal: np.ndarray, u: np.ndarray,
                         v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal curvatures (κ1 ≥ κ2, convex > 0 for an outward normal) by finite differences.

    Shape operator from the first (E, F, G) and second (L, M, N) fundamental forms; with the
    outward normal n and convex counted positive, L = r_u·n_u, M = (r_u·n_v + r_v·n_u)/2,
    N = r_v·n_v (do Carmo, Differential Geometry of Curves and Surfaces, §3-3, with the sign of
    the normal reversed); κ are the roots of det(II − κ I) = 0.
    """
    ru = np.gradient(position, u, axis=0)
    rv = np.gradient(position, v, axis=1)
    nu_ = np.gradient(normal, u, axis=0)
    nv_ = np.gradient(normal, v, axis=1)
    E, F, G = (ru * ru).sum(-1), (ru * rv).sum(-1), (rv * rv).sum(-1)
    L = (ru * nu_).sum(-1)
    M = 0.5 * ((ru * nv_).sum(-1) + (rv * nu_).sum(-1))
    N = (rv * nv_).sum(-1)
    det1 = E * G - F * F
    H = (E * N - 2 * F * M + G * L) / (2 * det1)
    K = (L * N - M * M) / det1
    disc = np.sqrt(np.maximum(H * H - K, 0.0))
    return H + disc, H - disc
