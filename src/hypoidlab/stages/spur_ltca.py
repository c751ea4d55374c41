"""Spur LTCA: loaded tooth contact over the roll, written as the meshing artefact.

Reads the spur geometry artefact (flank grids, pair data, member masses) and the compliance
artefact (bulk FE influence numbers of both members, near field removed), adds the half-space
contact compliance, and solves the exact load distribution at every roll position and load
(docs/ltca.md). Writes the shared meshing schema (hypoidlab.meshing) for one mesh cycle plus
single-pair stiffness, load sharing, the pinion force map and the data of all computed cycles.
"""

from __future__ import annotations

import numpy as np

from ..io import ArtefactError, read_artefact, require_made_from, write_artefact
from ._common import Progress, add_params_argument, stage_params

REFERENCES = (
    "Conry T.F., Seireg A., J. Appl. Mech. 38 (1971) 387-392 (load distribution as a QP); "
    "Nocedal J., Wright S.J., Numerical Optimization, 2nd ed., Springer 2006, sec. 16.5; "
    "Johnson K.L., Contact Mechanics, CUP 1985, sec. 3.2; "
    "Wang et al., Adv. Mech. Eng. 16 (2024), doi:10.1177/16878132241261471 (EMF, EMP, CED, TVMS); "
    "ISO 6336-1:2019 (nominal tangential load)"
)


def add_arguments(parser):
    add_params_argument(parser, "spur.ltca")
    parser.add_argument("--geometry", required=True, help="spur geometry artefact (geometry.nc)")
    parser.add_argument("--compliance", required=True, help="spur compliance artefact (compliance.nc)")
    parser.add_argument("--out", required=True, help="output meshing artefact (meshing.nc)")


def _member_compliance(ds, tag, grid):
    from ..contact.ltca import MemberCompliance

    name = f"{tag}_bulk_compliance"
    if name not in ds:
        raise ArtefactError(f"compliance artefact lacks '{name}' (the {tag} bulk FE compliance)")
    var = ds[name]
    offsets = ds[f"{tag}_offset"].values.astype(int)
    shape = (int(var.attrs.get("grid_nu", grid.u.size)), int(var.attrs.get("grid_nv", grid.v.size)))
    if shape != grid.shape:
        raise ArtefactError(f"compliance artefact: {tag} compliance is on a {shape[0]}x{shape[1]} grid, "
                            f"the geometry's {tag} flank grid is {grid.shape[0]}x{grid.shape[1]}")
    return MemberCompliance(offsets, np.asarray(var.values, float), grid.u, grid.v)


def build_model(geometry_ds, compliance_ds, params):
    """(LTCAModel, SpurPair) from the two input artefacts and the validated parameters."""
    from ..contact.boussinesq import flank_influence
    from ..contact.ltca import LTCAModel
    from ..contact.separation import PairGeometry, spur_placements
    from ..geometry.spur import load_grids, load_pair

    pair = load_pair(geometry_ds)
    grids = load_grids(geometry_ds)
    cp = _member_compliance(compliance_ds, "pinion", grids["pinion"])
    cg = _member_compliance(compliance_ds, "gear", grids["gear"])
    pin_place, gear_place, phi2_ref = spur_placements(pair.a_w, pair.pinion.z, pair.gear.z)
    geo = PairGeometry(grids["pinion"], grids["gear"], pin_place, gear_place)
    contact = flank_influence(grids["pinion"], pair.pinion.E, pair.pinion.nu, pair.gear.E, pair.gear.nu,
                              near=params["contact_near"])
    model = LTCAModel(geo, cp, cg, contact, n_pairs=params["n_pairs"], phi2_ref=phi2_ref,
                      cutoff=params["separation_cutoff"], subsamples=tuple(params["cell_samples"]),
                      cell_gap=params["cell_gap"])
    return model, pair


def gear_torques(pair, line_loads_n_per_mm) -> np.ndarray:
    """Gear torque T2 = w b d2/2 (N m) of nominal line loads w = F_t/b (N/mm → N/m)."""
    w = np.asarray(line_loads_n_per_mm, float) * 1e3
    b = min(pair.pinion.b, pair.gear.b)
    return w * b * pair.gear.r


def check_pinion_root(res, line_loads) -> None:
    """Stop if a cell on the lowest row of the pinion flank grid carries load: the mating tip
    reaches the grid's root-side end, a truncation of the flank (at most the form circle; below
    it the fillet), so the contact would lie beyond the modelled flank. Names load and position
    (the gear side is checked by the engine, ``LTCAModel``; docs/ltca.md, *Edge contact*)."""
    root = res.force_map[:, :, :, 0, :].sum(axis=(2, 3))  # (load, roll) N
    if np.any(root > 0):
        il, j = (int(i) for i in np.argwhere(root > 0)[0])
        raise ArtefactError(
            f"spur LTCA at pinion angle {res.roll[j]:.6g} rad, line load {line_loads[il]:g} N/mm: "
            f"{root[il, j]:.4g} N on the lowest row of the pinion flank grid, the root-side end of the "
            "grid: contact beyond the modelled flank; increase spur.geometry.sap_margin")


def meshing_dataset(res, pair, geometry_ds, params, n_roll):
    """The meshing artefact (first mesh cycle) plus extra variables of all computed cycles."""
    from ..contact.ltca import LOADED_SHARE
    from ..meshing import build_meshing, mesh_period

    sl = slice(0, n_roll)
    total = res.pair_force.sum(-1, keepdims=True)
    share = np.divide(res.pair_force, total, out=np.zeros_like(res.pair_force), where=total > 0)
    data = {
        "emf": res.emf[:, sl], "emf_vector": res.emf_vector[:, sl], "emp": res.emp[:, sl],
        "loa": res.loa[:, sl], "lambda_pinion": res.lambda_pinion[:, sl],
        "lambda_gear": res.lambda_gear[:, sl], "ute": res.ute[sl], "lte": res.lte[:, sl],
        "ced": res.ced[:, sl], "tvms": res.tvms[:, sl], "tvms_tangent": res.tvms_tangent[:, sl],
        "pair_force": res.pair_force[:, sl], "contact_ratio": res.contact_ratio(),
        "pair_stiffness": res.pair_stiffness[:, sl], "load_sharing": share[:, sl],
    }
    pin = geometry_ds
    shp = res.force_map.shape[-2:]
    extra = {
        "line_load": (("load",), np.asarray(params["loads_sorted"], float) * 1e3, "N m-1",
                      "nominal line load F_t/b at the gear reference circle"),
        "theta": (("load", "roll"), res.theta[:, sl], "rad", "rigid approach of the LTCA as a gear angle"),
        "pinion_teeth": (("roll", "pair"), res.pinion_teeth[sl], "1", "pinion tooth index of each pair"),
        "force_map": (("load", "roll", "pair", "pinion_u", "pinion_v"), res.force_map[:, sl], "N",
                      "normal force of each pinion flank node (LTCA cell)"),
        "cell_area": (("pinion_u", "pinion_v"), pin["pinion_area"].values, "m2",
                      "tributary area of each pinion flank node (pressure = force_map / cell_area)"),
        "n_cells": (("load", "roll"), res.n_cells[:, sl], "1", "cells in the contact problem"),
        "n_loaded_cells": (("load", "roll"), res.n_loaded[:, sl], "1", "cells carrying load"),
        "torque_residual": (("load", "roll"), res.torque_residual[:, sl], "1",
                            "relative torque balance residual |h.p - T|/T"),
        "kkt_residual": (("load", "roll"), res.kkt_residual[:, sl], "1",
                         "relative KKT residual of the load distribution"),
        "torque_mismatch": (("load", "roll"), res.torque_mismatch[:, sl], "1",
                            "(T - emf lambda_gear)/T, zero without wrench pitch"),
        "emf_all": (("load", "roll_all"), res.emf, "N", "equivalent meshing force, all computed cycles"),
        "ced_all": (("load", "roll_all"), res.ced, "m", "CED, all computed cycles"),
        "tvms_all": (("load", "roll_all"), res.tvms, "N m-1", "secant TVMS, all computed cycles"),
        "lte_all": (("load", "roll_all"), res.lte, "rad", "loaded TE, all computed cycles"),
        "ute_all": (("roll_all",), res.ute, "rad", "unloaded TE, all computed cycles"),
        "pair_force_all": (("load", "roll_all", "pair"), res.pair_force, "N", "pair forces, all cycles"),
        "pair_stiffness_all": (("load", "roll_all", "pair"), res.pair_stiffness, "N m-1",
                               "single-pair stiffness, all cycles"),
    }
    w = params["reference_pinion_speed"]
    attrs = dict(
        z_pinion=int(pair.pinion.z), z_gear=int(pair.gear.z),
        pinion_axis=[0.0, 0.0, 1.0], gear_axis=[0.0, 0.0, -1.0],
        pinion_centre=[0.0, 0.0, 0.0], gear_centre=[0.0, float(pair.a_w), 0.0],
        reference_pinion_speed=float(w), mesh_frequency=float(pair.pinion.z * w / (2 * np.pi)),
        gear_kind="spur",
        pinion_mass=float(geometry_ds.attrs["pinion_mass"]), gear_mass=float(geometry_ds.attrs["gear_mass"]),
        pinion_inertia=float(geometry_ds.attrs["pinion_inertia"]),
        gear_inertia=float(geometry_ds.attrs["gear_inertia"]),
        roll_centre=float(res.phi_centre), loaded_share_threshold=LOADED_SHARE,
        pair_order="pair 0 entered the mesh first (most advanced pinion tooth)",
        roll_definition="pinion angle phi1 (rad); phi1 = 0 with pinion tooth 0 symmetric about +y",
        geometric_contact_ratio=float(pair.contact_ratio),
        max_torque_residual=float(res.torque_residual.max()),
        max_kkt_residual=float(res.kkt_residual.max()),
        cell_gap=params["cell_gap"],
    )
    nr = res.emf.shape[1]
    if nr >= 2 * n_roll:
        c1, c2 = res.tvms[:, :n_roll], res.tvms[:, n_roll:2 * n_roll]
        attrs["periodicity_error"] = float(np.max(np.abs(c2 - c1) / np.abs(c1)))
    ds = build_meshing(res.torque, res.roll[sl], data, attrs, extra)
    gu = geometry_ds["pinion_u"]
    gv = geometry_ds["pinion_v"]
    ds = ds.assign_coords(
        roll_all=("roll_all", res.roll, {"units": "rad", "long_name": "pinion roll angle, all cycles"}),
        pinion_u=("pinion_u", gu.values[: shp[0]], dict(gu.attrs)),
        pinion_v=("pinion_v", gv.values[: shp[1]], dict(gv.attrs)),
        pair=("pair", np.arange(res.pair_force.shape[-1]),
              {"units": "1", "long_name": "tracked tooth pair (0 entered first)"}),
    )
    period = mesh_period(pair.pinion.z)
    assert abs((res.roll[1] - res.roll[0]) * n_roll - period) < 1e-9 * period
    return ds


def run(args):
    from ..contact.ltca import roll_loop
    from ..contact.solver import SolverError
    from ..meshing import validate_meshing

    params = stage_params(args, "spur_ltca")
    geometry_ds = read_artefact(args.geometry, kind="spur-geometry")
    compliance_ds = read_artefact(args.compliance, kind="spur-compliance")
    require_made_from(compliance_ds, args.compliance, args.geometry, "geometry artefact")
    for key in ("pinion_mass", "gear_mass", "pinion_inertia", "gear_inertia"):
        if key not in geometry_ds.attrs:
            raise ArtefactError(f"{args.geometry}: missing attribute '{key}'")
    params["loads_sorted"] = sorted(params["loads"])
    model, pair = build_model(geometry_ds, compliance_ds, params)
    torques = gear_torques(pair, params["loads_sorted"])
    n_roll, cycles = params["n_roll"], params["cycles"]
    progress = Progress("spur-ltca", n_roll * cycles)
    try:
        res = roll_loop(model, torques, n_roll, cycles, single_pair=params["single_pair_stiffness"],
                        progress=progress)
    except SolverError as exc:  # no convergence, or contact beyond the gear grid: load and position
        raise ArtefactError(f"spur LTCA: {exc}") from exc
    check_pinion_root(res, params["loads_sorted"])
    ds = meshing_dataset(res, pair, geometry_ds, params, n_roll)
    validate_meshing(ds, args.out)
    params.pop("loads_sorted")
    write_artefact(ds, args.out, title="spur gear pair: loaded tooth contact analysis (meshing)",
                   stage="spur-ltca", config_section=params, inputs=[args.geometry, args.compliance],
                   references=REFERENCES, kind="meshing")
