"""Figures of the Fourier fits: data against truncated series, and R² against the series order.

Inputs are the meshing artefact (the sampled data) and the coefficients artefact of the
`fourier` stage. Stiffness is shown in MN/m and transmission error in arc-seconds
(:mod:`hypoidlab.plotting.style` factors); the abscissa is the position in the mesh cycle.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from ..fourier import evaluate
from ..meshing import load_index
from .style import COLOURS, DOUBLE_COLUMN, TO_ARCSEC, TO_MN_PER_M

#: quantity -> (display factor from SI, axis label)
DISPLAY = {
    "tvms": (TO_MN_PER_M, "mesh stiffness $k$ (MN/m)"),
    "lte": (TO_ARCSEC, "loaded TE (arcsec)"),
}


def select_loads(coeffs: xr.Dataset, loads=None) -> list[int]:
    """Indices of ``loads`` (N m) among the stored loads, each exactly one of them
    (:func:`hypoidlab.meshing.load_index`); all loads when empty/None."""
    stored = np.asarray(coeffs["load"].values, dtype=float)
    if loads is None or len(loads) == 0:
        return list(range(stored.size))
    idx = []
    for t in loads:
        k = load_index(stored, t, "Fourier coefficients", " (config fourier.plot_loads)")
        if k not in idx:
            idx.append(k)
    return idx


def shown_orders(coeffs: xr.Dataset, quantity: str, load_index: int) -> tuple[list[int], int]:
    """(sorted orders drawn for one load: kept orders plus the selected one, selected order)."""
    sel = int(coeffs[f"{quantity}_selected_order"].values[load_index])
    kept = [int(n) for n in np.atleast_1d(coeffs["kept_orders"].values)]
    return sorted({*kept, sel}), sel


def series_curve(coeffs: xr.Dataset, quantity: str, load_index: int, order: int, phase) -> np.ndarray:
    """The fitted series of ``order`` at the mesh phases ``phase`` (rad), SI units."""
    k = order - 1
    return evaluate(float(coeffs[f"{quantity}_mean"].values[load_index, k]),
                    coeffs[f"{quantity}_cos"].values[load_index, k],
                    coeffs[f"{quantity}_sin"].values[load_index, k], phase)


def plot_fits(mesh: xr.Dataset, coeffs: xr.Dataset, quantity: str, loads=None, n_fine: int = 400):
    """One panel per load: the sampled ``quantity`` (markers) and its fits of the shown orders.

    The curves are evaluated on the mesh phase ψ = z1·φ1 of a fine roll grid over the cycle.
    """
    factor, label = DISPLAY[quantity]
    idx = select_loads(coeffs, loads)
    z1 = int(np.asarray(mesh.attrs["z_pinion"]))
    roll = mesh["roll"].values
    period = 2 * np.pi / z1
    fine = roll[0] + period * np.arange(n_fine + 1) / n_fine
    ncol = min(len(idx), 3)
    nrow = int(np.ceil(len(idx) / ncol))
    fig, axes = plt.subplots(nrow, ncol, figsize=(DOUBLE_COLUMN, 3.0 * nrow + 0.3), squeeze=False,
                             sharex=True)
    for ax in axes.flat[len(idx):]:
        ax.set_visible(False)
    # one colour and dash per order in every panel; the selected order solid, wide, underneath
    drawn = sorted({n for l in idx for n in shown_orders(coeffs, quantity, l)[0]})
    styles = ("--", ":", "-.", (0, (5, 1, 1, 1)), (0, (1, 1)), (0, (3, 1, 1, 1, 1, 1)))
    for ax, l in zip(axes.flat, idx):
        load = float(coeffs["load"].values[l])
        ml = load_index(mesh["load"].values, load, "meshing artefact",
                        " (the Fourier coefficients were fitted to another meshing artefact)")
        ax.plot((roll - roll[0]) / period, factor * mesh[quantity].values[ml], "o", color=COLOURS[0],
                mfc="none", ms=3, label="LTCA data")
        orders, sel = shown_orders(coeffs, quantity, l)
        for n in orders:
            gap = 1.0 - float(coeffs[f"{quantity}_r2"].values[l, n - 1])
            met = bool(coeffs[f"{quantity}_threshold_met"].values[l])
            tag = ("" if n != sel else " (selected)" if met else " (selected, flagged)")
            c = drawn.index(n)
            ax.plot((fine - roll[0]) / period, factor * series_curve(coeffs, quantity, l, n, z1 * fine),
                    color=COLOURS[1 + c % (len(COLOURS) - 1)],
                    ls="-" if n == sel else styles[c % len(styles)], lw=1.6 if n == sel else 0.9,
                    zorder=2 if n == sel else 3, label=f"$n$ = {n}{tag}: $1-R^2$ = {max(gap, 0.0):.1e}")
        ax.set_title(f"{load:g} N m")
        ax.set_xlabel("position in mesh cycle (–)")
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.22), fontsize=6, ncol=1)
    for row in axes:
        row[0].set_ylabel(label)
    return fig


def plot_r2(coeffs: xr.Dataset, loads=None):
    """1 − R² against the series order for TVMS and LTE (log scale), threshold and selection marked."""
    idx = select_loads(coeffs, loads)
    orders = coeffs["order"].values
    thr = float(coeffs.attrs["r2_threshold"])
    fig, axes = plt.subplots(1, 2, figsize=(DOUBLE_COLUMN, 2.6), sharey=True)
    for ax, quantity, title in zip(axes, ("tvms", "lte"), ("mesh stiffness", "loaded TE")):
        for c, l in enumerate(idx):
            colour = COLOURS[c % len(COLOURS)]
            gap = np.maximum(1.0 - coeffs[f"{quantity}_r2"].values[l], 1e-16)
            ax.semilogy(orders, gap, "o-", color=colour, ms=3,
                        label=f"{float(coeffs['load'].values[l]):g} N m")
            sel = int(coeffs[f"{quantity}_selected_order"].values[l])
            ax.semilogy([sel], [gap[sel - 1]], "s", color=colour, ms=7, mfc="none")
        ax.axhline(1.0 - thr, color="0.4", ls="--", lw=0.8, label=f"$R^2$ = {thr:g}")
        ax.set_xlabel("series order $n$ (–)")
        ax.set_title(title)
        ax.set_xticks(orders)
    axes[0].set_ylabel("$1 - R^2$ (–)")
    axes[1].legend(loc="best", fontsize=6)
    return fig
