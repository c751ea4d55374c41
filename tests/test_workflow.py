"""The DAG end to end on config/quick.yaml in a temporary copy of the repository.

Shows: the whole quick study runs; a second run has nothing to do; changing one LTCA parameter
reruns the LTCA and what depends on it, and nothing upstream; a second hypoid pair (ISO 23509 F.3)
runs through the hypoid chain with its rigid UTE on the tangency TCA.
"""

import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).parent / "snakemake")
pytestmark = pytest.mark.workflow
#: the quick configuration writes its own results folder, never the full study's
QUICK_RESULTS = yaml.safe_load((ROOT / "config" / "quick.yaml").read_text())["results"]


def _snakemake(workdir, *args, timeout=900):
    return subprocess.run([SNAKEMAKE, "--cores", "2", *args], cwd=workdir, capture_output=True,
                          text=True, timeout=timeout)


def _planned_jobs(output: str) -> dict[str, int]:
    """Rule name -> job count of the 'Job stats' table of a dry run."""
    match = re.search(r"Job stats:\n.*?\n-+\s+-+\n(.*?)\ntotal", output, re.S)
    if match is None:
        return {}
    return {line.split()[0]: int(line.split()[1]) for line in match.group(1).strip().splitlines()}


def _planned_rules(output: str) -> set[str]:
    """Rule names of the 'Job stats' table of a dry run."""
    return set(_planned_jobs(output))


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    work = tmp_path_factory.mktemp("study")
    skip = {".venv", ".git", "results", QUICK_RESULTS, ".snakemake"}
    ignore = shutil.ignore_patterns(*skip, "__pycache__", "*.egg-info", ".pytest_cache", ".ruff_cache")
    for item in ROOT.iterdir():
        if item.name in skip:
            continue
        dest = work / item.name
        if item.is_dir():
            shutil.copytree(item, dest, ignore=ignore)
        else:
            shutil.copy2(item, dest)
    t0 = time.perf_counter()
    run = _snakemake(work, "--configfile", "config/quick.yaml")
    elapsed = time.perf_counter() - t0
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-8000:]
    return work, elapsed


def test_quick_study_produces_every_stage(study):
    work, elapsed = study
    print(f"quick study: {elapsed:.1f} s")
    out = work / QUICK_RESULTS
    assert QUICK_RESULTS != "results" and not (work / "results").exists()
    for rel in ["spur/meshing.nc", "spur/verification.nc", "fourier/coefficients.nc", "hypoid/blank.nc"]:
        assert (out / rel).is_file(), rel
    assert list((out / "figures").glob("*.png"))
    assert list((out / "notebooks").glob("*.html"))
    # both hypoid members are meshed on their generated root fillets (truck case, quick grids)
    from hypoidlab.io import read_artefact

    for member in ("pinion", "gear"):
        ds = read_artefact(out / "hypoid" / f"compliance_{member}.nc")
        assert ds.attrs["fillet_loaded"] == ds.attrs["fillet_opposite"] == "generated", member
        assert 0 < float(ds["fillet_deviation_loaded"].max()) < 1e-3, member




def _quick_ltca_inputs(study):
    """The quick chain's hypoid LTCA parameters and the inputs of ``build_model`` after them."""
    from hypoidlab.config import validate
    from hypoidlab.io import read_artefact

    work, _ = study
    out = work / QUICK_RESULTS / "hypoid"
    params = validate(yaml.safe_load((work / "config" / "quick.yaml").read_text())["hypoid"]["ltca"],
                      "hypoid_ltca")
    blank = read_artefact(out / "blank.nc")
    return params, (read_artefact(out / "surfaces.nc"), read_artefact(out / "compliance_pinion.nc"),
                    read_artefact(out / "compliance_gear.nc"), float(blank["youngs_modulus"]),
                    float(blank["poisson_ratio"]))


def test_hypoid_tangent_stiffness_is_d_emf_d_ced(study):
    """On the real (quick) hypoid chain the equivalent meshing point moves with the load, and λ_g
    with it: the stored tangent equals the centred difference of emf over ced at T(1 ± 1e-4),
    which the fixed-λ_g form (dT/dθ)/λ_g² misses by percents."""
    from hypoidlab.contact.hypoid_ltca import run_hypoid_ltca
    from hypoidlab.stages.hypoid_ltca import build_model

    params, inputs = _quick_ltca_inputs(study)
    model, _ = build_model(*inputs, params)
    T, eps, n = 500.0, 1e-4, params["n_roll"]
    res = run_hypoid_ltca(model, [T], n).roll
    fd = run_hypoid_ltca(model, [T * (1 - eps), T * (1 + eps)], n, phi_centre=res.phi_centre).roll
    slope = (fd.emf[1] - fd.emf[0]) / (fd.ced[1] - fd.ced[0])
    np.testing.assert_allclose(res.tvms_tangent[0], slope, rtol=1e-7)  # measured 3.4e-10
    fixed_lambda = res.angular_stiffness[0] / res.lambda_gear[0] ** 2
    assert np.max(np.abs(fixed_lambda / slope - 1)) > 1e-2  # measured 3.1 %


def test_cells_along_the_contact_line_converge_faster(study):
    """On the quick hypoid chain, closest-point contact cells (``cell_gap: closest``, whose closure
    the obliquely crossing contact line spreads) sheared along the measured contact line
    (``contact_cell_shear: auto``) give a mean TVMS nearer to that of cells 4× finer in both
    directions than the grid's own boxes do, at one and at two cells per grid cell (the cell-size
    error falls with the cells' width across the line, docs/ltca_hypoid.md); the slope is that of
    the study pair's contact line (measured 44.9 … 47.6 1/m on these grids, 48.6 on the study's)."""
    from hypoidlab.contact.hypoid_ltca import run_hypoid_ltca
    from hypoidlab.stages.hypoid_ltca import build_model

    params, inputs = _quick_ltca_inputs(study)
    loads = [100.0, 2000.0]

    def tvms(shear, f):
        model, _ = build_model(*inputs, dict(params, contact_cell_shear=shear, contact_refinement=f,
                                             cell_gap="closest"))
        return model.geo.shear, run_hypoid_ltca(model, loads, params["n_roll"]).roll.tvms.mean(axis=1)

    _, fine = tvms(0, 4)
    for f in (1, 2):
        shear, aligned = tvms("auto", f)
        _, boxes = tvms(0, f)
        assert 40 < shear < 55
        assert np.all(np.abs(aligned - fine) < np.abs(boxes - fine))


def test_unmeasurable_cell_shear_names_the_key(study, monkeypatch):
    """When ``auto`` finds no contact line the stage stops with the key and the remedy, before any
    LTCA work (not with a traceback from the slope fit)."""
    from hypoidlab.config import ConfigError
    from hypoidlab.contact import separation
    from hypoidlab.stages.hypoid_ltca import build_model

    def no_line(*args, **kwargs):
        raise ValueError("contact_line_slope: no pinion angle gives a contact line inside the flank")

    monkeypatch.setattr(separation, "contact_line_slope", no_line)
    params, inputs = _quick_ltca_inputs(study)
    with pytest.raises(ConfigError, match=r"hypoid.ltca.contact_cell_shear: 'auto' cannot be measured .*"
                                          r"give the slope du/dv in 1/m, or 0"):
        build_model(*inputs, dict(params, contact_cell_shear="auto"))


def test_the_chain_runs_on_a_second_gear(study):
    """Changing only ``hypoid.case`` (here the ISO 23509 F.3 hypoid, z = 13/42, a = 15 mm, no
    design targets) builds blank, settings, surfaces, TCA, both FE compliances and the LTCA of
    that gear, and the LTCA laws hold for it: torque balance and KKT at every position and load,
    the gear torque carried by the meshing force (T = |F| λ_g up to the small wrench-pitch term), and
    stiffness, |LTE| and contact ratio rising with load."""
    work, _ = study
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    cfg["results"] = "results-f3"
    cfg["hypoid"]["case"] = "config/cases/iso23509_F3_hypoid.yaml"
    path = work / "config" / "f3.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "results-f3/hypoid/meshing.nc", "--configfile", str(path))
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-5000:]
    from hypoidlab.io import read_artefact

    ds = read_artefact(work / "results-f3" / "hypoid" / "meshing.nc")
    assert (int(ds.attrs["z_pinion"]), int(ds.attrs["z_gear"])) == (13, 42)
    assert float(ds["torque_residual"].max()) <= 1e-9 and float(ds["kkt_residual"].max()) <= 1e-9
    torque = ds["load"].values[:, None]
    carried = ds["emf"].values * ds["lambda_gear"].values
    assert np.max(np.abs(carried / torque - 1)) <= 1e-3  # the pitch term: 1e-4 on this gear
    assert np.all(np.diff(ds["tvms"].mean("roll").values) > 0)
    assert np.all(np.diff(np.abs(ds["lte"].mean("roll").values)) > 0)
    assert np.all(np.diff(ds["contact_ratio"].values) >= 0)


def test_study_summary_reads_the_quick_results(study):
    """scripts/study_summary.py (the numbers the docs quote) runs on a study's results and prints
    what the artefacts hold; the skipped hypoid FE check of the quick config is reported."""
    work, _ = study
    out = work / QUICK_RESULTS
    run = subprocess.run([sys.executable, str(work / "scripts" / "study_summary.py"), str(out)],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr[-4000:]
    from hypoidlab.io import read_artefact

    mesh = read_artefact(out / "hypoid" / "meshing.nc")
    ratios = " | ".join(f"{x:.3f}" for x in mesh["contact_ratio"].values)
    assert f"| contact ratio | {ratios} |" in run.stdout
    assert "## Hypoid FE checks: artefact not found" in run.stdout  # hypoid.verify is off in quick
    for section in ("## Spur verification", "## Fourier orders", "## Dynamics",
                    "backlash_L30_Oselected.nc up:"):
        assert section in run.stdout, section
    missing = subprocess.run([sys.executable, str(work / "scripts" / "study_summary.py"),
                              str(work / "nowhere")], capture_output=True, text=True, timeout=60)
    assert missing.returncode == 2 and "no results folder" in missing.stderr

def test_dynamics_notebook_standalone_finds_what_the_workflow_passed(study, monkeypatch):
    """Run standalone, 04_dynamics discovers its inputs from the gathered artefacts: the same
    loads, orders, files and figure names as the parameters the workflow injected."""
    import json

    from hypoidlab.plotting import dynamics as pd

    work, _ = study
    monkeypatch.chdir(work)
    nb = json.loads((Path(QUICK_RESULTS) / "notebooks" / "04_dynamics.ipynb").read_text())
    injected = next(c for c in nb["cells"] if "injected-parameters" in c["metadata"].get("tags", []))
    passed = {}
    exec("".join(injected["source"]), {}, passed)
    found = pd.study_inputs(Path(QUICK_RESULTS) / "dynamics")
    assert set(found) <= set(passed)
    for key, value in found.items():
        assert value == passed[key], key
    stray = Path(QUICK_RESULTS) / "dynamics" / "response_L1e+09_O3.nc"  # another order: ambiguous
    stray.write_bytes(b"")
    try:
        with pytest.raises(FileNotFoundError, match="one Fourier order"):
            pd.study_inputs(stray.parent)
    finally:
        stray.unlink()


def test_tca_pattern_ellipses_cut_at_the_flank_boundary(study):
    """The TCA contact ellipses of the geometry figure are clipped to the gear flank outline
    (the separation is computed on the flanks' extension; the tooth ends at the outline)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.patches import Ellipse

    from hypoidlab.io import read_artefact
    from hypoidlab.plotting import hypoid as H

    work, _ = study
    hyp = work / QUICK_RESULTS / "hypoid"
    tca, surf = read_artefact(hyp / "tca.nc"), read_artefact(hyp / "surfaces.nc")
    fig = H.pattern(tca, surf)
    ax = fig.axes[0]
    ellipses = [p for p in ax.patches if isinstance(p, Ellipse)]
    assert ellipses and len(ellipses) == int(np.sum(np.isfinite(tca["drive_ellipse_major"].values)
                                       & np.isfinite(tca["drive_gear_L"].values)))
    outline = next(ln for ln in ax.get_lines() if ln.get_label() == "flank boundary")
    L, h = outline.get_xdata(), outline.get_ydata()
    for e in ellipses:
        clip = e.get_clip_path()
        assert clip is not None
        verts = clip.get_fully_transformed_path().vertices
        np.testing.assert_allclose(ax.transData.inverted().transform(verts)[:L.size],
                                   np.column_stack([L, h]), rtol=1e-9, atol=1e-9)


def test_second_run_does_nothing(study):
    work, _ = study
    t0 = time.perf_counter()
    run = _snakemake(work, "--configfile", "config/quick.yaml", "-n")
    assert run.returncode == 0, run.stderr[-4000:]
    assert "Nothing to be done" in run.stdout + run.stderr
    print(f"no-change dry run: {time.perf_counter() - t0:.1f} s")


def test_changed_ltca_parameter_reruns_ltca_and_downstream_only(study):
    work, _ = study
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    ltca = cfg["spur"]["ltca"]
    key = "separation_cutoff" if "separation_cutoff" in ltca else sorted(ltca)[0]
    value = ltca[key]
    ltca[key] = value * 1.5 if isinstance(value, float) else value
    assert ltca[key] != value or key != "separation_cutoff", "pick a numeric LTCA parameter"
    changed = work / "config" / "changed.yaml"
    changed.write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "--configfile", str(changed), "-n", "--quiet", "rules")
    assert run.returncode == 0, run.stderr[-4000:]
    planned = _planned_rules(run.stdout + run.stderr)
    assert "spur_ltca" in planned, planned
    upstream = {"spur_geometry", "spur_compliance", "spur_compliance_refined", "blank"}
    assert not planned & upstream, planned


def test_edited_module_reruns_the_stages_that_import_it(study):
    """A rule's code inputs are the import closure of its stage module: plotting/names.py reaches
    the dynamics sweep only through dynamics/plan.py (no rule upstream of it lists the file)."""
    work, _ = study
    names = work / "src" / "hypoidlab" / "plotting" / "names.py"
    text, st = names.read_text(encoding="utf-8"), names.stat()
    names.write_text(text + "\n# an edit\n", encoding="utf-8")  # Snakemake compares contents
    try:
        run = _snakemake(work, "--configfile", "config/quick.yaml", "-n", "--quiet", "rules")
    finally:
        names.write_text(text, encoding="utf-8")
        os.utime(names, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert run.returncode == 0, run.stderr[-4000:]
    planned = _planned_rules(run.stdout + run.stderr)
    assert {"dynamics_sweep", "dynamics_gather", "dynamics_response"} <= planned, planned
    assert not planned & {"fourier", "hypoid_ltca", "spur_ltca", "tca"}, planned


def test_sweep_loads_choose_any_ltca_load_and_refuse_others(study):
    """A sweep's `loads` list may name any load of the hypoid LTCA (here one that is not a dynamics
    load); a load the LTCA does not have stops the DAG before any job, naming the key and the
    allowed loads."""
    work, _ = study
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    extra = min(cfg["hypoid"]["ltca"]["loads"])
    assert extra not in cfg["dynamics"]["loads"]["hypoid"]
    cfg["dynamics"]["sweeps"]["regime"]["loads"] = [extra]
    changed = work / "config" / "sweep_loads.yaml"
    changed.write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "--configfile", str(changed), "-n")
    assert run.returncode == 0, run.stderr[-4000:]
    assert f"regime_L{extra:g}_Oselected.nc" in run.stdout + run.stderr
    cfg["dynamics"]["sweeps"]["regime"]["loads"] = [123.0]
    changed.write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "--configfile", str(changed), "-n")
    assert run.returncode != 0
    assert "dynamics.sweeps.regime.loads: ['123'] not in hypoid.ltca.loads" in run.stdout + run.stderr


def _dry_run_with(work, name, change):
    """Dry run of the quick study with ``change(cfg)`` applied to config/quick.yaml."""
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    change(cfg)
    path = work / "config" / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return _snakemake(work, "--configfile", str(path), "-n", "--quiet", "rules")


def test_config_values_rerun_only_the_stages_that_read_them(study):
    """Each rule gets only the config keys its stage reads (the stage's CONFIG_KEYS)."""
    work, _ = study

    def tca_key(cfg):
        cfg["hypoid"]["geometry"]["tca"]["ellipse_every"] += 1

    run = _dry_run_with(work, "tca_key", tca_key)
    jobs = _planned_jobs(run.stdout + run.stderr)
    assert run.returncode == 0 and "tca" in jobs, run.stderr[-3000:]
    assert not {"machine_settings", "surfaces", "hypoid_compliance"} & set(jobs), jobs

    def gear_key(cfg):
        cfg["hypoid"]["fe"]["gear"]["full_ring"] = not cfg["hypoid"]["fe"]["gear"].get("full_ring", False)

    run = _dry_run_with(work, "gear_key", gear_key)
    jobs = _planned_jobs(run.stdout + run.stderr)
    assert jobs.get("hypoid_compliance") == 1 and "surfaces" not in jobs, jobs

    def figure_key(cfg):
        cfg["hypoid"].setdefault("figures", {})["cycle_load"] = 1000.0

    run = _dry_run_with(work, "figure_key", figure_key)
    jobs = _planned_jobs(run.stdout + run.stderr)
    assert run.returncode == 0 and set(jobs) == {"notebook_meshing", "all"}, jobs

    def fourier_figure_key(cfg):  # a figure setting of another notebook, also passed as a parameter
        cfg["fourier"]["plot_loads"] = [1000.0]

    run = _dry_run_with(work, "fourier_figure_key", fourier_figure_key)
    jobs = _planned_jobs(run.stdout + run.stderr)
    assert run.returncode == 0 and set(jobs) == {"notebook_fourier", "all"}, jobs

    def response_key(cfg):
        cfg["dynamics"]["response"]["history_periods"] += 1

    run = _dry_run_with(work, "response_key", response_key)
    jobs = _planned_jobs(run.stdout + run.stderr)
    assert "dynamics_response" in jobs, jobs
    assert not {"dynamics_sweep", "dynamics_gather", "fourier"} & set(jobs), jobs

    # the nominal damping ratio: every sweep and response that reads it, not the damping sweep
    # and the regime map, whose points each set ζ
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    cfg["dynamics"]["zeta"] = 0.07
    path = work / "config" / "zeta_key.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "--configfile", str(path), "-n")
    out = run.stdout + run.stderr
    planned = set(re.findall(r"^\s*output: .*?dynamics/(?:chunks/)?([a-z]+)_L", out, re.M))
    assert run.returncode == 0 and {"omega", "backlash", "response"} <= planned, out[-3000:]
    assert not {"damping", "regime"} & planned, planned


@pytest.mark.parametrize("name, change, message", [
    ("dyn_load", lambda c: c["dynamics"]["loads"].update(hypoid=[777.0]),
     "dynamics.loads.hypoid: ['777'] not in hypoid.ltca.loads"),
    ("max_order", lambda c: c["fourier"].update(max_order=6),
     "fourier.max_order = 6 needs 2n+1 = 13 samples"),
    ("sweep_order", lambda c: c["dynamics"]["sweeps"]["omega"].update(orders=[2, 9, "selected"]),
     "dynamics.sweeps.omega.orders: orders [9] exceed fourier.max_order = 5"),
    ("spiral_bevel", lambda c: c["hypoid"].update(case="config/cases/iso23509_F2_spiral_bevel.yaml"),
     "invalid gear case: key 'a' = 0 mm"),
    ("cycle_load", lambda c: c["hypoid"].setdefault("figures", {}).update(cycle_load=2000.0),
     "hypoid.figures.cycle_load = 2000.0 N m must be one of hypoid.ltca.loads"),
    ("pressure_positions", lambda c: c["hypoid"].setdefault("figures", {}).update(pressure_positions=[0, 99]),
     "hypoid.figures.pressure_positions: 99 is not a roll position"),
    ("plot_loads", lambda c: c["fourier"].update(plot_loads=[1000.0, 999.0]),
     "fourier.plot_loads: 999.0 N m must be one of hypoid.ltca.loads"),
])
def test_inconsistent_sections_stop_before_any_job(study, name, change, message):
    work, _ = study
    run = _dry_run_with(work, name, change)
    assert run.returncode != 0 and message in run.stdout + run.stderr, run.stderr[-3000:]


def test_invalid_machine_settings_of_the_case_stop_before_any_job(study):
    """The case's machine_settings are validated while the DAG is built, not first by the
    machine-settings job."""
    work, _ = study
    case = yaml.safe_load((work / "config" / "cases" / "hypoid_truck.yaml").read_text())
    case["machine_settings"]["pinion"]["edge_radius"] = -1.0
    bad = work / "config" / "cases" / "truck_bad_settings.yaml"
    bad.write_text(yaml.safe_dump(case))
    run = _dry_run_with(work, "bad_settings", lambda c: c["hypoid"].update(case=str(bad)))
    assert run.returncode != 0 and "machine_settings" in run.stdout + run.stderr, run.stderr[-3000:]
    assert "edge_radius" in run.stdout + run.stderr


def test_iso_f3_pair_through_the_quick_chain_keeps_the_tangency_te(study):
    """The ISO 23509 F.3 hypoid through the hypoid chain on the quick grids (11 × 15): the rigid UTE
    of the LTCA's cells follows the tangency TCA within 1″ at all 12 positions (measured 0.50″).
    Where a pinion normal line passed beyond the gear's tip edge, the gap along the cell's own
    normal understated the edge's distance by κd²/2, up to 5 µm here, and closed the entering
    pair on the tip edge up to 11.6″ early (docs/ltca.md, *Edge contact*)."""
    from hypoidlab.io import read_artefact

    work, _ = study
    cfg = yaml.safe_load((work / "config" / "quick.yaml").read_text())
    cfg["results"] = "results-f3"
    cfg["hypoid"]["case"] = "config/cases/iso23509_F3_hypoid.yaml"
    (work / "config" / "f3_quick.yaml").write_text(yaml.safe_dump(cfg))
    run = _snakemake(work, "results-f3/hypoid/meshing.nc", "--configfile", "config/f3_quick.yaml")
    assert run.returncode == 0, run.stdout[-4000:] + run.stderr[-8000:]
    ds = read_artefact(work / "results-f3" / "hypoid" / "meshing.nc")
    diff = np.degrees(ds["ute"].values - ds["ute_tca"].values) * 3600
    assert np.abs(diff - diff.mean()).max() < 1.0


def test_mean_cell_gap_converges_faster(study):
    """On the quick hypoid chain, cells that take the mean gap of their box (``cell_gap: mean``)
    change less toward cells 4× finer than closest-point cells do, at one and at two cells per
    grid cell, and the two rules draw together as the cells shrink (the same limit); the unloaded
    TE is the exact rigid contact under both rules (docs/ltca.md, *Cell gap*)."""
    from hypoidlab.contact.hypoid_ltca import run_hypoid_ltca
    from hypoidlab.stages.hypoid_ltca import build_model

    params, inputs = _quick_ltca_inputs(study)
    loads = [100.0, 2000.0]

    def run(rule, f):
        model, _ = build_model(*inputs, dict(params, cell_gap=rule, contact_refinement=f))
        return run_hypoid_ltca(model, loads, params["n_roll"]).roll

    res = {(rule, f): run(rule, f) for rule in ("closest", "mean") for f in (1, 2, 4)}
    tvms = {key: r.tvms.mean(axis=1) for key, r in res.items()}
    for f in (1, 2):
        change = {rule: np.abs(tvms[rule, f] - tvms[rule, 4]) for rule in ("closest", "mean")}
        assert np.all(change["mean"] < change["closest"])
        np.testing.assert_allclose(res["mean", f].ute, res["closest", f].ute, rtol=0, atol=1e-12)
        assert np.all(res["closest", f].cell_offset == 0) and res["mean", f].cell_offset.max() > 0
    gap = {f: np.abs(tvms["mean", f] - tvms["closest", f]) for f in (1, 4)}
    assert np.all(gap[4] < gap[1])
