"""FE compliance (bulk influence numbers) of one hypoid member's loaded flank grid.

Builds the hexahedral sector mesh of the pinion or the gear from its drive and coast flank grids
(tooth surfaces artefact) and the blank, clamps it (pinion: shaft-seat cylinder; gear: mounting
plane; sector cut faces), factorises the stiffness once and writes the influence blocks
C[offset, node_i, node_j] (m/N) with the Boussinesq near field removed from the centre block
(docs/compliance_hypoid.md). A sector model optionally gets the two-level full-ring correction
(``full_ring_correction``: coarse closed ring − coarse sector added to the blocks).

Inputs read:
  --surfaces  variables {member}_{side}_position, _normal, _area, _kappa1, _kappa2 on dims
              {member}_{side}_u, {member}_{side}_v, xyz (FlankGrid.to_dataset with the prefix
              "{member}_{side}_"), side = drive | coast, body frame of the member; the root
              fillets {member}_{side}_fillet_position where the attribute
              {member}_{side}_fillet_status is "generated"
  --blank     z1, z2, m_mn, youngs_modulus, poisson_ratio, dfi1 (SI); the body dimensions of the
              case, pinion_bore_diameter, gear_bore_diameter, gear_mounting_face_distance (m)
"""

from __future__ import annotations

import math
import resource
import sys
import time

import numpy as np

from ..config import ConfigError
from ..contact.hypoid_mesh import MeshSpec, Support, hypoid_compliance
from ..geometry.grid import FlankGrid
from ..io import ArtefactError, config_hash, read_artefact, require_common_origin, variable, write_artefact
from ._common import Progress, add_params_argument, stage_params

KIND = "hypoid-compliance"
SCHEMA = "hypoid_fe"
#: the keys of hypoid.fe this stage reads, besides the subsection of its member (pinion | gear)
CONFIG_KEYS = ("side", "n_teeth", "max_offset", "element", "refinement", "mesh", "patch", "fillet_max_slope",
               "clamp_cut_faces", "full_ring_correction", "quadrature_order")
REFERENCES = ("Boussinesq half-space: Johnson, Contact Mechanics (1985) §3.2; influence-coefficient "
              "LTCA: Conry & Seireg (1973); 27-node hexahedra: scikit-fem (Gustafsson & McBain 2020)")


def add_arguments(parser):
    add_params_argument(parser, "hypoid.fe")
    parser.add_argument("--member", required=True, choices=["pinion", "gear"],
                        help="the member whose compliance is built")
    parser.add_argument("--surfaces", required=True, help="tooth-surfaces artefact (netCDF)")
    parser.add_argument("--blank", required=True, help="blank artefact (netCDF)")
    parser.add_argument("--out", required=True, help="compliance artefact to write (netCDF)")


def read_fillets(ds, member: str) -> tuple[tuple, dict[str, str]]:
    """((drive, coast) root fillet grids (m, nv, 3) or None, {side: status}) of ``member`` from a
    surfaces dataset: ``{member}_{side}_fillet_position`` where the attribute
    ``{member}_{side}_fillet_status`` is "generated" (the fillet is None otherwise)."""
    grids, status = [], {}
    for side in ("drive", "coast"):
        key = f"{member}_{side}_fillet_position"
        st = str(ds.attrs.get(f"{member}_{side}_fillet_status", "absent" if key not in ds.variables
                              else "generated"))
        status[side] = st
        grids.append(np.asarray(ds[key].values, float) if st == "generated" and key in ds.variables else None)
    return (grids[0], grids[1]), status


def read_flanks(ds, member: str, path: str = "surfaces") -> tuple[FlankGrid, FlankGrid, tuple]:
    """(drive, coast, (lift_drive, lift_coast)) of ``member`` from a surfaces dataset: the two
    FlankGrids and the heights (m) of their lower boundaries above the root cone
    (``{member}_{side}_root_lift``, 0 when absent)."""
    grids, lifts = [], []
    for side in ("drive", "coast"):
        prefix = f"{member}_{side}_"
        missing = [f"{prefix}{k}" for k in ("position", "normal", "area", "kappa1", "kappa2", "u", "v")
                   if f"{prefix}{k}" not in ds.variables]
        if missing:
            raise ArtefactError(f"{path}: missing variables {', '.join(missing)} (expected "
                                f"FlankGrid.to_dataset(prefix='{prefix}'))")
        g = FlankGrid.from_dataset(ds, prefix)
        grids.append(FlankGrid(g.position, g.normal, g.area, g.kappa1, g.kappa2, g.u, g.v, member, side))
        lifts.append(float(ds[f"{prefix}root_lift"].values) if f"{prefix}root_lift" in ds.variables else 0.0)
    return grids[0], grids[1], (lifts[0], lifts[1])


def _scalar(ds, key: str, path: str) -> float:
    if key not in ds.variables:
        raise ArtefactError(f"{path}: missing variable '{key}'")
    return float(ds[key].values)


def member_inputs(blank, member: str, params: dict, drive: FlankGrid, lift: float = 0.0,
                  path: str = "blank") -> dict:
    """Teeth, module, material and support of ``member`` from the blank and the params: the pinion
    clamped on the cylinder r_s = ``support_radius_ratio``·d_fi1/2 (outside its bore), the gear on
    the case's mounting face, ``gear_mounting_face_distance`` behind the heel root point, with the
    case's bore (docs/compliance_hypoid.md, Supports)."""
    i = 1 if member == "pinion" else 2
    z = round(_scalar(blank, f"z{i}", path))
    out = {"z_teeth": z, "module": _scalar(blank, "m_mn", path),
           "E": _scalar(blank, "youngs_modulus", path), "nu": _scalar(blank, "poisson_ratio", path)}
    if member == "pinion":
        r_s = params["pinion"]["support_radius_ratio"] * 0.5 * _scalar(blank, "dfi1", path)
        bore = 0.5 * _scalar(blank, "pinion_bore_diameter", path)
        if r_s < bore:
            raise ConfigError(f"hypoid.fe.pinion.support_radius_ratio: the support radius {r_s * 1e3:.2f} mm "
                              f"lies inside the pinion bore (radius {bore * 1e3:.2f} mm); allowed: >= "
                              f"{bore / (0.5 * _scalar(blank, 'dfi1', path)):.3f}")
        out["support"] = Support("cylinder", r_s)
    else:
        # mounting plane behind the heel end of the root line (in the grid's own body frame)
        pos = drive.position
        dz = (pos[1, -1, 2] - pos[0, -1, 2]) / (drive.u[1] - drive.u[0])
        dR = (np.hypot(*pos[1, -1, :2]) - np.hypot(*pos[0, -1, :2])) / (drive.u[1] - drive.u[0])
        u_root = -lift / float(np.hypot(dz, dR))
        z_heel_root = float(pos[0, -1, 2] + (u_root - drive.u[0]) * dz)
        s = _scalar(blank, "gear_mounting_face_distance", path)
        bore = 0.5 * _scalar(blank, "gear_bore_diameter", path)
        out["support"] = Support("plane", z_heel_root + s, bore)
    return out


def run(args):
    params = stage_params(args, SCHEMA, (*CONFIG_KEYS, args.member))
    full_ring = params[args.member]["full_ring"]
    if params["n_teeth"] % 2 == 0 and not full_ring:
        raise ConfigError(f"--params ({SCHEMA}): key 'n_teeth' must be odd, got {params['n_teeth']}")
    progress = Progress(f"hypoid-compliance {args.member}", 4)
    surfaces = read_artefact(args.surfaces, kind="hypoid-surfaces")
    blank = read_artefact(args.blank, kind="hypoid-blank")
    require_common_origin(blank, args.blank, surfaces, args.surfaces, "case file")
    drive, coast, lifts = read_flanks(surfaces, args.member, args.surfaces)
    fillets, fillet_status = read_fillets(surfaces, args.member)
    for side, st in fillet_status.items():
        if st != "generated":
            print(f"[hypoid-compliance {args.member}] warning: no {side} root fillet in the surfaces "
                  f"({st}); that side is continued along its flank tangent to the root cone", file=sys.stderr)
    if params["side"] == "coast":  # the loaded flank takes the place of "drive" in the mesher
        drive, coast, lifts = coast, drive, (lifts[1], lifts[0])
        fillets = (fillets[1], fillets[0])
    mi = member_inputs(blank, args.member, params, drive, lifts[0], args.blank)
    n_teeth = mi["z_teeth"] if full_ring else params["n_teeth"]
    if n_teeth > mi["z_teeth"]:
        raise ConfigError(f"--params ({SCHEMA}): key 'n_teeth' = {params['n_teeth']} exceeds the "
                          f"{mi['z_teeth']} teeth of the {args.member}")
    m = params["mesh"]
    spec = MeshSpec(thickness=m["thickness"], height=m["height"], space=m["space"], rim=m["rim"],
                    face=m["face"], n_teeth=n_teeth,
                    fillet_max_slope=math.radians(params["fillet_max_slope"]),
                    refinement=params["refinement"])
    t0 = time.perf_counter()
    try:
        bc, sector = hypoid_compliance(
            drive, coast, z_teeth=mi["z_teeth"], support=mi["support"], E=mi["E"], nu=mi["nu"],
            module=mi["module"], spec=spec, patch=(params["patch"]["profile"], params["patch"]["face"]),
            clamp_cut_faces=params["clamp_cut_faces"], element=params["element"],
            intorder=params["quadrature_order"], member=args.member, root_lift=lifts,
            max_offset=params["max_offset"], full_ring_correction=params["full_ring_correction"],
            fillets=fillets, progress=progress)
    except ValueError as exc:
        raise ConfigError(f"hypoid-compliance {args.member}: {exc}") from exc
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024.0  # Linux: kB
    ds = bc.to_dataset()
    ds = ds.merge(drive.to_dataset(prefix="flank_"))
    n = drive.shape[0] * drive.shape[1]
    ds["node_position"] = variable(drive.position.reshape(n, 3), ("node_j", "xyz"), "m",
                                   "flank node position, tooth 0, body frame")
    ds["node_normal"] = variable(drive.normal.reshape(n, 3), ("node_j", "xyz"), "1",
                                 "outward unit normal of the flank node, tooth 0, body frame")
    counts = spec.counts()
    n_tooth = n_teeth * counts["thickness"] * counts["height"] * counts["face"]
    ds["fe_elements_teeth"] = variable(n_tooth, (), "1", "hexahedra in the tooth blocks")
    ds["fe_elements_rim"] = variable(bc.n_elements - n_tooth, (), "1", "hexahedra in the rim block")
    ds["fe_volume"] = variable(sector.volume(), (), "m3", "volume of the sector mesh")
    if sector.correction is not None:
        k0 = list(bc.offsets).index(0)
        uncorrected = bc.matrix - sector.correction
        ds["ring_correction_share"] = variable(
            np.abs(sector.correction).mean(axis=(1, 2)) / np.abs(uncorrected[k0]).mean(),
            ("offset",), "1", "mean |full-ring correction| of each block over the mean |bulk "
            "centre block| of the uncorrected sector")
        ds["ring_correction_mean_ratio"] = variable(
            np.abs(bc.matrix).mean(axis=(1, 2)) / np.abs(uncorrected).mean(axis=(1, 2)), ("offset",), "1",
            "mean |C| of each block with the full-ring correction over that of the sector alone")
    for side_name, side in (("loaded", sector.pair.hi if sector.pair.sign_drive > 0 else sector.pair.lo),
                            ("opposite", sector.pair.lo if sector.pair.sign_drive > 0 else sector.pair.hi)):
        if side.fillet is not None:
            vdim = "flank_v" if side_name == "loaded" else "opposite_v"
            ds[f"fillet_deviation_{side_name}"] = variable(
                side.fillet.deviation, (vdim,), "m", f"largest lateral distance between the "
                f"generated root fillet of the {side_name} flank and the meshed tooth side below its "
                "cap, per grid column")
            ds[f"fillet_cap_u_{side_name}"] = variable(
                side.fillet.u_cap, (vdim,), "1", f"grid u below which the {side_name} side leaves "
                "the fillet and runs straight to the slot bottom")
    ds["time_wall"] = variable(wall, (), "s", "wall time of the compliance computation")
    ds["peak_memory"] = variable(peak, (), "By", "peak resident memory of the stage process")
    ds.attrs.update(member=args.member, loaded_side=params["side"], support=sector.support.kind,
                    refinement=float(params["refinement"]),
                    full_ring_correction=float(params["full_ring_correction"]) if not full_ring else 0.0,
                    n_teeth_model=n_teeth, full_ring=int(full_ring),
                    support_value=float(sector.support.value), z_teeth=mi["z_teeth"],
                    loaded_side_sign=int(sector.pair.sign_drive),
                    facet_quadrature_order=int(sector.timing["facet_quadrature_order"]),
                    root_line_mismatch=float(sector.pair.root_mismatch),
                    fillet_loaded=fillet_status[params["side"]],
                    fillet_opposite=fillet_status["coast" if params["side"] == "drive" else "drive"],
                    geometry_sha256=config_hash({"drive": drive.position.round(12).tolist(),
                                                 "coast": coast.position.round(12).tolist()}))
    write_artefact(ds, args.out, title=f"FE bulk compliance of the hypoid {args.member}",
                   stage="hypoid-compliance", config_section=params,
                   inputs=[args.surfaces, args.blank], references=REFERENCES, kind=KIND)
    print(f"[hypoid-compliance {args.member}] {bc.dof} DOF, {bc.n_elements} hexahedra, "
          f"{wall:.1f} s, peak {peak / 2**20:.0f} MiB -> {args.out}", file=sys.stderr)


__all__ = ["member_inputs", "read_flanks", "run"]
