"""Concatenate the chunks of one sweep and classify every point (period-n, chaos, impacts).

Reads the chunk artefacts of one (sweep, load, order) written by ``dynamics-sweep``, joins them
along the swept parameter (omega/damping/backlash: dim ``point``; regime map: dim ``zeta``) and
adds per point and pass: the response class (hypoidlab.dynamics.analysis.classify_point on the
Poincaré samples of x_n and all states, with the largest Lyapunov exponent as chaos indicator;
"unbounded" also where the integration failed, see ``status``), the period n, and the impact
regime from the range of δ against the half-backlash (no impact / single-sided / double-sided /
no contact).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..dynamics.analysis import CLASS_LABELS, IMPACT_LABELS, classify_point
from ..io import ArtefactError, read_artefact, variable, write_artefact
from ._common import Progress, add_params_argument, stage_params
from .dynamics_sweep import REFERENCES

#: the keys of the dynamics section this stage reads
CONFIG_KEYS = ("classification",)
PERIOD_LONG_NAME = ("period n of a periodic response in mesh periods (0 = not periodic, "
                    "-1 = periodic with n > 32 or not converged)")


def add_arguments(parser):
    add_params_argument(parser, "dynamics")
    parser.add_argument("--chunks", required=True, nargs="+", help="chunk artefacts (netCDF), any order")
    parser.add_argument("--out", required=True, help="sweep artefact to write (netCDF)")
    parser.add_argument("--order", default=None,
                        help="Fourier order name of the gathered artefact when it differs from the chunks' "
                             "(the 'selected' sweep reusing the chunks of the integer order it resolves to)")


def concatenate(chunks: list[xr.Dataset]) -> xr.Dataset:
    """Join chunk datasets along their swept dimension, ordered by chunk index; check completeness."""
    if not chunks:
        raise ArtefactError("no chunk artefacts given")
    chunks = sorted(chunks, key=lambda d: int(d.attrs["chunk"]))
    n = int(chunks[0].attrs["chunks"])
    got = [int(d.attrs["chunk"]) for d in chunks]
    if got != list(range(n)):
        raise ArtefactError(f"sweep '{chunks[0].attrs['sweep']}': chunks {got} given, expected 0..{n - 1}")
    # the same sweep, the same settings and the same model: every chunk's stage parameters hash
    # alike (chunks of another configuration, e.g. another damping ratio or range, must not be
    # joined), and so do its inputs (the meshing and Fourier artefacts it was integrated from)
    for key in ("sweep", "load", "fourier_order", "hypoidlab_config_sha256", "hypoidlab_inputs_sha256"):
        vals = {str(d.attrs.get(key)) for d in chunks}
        if len(vals) > 1:
            raise ArtefactError(f"chunks of different {key}: {sorted(vals)}")
    dim = "zeta" if chunks[0].attrs["sweep"] == "regime" else "point"
    ds = xr.concat(chunks, dim=dim, data_vars="minimal", coords="minimal", compat="override",
                   combine_attrs="override")
    ds.attrs = {k: v for k, v in chunks[0].attrs.items() if k not in ("chunk",)}
    return ds


def relabel_order(ds: xr.Dataset, order: str | None) -> xr.Dataset:
    """Name the gathered sweep by ``order`` when its chunks were run under another order name.

    Used for the "selected" sweep when the order selected by the Fourier stage equals an integer
    order of the same sweep (both k and e): the model is then identical, so the workflow gathers
    that order's chunks instead of integrating the same sweep twice. The artefact records it:
    ``fourier_order`` = ``order``, ``same_run_as_order`` = the chunks' order."""
    run_order = str(ds.attrs["fourier_order"])
    if order is None or str(order) == run_order:
        return ds
    if str(order) != "selected":
        raise ArtefactError(f"--order {order}: only 'selected' may reuse the chunks of order {run_order}")
    orders = (int(ds.attrs["tvms_order"]), int(ds.attrs["te_order"]))
    n_te = 0 if ds.attrs["te_excitation"] == "none" else int(run_order)
    if orders != (int(run_order), n_te):
        raise ArtefactError(f"--order selected reusing order {run_order}: the chunks have k/e orders "
                            f"{orders}")
    ds = ds.copy()
    ds.attrs["fourier_order"] = str(order)
    ds.attrs["same_run_as_order"] = run_order
    return ds


def classify_all(ds: xr.Dataset, cls: dict) -> xr.Dataset:
    lead = ds["lle"].dims
    shape = ds["lle"].shape
    code = np.zeros(shape, dtype=np.int8)
    period = np.zeros(shape, dtype=np.int16)
    impact = np.zeros(shape, dtype=np.int8)
    xn, smp, lle = ds["x_n"].values, ds["samples"].values, ds["lle"].values
    st, dmin, dmax, b = (ds[k].values for k in ("status", "delta_min", "delta_max", "half_backlash"))
    prog = Progress("dynamics-gather", int(np.prod(shape)))
    for k, idx in enumerate(np.ndindex(*shape)):
        code[idx], period[idx], impact[idx] = classify_point(xn[idx], smp[idx], lle[idx], st[idx],
                                                             dmin[idx], dmax[idx], b[idx], cls)
        if (k + 1) % 500 == 0:
            prog(k + 1)
    ds = ds.copy()
    ds["response_class"] = variable(code, lead, "1", "response class of the Poincare samples",
                                    flag_values=np.arange(len(CLASS_LABELS), dtype=np.int8),
                                    flag_meanings=" ".join(s.replace("-", "_") for s in CLASS_LABELS))
    ds["period"] = variable(period, lead, "1", PERIOD_LONG_NAME)
    ds["impact_regime"] = variable(impact, lead, "1", "impact regime from the range of delta",
                                   flag_values=np.arange(len(IMPACT_LABELS), dtype=np.int8),
                                   flag_meanings=" ".join(s.replace(" ", "_").replace("-", "_")
                                                          for s in IMPACT_LABELS))
    return ds


def run(args):
    params = stage_params(args, "dynamics", CONFIG_KEYS)
    chunks = [read_artefact(p, kind="dynamics-sweep-chunk") for p in args.chunks]
    ds = classify_all(relabel_order(concatenate(chunks), args.order), params["classification"])
    write_artefact(ds, args.out, title=f"dynamics sweep '{ds.attrs['sweep']}' at {ds.attrs['load']:g} N m, "
                   f"Fourier order {ds.attrs['fourier_order']}", stage="dynamics-gather",
                   config_section=params, inputs=args.chunks, references=REFERENCES, kind="dynamics-sweep")
