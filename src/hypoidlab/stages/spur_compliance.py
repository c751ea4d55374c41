"""Spur FE compliance: bulk influence numbers of both members' drive-flank grids.

Reads the spur geometry artefact (tooth outlines, drive-flank grids, pair data), builds a 3-D
27-node hexahedral FE model of a sector of each member (bore and radial cut faces clamped),
loads every flank-grid node of the centre tooth with a unit normal patch load, corrects for the
sector's artificial supports with a coarse whole-gear model, and writes the
bulk compliance C[offset, i, j] (near field removed; docs/compliance.md) of pinion and gear with
FE DOF counts and wall times. ``--refinement`` overrides spur.fe.refinement (the 1.5x
convergence variant).
"""

from __future__ import annotations

import time

import xarray as xr

from ..config import ConfigError
from ..io import read_artefact, write_artefact
from ._common import Progress, add_params_argument, stage_params

REFERENCES = ("Johnson K.L., Contact Mechanics, CUP 1985, §3.2 (Love's rectangle solution); "
              "Hughes T.J.R., The Finite Element Method, Dover 2000; scikit-fem (Gustafsson & "
              "McBain, JOSS 5 (2020) 2369); Andersson A., Vedmar L., J. Sound Vib. 260 (2003) 195-212 "
              "(FE/half-space split of tooth compliance)")
KIND = "spur-compliance"


def add_arguments(parser):
    add_params_argument(parser, "spur.fe")
    parser.add_argument("--geometry", required=True, help="spur geometry artefact (geometry.nc)")
    parser.add_argument("--refinement", type=float, default=None,
                        help="override spur.fe.refinement (factor on every element count)")
    parser.add_argument("--out", required=True, help="output compliance artefact (compliance.nc)")


def spec_from_params(params: dict):
    """:class:`~hypoidlab.contact.fe.SectorSpec` of validated spur.fe parameters."""
    from ..contact.fe import SectorSpec

    if params["n_teeth"] % 2 == 0:
        raise ConfigError(f"spur.fe: key 'n_teeth' must be odd (centre tooth loaded), got "
                          f"{params['n_teeth']} (allowed: odd integers 1..9)")
    return SectorSpec(thickness=params["thickness_elements"], height=params["height_elements"],
                      neck=params["neck_elements"], rim=params["rim_elements"],
                      face=params["face_elements"], n_teeth=params["n_teeth"],
                      neck_depth=params["neck_depth"], refinement=params["refinement"],
                      smoothing=params["smoothing"])


def check_members(pair, params: dict) -> None:
    """Refuse, naming the key, a sector wider than a member (n_teeth > z) or a neck reaching the
    bore (bore radius >= r_f − neck_depth·m, the rim block would vanish), before any FE work."""
    for tag in ("pinion", "gear"):
        gear = getattr(pair, tag)
        if params["n_teeth"] > gear.z:
            raise ConfigError(f"spur.fe: key 'n_teeth' = {params['n_teeth']} exceeds the {gear.z} teeth "
                              f"of the {tag} (allowed: odd, <= {gear.z})")
        r_c = gear.rf - params["neck_depth"] * gear.m
        if not gear.bore_radius < r_c:
            allowed = (gear.rf - gear.bore_radius) / gear.m
            raise ConfigError(f"spur.fe: key 'neck_depth' = {params['neck_depth']} puts the rim block of the "
                              f"{tag} at r_f − neck_depth·m = {r_c * 1e3:.3f} mm, not above its bore "
                              f"radius {gear.bore_radius * 1e3:.3f} mm (allowed: < {allowed:.3f})")


def member_compliance(gear, outline, grid, params: dict, progress=None):
    """:class:`~hypoidlab.contact.fe.BulkCompliance` of one member from validated params."""
    from ..contact.fe import compliance_for_grid

    spec = spec_from_params(params)
    return compliance_for_grid(
        outline[0], outline[1], grid, z=gear.z, face_width=gear.b, bore_radius=gear.bore_radius,
        module=gear.m, E=gear.E, nu=gear.nu, n_teeth=params["n_teeth"],
        refinement=params["refinement"], spec=spec,
        patch=(params["patch_profile"], params["patch_face"]), element=params["element"],
        intorder=params["intorder"], solver=params["solver"],
        clamp_cut_faces=params["clamp_cut_faces"],
        full_gear_correction=params["full_gear_correction"], progress=progress)


def compliance_dataset(geometry_ds: xr.Dataset, params: dict, stage: str = "spur-compliance") -> xr.Dataset:
    """Bulk compliance of pinion and gear (variables ``pinion_*``, ``gear_*``)."""
    from ..contact.fe import available_solver
    from ..geometry.spur import load_grids, load_outlines, load_pair

    pair = load_pair(geometry_ds)
    grids = load_grids(geometry_ds)
    outlines = load_outlines(geometry_ds)
    spec_from_params(params)  # checks before the long work
    check_members(pair, params)
    progress = Progress(stage, 6)
    parts = []
    step = 0
    for tag in ("pinion", "gear"):
        gear = getattr(pair, tag)

        def say(i, msg, tag=tag, base=step):
            progress(base + i, f"{tag}: {msg}")

        bc = member_compliance(gear, outlines[tag], grids[tag], params, say)
        step += 3
        parts.append(bc.to_dataset(prefix=f"{tag}_"))
    ds = xr.merge(parts)
    ds.attrs.update(refinement=float(params["refinement"]), solver=available_solver(params["solver"]),
                    element=params["element"], n_teeth=int(params["n_teeth"]),
                    clamp_cut_faces=int(bool(params["clamp_cut_faces"])),
                    full_gear_correction=float(params["full_gear_correction"]),
                    sign_convention="C[o,i,j] > 0: node i of tooth o moves into the material "
                                    "under a unit load at node j of tooth 0 pressing into it")
    return ds


def run(args):
    params = stage_params(args, "spur_fe")
    if args.refinement is not None:
        if not 0.25 <= args.refinement <= 4:
            raise ConfigError(f"--refinement must be in [0.25, 4], got {args.refinement}")
        params["refinement"] = float(args.refinement)
    geometry_ds = read_artefact(args.geometry, kind="spur-geometry")
    t0 = time.perf_counter()
    ds = compliance_dataset(geometry_ds, params)
    ds.attrs["wall_time_total"] = time.perf_counter() - t0
    write_artefact(ds, args.out, title="spur bulk FE compliance of both members",
                   stage="spur-compliance", config_section=params, inputs=[args.geometry],
                   references=REFERENCES, kind=KIND)
