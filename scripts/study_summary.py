"""The numbers the docs quote, read back from the artefacts of a study.

    .venv/bin/python scripts/study_summary.py [RESULTS]      (default: results; or `make summary`)

Prints, for whatever the results folder holds: the spur verification, the hypoid LTCA by load
(contact ratio, LTE, TVMS, the CED cross-check and its parts, edge contact, contact pattern,
TVMS harmonics), the hypoid FE checks, the Fourier orders, and the dynamics findings (regime
maps, backlash route, ω_h / ζ sweeps, quasi-static TE of the excitation variants) and the job
times and memory of the benchmark files. Read-only; a
missing artefact is reported and skipped. docs/ltca_hypoid.md, docs/dynamics.md and
docs/fourier.md give the meaning of every row.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from hypoidlab.io import ArtefactError, read_artefact

ARCSEC = 180.0 / np.pi * 3600.0


def labels(var) -> list[str]:
    """The names of a flag variable's codes (its CF ``flag_meanings``)."""
    return [m.replace("_", " ") for m in var.attrs["flag_meanings"].split()]


def counts_of(codes) -> dict:
    values, counts = np.unique(codes, return_counts=True)
    return dict(zip(values.tolist(), counts.tolist()))


def row(name, values, fmt) -> None:
    print(f"| {name} | " + " | ".join(fmt(v) for v in values) + " |")


def pct(v) -> str:
    return f"{100 * v:+.1f}"


def section(title: str, path: Path, kind: str):
    """The artefact at ``path`` under a heading, or None (reported) when it cannot be read."""
    try:
        ds = read_artefact(path, kind=kind)
    except ArtefactError as exc:
        print(f"\n## {title}: {exc}; skipped")
        return None
    print(f"\n## {title} ({path})")
    return ds


def spur(res: Path) -> None:
    v = section("Spur verification", res / "spur" / "verification.nc", "spur-verification")
    if v is None:
        return
    for k in ("fe_mean_mesh_stiffness", "pem_mean_mesh_stiffness", "pem_mean_mesh_stiffness_coupled",
              "fe_refined_mean_mesh_stiffness"):
        print(f"{k}: {float(v[k]) / 1e6:.1f} MN/m")
    for k in ("mesh_difference_pem", "mesh_difference_iso", "mesh_difference_pem_coupled",
              "ky_mean_difference", "double_contact_coupling", "pair_difference_pem",
              "convergence_difference", "alternation_error"):
        print(f"{k}: {pct(float(v[k]))} %")
    print(f"ky_correlation: {float(v['ky_correlation']):.3f}")
    print("passed:", {k[7:]: int(v[k]) for k in v.data_vars if k.startswith("passed_")})


def hypoid_ltca(res: Path) -> None:
    ds = section("Hypoid LTCA", res / "hypoid" / "meshing.nc", "meshing")
    if ds is None:
        return
    loads = ds["load"].values
    print("| gear torque (N m) | " + " | ".join(f"{x:g}" for x in loads) + " |")
    ced = ds["ced"].values
    pair = ds["ced_contact_pair_discrepancy"].values
    row("contact ratio", ds["contact_ratio"].values, lambda x: f"{x:.3f}")
    row("mean LTE (″)", ds["lte"].values.mean(1) * ARCSEC, lambda x: f"{x:.1f}")
    row("LTE peak-to-peak (″)", np.ptp(ds["lte"].values, 1) * ARCSEC, lambda x: f"{x:.1f}")
    row("mean TVMS secant (MN/m)", ds["tvms"].values.mean(1) / 1e6, lambda x: f"{x:.0f}")
    row("mean TVMS tangent (MN/m)", ds["tvms_tangent"].values.mean(1) / 1e6, lambda x: f"{x:.0f}")
    row("TVMS min / max (MN/m)", zip(ds["tvms"].values.min(1), ds["tvms"].values.max(1)),
        lambda x: f"{x[0] / 1e6:.0f}/{x[1] / 1e6:.0f}")
    row("TVMS maximum at roll sample", ds["tvms"].values.argmax(1), str)
    row("mean CED_TE (µm)", ced.mean(1) * 1e6, lambda x: f"{x:.3g}")
    row("CED_contact vs CED_TE, mean (%)", ds["ced_contact_discrepancy"].values.mean(1), pct)
    row("… separation part (%)", ds["ced_separation_term"].values.mean(1), pct)
    row("… gap part (%)", ds["ced_gap_term"].values.mean(1), pct)
    row("CED_TE,pairs vs CED_TE, mean (%)", (ds["ced_te_pairs"].values / ced - 1).mean(1), pct)
    row("CED_contact vs CED_TE,pairs, mean (%)", pair.mean(1), pct)
    row("… range over the cycle (%)", pair, lambda x: f"{100 * x.min():+.1f}…{100 * x.max():+.1f}")
    row("… positions beyond 2 %", (np.abs(pair) > 0.02).sum(1), str)
    row("patch-average CED vs CED_TE (%)", (ds["ced_node"].values / ced - 1).mean(1), pct)
    print(f"torque residual ≤ {ds['torque_residual'].values.max():.2g}, "
          f"KKT ≤ {ds['kkt_residual'].values.max():.2g}, "
          f"|T − |F|λ_g|/T ≤ {np.abs(ds['torque_mismatch'].values).max():.2g}; unloaded TE peak-to-peak "
          f"{np.ptp(ds['ute'].values) * ARCSEC:.2f}″")
    share = ds["edge_share"].values  # (load, edge), largest share over the cycle
    threshold = json.loads(ds.attrs["hypoidlab_config"]).get("edge_share_threshold", 1e-3)
    for j, edge in enumerate(ds["edge"].values):
        on = share[:, j] > threshold
        if on.any():
            print(f"edge contact {edge}: from {loads[on].min():g} N m, largest share "
                  f"{100 * share[on, j].min():.2f}–{100 * share[on, j].max():.2f} %")
    from hypoidlab.contact.hypoid_ltca import pattern_extent

    extents = [pattern_extent(ds["contact_pressure"].values[i], ds["gear_plane"].values)
               for i in range(loads.size)]
    print("contact pattern L (mm) by load: " + ", ".join(
        f"{x:g} N m {1e3 * lo[0]:+.1f} … {1e3 * hi[0]:+.1f}" for x, (lo, hi) in zip(loads, extents)))
    for i, x in enumerate(loads):
        tv = ds["tvms"].values[i]
        spec = np.abs(np.fft.rfft(tv - tv.mean()))
        print(f"TVMS harmonics at {x:g} N m, 2nd … 7th / 1st: {np.round(spec[2:8] / spec[1], 2).tolist()}")


def hypoid_verify(res: Path) -> None:
    v = section("Hypoid FE checks", res / "hypoid" / "verification.nc", "hypoid-verification")
    if v is None:
        return
    print(f"TVMS at {float(v['verify_load']):g} N m base → refined: {float(v['tvms_mean'][0]) / 1e8:.3f} → "
          f"{float(v['tvms_mean'][1]) / 1e8:.3f}e8 N/m; change mean / min / max (%) "
          + " / ".join(f"{100 * float(v[f'tvms_{k}_change']):+.2f}" for k in ("mean", "min", "max")))
    print(f"centre-block asymmetry ≤ {float(v['centre_asymmetry'].max()):.2g}; C[+o] vs C[-o]^T "
          f"(member × level × offset): {np.array2string(v['cross_tooth_mismatch'].values, precision=4)}")
    print(f"compliance wall time (s, member × level): {np.round(v['compliance_time'].values, 1).tolist()}")


def fourier(res: Path) -> None:
    ds = section("Fourier orders", res / "fourier" / "coefficients.nc", "fourier")
    if ds is None:
        return
    orders = list(ds["order"].values)
    for q in ("tvms", "lte", "ute"):
        n = ds[f"{q}_selected_order"].values
        r2 = ds[f"{q}_r2"].values
        at = [r2[i, orders.index(k)] for i, k in enumerate(n)]
        print(f"{q}: selected {n.tolist()}; 1 − R² there {[f'{1 - x:.1e}' for x in at]}")


def dynamics(res: Path) -> None:
    d = res / "dynamics"
    print(f"\n## Dynamics ({d})")
    for f in sorted(d.glob("regime_*.nc")):
        ds = read_artefact(f, kind="dynamics-sweep")
        c, imp, lle = ds["response_class"].values, ds["impact_regime"].values, ds["lle"].values
        w, z = ds["omega_h"].values, ds["zeta"].values
        names = labels(ds["response_class"])
        counts = ", ".join(f"{name} {int((c == k).sum())}" for k, name in enumerate(names))
        print(f"{f.name}: {counts}; with contact loss {int((imp != 0).sum())}; F0/(k_m b_c) "
              f"{float(ds.attrs['f0_dimensionless']):.3f}")
        chaos = c == 2
        if chaos.any():
            zi, wi = np.nonzero(chaos)
            k = np.unravel_index(np.nanargmax(np.where(chaos, lle, -np.inf)), lle.shape)
            print(f"  chaos at ζ ≤ {z[zi].max():.3f}, ω_h {w[wi].min():.2f}–{w[wi].max():.2f}; largest LLE "
                  f"{lle[k]:.3f} at ζ {z[k[0]]:.3f}, ω_h {w[k[1]]:.3f}")
            for j in np.unique(zi):
                print(f"  ζ {z[j]:.3f}: chaotic at ω_h {np.round(w[wi[zi == j]], 2).tolist()}")
    for f in sorted(d.glob("backlash_*.nc")):
        ds = read_artefact(f, kind="dynamics-sweep")
        v = ds["value"].values * 1e6
        classes, impacts = labels(ds["response_class"]), labels(ds["impact_regime"])
        for k, name in enumerate(ds["pass"].values):
            key = list(zip(*(ds[q].values[k] for q in ("response_class", "period", "impact_regime"))))
            runs, start = [], 0
            for i in range(1, v.size + 1):
                if i == v.size or key[i] != key[start]:
                    cl, per, imp = key[start]
                    runs.append(f"{v[start]:.2f}–{v[i - 1]:.2f} µm {classes[cl]}"
                                + (f" period-{per}" if per > 0 else "") + f", {impacts[imp]}")
                    start = i
            print(f"{f.name} {name}: " + "; ".join(runs))
            lle = ds["lle"].values[k][ds["response_class"].values[k] == 2]
            if lle.size:
                print(f"  chaotic LLE {lle.min():.3f}–{lle.max():.3f}")
    for pattern in ("omega_*.nc", "damping_*.nc"):
        for f in sorted(d.glob(pattern)):
            ds = read_artefact(f, kind="dynamics-sweep")
            c, per, imp = ds["response_class"].values, ds["period"].values, ds["impact_regime"].values
            print(f"{f.name}: classes {counts_of(c)}, periods {counts_of(per)}, "
                  f"points with contact loss {int((imp != 0).sum())} of {imp.size}")


def quasi_static_te(res: Path) -> None:
    """Peak-to-peak of the quasi-static TE δ/λ̄_g, δ = e + F_0/k at the roll positions
    (docs/dynamics.md, *Which TE excites the mesh*): e = −λ̄_g·lte (the paper's excitation) or
    −λ̄_g·ute, k the secant TVMS, F_0 = T/λ̄_g, λ̄_g the cycle mean; against the LTCA's loaded TE."""
    ds = section("Quasi-static TE of the excitation variants", res / "hypoid" / "meshing.nc", "meshing")
    if ds is None:
        return
    loads = ds["load"].values
    lam = ds["lambda_gear"].values.mean(1, keepdims=True)
    tvms = ds["tvms"].values
    lte, ute = ds["lte"].values, ds["ute"].values[None, :]
    print("| gear torque (N m) | " + " | ".join(f"{x:g}" for x in loads) + " |")
    row("LTCA loaded TE (″)", np.ptp(lte, axis=1) * ARCSEC, lambda x: f"{x:.2f}")
    for name, te in (("loaded", lte), ("unloaded", ute)):
        delta = -lam * te + loads[:, None] / lam / tvms
        row(f"model, e from the {name} TE (″)", np.ptp(delta / lam, axis=1) * ARCSEC, lambda x: f"{x:.2f}")


def job_times(res: Path) -> None:
    """Wall and CPU time and sampled peak memory of every job (Snakemake's benchmark files,
    ``results/benchmarks``), summed by rule; Snakemake samples the memory every 30 s after the
    first 15 s, so a stage's own ``peak_memory`` attribute (from getrusage) is the better peak."""
    b = res / "benchmarks"
    files = sorted(b.glob("*.tsv"))
    print(f"\n## Job times ({b}; wall s, CPU s, sampled max RSS MB)")
    if not files:
        print("(no benchmark files)")
        return
    groups: dict[str, list] = {}
    for f in files:
        lines = f.read_text().splitlines()
        head, vals = lines[0].split("\t"), lines[-1].split("\t")
        rec = dict(zip(head, vals))
        rule = f.stem.split("_L")[0] if f.stem.startswith("dynamics_") else f.stem
        groups.setdefault(rule, []).append((float(rec["s"]), float(rec["cpu_time"]), float(rec["max_rss"])))
    total_wall = total_cpu = 0.0
    for rule, recs in groups.items():
        w, c, m = np.array(recs).T
        total_wall, total_cpu = total_wall + w.sum(), total_cpu + c.sum()
        print(f"{rule}: {len(recs)} job(s), wall {w.sum():.1f}, CPU {c.sum():.1f}, max RSS {m.max():.0f}")
    print(f"all jobs: wall {total_wall:.0f} s ({total_wall / 60:.1f} min), CPU {total_cpu:.0f} s "
          f"({total_cpu / 60:.1f} min)")
    for f in [*sorted((res / "hypoid").glob("compliance_*.nc")), res / "spur" / "compliance.nc"]:
        if f.exists():
            kind = "spur-compliance" if f.parent.name == "spur" else "hypoid-compliance"
            try:
                ds = read_artefact(f, kind=kind)
            except ArtefactError as exc:
                print(f"{f.name}: {exc}; skipped")
                continue
            peaks = {k: round(float(ds[k].max()) / 2**30, 2) for k in ds.data_vars if "peak_memory" in k}
            times = {k.replace("time_", ""): round(float(ds[k]), 2) for k in ds.data_vars if "time_" in k}
            print(f"{f.name}: peak memory (GiB) {peaks}; times (s) {times}")


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    res = Path(argv[0] if argv else "results")
    if not res.is_dir():
        print(f"study_summary: no results folder {res}", file=sys.stderr)
        return 2
    spur(res)
    hypoid_ltca(res)
    hypoid_verify(res)
    fourier(res)
    dynamics(res)
    quasi_static_te(res)
    job_times(res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
