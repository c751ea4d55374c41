"""Fourier fits of mesh stiffness and loaded TE per load, with order selection.

Reads a meshing artefact (spur or hypoid, one mesh cycle per load), fits the truncated series
y(ψ) = y_m + Σ_{i≤n} [y_ai cos iψ + y_bi sin iψ] of the mesh phase ψ = z1·φ1 (φ1 the pinion roll
angle) to `tvms` (N/m), `lte` and `ute` (rad) for every order n = 1..max_order, and writes the
coefficients with R², adjusted R², RMS residual and the selected order (netCDF), plus the tables
of the selected-order coefficients (CSV: stiffness in N/m, transmission error in µrad).
"""

from __future__ import annotations

import csv
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .. import fourier
from ..io import ArtefactError, read_artefact, variable, write_artefact, write_atomic
from ..meshing import ATTRS, KIND, validate_meshing
from ._common import add_params_argument, stage_params

#: the keys of the fourier section this stage reads (plot_loads is for the figures only)
CONFIG_KEYS = ("meshing", "max_order", "selection", "kept_orders")

#: fitted quantity -> (units in the artefact, long name, CSV unit label, CSV scale factor, symbol)
QUANTITIES = {
    "tvms": ("N m-1", "time-varying mesh stiffness", "N/m", 1.0, "k"),
    "lte": ("rad", "loaded transmission error of the gear", "urad", 1e6, "e"),
    "ute": ("rad", "unloaded transmission error of the gear", "urad", 1e6, "u"),
}

#: largest accepted |least squares − DFT| coefficient difference relative to max |data|
DFT_TOLERANCE = 1e-9

REFERENCES = ("Wang et al. (2024) Adv. Mech. Eng. doi:10.1177/16878132241261471 (Fourier fits of "
              "LTE and TVMS); Press et al., Numerical Recipes 3rd ed. §15.4 (linear least squares)")


def add_arguments(parser):
    add_params_argument(parser, "fourier")
    parser.add_argument("--meshing", required=True, help="meshing artefact (netCDF)")
    parser.add_argument("--out", required=True, help="coefficients artefact to write (netCDF)")
    parser.add_argument("--tvms-csv", required=True, help="table of the selected TVMS coefficients (CSV)")
    parser.add_argument("--lte-csv", required=True, help="table of the selected LTE coefficients (CSV)")


def mesh_phase(ds: xr.Dataset) -> np.ndarray:
    """Mesh phase ψ = z1·φ1 (rad) of the roll positions of a meshing dataset."""
    return int(ds.attrs["z_pinion"]) * ds["roll"].values


def fit_quantity(phase: np.ndarray, values: np.ndarray, params: dict) -> dict[str, np.ndarray]:
    """Fits of orders 1..max_order for every load of ``values`` (load × roll)."""
    n_max = params["max_order"]
    sel = params["selection"]
    n_load = values.shape[0]
    out = {
        "mean": np.zeros((n_load, n_max)),
        "cos": np.zeros((n_load, n_max, n_max)),
        "sin": np.zeros((n_load, n_max, n_max)),
        "r2": np.zeros((n_load, n_max)),
        "adj_r2": np.zeros((n_load, n_max)),
        "rms": np.zeros((n_load, n_max)),
        "dft_deviation": np.zeros((n_load, n_max)),
        "selected_order": np.zeros(n_load, dtype=np.int32),
        "threshold_met": np.zeros(n_load, dtype=np.int8),
    }
    uniform = fourier.is_uniform_period(phase - phase[0])
    for l in range(n_load):
        fits = fourier.fit_orders(phase, values[l], n_max)
        for k, fit in enumerate(fits):
            out["mean"][l, k] = fit.mean
            out["cos"][l, k, :fit.order] = fit.cos
            out["sin"][l, k, :fit.order] = fit.sin
            out["r2"][l, k], out["adj_r2"][l, k], out["rms"][l, k] = fit.r2, fit.adj_r2, fit.rms
            out["dft_deviation"][l, k] = (fourier.dft_deviation(phase, values[l], fit)
                                          if uniform else np.nan)
        worst = np.nanmax(out["dft_deviation"][l], initial=0.0)
        if worst > DFT_TOLERANCE:
            raise RuntimeError(f"least-squares and DFT coefficients differ by {worst:.3g} (relative) at load "
                               f"index {l}: the fit is numerically unreliable")
        n, met = fourier.select_order(out["r2"][l], out["adj_r2"][l], sel["rule"], sel["r2_threshold"],
                                      sel["fallback"])
        out["selected_order"][l], out["threshold_met"][l] = n, met
    out["amplitude"], out["phase"] = fourier.amplitude_phase(out["cos"], out["sin"])
    return out


def build_dataset(mesh: xr.Dataset, params: dict) -> xr.Dataset:
    """The coefficients dataset (dims load × order × harmonic) of a validated meshing dataset."""
    phase = mesh_phase(mesh)
    n_max = params["max_order"]
    lo, lh = ("load", "order"), ("load", "order", "harmonic")
    data = {}
    for q, (units, long_name, *_rest) in QUANTITIES.items():
        # (load, roll); ute has no load dimension: the same series at every load
        r = fit_quantity(phase, mesh[q].broadcast_like(mesh["lte"]).values, params)
        data[f"{q}_mean"] = variable(r["mean"], lo, units, f"{long_name}: mean term of the series")
        data[f"{q}_cos"] = variable(r["cos"], lh, units, f"{long_name}: cosine coefficient of harmonic i "
                                    "(zero for i > order)")
        data[f"{q}_sin"] = variable(r["sin"], lh, units, f"{long_name}: sine coefficient of harmonic i "
                                    "(zero for i > order)")
        data[f"{q}_amplitude"] = variable(r["amplitude"], lh, units,
                                          f"{long_name}: amplitude A_i of harmonic i")
        data[f"{q}_phase"] = variable(r["phase"], lh, "rad", f"{long_name}: initial phase φ_i of "
                                      "harmonic i, a cos + b sin = A sin(iψ + φ)")
        data[f"{q}_r2"] = variable(r["r2"], lo, "1", f"{long_name}: coefficient of determination R²")
        data[f"{q}_adj_r2"] = variable(r["adj_r2"], lo, "1", f"{long_name}: adjusted R² (p = 2n+1)")
        data[f"{q}_rms"] = variable(r["rms"], lo, units, f"{long_name}: RMS residual of the fit")
        data[f"{q}_dft_deviation"] = variable(
            r["dft_deviation"], lo, "1",
            f"{long_name}: max |least squares - DFT| coefficient difference over max |data|")
        data[f"{q}_selected_order"] = variable(r["selected_order"], ("load",), "1",
                                               f"{long_name}: selected series order")
        data[f"{q}_threshold_met"] = variable(
            r["threshold_met"], ("load",), "1", f"{long_name}: R² of the selected order reaches the "
            "threshold", flag_values=np.array([0, 1], dtype=np.int8),
            flag_meanings="below_threshold threshold_met")
    data["lambda_pinion_mean"] = variable(mesh["lambda_pinion"].mean("roll").values, ("load",), "m",
                                          "directional rotation radius of the pinion, cycle mean")
    data["lambda_gear_mean"] = variable(mesh["lambda_gear"].mean("roll").values, ("load",), "m",
                                        "directional rotation radius of the gear, cycle mean")
    data["kept_orders"] = variable(np.asarray(params["kept_orders"], dtype=np.int32), ("kept",), "1",
                                   "series orders compared with the selected one")
    coords = {
        "load": variable(mesh["load"].values, ("load",), "N m", "gear (output) torque"),
        "order": variable(np.arange(1, n_max + 1, dtype=np.int32), ("order",), "1",
                          "order n of the truncated Fourier series"),
        "harmonic": variable(np.arange(1, n_max + 1, dtype=np.int32), ("harmonic",), "1",
                             "harmonic index i (multiple of the mesh frequency)"),
    }
    attrs = {name: mesh.attrs[name] for name in ATTRS}
    attrs.update(
        meshing_source=params["meshing"],
        phase_definition="psi = z_pinion * roll = 2 pi mesh_frequency t (rad), t = 0 at roll = 0",
        series="y(psi) = mean + sum_i [cos_i cos(i psi) + sin_i sin(i psi)]",
        amplitude_phase_convention="cos_i cos(i psi) + sin_i sin(i psi) = A_i sin(i psi + phi_i), "
                                   "phi_i = atan2(cos_i, sin_i)",
        selection_rule=params["selection"]["rule"],
        r2_threshold=float(params["selection"]["r2_threshold"]),
        selection_fallback=params["selection"]["fallback"],
        n_roll=int(mesh.sizes["roll"]),
    )
    return xr.Dataset(data, coords=coords, attrs=attrs)


def coefficient_table(ds: xr.Dataset, quantity: str) -> list[list[str]]:
    """Rows (header first) of the selected-order coefficients per load in table units."""
    _units, _ln, unit, scale, sym = QUANTITIES[quantity]
    sel = ds[f"{quantity}_selected_order"].values
    n_cols = int(sel.max())
    header = ["load [N m]", "order", "R2", "adj_R2", f"rms [{unit}]", f"{sym}_m [{unit}]"]
    for i in range(1, n_cols + 1):
        header += [f"{sym}_a{i} [{unit}]", f"{sym}_b{i} [{unit}]"]
    rows = [header]
    for l, load in enumerate(ds["load"].values):
        k = int(sel[l]) - 1
        row = [f"{load:.10g}", str(k + 1), f"{ds[f'{quantity}_r2'].values[l, k]:.8f}",
               f"{ds[f'{quantity}_adj_r2'].values[l, k]:.8f}",
               f"{scale * ds[f'{quantity}_rms'].values[l, k]:.8g}",
               f"{scale * ds[f'{quantity}_mean'].values[l, k]:.8g}"]
        a = scale * ds[f"{quantity}_cos"].values[l, k]
        b = scale * ds[f"{quantity}_sin"].values[l, k]
        for i in range(n_cols):
            row += [f"{a[i]:.8g}", f"{b[i]:.8g}"] if i <= k else ["", ""]
        rows.append(row)
    return rows


def write_csv(rows: list[list[str]], path: str | os.PathLike) -> Path:
    """Write rows as CSV atomically (:func:`hypoidlab.io.write_atomic`)."""

    def write(tmp: str) -> None:
        with open(tmp, "w", newline="") as fh:
            csv.writer(fh, lineterminator="\n").writerows(rows)

    return write_atomic(path, write)


def run(args):
    params = stage_params(args, "fourier", CONFIG_KEYS)
    fourier.check_params(params)
    mesh = validate_meshing(read_artefact(args.meshing, kind=KIND), source=str(args.meshing))
    fourier.check_params(params, mesh.sizes["roll"])
    if mesh.attrs.get("gear_kind") != params["meshing"]:
        raise ArtefactError(f"{args.meshing} is the meshing artefact of a {mesh.attrs.get('gear_kind')} "
                            f"pair, config fourier.meshing says '{params['meshing']}'")
    ds = build_dataset(mesh, params)
    # the tables first: a complete netCDF artefact implies its tables were written; a failure
    # removes the tables already written, so no output of a failed run is left
    tables = (args.tvms_csv, args.lte_csv)
    try:
        for q, path in zip(("tvms", "lte"), tables):
            write_csv(coefficient_table(ds, q), path)
        write_artefact(ds, args.out, title="Fourier series of mesh stiffness and loaded transmission error",
                       stage="fourier", config_section=params, inputs=[args.meshing],
                       references=REFERENCES, kind="fourier")
    except BaseException:
        for path in tables:
            Path(path).unlink(missing_ok=True)
        raise
