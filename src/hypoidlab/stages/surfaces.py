"""Generated hypoid tooth surfaces: flank grids of both members and flanks, and the ease-off.

Reads the case and the settings artefact, maps every node of the projected tooth plane
(bounded by the face cone, the root cone or the cut slot bottom, the toe and the heel) to the
flank by solving the equation of meshing, and writes FlankGrids (body frames) with positions,
normals, areas and principal curvatures, the placements of the members for each flank pair,
the ease-off of the pinion relative to the exact conjugate of the gear, and the root-fillet grids
below the flanks (``{member}_{side}_fillet_*``, docs/hypoid_geometry.md Method 5)."""

from __future__ import annotations

import sys

import numpy as np
import xarray as xr

from ..io import read_artefact, require_made_from, write_artefact
from ._common import add_params_argument, stage_params

#: the keys of hypoid.geometry this stage reads
CONFIG_KEYS = ("gear_grid", "pinion_grid", "root_margin", "pinion_top_fraction")


def add_arguments(parser):
    add_params_argument(parser, "hypoid.geometry")
    parser.add_argument("--case", required=True, help="hypoid case file")
    parser.add_argument("--settings", required=True, help="settings artefact of machine-settings")
    parser.add_argument("--out", required=True, help="surfaces artefact (netCDF)")


def build_surfaces(pair, gens, params):
    """{(member, side): (FlankGrid, info)} and ease-off grids {side: array (nu, nv)}."""
    from ..geometry.hypoid.generation import GenerationError
    from ..geometry.hypoid.machine import SIDES
    from ..geometry.hypoid.surfaces import check_not_pointed, flank_grid

    gg, pg = params["gear_grid"], params["pinion_grid"]
    u0 = params["root_margin"]  # the gear's first row above its fillet junction; the pinion's
    # lowest row lies on its lower boundary, the clearance line the gear tip reaches
    clearance = pair.pinion.h_fm - pair.gear.h_am
    depth = pair.pinion.h_fm + pair.pinion.h_am
    out, ease = {}, {}
    for side in SIDES:
        g = gens[(side, "gear")]
        grid, X, info = flank_grid(g, pair.gear, "gear", side, gg["nu"], gg["nv"], u0=u0)
        info["params"] = X
        out[("gear", side)] = (grid, info)
        p = gens[(side, "pinion")]
        grid, X, info = flank_grid(p, pair.pinion, "pinion", side, pg["nu"], pg["nv"], u0=0.0,
                                   u1=params["pinion_top_fraction"],
                                   root_lift=clearance, depth_for_lift=depth, max_lifts=8)
        info["params"] = X
        out[("pinion", side)] = (grid, info)
        wk = info["width_factor"]
        try:
            conj, _, _ = flank_grid(gens[(side, "pinion_conjugate")], pair.pinion, "pinion", side,
                                    pg["nu"], pg["nv"], u0=0.0, u1=info["u_top"],
                                    width=(wk * pair.pinion.b_toe, wk * pair.pinion.b_heel),
                                    root_lift=info["root_lift"])
            ease[side] = ((conj.position - grid.position) * conj.normal).sum(-1)
        except GenerationError as exc:
            print(f"surfaces: warning: no {side} ease-off (the exact conjugate pinion flank cannot be "
                  f"gridded on the pinion's bounds: {exc}); stored as NaN", file=sys.stderr)
            ease[side] = np.full(grid.shape, np.nan)
    for member in ("gear", "pinion"):
        check_not_pointed(out[(member, "drive")][0], out[(member, "coast")][0], member)
    return out, ease


def build_fillets(pair, gens, grids, pinion_edge_radius: float) -> dict:
    """{(member, side): fillet dict of ``surfaces.fillet_grid``} below every working-flank grid:
    the gear's formate fillet (its own blade edge radius) and the pinion's generated fillet (the
    pinion cutter's tip edge radius ``pinion_edge_radius``, m, ``machine.pinion_fillet_generator``).
    The flank grids are not changed."""
    from ..geometry.hypoid.generation import GenerationError
    from ..geometry.hypoid.machine import SIDES, check_pinion_edge_radius, pinion_fillet_generator
    from ..geometry.hypoid.surfaces import fillet_grid

    check_pinion_edge_radius(pair, {s: gens[(s, "gear")].blade.alpha for s in SIDES}, pinion_edge_radius)
    out = {}
    for side in SIDES:
        grid, info = grids[("gear", side)]
        out[("gear", side)] = fillet_grid(gens[(side, "gear")], pair.gear, info["params"][0], grid.v,
                                          what=f"gear {side} fillet")
        grid, info = grids[("pinion", side)]
        gen = pinion_fillet_generator(pair, gens[(side, "pinion")], side, pinion_edge_radius)
        try:
            fil = fillet_grid(gen, pair.pinion, info["params"][0], grid.v, what=f"pinion {side} fillet")
        except GenerationError as exc:
            # limits of the virtual generator below the working flank (the flank grid, down to the
            # mating tip's clearance line, reaches the region the blade tip cuts; or the envelope of
            # the extended blade folds there): no pinion fillet grid for this flank, the reason is stored
            msg = f"{exc} [machine_settings.pinion.edge_radius = {pinion_edge_radius * 1e3:.4g} mm]"
            print(f"surfaces: warning: no pinion {side} fillet grid: {msg}", file=sys.stderr)
            out[("pinion", side)] = {"skipped": msg}
            continue
        fil["r_e"] = gen.blade.r_e
        out[("pinion", side)] = fil
    for side in SIDES:
        out[("gear", side)]["r_e"] = gens[(side, "gear")].blade.r_e
    return out


def fillet_dataset(fillets: dict) -> xr.Dataset:
    """Fillet grids as variables ``{member}_{side}_fillet_*`` on dims ``{member}_{side}_fillet_u`` and
    the flank grid's ``{member}_{side}_v``."""
    ds = xr.Dataset()
    for (member, side), f in fillets.items():
        pre = f"{member}_{side}_"
        ds.attrs[pre + "fillet_status"] = f.get("skipped", "generated")
        if "skipped" in f:
            continue
        du, dv = pre + "fillet_u", pre + "v"
        kind = "formate copy of the cutter edge radius" if member == "gear" else \
            "envelope of the pinion cutter's edge arc over the roll"
        ds[pre + "fillet_position"] = ((du, dv, "xyz"), f["position"],
                                       {"units": "m", "long_name": f"root fillet point, body frame ({kind})"})
        ds[pre + "fillet_normal"] = ((du, dv, "xyz"), f["normal"],
                                     {"units": "1", "long_name": "root fillet outward unit normal"})
        ds[pre + "fillet_h"] = ((du, dv), f["h"], {"units": "m", "long_name": "height of the fillet node "
                                "along the profile line of its column (from the pitch-cone point)"})
        ds[pre + "fillet_root_offset"] = ((dv,), f["h"][-1] - f["h_root"],
                                          {"units": "m", "long_name": "end of the fillet (slot bottom) above "
                                           "the blank's root cone along the profile line"})
        ds[pre + "fillet_edge_radius"] = ((), float(f["r_e"]), {"units": "m",
                                         "long_name": "cutter blade edge radius generating the fillet"})
        lname = ("fillet parameter: 0 junction with the flank grid's lowest row, 0.5 start of the edge "
                 "arc, 1 slot bottom")
        ds = ds.assign_coords({du: (du, f["u"], {"units": "1", "long_name": lname})})
    return ds


def run(args):
    from ..geometry.hypoid.machine import SIDES, generators_from_dataset
    from ..geometry.hypoid.tca import generator_phases, placements
    from .machine_settings import load_pair

    params = stage_params(args, "hypoid_geometry", CONFIG_KEYS)
    _, _, pair, settings = load_pair(args.case)
    settings_ds = read_artefact(args.settings, kind="hypoid-settings")
    require_made_from(settings_ds, args.settings, args.case, "case")
    gens = generators_from_dataset(settings_ds)
    grids, ease = build_surfaces(pair, gens, params)
    fillets = build_fillets(pair, gens, grids, settings["pinion"]["edge_radius"] * 1e-3)
    parts = []
    for (member, side), (grid, info) in grids.items():
        pre = f"{member}_{side}_"
        ds = grid.to_dataset(prefix=pre)
        for k in ("h_low", "h_top"):
            ds[pre + k] = ((pre + "v",), info[k], {"units": "m",
                                                 "long_name": f"flank boundary {k} along the profile line"})
        ds[pre + "root_lift"] = ((), info["root_lift"], {"units": "m",
                                                        "long_name": "lower boundary above the root cone"})
        if member == "pinion":
            ds[pre + "u_tip"] = ((), float(params["pinion_top_fraction"]),
                                 {"units": "1", "long_name": "u of the pinion top-land edge (tip of the "
                                  "modelled flank): the grid's top row is the real tip when u[-1] >= u_tip"})
        ds[pre + "v"].attrs.update(units="m",
                                   long_name="face position L from the calculation point (toe to heel)")
        ds[pre + "u"].attrs["long_name"] = "fraction of the depth from the lower boundary to the face cone"
        parts.append(ds)
    out = xr.merge(parts)
    fds = fillet_dataset(fillets)
    out = xr.merge([out, fds])
    out.attrs.update(fds.attrs)
    for side in SIDES:
        pin, gear = placements(pair, side, phases=generator_phases(gens[(side, "pinion")],
                                                                   gens[(side, "gear")]))
        for name, pl in (("pinion", pin), ("gear", gear)):
            pre = f"{name}_{side}_"
            out[pre + "axis"] = (("xyz",), pl.axis,
                                 {"units": "1", "long_name": "running-sense unit axis, pair frame"})
            out[pre + "centre"] = (("xyz",), pl.centre,
                                   {"units": "m", "long_name": "crossing point on the axis, pair frame"})
            out[pre + "mount"] = (("xyz", "body_axis"), pl.mount,
                                  {"units": "1", "long_name": "body axes in the pair frame at zero rotation"})
        out[f"ease_off_{side}"] = ((f"pinion_{side}_u", f"pinion_{side}_v"), ease[side],
                                   {"units": "m", "long_name": "pinion ease-off: material removed relative "
                                    "to the exact conjugate of the gear, along its normal"})
    out = out.assign_coords(body_axis=("body_axis", np.array(["x", "y", "z"]),
                                       {"units": "1", "long_name": "body axis"}))
    out.attrs.update(z1=pair.pinion.z, z2=pair.gear.z, offset_sign=int(pair.eps))
    write_artefact(out, args.out, title="hypoid tooth surfaces", stage="surfaces",
                   config_section=params, inputs=[args.case, args.settings], kind="hypoid-surfaces",
                   references="Litvin & Fuentes 2004 ch. 6, 21; docs/hypoid_geometry.md")
