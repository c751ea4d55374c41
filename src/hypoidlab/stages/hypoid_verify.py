"""FE mesh convergence and reciprocity of the hypoid member compliances.

Reads the compliance artefacts of both members on the base mesh and on the refined mesh (every
element count × ``hypoid.verify.refinement``) and the meshing artefacts of the hypoid LTCA run on
each pair of compliances at the single gear torque ``hypoid.verify.load``. Writes the DOF and
element counts of both levels, the mean/min/max TVMS at that load and their relative change, and
the Maxwell–Betti reciprocity numbers of every influence matrix
(:func:`hypoidlab.contact.hypoid_mesh.reciprocity_measures`), with ``passed_*`` flags against the
configured limits (docs/compliance_hypoid.md). The stage never fails on a missed limit; it prints
the numbers as a table on stderr.

Inputs read:
  --compliance-{pinion,gear}[-refined]  hypoid-compliance artefacts: bulk_compliance
              (offset, node_i, node_j) m/N, halfspace_compliance (node_i, node_j) m/N, offset,
              fe_dof, fe_elements, time_wall (s), peak_memory (By); attrs member, full_ring
  --meshing, --meshing-refined  meshing artefacts of hypoid-ltca: tvms (load, roll) N/m, load (N m)
"""

from __future__ import annotations

import sys

import numpy as np

from ..contact.hypoid_mesh import reciprocity_measures
from ..io import ArtefactError, read_artefact, require_made_from, variable, write_artefact
from ..meshing import load_index
from ._common import ACCEPTANCE_FLAGS, add_params_argument, stage_params

KIND = "hypoid-verification"
SCHEMA = "hypoid_verify"
REFERENCES = ("Maxwell-Betti reciprocal theorem: Timoshenko & Goodier, Theory of Elasticity (1970) "
              "sec. 93; TVMS of the LTCA: Wang et al., Adv. Mech. Eng. 16 (2024), "
              "doi:10.1177/16878132241261471")
MEMBERS = ("pinion", "gear")
LEVELS = ("base", "refined")


def add_arguments(parser):
    add_params_argument(parser, "hypoid.verify")
    for m in MEMBERS:
        parser.add_argument(f"--compliance-{m}", required=True, help=f"{m} compliance, base mesh")
        parser.add_argument(f"--compliance-{m}-refined", required=True, help=f"{m} compliance, refined mesh")
    parser.add_argument("--meshing", required=True,
                        help="meshing artefact of the LTCA on the base compliances")
    parser.add_argument("--meshing-refined", required=True,
                        help="meshing artefact of the LTCA on the refined compliances")
    parser.add_argument("--out", required=True, help="verification artefact to write (netCDF)")


def tvms_at(ds, load: float, path: str = "meshing") -> np.ndarray:
    """TVMS over the roll (N/m) of the stored load equal to ``load`` (N m,
    :func:`hypoidlab.meshing.load_index`)."""
    if "tvms" not in ds or "load" not in ds.coords:
        raise ArtefactError(f"{path}: missing 'tvms' (load, roll) or the 'load' coordinate")
    k = load_index(ds["load"].values, load, path, " (config hypoid.verify.load)")
    tv = np.asarray(ds["tvms"].values[k], float)
    if not np.all(np.isfinite(tv)) or np.any(tv <= 0):
        raise ArtefactError(f"{path}: TVMS at {load} N m is not finite and positive")
    return tv


def compliance_numbers(ds, path: str) -> dict:
    """DOF, elements, times, memory and reciprocity numbers of one compliance artefact."""
    for k in ("bulk_compliance", "halfspace_compliance", "offset", "fe_dof", "fe_elements"):
        if k not in ds.variables:
            raise ArtefactError(f"{path}: missing variable '{k}' (not a hypoid-compliance artefact?)")
    rec = reciprocity_measures(ds["bulk_compliance"].values, ds["offset"].values,
                               ds["halfspace_compliance"].values)

    def get(k):
        return float(ds[k].values) if k in ds.variables else float("nan")

    return {"dof": int(ds["fe_dof"].values), "elements": int(ds["fe_elements"].values),
            "time": get("time_wall"), "memory": get("peak_memory"),
            "full_ring": int(ds.attrs.get("full_ring", 0)), **rec}


def run(args):
    params = stage_params(args, SCHEMA)
    load = float(params["load"])
    comp = {}
    for m in MEMBERS:
        geometry = {}
        for lev, suffix in zip(LEVELS, ("", "_refined")):
            path = getattr(args, f"compliance_{m}{suffix}")
            ds = read_artefact(path, kind="hypoid-compliance")
            if ds.attrs.get("member") != m:
                raise ArtefactError(f"{path}: passed as the {m} compliance, but it is the "
                                    f"{ds.attrs.get('member', '?')}'s")
            geometry[lev] = (ds.attrs.get("geometry_sha256"), float(ds.attrs.get("refinement", np.nan)))
            comp[m, lev] = compliance_numbers(ds, path)
            if comp[m, lev]["full_ring"] != comp[m, "base"]["full_ring"]:
                raise ArtefactError(f"{path}: the {m} is a full ring on one level and a sector on the other")
        if geometry["base"][0] != geometry["refined"][0]:
            raise ArtefactError(f"the {m} compliances of the two mesh levels were computed on different "
                                "flank grids (geometry_sha256 differs): rerun both from the same surfaces")
        if not geometry["refined"][1] > geometry["base"][1]:
            raise ArtefactError(f"the refined {m} compliance has mesh refinement {geometry['refined'][1]}, "
                                f"not above the base one's {geometry['base'][1]}")
    offs = comp["pinion", "base"]["offset"]
    for key, c in comp.items():
        if not np.array_equal(c["offset"], offs):
            raise ArtefactError(f"{key[0]} {key[1]} compliance has tooth offsets {c['offset'].tolist()}, "
                                f"expected {offs.tolist()}")
    tv = {}
    for lev, path, suffix in zip(LEVELS, (args.meshing, args.meshing_refined), ("", "_refined")):
        mesh = read_artefact(path, kind="meshing")
        for m in MEMBERS:  # each LTCA on the compliances of its own mesh level
            require_made_from(mesh, path, getattr(args, f"compliance_{m}{suffix}"), f"{lev} {m} compliance")
        tv[lev] = tvms_at(mesh, load, path)
    stats = {lev: (float(tv[lev].mean()), float(tv[lev].min()), float(tv[lev].max())) for lev in LEVELS}
    change = [stats["refined"][k] / stats["base"][k] - 1.0 for k in range(3)]

    import xarray as xr

    ml = ("member", "level")

    def arr(key):
        return np.array([[comp[m, lev][key] for lev in LEVELS] for m in MEMBERS])

    cross = np.array([[comp[m, lev]["cross_tooth_mismatch"] for lev in LEVELS] for m in MEMBERS])
    cross_rms = np.array([[comp[m, lev]["cross_tooth_mismatch_rms"] for lev in LEVELS] for m in MEMBERS])
    ring = np.array([comp[m, "base"]["full_ring"] for m in MEMBERS])
    tol_r, tol_t = float(params["reciprocity_tolerance"]), float(params["tvms_tolerance"])
    centre = arr("centre_asymmetry")
    ok_rec = (centre.max(axis=1) <= tol_r) & ((ring == 0) | (cross.max(axis=(1, 2)) <= tol_r))
    ds = xr.Dataset(
        {
            "fe_dof": variable(arr("dof"), ml, "1", "FE degrees of freedom of the member model"),
            "fe_elements": variable(arr("elements"), ml, "1", "27-node hexahedra of the member model"),
            "compliance_time": variable(arr("time"), ml, "s", "wall time of the compliance computation"),
            "compliance_peak_memory": variable(arr("memory"), ml, "By",
                                               "peak resident memory of the compliance stage process"),
            "full_ring": variable(ring, ("member",), "1", "1 if the member is meshed as the closed ring"),
            "centre_asymmetry": variable(centre, ml, "1", "max|C0 - C0^T| / max|C0| of the FE centre "
                                         "block (bulk + single-body half space)"),
            "cross_tooth_mismatch": variable(cross, (*ml, "pair_offset"), "1",
                                             "max|C[+o] - C[-o]^T| / max|C[+o]| (round-off on a closed "
                                             "ring; on a sector: asymmetry from the cut faces)"),
            "cross_tooth_mismatch_rms": variable(cross_rms, (*ml, "pair_offset"), "1",
                                                 "||C[+o] - C[-o]^T||_F / ||C[+o]||_F"),
            "tvms_mean": variable([stats[lev][0] for lev in LEVELS], ("level",), "N m-1",
                                  "mean TVMS over the mesh cycle at the verification load"),
            "tvms_min": variable([stats[lev][1] for lev in LEVELS], ("level",), "N m-1",
                                 "smallest TVMS over the mesh cycle at the verification load"),
            "tvms_max": variable([stats[lev][2] for lev in LEVELS], ("level",), "N m-1",
                                 "largest TVMS over the mesh cycle at the verification load"),
            "tvms": variable(np.stack([tv[lev] for lev in LEVELS]), ("level", "roll"), "N m-1",
                             "TVMS over the mesh cycle at the verification load"),
            "tvms_mean_change": variable(change[0], (), "1", "(refined - base)/base of the mean TVMS"),
            "tvms_min_change": variable(change[1], (), "1", "(refined - base)/base of the smallest TVMS"),
            "tvms_max_change": variable(change[2], (), "1", "(refined - base)/base of the largest TVMS"),
            "verify_load": variable(load, (), "N m", "gear torque of the compared LTCA load case"),
            "passed_tvms_convergence": variable(np.int8(abs(change[0]) <= tol_t), (), "1",
                                                "1 if |tvms_mean_change| <= tvms_tolerance",
                                                **ACCEPTANCE_FLAGS),
            "passed_reciprocity": variable(ok_rec.astype(np.int8), ("member",), "1",
                                           "1 if the centre block (and, on a ring, C[+o] vs C[-o]^T) is "
                                           "symmetric within reciprocity_tolerance on both levels",
                                           **ACCEPTANCE_FLAGS),
        },
        coords={"member": ("member", list(MEMBERS), {"units": "1", "long_name": "gear member"}),
                "level": ("level", list(LEVELS), {"units": "1", "long_name": "FE mesh level"}),
                "pair_offset": ("pair_offset", offs[offs > 0],
                                {"units": "1", "long_name": "tooth offset o of C[+o] vs C[-o]"})},
    )
    ds.attrs.update(refinement=float(params["refinement"]), tvms_tolerance=tol_t, reciprocity_tolerance=tol_r)
    inputs = [getattr(args, f"compliance_{m}{s}") for m in MEMBERS for s in ("", "_refined")]
    write_artefact(ds, args.out, title="FE mesh convergence and reciprocity of the hypoid compliances",
                   stage="hypoid-verify", config_section=params,
                   inputs=[*inputs, args.meshing, args.meshing_refined], references=REFERENCES, kind=KIND)
    lines = [f"[hypoid-verify] load {load:g} N m, refinement {params['refinement']:g}"]
    for m in MEMBERS:
        for lev in LEVELS:
            c = comp[m, lev]
            lines.append(f"  {m:6s} {lev:7s} {c['dof']:7d} DOF {c['elements']:6d} hex  centre asym "
                         f"{c['centre_asymmetry']:.1e}  C[+o] vs C[-o]^T "
                         + " ".join(f"{x:.2e}" for x in c["cross_tooth_mismatch"]))
    for lev in LEVELS:
        lines.append(f"  TVMS {lev:7s} mean {stats[lev][0]:.4e} min {stats[lev][1]:.4e} "
                     f"max {stats[lev][2]:.4e} N/m")
    lines.append(f"  change mean {change[0]:+.2%} min {change[1]:+.2%} max {change[2]:+.2%} "
                 f"(limit {tol_t:.0%}) -> {args.out}")
    print("\n".join(lines), file=sys.stderr)


__all__ = ["compliance_numbers", "run", "tvms_at"]
