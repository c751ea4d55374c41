"""Figures of the spur verification: force distribution on the flanks and the stiffness curves.

* :func:`meshing_force_figure` — per-cell normal forces on the pinion drive flank of every pair
  in contact at one roll position (the paper's Fig. 3), one contour panel per loaded pair on the
  flank coordinates (face width × radius), with a shared colour scale;
* :func:`stiffness_figure` — single-pair and mesh stiffness against pinion roll angle: FE-LTCA
  against Kuang & Yang, the potential energy method and ISO 6336-1 (Fig. 4).

The functions take the artefact datasets (``results/spur/meshing.nc``, ``geometry.nc``,
``verification.nc``) and compute nothing but unit conversions and selections.
"""

from __future__ import annotations

import numpy as np

from ..meshing import load_or_largest
from .style import DOUBLE_COLUMN, TO_DEGREE, TO_MILLIMETRE, TO_MN_PER_M

#: names under which the meshing artefact may store the per-cell force map
#: (load, roll, pair, u, v) in N
FORCE_MAP_NAMES = ("cell_force", "force_map")


def force_map_variable(mesh):
    """The per-cell force map of a meshing dataset (dims load, roll, pair, u, v) or KeyError."""
    for name in FORCE_MAP_NAMES:
        if name in mesh:
            return mesh[name]
    raise KeyError(f"meshing artefact has no per-cell force map (looked for {', '.join(FORCE_MAP_NAMES)})")


def select_roll(mesh, load_index: int, roll_index=None) -> int:
    """Roll index to draw: given, or the position with the most loaded pairs and, among those,
    the most even load sharing (a double-contact position)."""
    if roll_index is not None:
        return int(roll_index)
    f = np.asarray(mesh["pair_force"].values[load_index], float)
    share = f / np.maximum(f.sum(axis=1, keepdims=True), 1e-300)
    n = (share > 1e-3).sum(axis=1)
    score = n + share.min(axis=1, where=share > 1e-3, initial=1.0)
    return int(np.argmax(score))


def meshing_force_figure(mesh, geometry, torque=None, roll_index=None, min_share: float = 1e-3):
    """Contour maps of the pinion-node forces (N) of every loaded pair at one roll position.

    ``mesh``: meshing dataset with the force map; ``geometry``: spur geometry dataset (pinion
    drive-flank grid ``pinion_position`` (u, v, xyz), body frame). Axes: face position z (mm) and
    flank radius (mm). Returns the figure.
    """
    import matplotlib.pyplot as plt

    fmap = force_map_variable(mesh)
    il = load_or_largest(mesh["load"].values, torque, "spur meshing artefact")
    ir = select_roll(mesh, il, roll_index)
    forces = np.asarray(fmap.values[il, ir], float)  # (pair, nu, nv)
    pos = np.asarray(geometry["pinion_position"].values, float)  # (nu, nv, 3)
    if forces.shape[1:] != pos.shape[:2]:
        raise ValueError(f"force map cells {forces.shape[1:]} do not match the pinion grid {pos.shape[:2]}")
    radius = np.hypot(pos[..., 0], pos[..., 1]) * TO_MILLIMETRE
    face = pos[..., 2] * TO_MILLIMETRE
    pair_total = forces.reshape(forces.shape[0], -1).sum(axis=1)
    loaded = np.flatnonzero(pair_total > min_share * max(pair_total.sum(), 1e-300))
    vmax = max(float(forces[loaded].max()), 1e-12) if loaded.size else 1.0
    fig, axes = plt.subplots(1, max(loaded.size, 1), figsize=(DOUBLE_COLUMN, 2.6), squeeze=False)
    from matplotlib.ticker import MaxNLocator

    levels = MaxNLocator(nbins=12).tick_values(0.0, vmax)
    cs = None
    for ax, a in zip(axes[0], loaded):
        cs = ax.contourf(face, radius, forces[a], levels=levels, cmap="viridis", extend="neither")
        ax.plot(face, radius, ",", color="0.6")
        ax.set_title(f"pair {a}: {pair_total[a]:.0f} N ({100 * pair_total[a] / pair_total.sum():.0f} %)")
        ax.set_xlabel("face position z (mm)")
        ax.grid(False)
    axes[0][0].set_ylabel("pinion flank radius (mm)")
    r_rows = radius.mean(axis=1)
    for ax, a in zip(axes[0], loaded):  # each pair's loaded band and two grid rows either side
        rows = np.flatnonzero((forces[a] > 0).any(axis=1))
        lo, hi = max(rows.min() - 2, 0), min(rows.max() + 2, radius.shape[0] - 1)
        ax.set_ylim(min(r_rows[lo], r_rows[hi]), max(r_rows[lo], r_rows[hi]))
    if cs is not None:
        fig.colorbar(cs, ax=axes[0].tolist(), label="cell normal force (N)")
    roll = float(mesh["roll"].values[ir]) * TO_DEGREE
    torque_val = float(mesh["load"].values[il])
    fig.suptitle(f"gear torque {torque_val:.0f} N m, pinion angle {roll:.2f}°")
    return fig


def stiffness_figure(ver, n_cycles: int | None = None):
    """Single-pair (a) and mesh (b) stiffness vs pinion roll angle from a verification dataset.

    (a) single pair against the roll angle since the start of contact of that pair: FE-LTCA
    points, potential energy and Kuang & Yang curves, ISO c′ b; (b) mesh stiffness over
    ``n_cycles`` mesh cycles (default: the dataset's ``n_figure_cycles`` attribute or 2): FE-LTCA,
    potential energy, Kuang & Yang, ISO c_γα b. Stiffness in MN/m, angles in degrees."""
    import matplotlib.pyplot as plt

    n_cycles = int(ver.attrs.get("n_figure_cycles", 2) if n_cycles is None else n_cycles)
    xi_a = float(ver.attrs["xi_start"])
    rb1 = float(ver.attrs["pinion_base_radius"])
    period = float(ver.attrs["mesh_period"])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 2.9), layout="constrained")

    xi = np.asarray(ver["contact_position"].values, float)
    k_fe = np.asarray(ver["fe_pair_stiffness"].values, float)
    ok = np.isfinite(xi) & np.isfinite(k_fe) & (k_fe > 0)
    order = np.argsort(xi[ok])
    ax1.plot(((xi[ok] - xi_a) / rb1 * TO_DEGREE)[order], (k_fe[ok] * TO_MN_PER_M)[order], "o",
             mfc="none", label="FE-LTCA", color="C0")
    path_roll = np.asarray(ver["path_roll"].values) * TO_DEGREE
    ax1.plot(path_roll, ver["pem_single_path"].values * TO_MN_PER_M, "-", color="C2",
             label="potential energy")
    ax1.plot(path_roll, ver["ky_single_path"].values * TO_MN_PER_M, "--", color="C1",
             label="Kuang & Yang")
    ax1.axhline(float(ver["iso_single_stiffness"]) * TO_MN_PER_M, color="C4", ls=":",
                label="ISO 6336-1 c′b")
    ax1.set_xlabel("pinion roll angle from start of contact (°)")
    ax1.set_ylabel("single-pair stiffness (MN/m)")
    ax1.set_title("(a) single tooth pair")

    roll = np.asarray(ver["roll"].values, float)
    r0 = roll[0]
    rr = np.concatenate([roll - r0 + c * period for c in range(n_cycles)]) * TO_DEGREE

    def tile(name):
        return np.tile(np.asarray(ver[name].values, float), n_cycles) * TO_MN_PER_M

    ax2.plot(rr, tile("fe_mesh_stiffness"), "o-", ms=2.5, mfc="none", color="C0", label="FE-LTCA")
    if "fe_independent_pairs_stiffness" in ver:  # artefacts before the coupling diagnosis lack it
        ax2.plot(rr, tile("fe_independent_pairs_stiffness"), ":", color="C0",
                 label="FE single pairs added")
    ax2.plot(rr, tile("pem_mesh_stiffness"), "-", color="C2", label="potential energy")
    ax2.plot(rr, tile("ky_mesh_stiffness"), "--", color="C1", label="Kuang & Yang")
    ax2.axhline(float(ver["iso_mesh_stiffness"]) * TO_MN_PER_M, color="C5", ls=":",
                label="ISO 6336-1 c$_{γα}$b")
    ax2.set_xlabel(f"pinion roll angle φ₁ − φ₁,₀ (°), φ₁,₀ = {r0 * TO_DEGREE:.2f}°")
    ax2.set_ylabel("mesh stiffness (MN/m)")
    ax2.set_title(f"(b) mesh, gear torque {float(ver['torque']):.0f} N m")
    h2, l2 = ax2.get_legend_handles_labels()
    extra = [i for i, lab in enumerate(l2) if lab.startswith("FE single") or lab.startswith("ISO")]
    handles = ax1.get_legend_handles_labels()[0] + [h2[i] for i in extra]
    labels = ax1.get_legend_handles_labels()[1] + [l2[i] for i in extra]
    fig.legend(handles, labels, loc="outside lower center", ncol=6)
    return fig


def diagnosis_table(ver) -> list[tuple[str, float]]:
    """(quantity, value) rows explaining the potential-energy comparison (docs/verification_spur.md);
    empty for an artefact written before these variables existed."""
    rows = [
        ("FE single pair vs potential energy on the path, mean (rel.)", "pair_difference_pem", 1.0),
        ("FE single pairs added vs potential energy, mean mesh (rel.)",
         "mesh_difference_pem_independent_pairs", 1.0),
        ("FE double contact vs its single pairs added (rel.)", "double_contact_coupling", 1.0),
        ("FE vs potential energy with shared disc twist, mean mesh (rel.)",
         "mesh_difference_pem_shared_disc", 1.0),
        ("mean FE single pairs added (MN/m)", "fe_independent_pairs_mean", TO_MN_PER_M),
        ("mean potential energy with shared disc twist (MN/m)", "pem_mean_mesh_stiffness_shared_disc",
         TO_MN_PER_M),
    ]
    return [(label, float(ver[name]) * scale) for label, name, scale in rows if name in ver]


def acceptance_table(ver) -> list[tuple[str, float, float, bool]]:
    """(quantity, value, limit, passed) rows of the verification dataset for the notebook."""
    import json

    lim = json.loads(ver.attrs["limits_json"])
    rows = [
        ("FE vs potential energy, mean mesh stiffness (rel.)", "mesh_difference_pem",
         lim["mesh_relative_difference"], "passed_mesh_pem"),
        ("FE vs ISO c_γα b, mean mesh stiffness (rel.)", "mesh_difference_iso",
         lim["mesh_relative_difference"], "passed_mesh_iso"),
        ("FE vs Kuang & Yang single pair, correlation", "ky_correlation", lim["ky_correlation"],
         "passed_ky_correlation"),
        ("FE vs Kuang & Yang single pair, mean (rel.)", "ky_mean_difference", lim["ky_mean_difference"],
         "passed_ky_mean"),
        ("single/double alternation error / mesh period", "alternation_error", lim["alternation_error"],
         "passed_alternation"),
        ("refined vs base FE mesh, mean TVMS (rel.)", "convergence_difference", lim["convergence"],
         "passed_convergence"),
    ]
    return [(label, float(ver[name]), float(limit), bool(int(ver[flag])))
            for label, name, limit, flag in rows]
