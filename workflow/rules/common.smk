# Shared helpers for every rule file.
#
# * Rules run the venv's tools even when the venv is not activated: the PATH of every shell
#   command starts with the folder of the Python that runs Snakemake.
# * `src(...)` lists package source files as inputs, so editing a stage's code reruns exactly
#   that stage and what depends on it.
# * `params_json(section)` passes a config section to the CLI as canonical JSON (plain builtins),
#   so a changed config value reruns its stage (Snakemake's params rerun trigger); with
#   `keys=stage_keys(stage)` only the keys that stage reads (its CONFIG_KEYS), so a value reruns
#   only the stages that read it.
import ast
import json
import os
import sys
from pathlib import Path

BIN = os.path.dirname(sys.executable)
shell.prefix(f'export PATH="{BIN}:$PATH"; set -euo pipefail; ')

PKG = Path(workflow.basedir) / "src" / "hypoidlab"
COMMON_SRC = ["__init__.py", "io.py", "config.py", "cli.py", "stages/_common.py"]


def src(*names):
    """Source files of the package (files or sub-folders, relative to src/hypoidlab)."""
    files = []
    for name in (*COMMON_SRC, *names):
        path = PKG / name
        files += sorted(str(p) for p in path.rglob("*.py")) if path.is_dir() else [str(path)]
    return sorted(set(files))


def schema(name):
    return str(Path(workflow.basedir) / "config" / "schema" / f"{name}.schema.yaml")


def params_json(*path, keys=None, **replace):
    """The config value at ``config[p0][p1]...`` as canonical JSON text; with ``keys`` only those
    keys of it, with ``replace`` some values replaced."""
    value = config
    for k in path:
        value = value[k]
    if keys is not None:
        value = {k: value[k] for k in keys}
    return json.dumps({**value, **replace}, sort_keys=True)


def stage_keys(stage, name="CONFIG_KEYS"):
    """The tuple ``name`` (default ``CONFIG_KEYS``) of ``hypoidlab.stages.<stage>``, read from its
    source (the module is not imported: Snakemake parses this file on every run)."""
    tree = ast.parse((PKG / "stages" / f"{stage}.py").read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == name for t in node.targets):
            return list(ast.literal_eval(node.value))
    raise ValueError(f"stages/{stage}.py defines no {name}")


R = config.get("results", "results")
LOGS = f"{R}/logs"
BENCH = f"{R}/benchmarks"

# Figure notebooks: papermill executes the notebook into the rule's `log.nb` (a log, so a failing
# notebook is kept for debugging), then nbconvert writes the HTML next to it.
NOTEBOOK_SHELL = (
    "papermill {input.nb} {log.nb} -k python3 -y {params.nbp:q} > {log.main} 2>&1"
    " && jupyter nbconvert --to html {log.nb} --output-dir $(dirname {output.html}) >> {log.main} 2>&1"
)
