"""Hypoid LTCA: loaded tooth contact over one mesh cycle at every load, the meshing artefact.

Reads the hypoid surfaces artefact (flank grids and placements of both members), the bulk FE
compliance of both members (near field removed), the blank artefact (material, masses,
inertias, reference speed) and the case file (blank data for the projected tooth plane), adds
the half-space contact compliance and solves the exact load distribution at every roll
position and gear torque (docs/ltca_hypoid.md). Writes the shared meshing schema
(hypoidlab.meshing) plus the node-based CED cross-check, edge contact, contact forces and
pressures, and the contact points on the gear's projected tooth plane.
"""

from __future__ import annotations

import sys

import numpy as np

from ..io import ArtefactError, read_artefact, require_made_from, write_artefact
from ._common import Progress, add_params_argument, stage_params

REFERENCES = (
    "Wang et al., Adv. Mech. Eng. 16 (2024), doi:10.1177/16878132241261471 (EMF, EMP, LTE, CED, TVMS, "
    "contact ratio, eqs. 7-10); Conry T.F., Seireg A., J. Appl. Mech. 38 (1971) 387-392; "
    "Sheveleva G.I. et al., Mech. Mach. Theory 42 (2007) 198-215; Johnson K.L., Contact Mechanics, "
    "CUP 1985, sec. 3.2; Litvin F.L., Fuentes A., Gear Geometry and Applied Theory, 2nd ed., 2004"
)

def add_arguments(parser):
    add_params_argument(parser, "hypoid.ltca")
    parser.add_argument("--case", required=True, help="hypoid case file (blank data)")
    parser.add_argument("--surfaces", required=True, help="hypoid surfaces artefact (surfaces.nc)")
    parser.add_argument("--compliance-pinion", required=True, help="pinion compliance artefact")
    parser.add_argument("--compliance-gear", required=True, help="gear compliance artefact")
    parser.add_argument("--blank", required=True, help="hypoid blank artefact (blank.nc)")
    parser.add_argument("--tca", help="unloaded TCA artefact (tca.nc), optional: its tangency TE and "
                        "contact path are stored alongside for comparison")
    parser.add_argument("--out", required=True, help="output meshing artefact (meshing.nc)")


def grid_of(surfaces_ds, member: str, side: str):
    from ..geometry.grid import FlankGrid

    pre = f"{member}_{side}_"
    if f"{pre}position" not in surfaces_ds:
        raise ArtefactError(f"surfaces artefact lacks the {member} {side} flank grid ('{pre}position')")
    return FlankGrid.from_dataset(surfaces_ds, prefix=pre)


def placement_of(surfaces_ds, member: str, side: str, z: int):
    from ..contact.separation import MemberPlacement

    pre = f"{member}_{side}_"
    for k in ("axis", "centre", "mount"):
        if pre + k not in surfaces_ds:
            raise ArtefactError(f"surfaces artefact lacks the {member} placement '{pre}{k}'")
    return MemberPlacement(surfaces_ds[pre + "axis"].values.astype(float),
                           surfaces_ds[pre + "centre"].values.astype(float),
                           surfaces_ds[pre + "mount"].values.astype(float), int(z))


def member_compliance(ds, member: str, grid):
    """MemberCompliance from a compliance artefact (variable ``[prefix]bulk_compliance``)."""
    from ..contact.ltca import MemberCompliance

    if ds.attrs.get("member") != member:
        raise ArtefactError(f"passed as the {member} compliance, but the artefact is the "
                            f"{ds.attrs.get('member', '(no member attribute)')}'s")
    names = [n for n in ds.data_vars if str(n).endswith("bulk_compliance")]
    if not names:
        raise ArtefactError(f"{member} compliance artefact has no '*bulk_compliance' variable")
    name = f"{member}_bulk_compliance" if f"{member}_bulk_compliance" in names else names[0]
    pre = name[: -len("bulk_compliance")]
    var = ds[name]
    shape = (int(var.attrs.get("grid_nu", grid.u.size)), int(var.attrs.get("grid_nv", grid.v.size)))
    if shape != grid.shape or var.shape[1] != grid.u.size * grid.v.size:
        raise ArtefactError(f"{member} compliance is on a {shape[0]}x{shape[1]} grid, the surfaces "
                            f"artefact's {member} flank grid is {grid.shape[0]}x{grid.shape[1]}")
    if "flank_position" in ds and not np.allclose(ds["flank_position"].values, grid.position, rtol=0,
                                                  atol=1e-9):
        raise ArtefactError(f"{member} compliance was computed on another flank grid than the surfaces "
                            f"artefact's {grid.side} flank (stale compliance artefact?)")
    offsets = ds[f"{pre}offset"].values.astype(int)
    return MemberCompliance(offsets, np.asarray(var.values, float), grid.u, grid.v), var


def boundary_from(surfaces_ds, pair, side: str):
    """FlankBoundary: which grid edges are truncations of the tooth (see docs/ltca_hypoid.md)."""
    from ..contact.hypoid_ltca import FlankBoundary

    real = {}
    pre = f"pinion_{side}_"
    if pre + "u_tip" not in surfaces_ds:
        raise ArtefactError(f"surfaces artefact lacks '{pre}u_tip' (u of the pinion top-land edge, written "
                            "by the surfaces stage): cannot tell whether the pinion grid reaches the tip; "
                            "regenerate the surfaces artefact")
    u_tip = float(surfaces_ds[pre + "u_tip"])
    u = surfaces_ds[pre + "u"].values
    v = surfaces_ds[pre + "v"].values
    clearance = pair.pinion.h_fm - pair.gear.h_am
    lift = float(surfaces_ds[pre + "root_lift"]) if pre + "root_lift" in surfaces_ds else clearance
    real["pinion_root"] = lift <= clearance + 1e-9
    real["pinion_tip"] = float(u[-1]) >= u_tip - 1e-9
    real["pinion_toe"] = float(v[0]) <= -pair.pinion.b_toe * (1 - 1e-6)
    real["pinion_heel"] = float(v[-1]) >= pair.pinion.b_heel * (1 - 1e-6)
    gv = surfaces_ds[f"gear_{side}_v"].values
    real["gear_toe"] = float(gv[0]) <= -pair.gear.b_toe * (1 - 1e-6)
    real["gear_heel"] = float(gv[-1]) >= pair.gear.b_heel * (1 - 1e-6)
    return FlankBoundary(real)


def cell_shear(value, cells, gear_grid, pinion_place, gear_place) -> float:
    """The contact cells' shear du/dv (1/m) for ``hypoid.ltca.contact_cell_shear``: the number
    itself, or for ``auto`` the slope of the contact line from the rigid TCA
    (:func:`~hypoidlab.contact.separation.contact_line_slope`); a line that cannot be measured
    stops with the key and the remedy."""
    from ..config import ConfigError
    from ..contact.separation import PairGeometry, contact_line_slope

    if value != "auto":
        return float(value)
    try:
        return contact_line_slope(PairGeometry(cells, gear_grid, pinion_place, gear_place))
    except ValueError as exc:
        raise ConfigError(f"hypoid.ltca.contact_cell_shear: 'auto' cannot be measured ({exc}); "
                          f"give the slope du/dv in 1/m, or 0 for the grid's boxes") from exc


def build_model(surfaces_ds, comp_p, comp_g, E: float, nu: float, params):
    from ..contact.boussinesq import flank_influence
    from ..contact.hypoid_ltca import HypoidLTCAModel
    from ..contact.separation import FlankSurface, PairGeometry

    side = params["side"]
    z1, z2 = int(surfaces_ds.attrs["z1"]), int(surfaces_ds.attrs["z2"])
    gp, gg = grid_of(surfaces_ds, "pinion", side), grid_of(surfaces_ds, "gear", side)
    pp, pg = placement_of(surfaces_ds, "pinion", side, z1), placement_of(surfaces_ds, "gear", side, z2)
    cp, vp = member_compliance(comp_p, "pinion", gp)
    cg, vg = member_compliance(comp_g, "gear", gg)
    # contact cells: the pinion grid, each cell split f × f (or f_u × f_v) times by
    # contact_refinement; the bulk FE compliance stays on the grid's nodes and is interpolated
    # bilinearly at the cells
    cells = FlankSurface(gp).resample(params["contact_refinement"])
    geo = PairGeometry(cells, gg, pp, pg, shear=cell_shear(params["contact_cell_shear"], cells, gg, pp, pg))
    contact = flank_influence(cells, E, nu, E, nu, near=params["contact_near"], shear=geo.shear)
    model = HypoidLTCAModel(geo, cp, cg, contact, n_pairs=params["n_pairs"], phi2_ref=0.0,
                            cutoff=params["separation_cutoff"], cell_gap=params["cell_gap"])
    fe = {"pinion_fe_dof": int(vp.attrs.get("dof", 0)), "gear_fe_dof": int(vg.attrs.get("dof", 0))}
    return model, fe


def meshing_dataset(res, model, pair, blank_ds, surfaces_ds, params, fe: dict):
    """The meshing artefact of a :class:`~hypoidlab.contact.hypoid_ltca.HypoidLTCAResult`."""

    from ..contact.hypoid_ltca import EDGES, projected_plane
    from ..contact.ltca import LOADED_SHARE
    from ..meshing import build_meshing

    rr = res.roll
    total = rr.pair_force.sum(-1, keepdims=True)
    share = np.divide(rr.pair_force, total, out=np.zeros_like(rr.pair_force), where=total > 0)
    data = {
        "emf": rr.emf, "emf_vector": rr.emf_vector, "emp": rr.emp, "loa": rr.loa,
        "lambda_pinion": rr.lambda_pinion, "lambda_gear": rr.lambda_gear, "ute": rr.ute, "lte": rr.lte,
        "ced": rr.ced, "tvms": rr.tvms, "tvms_tangent": rr.tvms_tangent, "pair_force": rr.pair_force,
        "contact_ratio": rr.contact_ratio(), "load_sharing": share,
    }
    if params["single_pair"]:
        data["pair_stiffness"] = rr.pair_stiffness
    side = params["side"]
    plane = projected_plane(res.gear_point_body, pair.gear)
    gap = np.where(np.isfinite(res.gap), res.gap, np.nan)
    emf = rr.emf[:, :, None]
    edge_share = (res.edge_force / emf).max(axis=1)
    p5 = ("load", "roll", "pair", "pinion_u", "pinion_v")
    p3 = ("load", "roll", "pair")
    extra = {
        "theta": (("load", "roll"), rr.theta, "rad", "rigid approach of the LTCA as a gear angle"),
        "ced_contact": (("load", "roll"), res.ced_contact, "m", "CED from the elastic displacements of "
                        "both members at the load centre of each pair, lambda_g sum_a (T_a/T) w_a/h_a"),
        "ced_contact_discrepancy": (("load", "roll"), res.ced_contact_discrepancy, "1",
                                    "(ced_contact - ced)/ced, displacement-based vs transmission-error CED"),
        "ced_separation_term": (("load", "roll"), res.ced_separation_term, "1", "part of "
                                "ced_contact_discrepancy from unloaded separations at the load centres, "
                                "-sum_a (T_a/T) s_a/(h_a theta)"),
        "ced_gap_term": (("load", "roll"), res.ced_gap_term, "1", "part of ced_contact_discrepancy from "
                         "the loaded gaps at the load centres, sum_a (T_a/T) g_a/(h_a theta)"),
        "ced_te_pairs": (("load", "roll"), res.ced_te_pairs, "m", "CED from each loaded pair's own "
                         "loaded-minus-unloaded TE, lambda_g sum_a (T_a/T)(theta - pair_unloaded_offset_a)"),
        "ced_contact_pair_discrepancy": (("load", "roll"), res.ced_contact_pair_discrepancy, "1",
                                         "(ced_contact - ced_te_pairs)/ced_te_pairs"),
        "pair_unloaded_offset": (("roll", "pair"), res.pair_offset, "rad",
                                 "gear rotation closing each pair's smallest unloaded separation, "
                                 "min_k s_k/h_k: how far the pair's own unloaded TE lies below the mesh's "
                                 "(0 for the pair in rigid contact; nan: the pair cannot touch)"),
        "cell_offset": (("roll", "pair"), res.roll.cell_offset, "rad",
                        "gear rotation taken out of each pair's cell gaps so that their closure is the "
                        "pair's exact rigid contact (0 for closest-point cells; cell_gap attribute)"),
        "centre_approach": (p3, np.nan_to_num(res.centre_approach), "m", "elastic approach of both members "
                            "at each pair's load centre along its normal, w_a (0: pair not loaded)"),
        "centre_separation": (p3, np.nan_to_num(res.centre_separation), "m", "unloaded separation at "
                              "each pair's load centre, s_a (0: pair not loaded)"),
        "ced_node": (("load", "roll"), res.ced_node, "m", "CED as the force-weighted elastic displacement "
                     "of the loaded cells, sum p_k w_k / emf (patch average, diagnostic)"),
        "ced_discrepancy": (("load", "roll"), res.ced_discrepancy, "1",
                            "(ced_node - ced)/ced, node-based vs transmission-error CED"),
        "ced_node_peak": (("load", "roll"), res.ced_node_peak, "m", "CED at the deepest contact node, "
                          "lambda_g max_k(w_k/h_k)"),
        "ced_peak_discrepancy": (("load", "roll"), res.ced_node_peak / rr.ced - 1.0, "1",
                                 "(ced_node_peak - ced)/ced"),
        "separation_share": (("load", "roll"), res.separation_share, "1",
                             "share of the rigid approach closing unloaded separations, sum p s/(T theta)"),
        "edge_force": (("load", "roll", "edge"), res.edge_force, "N", "normal force on cells at each "
                       "flank edge (edge contact)"),
        "edge_share": (("load", "edge"), edge_share, "1",
                       "largest share of the emf on each edge over the cycle"),
        "edge_contact": (("load",), (edge_share.max(axis=1) > params["edge_share_threshold"]).astype(np.int8),
                         "1", "1 where contact reaches a flank edge (share above edge_share_threshold)"),
        "contact_force": (p5, res.contact_force, "N", "normal force of each pinion flank node (LTCA cell)"),
        "contact_pressure": (p5, res.contact_pressure, "Pa",
                             "mean contact pressure of each cell, force/area"),
        "cell_area": (("pinion_u", "pinion_v"), model.geo.pinion.area, "m2",
                      "tributary area of each pinion node"),
        "gear_plane": (("roll", "pair", "pinion_u", "pinion_v", "plane"), plane, "m",
                       "gear point met by each pinion node on the gear's projected tooth plane (L, h) "
                       "(NaN where its normal line misses the gear flank, as unloaded_gap)"),
        "unloaded_gap": (("roll", "pair", "pinion_u", "pinion_v"), gap, "m",
                         "unloaded separation along the pinion normal at the rigid position: for "
                         "cells near the contact the cell's gap (mean over its box or its closest "
                         "point, hypoid.ltca.cell_gap, turned by cell_offset), the node's elsewhere "
                         "(NaN: cannot touch)"),
        "gear_boundary_low": (("gear_v",), surfaces_ds[f"gear_{side}_h_low"].values, "m",
                              "lower flank boundary h of the gear on its projected tooth plane"),
        "gear_boundary_top": (("gear_v",), surfaces_ds[f"gear_{side}_h_top"].values, "m",
                              "upper flank boundary h of the gear on its projected tooth plane"),
        "pinion_teeth": (("roll", "pair"), res.pinion_teeth, "1", "pinion body tooth number of each pair"),
        "untracked_closure": (("roll",), np.where(np.isfinite(res.untracked_closure), res.untracked_closure,
                                                  np.nan), "rad",
                              "first-order rigid closure min s/h of the nearest untracked pairs "
                              "(must exceed theta; values >> 1 rad: far out of mesh, not a rotation)"),
        "n_cells": (("load", "roll"), rr.n_cells, "1", "cells in the contact problem"),
        "n_loaded_cells": (("load", "roll"), rr.n_loaded, "1", "cells carrying load"),
        "torque_residual": (("load", "roll"), rr.torque_residual, "1", "relative torque balance |h.p - T|/T"),
        "kkt_residual": (("load", "roll"), rr.kkt_residual, "1", "relative KKT residual"),
        "torque_mismatch": (("load", "roll"), rr.torque_mismatch, "1", "(T - emf lambda_gear)/T"),
    }
    w = float(blank_ds["pinion_speed"])
    gp = placement_of(surfaces_ds, "gear", side, pair.gear.z)
    pp = placement_of(surfaces_ds, "pinion", side, pair.pinion.z)
    attrs = dict(
        z_pinion=int(pair.pinion.z), z_gear=int(pair.gear.z),
        pinion_axis=[float(x) for x in pp.axis], gear_axis=[float(x) for x in gp.axis],
        pinion_centre=[float(x) for x in pp.centre], gear_centre=[float(x) for x in gp.centre],
        reference_pinion_speed=w, mesh_frequency=float(pair.pinion.z * w / (2 * np.pi)),
        gear_kind="hypoid", flank_side=side,
        pinion_mass=float(blank_ds["mass1"]), gear_mass=float(blank_ds["mass2"]),
        pinion_inertia=float(blank_ds["J1"]), gear_inertia=float(blank_ds["J2"]),
        roll_centre=float(rr.phi_centre), loaded_share_threshold=LOADED_SHARE,
        pair_order="pair 0 entered the mesh first", tooth_sense=int(model.sense),
        max_torque_residual=float(rr.torque_residual.max()), max_kkt_residual=float(rr.kkt_residual.max()),
        max_abs_ced_discrepancy=float(np.abs(res.ced_discrepancy).max()),
        max_abs_ced_contact_discrepancy=float(np.abs(res.ced_contact_discrepancy).max()),
        max_abs_ced_contact_pair_discrepancy=float(np.abs(res.ced_contact_pair_discrepancy).max()),
        cells_per_pair=int(model.geo.n_nodes), pairs=int(model.n_pairs), **fe,
        edges=",".join(EDGES), plane_axes="L (along the gear pitch generatrix, toward the heel), "
        "h (normal to it, toward the tip), from the calculation point",
    )
    ds = build_meshing(rr.torque, rr.roll, data, attrs, extra)
    ds["edge_contact"].attrs.update(flag_values=np.array([0, 1], dtype=np.int8),
                                    flag_meanings="no_edge_contact edge_contact")
    gv = surfaces_ds[f"gear_{side}_v"]
    pu, pv = surfaces_ds[f"pinion_{side}_u"], surfaces_ds[f"pinion_{side}_v"]
    cells = model.geo.pinion  # the contact cells: the pinion grid, refined by contact_refinement
    f_u = round((cells.u.size - 1) / max(model.cp.u.size - 1, 1))
    f_v = round((cells.v.size - 1) / max(model.cp.v.size - 1, 1))
    pu = (cells.u, dict(pu.attrs, contact_refinement=f_u))
    pv = (cells.v, dict(pv.attrs, contact_refinement=f_v, contact_cell_shear=model.geo.shear,
                        contact_cell_shear_units="m-1 (du/dv of the cells' long sides)",
                        cell_gap=model.cell_gap))
    ds = ds.assign_coords(
        pair=("pair", np.arange(rr.pair_force.shape[-1]), {"units": "1", "long_name": "tracked tooth pair"}),
        edge=("edge", np.array(EDGES), {"units": "1", "long_name": "flank edge"}),
        plane=("plane", np.array(["L", "h"]), {"units": "1", "long_name": "projected tooth plane axis"}),
        pinion_u=("pinion_u", *pu), pinion_v=("pinion_v", *pv),
        gear_v=("gear_v", gv.values, dict(gv.attrs)),
    )
    return ds


def tca_comparison(tca_ds, side: str, roll: np.ndarray, z1: int) -> dict:
    """Extra variables from the tangency TCA: its multi-pair unloaded TE at the LTCA roll
    positions (periodic with the pitch 2π/z1, linear interpolation) and the contact path of one
    pair on the gear's projected tooth plane."""
    pre = f"{side}_"
    for k in ("phi1", "ute", "gear_L", "gear_h"):
        if pre + k not in tca_ds:
            raise ArtefactError(f"TCA artefact lacks '{pre}{k}'")
    phi, te = tca_ds[pre + "phi1"].values, tca_ds[pre + "ute"].values
    ok = np.isfinite(te)
    if ok.sum() < 2:
        raise ArtefactError(f"TCA artefact: '{pre}ute' has fewer than two finite values")
    phi, te = phi[ok], te[ok]
    pitch = 2 * np.pi / z1
    x = phi[0] + np.mod(roll - phi[0], pitch)
    if x.max() > phi[-1]:
        raise ArtefactError("TCA artefact: its TE spans less than one mesh cycle")
    ute_tca = np.interp(x, phi, te)
    L, h = tca_ds[pre + "gear_L"].values, tca_ds[pre + "gear_h"].values
    return {
        "ute_tca": (("roll",), ute_tca, "rad", "unloaded TE of the tangency TCA at the roll positions"),
        "tca_path": (("tca_point", "plane"), np.stack([L, h], axis=-1), "m",
                     "tangency contact path of one pair on the gear's projected tooth plane (NaN outside)"),
    }


def run(args):
    from ..config import ConfigError
    from ..contact.hypoid_ltca import HypoidLTCAError, run_hypoid_ltca
    from .machine_settings import load_pair

    params = stage_params(args, "hypoid_ltca")
    loads = np.asarray(params["loads"], float)
    if np.any(np.diff(np.sort(loads)) <= 0):
        raise ConfigError("hypoid.ltca.loads: gear torques must be distinct (N m)")
    _, _, pair, _ = load_pair(args.case)
    surfaces = read_artefact(args.surfaces, kind="hypoid-surfaces")
    comp_p = read_artefact(args.compliance_pinion, kind="hypoid-compliance")
    comp_g = read_artefact(args.compliance_gear, kind="hypoid-compliance")
    blank = read_artefact(args.blank, kind="hypoid-blank")
    require_made_from(surfaces, args.surfaces, args.case, "case")
    require_made_from(blank, args.blank, args.case, "case")
    side = params["side"]  # what the artefact is built from after the LTCA: present before it
    for ds_, path, names in ((surfaces, args.surfaces, [f"gear_{side}_{k}" for k in ("h_low", "h_top", "v")]),
                             (blank, args.blank, ["pinion_speed", "mass1", "mass2", "J1", "J2"])):
        missing = [n for n in names if n not in ds_]
        if missing:
            raise ArtefactError(f"{path} lacks {', '.join(missing)} (rebuild it with this version)")
    tca_ds = None
    if args.tca:
        tca_ds = read_artefact(args.tca, kind="hypoid-tca")
        require_made_from(tca_ds, args.tca, args.case, "case")
    E, nu = float(blank["youngs_modulus"]), float(blank["poisson_ratio"])
    model, fe = build_model(surfaces, comp_p, comp_g, E, nu, params)
    boundary = boundary_from(surfaces, pair, side)
    prog = Progress("hypoid-ltca", params["n_roll"])
    try:
        res = run_hypoid_ltca(model, np.sort(loads), params["n_roll"], boundary,
                              single_pair=params["single_pair"], kkt_tol=params["kkt_tolerance"],
                              progress=prog)
    except HypoidLTCAError as exc:
        raise ArtefactError(str(exc)) from exc
    ds = meshing_dataset(res, model, pair, blank, surfaces, params, fe)
    inputs = [args.case, args.surfaces, args.compliance_pinion, args.compliance_gear, args.blank]
    if tca_ds is not None:
        import xarray as xr

        extra = tca_comparison(tca_ds, params["side"], ds["roll"].values, pair.pinion.z)
        ds = ds.assign({k: xr.Variable(dims, v, {"units": u, "long_name": n})
                        for k, (dims, v, u, n) in extra.items()})
        d = ds["ute"].values - ds["ute_tca"].values
        ds.attrs["ute_tca_max_difference"] = float(np.max(np.abs(d - d.mean())))
        ds.attrs["ute_tca_mean_offset"] = float(d.mean())
        inputs.append(args.tca)
        errors = {k: float(v) for k, v in tca_ds.attrs.items() if k.startswith("assembly_")}  # stage tca
        if any(errors.values()):
            ds.attrs.update({f"tca_{k}": v for k, v in errors.items()})
            print("hypoid-ltca: warning: the TCA artefact analyses the pair with assembly errors "
                  f"({', '.join(f'{k} = {v:.4g}' for k, v in errors.items())}), this LTCA the pair "
                  "without: ute_tca and tca_path belong to another mounting than ute", file=sys.stderr)
    write_artefact(ds, args.out, title="hypoid loaded tooth contact analysis (meshing characteristics)",
                   stage="hypoid-ltca", config_section=params,
                   inputs=inputs,
                   references=REFERENCES, kind="meshing")
