# 8-DOF nonlinear dynamics: sweep chunks -> gathered sweeps (classified), responses at chosen
# omega_h, and the figure notebook 04_dynamics. The meshing source is config fourier.meshing
# (hypoid | spur; sweeps that list loads of one source need loads of the other when it changes);
# the loads of that source are config dynamics.loads[<source>].
# The "selected" Fourier order: when the Fourier stage selects, at a load, an order n (for both k
# and e) that is also an integer order of the same sweep, the selected sweep is the order-n sweep;
# its chunks are not integrated twice: the gather of O{selected} reads the O{n} chunks and records
# same_run_as_order = n (an input function on the fourier checkpoint).
# Each sweep runs for the loads of config dynamics.sweeps.<sweep>.loads (default: the dynamics
# loads; the regime map: the lowest).
from hypoidlab.dynamics.sweep_grid import check_sweeps
from hypoidlab.plotting.names import dynamics_figure_names

DYN = config["dynamics"]
DYN_SOURCE = config["fourier"].get("meshing", "hypoid")
DYN_MESHING = f"{R}/{DYN_SOURCE}/meshing.nc"
DYN_FOURIER = f"{R}/fourier/coefficients.nc"
DYN_LOADS = [f"{float(v):g}" for v in DYN["loads"][DYN_SOURCE]]
DYN_SWEEPS = DYN["sweeps"]
if DYN_SOURCE == "hypoid":  # each dynamics load needs its LTCA and Fourier fit
    _ltca_loads = [f"{float(v):g}" for v in config["hypoid"]["ltca"]["loads"]]
    if any(v not in _ltca_loads for v in DYN_LOADS):
        raise WorkflowError(f"config dynamics.loads.hypoid: {[v for v in DYN_LOADS if v not in _ltca_loads]} "
                            f"not in hypoid.ltca.loads (allowed: {_ltca_loads})")
for _where, _orders in [*((f"sweeps.{s}.orders", v["orders"]) for s, v in DYN_SWEEPS.items()),
                        ("response.order", [DYN["response"]["order"]])]:
    _bad = [o for o in _orders if str(o) != "selected" and int(o) > config["fourier"]["max_order"]]
    if _bad:
        raise WorkflowError(f"config dynamics.{_where}: orders {_bad} exceed fourier.max_order = "
                            f"{config['fourier']['max_order']} (allowed: 1..{config['fourier']['max_order']} "
                            "or 'selected')")
try:  # every sweep range increasing, no more chunks than points: before any job
    check_sweeps(DYN_SWEEPS)
except ConfigError as exc:
    raise WorkflowError(str(exc)) from None
DYN_CODE = src("dynamics/model.py", "dynamics/integrator.py", "dynamics/sweep.py", "dynamics/sweep_grid.py",
               "dynamics/__init__.py", "meshing.py", "stages/dynamics_sweep.py")


def dyn_orders(sweep):
    return [str(o) for o in DYN_SWEEPS[sweep]["orders"]]


def dyn_sweep_loads(sweep):
    """Loads of a sweep, config dynamics.sweeps.<sweep>.loads: 'all' (default; the regime map:
    'lowest') = the dynamics loads, 'lowest' = the lightest of them, or a list: with the hypoid
    source any load of hypoid.ltca.loads (each has its Fourier fit), with the spur source one of
    the dynamics loads (the spur LTCA loads are per face width)."""
    choice = DYN_SWEEPS[sweep].get("loads", "lowest" if sweep == "regime" else "all")
    if choice == "all":
        return DYN_LOADS
    if choice == "lowest":
        return [min(DYN_LOADS, key=float)]
    allowed = ([f"{float(v):g}" for v in config["hypoid"]["ltca"]["loads"]] if DYN_SOURCE == "hypoid"
               else DYN_LOADS)
    chosen = [f"{float(v):g}" for v in choice]
    missing = [v for v in chosen if v not in allowed]
    if missing:
        where = "hypoid.ltca.loads" if DYN_SOURCE == "hypoid" else f"dynamics.loads.{DYN_SOURCE}"
        raise ValueError(f"config dynamics.sweeps.{sweep}.loads: {missing} not in {where} (allowed: {allowed})")
    return chosen


def dyn_run_order(wildcards):
    """The order name whose chunks hold the sweep: an integer order n for "selected" when the
    Fourier stage selects n for k and e at this load and n is an order of the same sweep."""
    if wildcards.order != "selected":
        return wildcards.order
    ints = [o for o in dyn_orders(wildcards.sweep) if o != "selected"]
    if not ints:
        return "selected"
    from hypoidlab.stages.dynamics_sweep import alias_order

    return alias_order(checkpoints.fourier.get().output.nc, float(wildcards.load), ints, DYN["te_excitation"])


def dyn_chunks(wildcards):
    n = DYN_SWEEPS[wildcards.sweep]["chunks"]
    order = dyn_run_order(wildcards)
    return [f"{R}/dynamics/chunks/{wildcards.sweep}_L{wildcards.load}_O{order}_c{c}.nc"
            for c in range(n)]


DYN_SWEEP_FILES = {
    sweep: {(load, order): f"{R}/dynamics/{sweep}_L{load}_O{order}.nc"
            for load in dyn_sweep_loads(sweep) for order in dyn_orders(sweep)}
    for sweep in ("omega", "damping", "backlash", "regime")
}
DYN_RESPONSE_ORDER = str(DYN["response"]["order"])
DYN_RESPONSE_FILES = {load: f"{R}/dynamics/response_L{load}_O{DYN_RESPONSE_ORDER}.nc" for load in DYN_LOADS}


DYN_FIGURES = dynamics_figure_names(DYN["response"]["omega_h"], dyn_orders("omega"))


def dyn_caption(name):
    """Caption file of a figure: one .rst per figure family."""
    for prefix in ("dynamics_response", "dynamics_pinion_xyz", "dynamics_bifurcation_omega"):
        if name.startswith(prefix):
            return f"../report/{prefix}.rst"
    return f"../report/{name}.rst"


wildcard_constraints:
    sweep="omega|damping|backlash|regime",
    load=r"[0-9.e+]+",
    order=r"[0-9]+|selected",
    chunk=r"[0-9]+",


rule dynamics_sweep:
    input:
        meshing=DYN_MESHING,
        fourier=DYN_FOURIER,
        schema=schema("dynamics"),
        code=DYN_CODE,
    output:
        f"{R}/dynamics/chunks/{{sweep}}_L{{load}}_O{{order}}_c{{chunk}}.nc",
    params:
        p=lambda w: params_json("dynamics", keys=stage_keys("dynamics_sweep"),
                                sweeps={w.sweep: DYN_SWEEPS[w.sweep]}),
    log:
        f"{LOGS}/dynamics_sweep_{{sweep}}_L{{load}}_O{{order}}_c{{chunk}}.log",
    benchmark:
        f"{BENCH}/dynamics_sweep_{{sweep}}_L{{load}}_O{{order}}_c{{chunk}}.tsv"
    shell:
        "hypoidlab dynamics-sweep --params {params.p:q} --meshing {input.meshing} --fourier {input.fourier}"
        " --load {wildcards.load} --order {wildcards.order} --sweep {wildcards.sweep}"
        " --chunk {wildcards.chunk} --out {output} > {log} 2>&1"


rule dynamics_gather:
    input:
        chunks=dyn_chunks,
        schema=schema("dynamics"),
        code=src("dynamics/analysis.py", "stages/dynamics_gather.py", "stages/dynamics_sweep.py"),
    output:
        f"{R}/dynamics/{{sweep}}_L{{load}}_O{{order}}.nc",
    params:
        p=params_json("dynamics", keys=stage_keys("dynamics_gather")),
    log:
        f"{LOGS}/dynamics_gather_{{sweep}}_L{{load}}_O{{order}}.log",
    benchmark:
        f"{BENCH}/dynamics_gather_{{sweep}}_L{{load}}_O{{order}}.tsv"
    shell:
        "hypoidlab dynamics-gather --params {params.p:q} --chunks {input.chunks} --order {wildcards.order}"
        " --out {output} > {log} 2>&1"


rule dynamics_response:
    input:
        meshing=DYN_MESHING,
        fourier=DYN_FOURIER,
        schema=schema("dynamics"),
        code=[*DYN_CODE, *src("dynamics/analysis.py", "stages/dynamics_response.py",
                              "stages/dynamics_gather.py")],
    output:
        f"{R}/dynamics/response_L{{load}}_O{{order}}.nc",
    params:
        p=params_json("dynamics", keys=stage_keys("dynamics_response")),
    log:
        f"{LOGS}/dynamics_response_L{{load}}_O{{order}}.log",
    benchmark:
        f"{BENCH}/dynamics_response_L{{load}}_O{{order}}.tsv"
    shell:
        "hypoidlab dynamics-response --params {params.p:q} --meshing {input.meshing} --fourier {input.fourier}"
        " --load {wildcards.load} --order {wildcards.order} --out {output} > {log} 2>&1"


rule notebook_dynamics:
    input:
        nb="notebooks/04_dynamics.ipynb",
        sweeps=[f for files in DYN_SWEEP_FILES.values() for f in files.values()],
        responses=list(DYN_RESPONSE_FILES.values()),
        code=src("plotting/dynamics.py", "plotting/names.py", "plotting/style.py", "plotting/__init__.py"),
    output:
        html=f"{R}/notebooks/04_dynamics.html",
        figs=[
            report(f"{R}/figures/{name}.{ext}", caption=dyn_caption(name), category="dynamics")
            for name in DYN_FIGURES.values()
            for ext in ("png", "pdf")
        ],
    params:
        nbp=lambda wildcards: json.dumps({
            "loads": DYN_LOADS,
            "omega_orders": dyn_orders("omega"),
            "omega_sweeps": {f"{l}|{o}": f for (l, o), f in DYN_SWEEP_FILES["omega"].items()},
            "damping_sweeps": {f"{l}|{o}": f for (l, o), f in DYN_SWEEP_FILES["damping"].items()},
            "backlash_sweeps": {f"{l}|{o}": f for (l, o), f in DYN_SWEEP_FILES["backlash"].items()},
            "regime_maps": {f"{l}|{o}": f for (l, o), f in DYN_SWEEP_FILES["regime"].items()},
            "responses": DYN_RESPONSE_FILES,
            "figures": DYN_FIGURES,
            "figdir": f"{R}/figures",
        }),
    log:
        main=f"{LOGS}/notebook_dynamics.log",
        nb=f"{R}/notebooks/04_dynamics.ipynb",
    benchmark:
        f"{BENCH}/notebook_dynamics.tsv"
    shell:
        NOTEBOOK_SHELL


DYNAMICS_TARGETS = [*rules.notebook_dynamics.output]
