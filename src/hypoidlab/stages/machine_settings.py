"""Face-milling machine settings of the hypoid pair (formate gear, generated pinion).

Reads the hypoid case (ISO 23509 blank recomputed from it, and the optional `machine_settings:`
mapping validated against config/schema/hypoid_settings.schema.yaml), places the gear cutter
from the blank, builds the pinion settings (local synthesis, exact conjugate or explicit summary)
and writes the Gleason-style summaries of every flank generator (SI) to the settings artefact."""

from __future__ import annotations

import numpy as np

from ..config import validate
from ..io import write_artefact
from ._common import add_params_argument, stage_params

#: the keys of hypoid.geometry this stage reads
CONFIG_KEYS = ("synthesis_iterations", "pinion_top_fraction", "root_margin")


def add_arguments(parser):
    add_params_argument(parser, "hypoid.geometry")
    parser.add_argument("--case", required=True, help="hypoid case file (config/cases/)")
    parser.add_argument("--out", required=True, help="settings artefact (netCDF)")


def load_pair(case_path: str):
    """(case, blank, pair geometry, validated machine_settings) of a case file."""
    from ..geometry.hypoid.blank import design_blank, load_case
    from ..geometry.hypoid.machine import pair_geometry

    case = load_case(case_path)
    settings = validate(case.get("machine_settings", {}) or {}, "hypoid_settings",
                        where=f"{case_path}: machine_settings")
    blank = design_blank(case)
    return case, blank, pair_geometry(blank), settings


def run(args):
    from ..geometry.hypoid.machine import settings_dataset
    from ..geometry.hypoid.synthesis import design_settings

    params = stage_params(args, "hypoid_geometry", CONFIG_KEYS)
    case, _, pair, settings = load_pair(args.case)
    # the pinion blade edge radius must fit the point width (fails before the synthesis)
    from ..geometry.hypoid.machine import SIDES, check_pinion_edge_radius, formate_gear_generator

    check_pinion_edge_radius(pair, {s: formate_gear_generator(pair, s).blade.alpha for s in SIDES},
                             settings["pinion"]["edge_radius"] * 1e-3)
    design = design_settings(pair, settings, case.get("design_targets"),
                             iterations=params["synthesis_iterations"],
                             pinion_top=params["pinion_top_fraction"],
                             root_margin=params["root_margin"])
    ds = settings_dataset(pair, design)
    keys = ("d_radius", "a_p", "roll_C", "roll_D", "path_angle", "ellipse_length", "te_amplitude", "te2",
            "target_path_angle", "target_ellipse_length", "target_te_amplitude", "envelope_amplitude",
            "local_te_target", "mean_L", "mean_h", "mean_face_fraction", "mean_profile_fraction", "mean_psi",
            "mean_phi1", "mean_phi2")
    units = {"d_radius": ("m", "pinion cutter radius mismatch at the mean point"),
             "a_p": ("m-1", "pinion parabolic blade-profile coefficient"),
             "roll_C": ("rad-1", "pinion modified roll, 2nd-order coefficient"),
             "roll_D": ("rad-2", "pinion modified roll, 3rd-order coefficient"),
             "path_angle": ("rad", "contact path angle on the gear projected tooth plane (local)"),
             "ellipse_length": ("m", "contact ellipse major axis at the mean point"),
             "te_amplitude": ("rad", "parabolic TE amplitude at the transfer points (local)"),
             "te2": ("rad-1", "second derivative of TE (rad) over the pinion angle (rad) at the mean point"),
             "target_path_angle": ("rad", "synthesis target: path angle"),
             "target_ellipse_length": ("m", "synthesis target: ellipse major axis"),
             "target_te_amplitude": ("rad", "synthesis target: TE amplitude"),
             "envelope_amplitude": ("rad", "peak-to-peak TE of the multi-pair TCA after synthesis"),
             "local_te_target": ("rad", "local parabolic TE-level target after the corrections"),
             "mean_L": ("m", "mean contact point M on the gear projected plane, L from P toward the heel"),
             "mean_h": ("m", "mean contact point M on the gear projected plane, h from P toward the tip"),
             "mean_face_fraction": ("1", "face position of M, toe 0 to heel 1"),
             "mean_profile_fraction": ("1", "depth position of M in the working depth, 0 pinion-tip line to "
                                            "1 gear tip"),
             "mean_psi": ("rad", "cradle angle of the virtual generator at which the conjugate touches M"),
             "mean_phi1": ("rad", "pinion running angle of the mean contact (placement phase)"),
             "mean_phi2": ("rad", "gear running angle of the mean contact (placement phase)")}
    for k in keys:
        vals = np.array([float(design[s]["report"].get(k, np.nan)) for s in ("drive", "coast")])
        ds[f"synthesis_{k}"] = (("side",), vals, {"units": units[k][0], "long_name": units[k][1]})
    ds["pinion_fillet_edge_radius"] = ((), float(settings["pinion"]["edge_radius"]) * 1e-3, {
        "units": "m", "long_name": "tip edge radius of the pinion cutter blades that generate the pinion "
        "root fillets (surfaces stage)"})
    ds.attrs["pinion_method"] = settings.get("pinion", {}).get("method", "synthesis")
    write_artefact(ds, args.out, title="hypoid face-milling machine settings", stage="machine-settings",
                   config_section={"machine_settings": settings, "case": case.get("name", "")},
                   inputs=[args.case], kind="hypoid-settings",
                   references="Litvin & Fuentes 2004 ch. 9, 21; ISO 23509:2016; docs/hypoid_geometry.md")
