"""Figures of the dynamics stage (notebook 04_dynamics): responses, bifurcation diagrams, spectra,
regime maps. Inputs are the artefact datasets of ``dynamics-response`` and ``dynamics-gather``;
all quantities are dimensionless (x_n = δ/b_c, τ = ω_n t, frequencies in mesh orders).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap

from ..io import read_artefact
from .names import DYNAMICS_SWEEPS, dynamics_figure_names, parse_dynamics_artefact
from .style import COLOURS, DOUBLE_COLUMN

PASS_STYLE = {"up": (COLOURS[0], "up (state carried)"), "down": (COLOURS[1], "down (state carried)"),
              "fresh": (COLOURS[2], "fresh initial condition")}
CLASS_COLOURS = ("#009E73", "#56B4E9", "#D55E00", "#000000")  # periodic, quasi-periodic, chaotic, unbounded
CLASS_NAMES = ("periodic", "quasi-periodic", "chaotic", "unbounded")


def _order_key(order: str):
    return (1, 0) if order == "selected" else (0, int(order))


def study_inputs(directory) -> dict:
    """The notebook parameters the workflow passes, found from the gathered artefacts in
    ``directory`` (``results/dynamics``): for running the notebook standalone. Files are named by
    :func:`~hypoidlab.plotting.names.dynamics_artefact_name` (as in the workflow); the responses must be of
    one Fourier order (else: which were found). Loads ascending, orders ascending, ``selected`` last."""
    directory = Path(directory)
    found = {kind: {} for kind in (*DYNAMICS_SWEEPS, "response")}
    for path in directory.glob("*.nc"):
        parsed = parse_dynamics_artefact(path.name)
        if parsed:
            kind, load, order = parsed
            found[kind][(load, order)] = str(path)
    orders = {order for _, order in found["response"]}
    if len(orders) != 1:
        raise FileNotFoundError(f"{directory}: expected the responses of one Fourier order "
                                f"(response_L<load>_O<order>.nc), found orders {sorted(orders) or 'none'}")
    loads = sorted({load for load, _ in found["response"]}, key=float)
    responses = {load: found["response"][(load, *orders)] for load in loads}

    def keyed(files: dict) -> dict:
        ranked = sorted(files, key=lambda lo: (float(lo[0]), _order_key(lo[1])))
        return {f"{load}|{order}": files[(load, order)] for load, order in ranked}

    omega_orders = sorted({order for _, order in found["omega"]}, key=_order_key)
    omega_h = read_artefact(responses[loads[0]], kind="dynamics-response")["omega_h"].values.tolist()
    return {"loads": loads, "omega_orders": omega_orders, "omega_sweeps": keyed(found["omega"]),
            "damping_sweeps": keyed(found["damping"]), "backlash_sweeps": keyed(found["backlash"]),
            "regime_maps": keyed(found["regime"]), "responses": responses,
            "figures": dynamics_figure_names(omega_h, omega_orders)}


def _load_label(ds) -> str:
    return f"{float(ds.attrs['load']):g} N m"


def _order_label(ds) -> str:
    return (f"Fourier order {ds.attrs['fourier_order']} (k: {ds.attrs['tvms_order']}, "
            f"e: {ds.attrs['te_order']})")


def _order_title(fig, responses) -> None:
    """The Fourier order(s) of the responses as the figure's title."""
    fig.suptitle("; ".join(dict.fromkeys(_order_label(ds) for ds in responses)), fontsize=7)


#: mesh periods of the time histories drawn (the last ones of the stored history): enough to see
#: the period of the response, few enough to see each cycle
HISTORY_SHOWN = 10


def response_figure(responses: list, omega_h: float):
    """Time history, phase portrait and Poincaré map of x_n at ω_h, one row per load (Figs. 11–12)."""
    fig, axes = plt.subplots(len(responses), 3, figsize=(DOUBLE_COLUMN, 1.9 * len(responses)), squeeze=False)
    for row, ds in zip(axes, responses):
        i = int(np.argmin(np.abs(ds["omega_h"].values - omega_h)))
        cyc = ds["mesh_cycles"].values
        xn = ds["x_n"].values[i]
        rate = ds["x_n_rate"].values[i]
        last = cyc >= cyc[-1] - HISTORY_SHOWN
        row[0].plot(cyc[last], xn[last], lw=0.6, color=COLOURS[0])
        row[0].set_xlabel("time (mesh periods)")
        row[0].set_ylabel(r"$x_n$")
        row[1].plot(xn, rate, lw=0.4, color=COLOURS[1])
        row[1].set_xlabel(r"$x_n$")
        row[1].set_ylabel(r"$\mathrm{d}x_n/\mathrm{d}\tau$")
        ps = ds["x_n_poincare"].values[i]
        pv = ds["x_n_poincare_rate"].values[i]
        # on the phase portrait's axes, the orbit in grey behind: a periodic response is a few
        # points, not a cloud of round-off magnified by automatic limits
        row[2].plot(xn, rate, lw=0.3, color="0.8")
        row[2].plot(ps, pv, ".", ms=2.5, color=COLOURS[2])
        row[2].set_xlim(row[1].get_xlim())
        row[2].set_ylim(row[1].get_ylim())
        row[2].set_xlabel(r"$x_n$")
        row[2].set_ylabel(r"$\mathrm{d}x_n/\mathrm{d}\tau$")
        row[0].set_title(f"{_load_label(ds)}, $\\omega_h$ = {ds['omega_h'].values[i]:.2f}", loc="left")
        row[2].set_title("Poincaré section", loc="left")
    _order_title(fig, responses)
    return fig


def pinion_xyz_figure(responses: list, omega_h: float):
    """Pinion displacement and velocity along X, Y, Z (units of b_c, b_c ω_n), per load (Fig. 13)."""
    fig, axes = plt.subplots(len(responses), 2, figsize=(DOUBLE_COLUMN, 1.8 * len(responses)), squeeze=False)
    names = ("x", "y", "z")
    for row, ds in zip(axes, responses):
        i = int(np.argmin(np.abs(ds["omega_h"].values - omega_h)))
        cyc = ds["mesh_cycles"].values
        h = ds["history"].values[i]
        last = cyc >= cyc[-1] - HISTORY_SHOWN
        for c in range(3):
            row[0].plot(cyc[last], h[last, c], lw=0.6, color=COLOURS[c], label=f"${names[c]}_p$")
            row[1].plot(cyc[last], h[last, 7 + c], lw=0.6, color=COLOURS[c], label=f"$\\dot {names[c]}_p$")
        row[0].set_ylabel("displacement / $b_c$")
        row[1].set_ylabel(r"velocity / $(b_c\omega_n)$")
        for ax in row:
            ax.set_xlabel("time (mesh periods)")
            ax.legend(ncol=3, frameon=False, loc="lower right", bbox_to_anchor=(1.0, 1.0), fontsize=6)
        row[0].set_title(f"{_load_label(ds)}, $\\omega_h$ = {ds['omega_h'].values[i]:.2f}", loc="left",
                         pad=12)
    _order_title(fig, responses)
    return fig


def bifurcation_figure(sweeps: list, xlabel: str, xscale: float = 1.0, passes=("up", "down", "fresh")):
    """x_n at the Poincaré times vs the swept parameter, one panel per sweep (load), all passes."""
    fig, axes = plt.subplots(len(sweeps), 1, figsize=(DOUBLE_COLUMN, 2.0 * len(sweeps)), squeeze=False)
    for ax, ds in zip(axes[:, 0], sweeps):
        v = ds["value"].values * xscale
        # the fresh pass first and largest, the carried passes on top: where the passes coincide
        # (a unique attractor) all three colours stay visible
        for name in sorted(passes, key=lambda q: {"fresh": 0, "down": 1}.get(q, 2)):
            k = list(ds["pass"].values).index(name)
            xn = ds["x_n"].values[k]
            colour, label = PASS_STYLE[name]
            ms = {"fresh": 4.0, "down": 2.5}.get(name, 1.2)
            ax.plot(np.repeat(v, xn.shape[1]), xn.ravel(), ".", ms=ms, mew=0, color=colour, alpha=0.8,
                    rasterized=True)
            ax.plot([], [], ".", color=colour, label=label)
        ax.set_ylabel(r"$x_n$")
        fixed = float(ds.attrs.get("fixed_omega_h", np.nan))
        at = f", $\\omega_h$ = {fixed:.2f}" if np.isfinite(fixed) else ""
        ax.set_title(f"{_load_label(ds)}{at}, {_order_label(ds)}", loc="left")
        ax.legend(frameon=False, ncol=3, markerscale=2)
    axes[-1, 0].set_xlabel(xlabel)
    return fig


def lle_figure(sweeps: list):
    """Largest Lyapunov exponent of the up pass vs ω_h: one panel per load (the loads' levels
    differ by less than the exponent's fluctuation along ω_h), one line per Fourier order, the
    lower orders wider."""
    loads = sorted({float(ds.attrs["load"]) for ds in sweeps})
    orders = sorted({str(ds.attrs["fourier_order"]) for ds in sweeps}, key=_order_key)
    fig, axes = plt.subplots(len(loads), 1, figsize=(DOUBLE_COLUMN, 1.1 + 1.2 * len(loads)), sharex=True,
                             squeeze=False)
    for ds in sorted(sweeps, key=lambda d: _order_key(str(d.attrs["fourier_order"]))):
        ax = axes[loads.index(float(ds.attrs["load"])), 0]
        k = list(ds["pass"].values).index("up")
        i = orders.index(str(ds.attrs["fourier_order"]))
        # widest first: orders that coincide stay visible under the later, thinner lines
        ax.plot(ds["value"].values, ds["lle"].values[k], lw=max(1.8 - 0.6 * i, 0.5),
                color=COLOURS[i % len(COLOURS)], alpha=0.7 if i == 0 else 1.0,
                label=f"order {ds.attrs['fourier_order']} "
                      f"(k: {ds.attrs['tvms_order']}, e: {ds.attrs['te_order']})")
        ax.set_title(_load_label(ds), loc="left")
    for ax in axes[:, 0]:
        ax.axhline(0.0, color="0.5", lw=0.5)
        ax.set_ylabel(r"LLE (per unit $\tau$)")
        ax.legend(frameon=False, ncol=len(orders), loc="upper left", fontsize=7)
    axes[-1, 0].set_xlabel(r"$\omega_h$")
    return fig


def spectra_figure(responses: list, max_order: float | None = None, floor: float = 1e-8):
    """Amplitude spectra of x_n (mesh orders, mean removed) per load (rows) and ω_h (columns),
    amplitudes below ``floor`` (round-off of a periodic response) not shown. The axis ends at
    ``max_order`` multiples of the mesh frequency; by default half an order above the highest
    harmonic of the responses' stiffness and TE series (attributes ``tvms_order``, ``te_order``),
    so every forced line is on it."""
    if max_order is None:
        max_order = max(int(ds.attrs[k]) for ds in responses for k in ("tvms_order", "te_order")) + 0.5
    n_w = responses[0].sizes["omega_h"]
    fig, axes = plt.subplots(len(responses), n_w, figsize=(DOUBLE_COLUMN, 1.7 * len(responses)),
                             squeeze=False)
    for row, ds in zip(axes, responses):
        f = ds["mesh_order"].values
        keep = f <= max_order
        for j, ax in enumerate(row):
            ax.plot(f[keep], ds["spectrum"].values[j][keep], lw=0.7, color=COLOURS[0])
            ax.set_yscale("log")
            ax.set_ylim(bottom=floor)
            ax.set_xlabel(r"frequency / $f_{mesh}$")
            ax.set_ylabel(r"amplitude of $x_n$")
            ax.set_title(f"{_load_label(ds)}, $\\omega_h$ = {ds['omega_h'].values[j]:.2f}", loc="left")
    _order_title(fig, responses)
    return fig


def regime_map_figure(maps: list):
    """ω_h × ζ maps coloured by response class (periodic / quasi-periodic / chaotic / unbounded)."""
    cmap = ListedColormap(CLASS_COLOURS)
    norm = BoundaryNorm(np.arange(-0.5, 4.5), cmap.N)
    fig, axes = plt.subplots(1, len(maps), figsize=(DOUBLE_COLUMN, 2.6), squeeze=False)
    for ax, ds in zip(axes[0], maps):
        w, z = ds["omega_h"].values, ds["zeta"].values
        ax.pcolormesh(w, z, ds["response_class"].values, cmap=cmap, norm=norm, shading="nearest")
        ax.set_xlabel(r"$\omega_h$")
        ax.set_ylabel(r"$\zeta$")
        ax.set_title(_load_label(ds), loc="left")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in CLASS_COLOURS]
    fig.legend(handles, CLASS_NAMES, loc="outside lower center", ncol=4, frameon=False)
    return fig
