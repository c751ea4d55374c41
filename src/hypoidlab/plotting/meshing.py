"""Figures of the hypoid meshing characteristics (notebook 05), from the meshing artefact only.

Every function takes the dataset written by ``hypoidlab hypoid-ltca`` and returns a matplotlib
figure; the notebook saves them with :func:`hypoidlab.plotting.style.save_figure`. Display units:
kN, µm, arc-seconds, mm, MN/m, MPa; the roll axis is the pinion angle within the mesh cycle in
degrees. Figures after Wang et al. 2024 (Adv. Mech. Eng. 16, doi 10.1177/16878132241261471),
Figs. 5-9.
"""

from __future__ import annotations

import json

import matplotlib.pyplot as plt
import numpy as np

from ..meshing import load_index
from .style import (
    COLOURS,
    DOUBLE_COLUMN,
    SINGLE_COLUMN,
    TO_ARCSEC,
    TO_DEGREE,
    TO_MICROMETRE,
    TO_MILLIMETRE,
    TO_MN_PER_M,
)

TO_KN = 1e-3
TO_MPA = 1e-6
#: the paper's actual contact ratio at 100 and 6000 N m (Wang et al. 2024, Fig. 8b)
PAPER_CONTACT_RATIO = ((100.0, 1.38), (6000.0, 3.01))


def _roll_deg(ds):
    r = ds["roll"].values
    return (r - r[0]) * TO_DEGREE


def _load_index(ds, load) -> int:
    return load_index(ds["load"].values, load, "meshing artefact")


def _colours(n):
    cmap = plt.get_cmap("viridis")
    return [cmap(x) for x in np.linspace(0.0, 0.9, max(n, 1))]


def edge_note(ds, il: int) -> str:
    """Names of the flank edges reached by the contact at load index ``il`` ('' if none)."""
    share = ds["edge_share"].values[il]
    thr = float(json.loads(ds.attrs.get("hypoidlab_config", "{}")).get("edge_share_threshold", 1e-3))
    names = [str(e).replace("_", " ") for e, s in zip(ds["edge"].values, share) if s > thr]
    return ", ".join(names)


def _boundary(ax, ds, short: bool = False):
    L = ds["gear_v"].values * TO_MILLIMETRE
    lo = ds["gear_boundary_low"].values * TO_MILLIMETRE
    hi = ds["gear_boundary_top"].values * TO_MILLIMETRE
    ax.plot(np.r_[L, L[::-1], L[0]], np.r_[lo, hi[::-1], lo[0]], color="0.3", lw=0.8)
    ax.set_xlabel("L, toe → heel (mm)" if short else "L along the gear face, toe → heel (mm)")
    ax.set_ylabel("h, root → tip (mm)")
    ax.set_aspect("equal", adjustable="datalim")


def pattern_points(ds, il: int):
    """(L, h) in mm and pressure (MPa) of every loaded sample (roll position, pair, pinion node) at
    load index ``il``: the gear point it meets and its pressure there."""
    p = ds["contact_pressure"].values[il]  # roll, pair, u, v
    pl = ds["gear_plane"].values  # roll, pair, u, v, 2
    m = p > 0
    return pl[m][:, 0] * TO_MILLIMETRE, pl[m][:, 1] * TO_MILLIMETRE, p[m] * TO_MPA


def plot_pattern(ds, load, ax=None, colorbar: bool = True, vmax: float | None = None):
    """Contact pattern (union over the mesh cycle) on the gear's projected tooth plane: every
    loaded sample of the cycle drawn in ascending pressure, so the largest pressure reached at a
    place lies on top (0 … ``vmax`` MPa, default the load's own maximum), with the unloaded TCA
    path."""
    il = _load_index(ds, load)
    fig = None
    if ax is None:
        fig, ax = plt.subplots(figsize=(SINGLE_COLUMN, 2.4))
    _boundary(ax, ds)
    L, h, p = pattern_points(ds, il)
    order = np.argsort(p)
    sc = ax.scatter(L[order], h[order], c=p[order], s=6, cmap="inferno_r", vmin=0, vmax=vmax, linewidths=0)
    if "tca_path" in ds:
        path = ds["tca_path"].values * TO_MILLIMETRE
        ax.plot(path[:, 0], path[:, 1], color=COLOURS[1], lw=0.8, label="TCA path")
    note = edge_note(ds, il)
    ax.set_title(f"{ds['load'].values[il]:.0f} N m" + (f"\nedge: {note}" if note else ""), fontsize=6.5)
    if colorbar and p.size:
        (fig or ax.figure).colorbar(sc, ax=ax, label="max. pressure (MPa)", shrink=0.8)
    return fig or ax.figure


def plot_patterns(ds, loads=None, ncols: int = 3):
    """Contact patterns over the loads (the paper's Fig. 8c), on one pressure scale."""
    loads = ds["load"].values if loads is None else np.asarray(loads)
    n = len(loads)
    nrows = int(np.ceil(n / ncols))
    vmax = max(float(np.max(pattern_points(ds, _load_index(ds, T))[2], initial=0.0)) for T in loads)
    fig, axes = plt.subplots(nrows, ncols, figsize=(DOUBLE_COLUMN, 1.7 * nrows), squeeze=False)
    for ax, T in zip(axes.flat, loads):
        plot_pattern(ds, T, ax=ax, colorbar=False, vmax=vmax)
        ax.set_xlabel("L, toe → heel (mm)")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    if vmax > 0:
        scale = plt.cm.ScalarMappable(plt.Normalize(0.0, vmax), "inferno_r")
        fig.colorbar(scale, ax=axes, label="largest pressure over the cycle (MPa)", shrink=0.6)
    return fig


def meshing_frame(ds, il: int):
    """Origin (mean EMP) and axes (e1, e2, e3 = mean line of action) of the meshing frame."""
    emp = ds["emp"].values[il]
    n = ds["loa"].values[il].mean(0)
    e3 = n / np.linalg.norm(n)
    a2 = np.asarray(ds.attrs["gear_axis"], float)
    e1 = a2 - (a2 @ e3) * e3
    e1 /= np.linalg.norm(e1)
    return emp.mean(0), np.stack([e1, np.cross(e3, e1), e3])


def plot_emp(ds, load):
    """Equivalent meshing points over the cycle in the meshing frame, two views (Fig. 6)."""
    il = _load_index(ds, load)
    o, E = meshing_frame(ds, il)
    q = (ds["emp"].values[il] - o) @ E.T * TO_MILLIMETRE
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 2.6))
    views = ("view 1: along the line of action e3", "view 2: along e2 (plane of e3 and the gear axis)")
    for ax, (i, j), lab in zip(axes, ((0, 1), (0, 2)), views):
        ax.plot(np.r_[q[:, i], q[0, i]], np.r_[q[:, j], q[0, j]], "-o", ms=2, lw=0.8, color=COLOURS[1])
        ax.set_xlabel(f"e{i + 1} (mm)")
        ax.set_ylabel(f"e{j + 1} (mm)")
        ax.set_title(lab)
        ax.set_aspect("equal", adjustable="datalim")
    fig.suptitle(f"EMP at {ds['load'].values[il]:.0f} N m; e3 = mean line of action, e1 normal to e3 in the "
                 "plane of the gear axis", fontsize=7)
    return fig


def plot_cycle(ds, load):
    """EMF, loaded TE, CED and TVMS over one mesh cycle at one load (Fig. 7)."""
    il = _load_index(ds, load)
    x = _roll_deg(ds)
    fig, axes = plt.subplots(2, 2, figsize=(DOUBLE_COLUMN, 4.0), sharex=True)
    ax = axes.flat
    ax[0].plot(x, ds["emf"].values[il] * TO_KN, color=COLOURS[1])
    ax[0].set_ylabel("EMF (kN)")
    ax[1].plot(x, ds["lte"].values[il] * TO_ARCSEC, color=COLOURS[2], label="loaded")
    ax[1].plot(x, ds["ute"].values * TO_ARCSEC, color="0.5", ls="--", label="unloaded")
    ax[1].set_ylabel("TE (arcsec)")
    ax[1].legend()
    ax[2].plot(x, ds["ced"].values[il] * TO_MICROMETRE, color=COLOURS[3], label="from TE")
    if "ced_contact" in ds:  # the paper's node-based CED, at the pairs' load centres (docs/ltca_hypoid.md)
        ax[2].plot(x, ds["ced_contact"].values[il] * TO_MICROMETRE, color=COLOURS[4], ls=":",
                   label="from contact displacements")
    ax[2].set_ylabel("CED (µm)")
    ax[2].legend(fontsize="x-small", framealpha=0.6)
    ax[3].plot(x, ds["tvms"].values[il] * TO_MN_PER_M, color=COLOURS[0])
    ax[3].set_ylabel("TVMS (MN/m)")
    for a in axes[1]:
        a.set_xlabel("pinion roll in the mesh cycle (deg)")
    fig.suptitle(f"{ds['load'].values[il]:.0f} N m, mesh frequency {ds.attrs['mesh_frequency']:.3g} Hz",
                 fontsize=8)
    return fig


def _over_loads(ds, name, factor, ylabel, ax):
    x = _roll_deg(ds)
    loads = ds["load"].values
    for T, c, y in zip(loads, _colours(loads.size), ds[name].values):
        ax.plot(x, y * factor, color=c, lw=0.9, label=f"{T:.0f}")
    ax.set_xlabel("pinion roll in the mesh cycle (deg)")
    ax.set_ylabel(ylabel)


def plot_lte_loads(ds):
    """Loaded TE over the mesh cycle for every load (Fig. 8a)."""
    fig, ax = plt.subplots(figsize=(SINGLE_COLUMN, 2.6))
    _over_loads(ds, "lte", TO_ARCSEC, "loaded TE (arcsec)", ax)
    ax.legend(title="N m", ncols=1, fontsize=5.5, loc="center left", bbox_to_anchor=(1.01, 0.5))
    return fig


def plot_contact_ratio(ds):
    """Actual contact ratio over load (Fig. 8b) with the paper's end points for reference;
    loads with edge contact are marked."""
    fig, ax = plt.subplots(figsize=(SINGLE_COLUMN, 2.4))
    T = ds["load"].values
    cr = ds["contact_ratio"].values
    ax.plot(T, cr, "-o", ms=3, color=COLOURS[1], label="this study")
    e = ds["edge_contact"].values.astype(bool)
    if e.any():
        ax.plot(T[e], cr[e], "s", mfc="none", ms=6, color=COLOURS[2], label="edge contact")
    ax.plot(*zip(*PAPER_CONTACT_RATIO), "x", color="0.4", label="Wang et al. 2024")
    ax.set_xlabel("gear torque (N m)")
    ax.set_ylabel("actual contact ratio")
    ax.legend()
    return fig


def plot_emf_tvms_loads(ds):
    """EMF and TVMS over the mesh cycle for every load (Fig. 9)."""
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 2.6))
    _over_loads(ds, "emf", TO_KN, "EMF (kN)", axes[0])
    _over_loads(ds, "tvms", TO_MN_PER_M, "TVMS (MN/m)", axes[1])
    axes[1].legend(title="N m", fontsize=5.5, loc="center left", bbox_to_anchor=(1.0, 0.5))
    return fig


def plot_tangent_secant(ds):
    """Secant (emf/ced) vs tangent (d emf/d ced) stiffness: cycle means over load, and the
    position of the TVMS maximum in the cycle."""
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 2.5))
    T = ds["load"].values
    for name, lab, c in (("tvms", "secant", COLOURS[1]), ("tvms_tangent", "tangent", COLOURS[2])):
        axes[0].plot(T, ds[name].values.mean(1) * TO_MN_PER_M, "-o", ms=3, color=c, label=lab)
    axes[0].set_xlabel("gear torque (N m)")
    axes[0].set_ylabel("mean mesh stiffness (MN/m)")
    axes[0].legend()
    x = _roll_deg(ds)
    axes[1].plot(T, x[np.argmax(ds["tvms"].values, axis=1)], "-o", ms=3, color=COLOURS[1], label="max")
    axes[1].plot(T, x[np.argmin(ds["tvms"].values, axis=1)], "-s", ms=3, color=COLOURS[3], label="min")
    axes[1].set_xlabel("gear torque (N m)")
    axes[1].set_ylabel("roll of TVMS extreme (deg)")
    axes[1].legend()
    return fig


def plot_pressure(ds, load, positions=None):
    """Contact pressure of all pairs on the gear's projected tooth plane at chosen roll positions."""
    il = _load_index(ds, load)
    nr = ds["roll"].size
    positions = [0, nr // 4, nr // 2, 3 * nr // 4] if positions is None else list(positions)
    ncols = min(len(positions), 2)  # two per row: the flank is about 4 times wider than tall
    nrows = -(-len(positions) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(DOUBLE_COLUMN, 1.4 * nrows + 0.6), squeeze=False,
                             sharex=True, sharey=True)
    p_all = ds["contact_pressure"].values[il]
    vmax = float(p_all.max()) * TO_MPA or 1.0
    x = _roll_deg(ds)
    sc = None
    for ax, j in zip(axes.flat, positions):
        _boundary(ax, ds, short=True)
        p = p_all[j]
        pl = ds["gear_plane"].values[j]
        m = p > 0
        sc = ax.scatter(pl[m][:, 0] * TO_MILLIMETRE, pl[m][:, 1] * TO_MILLIMETRE, c=p[m] * TO_MPA, s=7,
                        cmap="inferno_r", vmin=0, vmax=vmax, linewidths=0)
        ax.set_aspect("equal", adjustable="box")  # the flank's extent, not widened to fill the panel
        ax.set_title(f"roll {x[j]:.1f}°")
    for ax in axes[:, 1:].flat:
        ax.set_ylabel("")
    for ax in axes[:-1].flat:
        ax.set_xlabel("")
    for ax in axes.flat[len(positions):]:
        ax.set_visible(False)
    if sc is not None:
        fig.colorbar(sc, ax=axes.ravel().tolist(), label="pressure (MPa)", shrink=0.8)
    fig.suptitle(f"{ds['load'].values[il]:.0f} N m", fontsize=8)
    return fig


def plot_ced_check(ds):
    """CED from the TE vs the CED from the contact displacements: cycle means over load and the
    discrepancies (load-centre displacements with their two parts, and the patch average); one
    colour per CED in both panels."""
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 3.2), layout="none")  # tight_layout below
    T = ds["load"].values
    has_centre = "ced_contact" in ds
    axes[0].plot(T, ds["ced"].values.mean(1) * TO_MICROMETRE, "-o", ms=3, color=COLOURS[0],
                 label=r"from TE, $\lambda_g\theta$")
    if "ced_te_pairs" in ds:
        axes[0].plot(T, ds["ced_te_pairs"].values.mean(1) * TO_MICROMETRE, "--^", ms=3,
                     color=COLOURS[5], label="from each pair's own TE")
    if has_centre:
        axes[0].plot(T, ds["ced_contact"].values.mean(1) * TO_MICROMETRE, "-D", ms=3,
                     color=COLOURS[1], label="displacement at load centres")
    axes[0].plot(T, ds["ced_node"].values.mean(1) * TO_MICROMETRE, "-s", ms=3, color=COLOURS[2],
                 label="patch average (work)")
    axes[0].set_xlabel("gear torque (N m)")
    axes[0].set_ylabel("mean CED (µm)")
    axes[0].legend(fontsize="small")
    if has_centre:
        d = ds["ced_contact_discrepancy"].values * 100
        axes[1].fill_between(T, d.min(1), d.max(1), color=COLOURS[6], alpha=0.4, label="range over the cycle")
        axes[1].plot(T, d.mean(1), "-D", ms=3, color=COLOURS[1], label="load centres, mean")
        axes[1].plot(T, ds["ced_separation_term"].values.mean(1) * 100, "--", color="0.3",
                     label="part: separations at centres")
        axes[1].plot(T, ds["ced_gap_term"].values.mean(1) * 100, ":", color="0.3",
                     label="part: gaps at centres")
    if "ced_contact_pair_discrepancy" in ds:
        axes[1].plot(T, ds["ced_contact_pair_discrepancy"].values.mean(1) * 100, "-^", ms=3,
                     color=COLOURS[5], label="load centres vs pairs' own TE, mean")
    axes[1].plot(T, ds["ced_discrepancy"].values.mean(1) * 100, "-s", ms=3, color=COLOURS[2],
                 label="patch average, mean")
    axes[1].axhspan(-2, 2, color="0.9", zorder=0)
    axes[1].set_xlabel("gear torque (N m)")
    axes[1].set_ylabel("difference from the TE-based CED (%)")
    fig.tight_layout(rect=(0.0, 0.15, 1.0, 1.0))  # the right panel's legend below both panels
    axes[1].legend(fontsize="x-small", ncol=3, loc="upper center", bbox_to_anchor=(0.5, 0.14),
                   bbox_transform=fig.transFigure)
    return fig


def summary_table(ds) -> list[dict]:
    """Per-load summary rows (means over the cycle) for the notebook's printed table."""
    rows = []
    for il, T in enumerate(ds["load"].values):
        rows.append({
            "load_Nm": float(T), "emf_kN": float(ds["emf"].values[il].mean() * TO_KN),
            "lte_pp_arcsec": float(np.ptp(ds["lte"].values[il]) * TO_ARCSEC),
            "lte_mean_arcsec": float(ds["lte"].values[il].mean() * TO_ARCSEC),
            "tvms_MN_m": float(ds["tvms"].values[il].mean() * TO_MN_PER_M),
            "tvms_tangent_MN_m": float(ds["tvms_tangent"].values[il].mean() * TO_MN_PER_M),
            "contact_ratio": float(ds["contact_ratio"].values[il]),
            "ced_um": float(ds["ced"].values[il].mean() * TO_MICROMETRE),
            "ced_node_um": float(ds["ced_node"].values[il].mean() * TO_MICROMETRE),
            "edge": edge_note(ds, il),
        })
        if "ced_contact_discrepancy" in ds:
            rows[-1]["ced_contact_vs_te_pct"] = float(ds["ced_contact_discrepancy"].values[il].mean() * 100)
        if "ced_contact_pair_discrepancy" in ds:
            rows[-1]["ced_contact_vs_pair_te_pct"] = float(
                ds["ced_contact_pair_discrepancy"].values[il].mean() * 100)
    return rows
