"""Spur LTCA performance, side by side with the naive approach, on one core.

Times (1) the bulk FE compliance of both members (hypoidlab.contact.fe; its parts per member in
``compliance_parts_s``: mesh, assembly, factorisation, solve, loads_and_readout,
full_gear_correction, halfspace, total), (2) one LTCA load case
over ``--positions`` roll positions with the production engine (geometry and compliance blocks
cached per position, warm-started active-set QP), and (3) the naive peer on the same positions:
a fresh rigid contact per position, the compliance re-assembled for every solve, and the QP
solved by SciPy SLSQP from a uniform start (a general NLP solver, what one writes without a
dedicated contact solver). The naive peer runs on ``--naive-positions`` of them (it is slow) and
its time is scaled to the full count; both must give the same θ: the script exits with status
1 (after printing the JSON) if θ differs by more than 1e-3 relative (SLSQP's own tolerance leaves
~1e-4). SLSQP solves that end without its success flag (typically "positive directional
derivative in line search" at ftol 1e-14, i.e. at its precision limit) are counted.

Usage: python benchmarks/ltca_spur.py [--quick] [--positions 60] [--naive-positions 6]
The last line printed is a JSON object with the measured numbers: wall-clock seconds (``*_s``)
and CPU seconds of this process (``*_cpu_s``, meaningful when other jobs share the machine).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import minimize

ROOT = Path(__file__).resolve().parents[1]


def part(name, quick):
    """The ``spur.<section>`` config of ``config/quick.yaml`` or ``config/config.yaml``."""
    data = yaml.safe_load((ROOT / "config" / ("quick.yaml" if quick else "config.yaml")).read_text())
    return data["spur"][name.split("_", 1)[1]]


def main():
    from hypoidlab.config import validate
    from hypoidlab.contact.boussinesq import flank_influence
    from hypoidlab.contact.ltca import LTCAModel, MemberCompliance, roll_loop
    from hypoidlab.contact.separation import PairGeometry, spur_placements
    from hypoidlab.geometry.spur import flank_grid, grid_start_radius, load_case, tooth_outline

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="coarse grids and FE mesh (config/quick.yaml)")
    ap.add_argument("--positions", type=int, default=60)
    ap.add_argument("--naive-positions", type=int, default=6)
    ap.add_argument("--load", type=float, default=200.0, help="line load N/mm")
    args = ap.parse_args()

    geo_p = validate(part("spur_geometry", args.quick), "spur_geometry")
    fe_p = validate(part("spur_fe", args.quick), "spur_fe")
    lt_p = validate(part("spur_ltca", args.quick), "spur_ltca")
    pair = load_case(ROOT / "config" / "cases" / "spur_verification.yaml")
    grids, comp, dof, parts = {}, {}, 0, {}
    t0, c0 = time.perf_counter(), time.process_time()
    from hypoidlab.stages.spur_compliance import member_compliance

    for tag in ("pinion", "gear"):
        mem = getattr(pair, tag)
        grids[tag] = flank_grid(mem, "drive", geo_p["n_profile"], geo_p["n_face"], tag,
                                r_start=grid_start_radius(pair, tag, geo_p["sap_margin"]))
        outline = tooth_outline(mem, geo_p["n_fillet"], geo_p["n_involute"], geo_p["n_root"])
        bc = member_compliance(mem, outline, grids[tag], fe_p)
        comp[tag] = MemberCompliance(np.asarray(bc.offsets), bc.matrix, grids[tag].u, grids[tag].v)
        dof = max(dof, int(bc.dof))
        parts[tag] = {k: round(float(v), 3) for k, v in bc.timing.items()}
    compliance_s, compliance_cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"compliance: {compliance_s:.1f} s ({dof} DOF per member)", file=sys.stderr)

    pin, gear, ref = spur_placements(pair.a_w, pair.pinion.z, pair.gear.z)
    torque = args.load * 1e3 * min(pair.pinion.b, pair.gear.b) * pair.gear.r

    def model():
        geo = PairGeometry(grids["pinion"], grids["gear"], pin, gear)
        contact = flank_influence(grids["pinion"], pair.pinion.E, pair.pinion.nu, pair.gear.E, pair.gear.nu,
                                  near=lt_p["contact_near"])
        return LTCAModel(geo, comp["pinion"], comp["gear"], contact, n_pairs=lt_p["n_pairs"],
                         phi2_ref=ref, cutoff=lt_p["separation_cutoff"],
                         subsamples=tuple(lt_p["cell_samples"]), cell_gap=lt_p["cell_gap"])

    t0, c0 = time.perf_counter(), time.process_time()
    m = model()
    centre = m.find_centre()
    res = roll_loop(m, [torque], args.positions, 1, phi_centre=centre, single_pair=False)
    ltca_s, ltca_cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"LTCA: {ltca_s:.2f} s for {args.positions} positions", file=sys.stderr)

    # naive peer: fresh model state per position, compliance re-assembled, SLSQP
    m2 = model()
    step = max(1, args.positions // args.naive_positions)
    idx = np.arange(0, args.positions, step)[: args.naive_positions]
    t0, c0 = time.perf_counter(), time.process_time()
    worst, unconverged = 0.0, 0
    for j in idx:
        m2._phi2_last = None
        m2.geo.forget_warm_start()
        pos = m2.position(float(res.roll[j]), centre)
        s = np.array([pos.gaps[a].s[k] for a, k in zip(pos.pair, pos.node)])
        h = np.array([pos.gaps[a].h[k] for a, k in zip(pos.pair, pos.node)])
        C = m2.assemble(pos, pos.pair, pos.node, pos.pair, pos.node)
        scale = 1.0 / np.abs(np.diag(C)).max()  # condition the NLP: unit compliance scale

        def f(p, C=C, s=s, scale=scale):
            return scale * (0.5 * p @ C @ p + s @ p)

        def jac(p, C=C, s=s, scale=scale):
            return scale * (C @ p + s)

        out = minimize(f, np.full(s.size, torque / h.sum()), jac=jac, method="SLSQP",
                       bounds=[(0, None)] * s.size,
                       constraints=[{"type": "eq", "fun": lambda p, h=h: (h @ p - torque) / torque,
                                     "jac": lambda p, h=h: h / torque}],
                       options={"ftol": 1e-14, "maxiter": 2000})
        unconverged += not out.success
        g = C @ out.x + s
        theta = float(np.min(g[out.x > 1e-6 * out.x.max()] / h[out.x > 1e-6 * out.x.max()]))
        worst = max(worst, abs(theta - res.theta[0, j]) / res.theta[0, j])
    naive_s = (time.perf_counter() - t0) * args.positions / idx.size
    naive_cpu = (time.process_time() - c0) * args.positions / idx.size
    print(f"naive: {naive_s:.1f} s scaled to {args.positions} positions "
          f"(theta agrees to {worst:.1e} relative)", file=sys.stderr)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    out = {
        "compliance_s": round(compliance_s, 3), "ltca_s": round(ltca_s, 3),
        "naive_ltca_s": round(naive_s, 3), "speedup": round(naive_s / ltca_s, 2),
        "compliance_cpu_s": round(compliance_cpu, 3), "ltca_cpu_s": round(ltca_cpu, 3),
        "naive_ltca_cpu_s": round(naive_cpu, 3), "speedup_cpu": round(naive_cpu / ltca_cpu, 2),
        "naive_theta_rel_diff": float(f"{worst:.3e}"), "naive_unconverged": int(unconverged),
        "peak_rss_mb": round(peak, 1), "compliance_parts_s": parts,
        "n_cells": int(res.n_cells.max()), "n_cells_mean": float(res.n_cells.mean()),
        "n_pairs": int(lt_p["n_pairs"]), "fe_dof": dof, "positions": args.positions,
        "grid": list(grids["pinion"].shape), "quick": bool(args.quick),
        "mean_tvms_N_per_m": float(res.tvms.mean()),
    }
    print(json.dumps(out))
    if worst > 1e-3:
        print("ltca_spur: the naive peer does not reproduce the engine's theta", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
