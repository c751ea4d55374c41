"""Unloaded tooth contact analysis of the hypoid pair (both flank pairs).

Tangency solution of the meshing equations along the pinion roll, transmission error over the
configured mesh cycles (rad), contact path on both members, contact ellipses at the elastic
approach, a gap-field recheck of interior points, and the V-H sensitivity table of the mean
contact point to the assembly errors dE, dP, dG, dSigma."""

from __future__ import annotations

import sys

import numpy as np
import xarray as xr

from ..io import read_artefact, require_made_from, write_artefact
from ._common import add_params_argument, stage_params

#: the keys of hypoid.geometry this stage reads
CONFIG_KEYS = ("tca", "assembly_errors", "sensitivity")


def assembly_error_attrs(errors: dict) -> dict:
    """The analysed pair's assembly errors (config ``hypoid.geometry.assembly_errors``, mm / deg)
    as SI attributes of the TCA artefact."""
    out = {f"assembly_{k}_m": float(errors.get(k, 0.0)) * 1e-3 for k in ("dE", "dP", "dG")}
    out["assembly_dSigma_rad"] = float(np.radians(errors.get("dSigma", 0.0)))
    return out


def add_arguments(parser):
    add_params_argument(parser, "hypoid.geometry")
    parser.add_argument("--case", required=True, help="hypoid case file")
    parser.add_argument("--settings", required=True, help="settings artefact")
    parser.add_argument("--surfaces", required=True, help="surfaces artefact")
    parser.add_argument("--out", required=True, help="TCA artefact (netCDF)")


def _v(dims, data, units, long_name):
    return (dims, np.asarray(data, dtype=float), {"units": units, "long_name": long_name})


def run(args):
    from ..geometry.grid import FlankGrid
    from ..geometry.hypoid.machine import SIDES, generators_from_dataset
    from ..geometry.hypoid.tca import ERROR_KINDS, analyse_side
    from .machine_settings import load_pair

    params = stage_params(args, "hypoid_geometry", CONFIG_KEYS)
    _, _, pair, _ = load_pair(args.case)
    settings = read_artefact(args.settings, kind="hypoid-settings")
    surf = read_artefact(args.surfaces, kind="hypoid-surfaces")
    require_made_from(settings, args.settings, args.case, "case")
    require_made_from(surf, args.surfaces, args.case, "case")
    require_made_from(surf, args.surfaces, args.settings, "settings artefact")
    gens = generators_from_dataset(settings)
    parts = []
    for side in SIDES:
        grids, bounds = {}, {}
        for member in ("pinion", "gear"):
            pre = f"{member}_{side}_"
            grids[member] = FlankGrid.from_dataset(surf, prefix=pre)
            bounds[member] = {"v": surf[pre + "v"].values, "h_low": surf[pre + "h_low"].values,
                              "h_top": surf[pre + "h_top"].values}
        out = analyse_side(pair, side, gens[(side, "pinion")], gens[(side, "gear")], grids["pinion"],
                           grids["gear"], bounds, params)
        r = out["result"]
        s = f"{side}_"
        gaps = int(np.count_nonzero(~np.isfinite(out["te"])))
        if gaps:  # an amplitude over the covered positions only would understate it
            print(f"tca: warning: {side} flanks: the multi-pair unloaded TE is undefined at {gaps} of "
                  f"{out['te'].size} roll positions (no tangency solution there: one pair's contact spans "
                  f"less than a mesh cycle within the flank boundaries, or line contact); "
                  f"{side}_te_amplitude is NaN", file=sys.stderr)
        amplitude = np.max(out["te"]) - np.min(out["te"]) if not gaps else np.nan
        if not out["sens"]["base"]["found"]:
            print(f"tca: warning: {side} flanks: no vertex of the TE parabola was found on the flanks "
                  f"near φ1 = 0 (geometry.hypoid.tca.mean_contact); {side}_mean_* hold the last point "
                  "tried, not the mean contact", file=sys.stderr)
        dp, do, dg, de = f"{s}tca_point", f"{s}roll", f"{s}gap_check", "error_kind"
        sens = out["sens"]
        ds = xr.Dataset({
            s + "phi1_tca": _v((dp,), r.phi1, "rad", "pinion running angle of the tangency points"),
            s + "phi2_tca": _v((dp,), r.phi2, "rad", "gear running angle at tangency"),
            s + "te_pair": _v((dp,), r.te, "rad", "transmission error of one tooth pair, TE_0"),
            s + "contact_point": _v((dp, "xyz"), r.point, "m", "contact point, pair frame"),
            s + "contact_normal": _v((dp, "xyz"), r.normal, "1", "pinion unit normal at contact"),
            s + "gear_point": _v((dp, "xyz"), r.r_gear_body, "m", "contact point, gear body frame"),
            s + "pinion_point": _v((dp, "xyz"), r.r_pinion_body, "m", "contact point, pinion body frame"),
            s + "gear_L": _v((dp,), out["gear_Lh"][:, 0], "m", "gear path, along the pitch generatrix (L)"),
            s + "gear_h": _v((dp,), out["gear_Lh"][:, 1], "m", "gear path, toward the tip (h)"),
            s + "pinion_L": _v((dp,), out["pinion_Lh"][:, 0], "m", "pinion path, along the generatrix (L)"),
            s + "pinion_h": _v((dp,), out["pinion_Lh"][:, 1], "m", "pinion path, toward the tip (h)"),
            s + "residual": _v((dp,), r.residual, "m", "largest residual of the tangency equations"),
            s + "ellipse_major": _v((dp,), out["major"], "m", "ellipse semi-major axis (inf: line contact)"),
            s + "ellipse_minor": _v((dp,), out["minor"], "m", "contact ellipse semi-minor axis"),
            s + "ellipse_axis": _v((dp, "xyz"), out["axis"], "1", "major-axis unit vector, pair frame"),
            s + "phi1": _v((do,), out["phi_out"], "rad", "pinion running angle, multi-pair TE"),
            s + "ute": _v((do,), out["te"], "rad", "unloaded TE = phi2 - (z1/z2) phi1"),
            s + "gap_phi1": _v((dg,), out["gf_phi1"], "rad", "pinion angles rechecked by the gap field"),
            s + "gap_dphi2": _v((dg,), out["gf_dphi2"], "rad", "gap-field minus tangency gear angle"),
            s + "gap_dpoint": _v((dg,), out["gf_dpoint"], "m", "gap-field to tangency point distance"),
            s + "vh_dL": _v((de, "error_sign"), sens["dL"], "m", "mean contact shift toward the heel"),
            s + "vh_dh": _v((de, "error_sign"), sens["dh"], "m", "mean contact shift toward the tip"),
            s + "vh_d_amplitude": _v((de, "error_sign"), sens["d_amplitude"], "rad",
                                     "change of the parabolic TE amplitude"),
            s + "mean_L": _v((), sens["base"]["L"], "m", "mean contact point on the gear plane, L (the "
                             "pair without assembly errors: the V-H base)"),
            s + "mean_h": _v((), sens["base"]["h"], "m", "mean contact point on the gear plane, h (the "
                             "pair without assembly errors: the V-H base)"),
            s + "mean_face_fraction": _v((), out["mean_fractions"][0], "1",
                                         "face position of the TE-parabola vertex, toe 0 to heel 1 "
                                         "(pair without assembly errors)"),
            s + "mean_profile_fraction": _v((), out["mean_fractions"][1], "1",
                                            "depth position of the TE-parabola vertex, 0 lowest point of "
                                            "the pinion tip to 1 gear tip (pair without assembly "
                                            "errors)"),
            s + "path_angle": _v((), out["path_angle_mean"], "rad", "path angle at phi1 = 0 (chord of the "
                                 "neighbouring tangency points)"),
            s + "path_angle_fit": _v((), out["path_angle_fit"], "rad", "path angle, line fit"),
            s + "te_amplitude": _v((), amplitude, "rad", "peak-to-peak unloaded TE over the mesh cycles "
                                   "(NaN where the TE is undefined at some roll position)"),
        })
        parts.append(ds)
    out = xr.merge(parts)
    out = out.assign_coords(
        xyz=("xyz", np.array(["x", "y", "z"]), {"units": "1", "long_name": "Cartesian component"}),
        error_kind=("error_kind", np.array(ERROR_KINDS), {"units": "1", "long_name": "assembly error"}),
        error_sign=("error_sign", np.array([1.0, -1.0]), {"units": "1", "long_name": "sign of the step"}))
    out.attrs.update(z1=pair.pinion.z, z2=pair.gear.z, gear_pitch_angle=float(pair.gear.delta),
                     pinion_pitch_angle=float(pair.pinion.delta),
                     ellipse_elastic_approach_m=params["tca"]["elastic_approach"] * 1e-6,
                     vh_length_step_m=params["sensitivity"]["length_step"] * 1e-3,
                     vh_angle_step_rad=float(np.radians(params["sensitivity"]["angle_step"])),
                     **assembly_error_attrs(params["assembly_errors"]))
    write_artefact(out, args.out, title="hypoid unloaded tooth contact analysis", stage="tca",
                   config_section=params, inputs=[args.case, args.settings, args.surfaces],
                   kind="hypoid-tca", references="Litvin & Fuentes 2004 ch. 9, 21; docs/hypoid_geometry.md")
