"""Command line: ``hypoidlab <stage> ...``, one subcommand per DAG stage.

Each module in :mod:`hypoidlab.stages` is a subcommand (``spur_ltca`` → ``spur-ltca``). A stage
module provides ``add_arguments(parser)`` and ``run(args)``; its docstring's first line is the
help text. Stages read their config section as JSON (``--params``), their inputs as artefact paths,
and write one artefact with :func:`hypoidlab.io.write_artefact`.

Only the module of the stage being run is imported (the others' help lines are read from their
docstrings), so a stage job does not pay for the imports of every other stage.
"""

from __future__ import annotations

import argparse
import ast
import importlib
import importlib.util
import os
import pkgutil
import signal
import sys
from pathlib import Path

from . import __version__, stages
from .config import ConfigError
from .io import ArtefactError, stop_on_signal

#: the stages in the order of the workflow's chains (the DAG: workflow/rules/*.smk)
CHAINS = (
    ("spur verification", ("spur-geometry", "spur-compliance", "spur-ltca", "spur-verify")),
    ("hypoid", ("blank", "machine-settings", "surfaces", "tca", "hypoid-compliance", "hypoid-ltca",
                "hypoid-verify")),
    ("dynamics", ("fourier", "dynamics-sweep", "dynamics-gather", "dynamics-response")),
)


def _epilog() -> str:
    lines = [f"  {name}: {' -> '.join(chain)}" for name, chain in CHAINS]
    return ("stages in workflow order (the Snakemake workflow runs them; README.md):\n"
            + "\n".join(lines))


def _stage_modules() -> dict[str, str]:
    return {
        info.name.replace("_", "-"): f"{stages.__name__}.{info.name}"
        for info in sorted(pkgutil.iter_modules(stages.__path__), key=lambda i: i.name)
        if not info.name.startswith("_")
    }


def _docstring(modname: str) -> str:
    """The module docstring of a stage, read from its source without importing it."""
    origin = importlib.util.find_spec(modname).origin
    with open(origin, encoding="utf-8") as fh:
        return ast.get_docstring(ast.parse(fh.read())) or ""


def build_parser(stage: str | None = None) -> argparse.ArgumentParser:
    """The CLI parser; with ``stage`` given only that stage's module is imported and wired."""
    parser = argparse.ArgumentParser(
        prog="hypoidlab",
        description="Hypoid gear LTCA and dynamics study: one subcommand per workflow stage.",
        epilog=_epilog(), formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"hypoidlab {__version__}")
    sub = parser.add_subparsers(dest="stage", metavar="STAGE", required=True)
    for name, modname in _stage_modules().items():
        doc = _docstring(modname)
        p = sub.add_parser(name, help=(doc or name).strip().splitlines()[0], description=doc,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        if stage is None or name == stage:
            module = importlib.import_module(modname)
            module.add_arguments(p)
            p.set_defaults(_run=module.run)
    return parser


def stop_cleanly_on_signals() -> dict:
    """SIGTERM (Snakemake cancelling a job, a cluster scheduler's time limit), SIGINT (Ctrl-C) and
    SIGHUP stop the stage through :func:`hypoidlab.io.stop_on_signal`: the temporary file of an
    artefact being written is removed and the process exits with 128 + signum (143, 130, 129),
    without a traceback and without a file left behind. Returns the handlers it replaced."""
    return {sig: signal.signal(sig, stop_on_signal) for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)}


def check_outputs(args: argparse.Namespace) -> None:
    """Before any work: every output (``--out``, ``--*-csv``) can be written — not a folder, its
    folder creatable and writable — and none is also one of the stage's input files."""
    option = lambda key: "--" + key.replace("_", "-")  # noqa: E731
    outs = {k: Path(v) for k, v in vars(args).items()
            if (k == "out" or k.endswith("_csv")) and isinstance(v, str)}

    def existing_file(text) -> bool:
        try:
            return isinstance(text, str) and Path(text).is_file()
        except OSError:  # not a path at all (e.g. JSON text of --params longer than a file name)
            return False

    ins = {}
    for k, v in vars(args).items():
        for item in v if isinstance(v, list) else [v]:
            if k not in outs and existing_file(item):
                ins[Path(item).resolve()] = k
    seen = {}
    for key, path in outs.items():
        if path.is_dir():
            raise ConfigError(f"{option(key)} {path}: is a folder (give the file to write)")
        folder = path.resolve().parent
        while not folder.exists():
            folder = folder.parent
        if not folder.is_dir() or not os.access(folder, os.W_OK | os.X_OK):
            raise ConfigError(f"{option(key)} {path}: cannot write into {folder}")
        if path.resolve() in ins:
            raise ConfigError(f"{option(key)} {path} is also the input {option(ins[path.resolve()])}: "
                              "it would be overwritten")
        if path.resolve() in seen:
            raise ConfigError(f"{option(key)} and {option(seen[path.resolve()])} are the same file {path}")
        seen[path.resolve()] = key


def main(argv: list[str] | None = None) -> int:
    previous = stop_cleanly_on_signals()
    try:
        return _main(argv)
    finally:  # called in-process (the tests), the caller keeps its own handlers
        for sig, handler in previous.items():
            if handler is not None:  # None: a handler not installed from Python, left as it is
                signal.signal(sig, handler)


def _main(argv: list[str] | None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    stage = next((a for a in argv if not a.startswith("-")), None)
    args = build_parser(stage if stage in _stage_modules() else None).parse_args(argv)
    try:
        check_outputs(args)
        args._run(args)
    except (ConfigError, ArtefactError) as exc:
        print(f"hypoidlab {args.stage}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into a reader that stopped (e.g. `| head`): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # a file system failure while writing (disk full, permissions)
        print(f"hypoidlab {args.stage}: error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
