"""The one netCDF reader/writer of the project (artefact contract of docs/artefacts.md).

Every artefact is a CF-1.10 netCDF-4 file written through :func:`write_artefact`:

* every data variable and coordinate carries ``units`` (UDUNITS) and ``long_name``;
* global attributes hold title, source, history, references and provenance (package version,
  git commit, sha256 of the stage's config section, names and sha256 of the input files);
* zlib level 4 compression;
* atomic: written to a temporary file in the target folder, flushed to disk, then renamed, so
  an interrupted stage never leaves a file that looks valid;
* deterministic: no time stamps, sorted attributes, so the same inputs give the same numbers.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import signal
import subprocess
import sys
import tempfile
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

ZLIB_LEVEL = 4

#: The artefact schemas (``hypoidlab_kind``), one per kind of stage output (docs/artefacts.md).
ARTEFACT_KINDS = frozenset({
    "spur-geometry", "spur-compliance", "spur-verification",
    "hypoid-blank", "hypoid-settings", "hypoid-surfaces", "hypoid-tca", "hypoid-compliance",
    "hypoid-verification", "meshing", "fourier",
    "dynamics-sweep-chunk", "dynamics-sweep", "dynamics-response",
})


class ArtefactError(ValueError):
    """An artefact is missing, malformed or lacks required metadata."""


def config_hash(section: Mapping | None) -> str:
    """sha256 of a config section, canonical JSON (sorted keys) so equal dicts hash equal."""
    blob = json.dumps(section if section is not None else {}, sort_keys=True, default=str)
    return hashlib.sha256(blob.encode()).hexdigest()


def file_sha256(path: str | os.PathLike) -> str:
    """sha256 of a file's bytes (read in 1 MiB blocks)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """Commit of the project the package runs from (``src/hypoidlab`` of a git checkout), with
    ``-dirty`` when its ``src/`` differs from that commit; ``"unknown"`` outside such a checkout
    (an installed copy, or a copy nested in another repository)."""
    root = Path(__file__).resolve().parents[2]

    def git(*args):
        return subprocess.run(["git", "-C", str(root), *args], capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()

    try:
        if Path(git("rev-parse", "--show-toplevel")).resolve() != root:
            return "unknown"
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", "src")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return (commit + ("-dirty" if dirty else "")) if commit else "unknown"


def check_metadata(ds: xr.Dataset) -> None:
    """Raise :class:`ArtefactError` naming every variable without a non-empty ``units`` or
    ``long_name`` (dimensionless: ``"1"``)."""
    missing = [
        f"{name} ({key})"
        for name in [*ds.data_vars, *ds.coords]
        for key in ("units", "long_name")
        if not str(ds[name].attrs.get(key, "")).strip()
    ]
    if missing:
        raise ArtefactError("variables without required attributes: " + ", ".join(missing))


def write_artefact(
    ds: xr.Dataset,
    path: str | os.PathLike,
    *,
    title: str,
    stage: str,
    config_section: Mapping | None = None,
    inputs: Iterable[str | os.PathLike] = (),
    references: str = "",
    kind: str,
) -> Path:
    """Write ``ds`` to ``path`` atomically with CF and provenance attributes.

    ``kind`` names the artefact schema, one of :data:`ARTEFACT_KINDS` (e.g. ``"meshing"``), so
    readers can check it.
    """
    _check_kind(kind)
    path = Path(path)
    check_metadata(ds)
    inputs = [Path(p) for p in inputs]
    missing = [str(p) for p in inputs if not p.is_file()]
    if missing:
        raise ArtefactError(f"write_artefact: input files not found: {', '.join(missing)}")
    ds = ds.copy()
    attrs = dict(ds.attrs)
    attrs.update(
        Conventions="CF-1.10",
        title=title,
        source=f"hypoidlab {__version__} stage '{stage}'",
        history=f"written by hypoidlab {stage}",
        references=references or "see docs/ of the hypoidlab repository",
        hypoidlab_version=__version__,
        hypoidlab_git_commit=git_commit(),
        hypoidlab_stage=stage,
        hypoidlab_config_sha256=config_hash(config_section),
        hypoidlab_config=json.dumps(config_section or {}, sort_keys=True, default=str),
        hypoidlab_inputs=json.dumps([p.name for p in inputs]),
        hypoidlab_inputs_sha256=json.dumps([file_sha256(p) for p in inputs]),
        hypoidlab_kind=kind,
    )
    ds.attrs = dict(sorted(attrs.items()))
    encoding = {}
    for name, var in ds.variables.items():
        if var.dtype.kind in "fiub":
            encoding[name] = {"zlib": True, "complevel": ZLIB_LEVEL}
    return write_atomic(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4",
                                                       encoding=encoding))


#: temporary files that :func:`write_atomic` is writing (removed by :func:`stop_on_signal`)
_WRITING: set[str] = set()


def stop_on_signal(signum, frame) -> None:
    """Signal handler of the CLI (SIGTERM, SIGINT, SIGHUP: Snakemake cancelling a job, a cluster
    time limit, Ctrl-C): remove the temporary file of a :func:`write_atomic` in progress, if any,
    and exit at once with status 128 + signum. The process does not unwind: a signal that arrives
    inside the netCDF/HDF5 library or a compiled loop would otherwise leave the library's lock
    held (the clean-up then waits on it forever) or surface as a SystemError. No file at an
    output path is touched: an artefact is either complete (renamed) or absent."""
    for tmp in list(_WRITING):
        try:
            os.unlink(tmp)
        except OSError:
            pass
    try:
        sys.stdout.flush()
        print(f"hypoidlab: stopped by {signal.Signals(signum).name}", file=sys.stderr, flush=True)
    except (OSError, ValueError):  # a closed stream, or a signal number without a name
        pass
    os._exit(128 + signum)


def write_atomic(path: str | os.PathLike, write: Callable[[str], None]) -> Path:
    """Create ``path`` by ``write(tmp)`` on a temporary file in the same folder, then rename.

    A failed or interrupted write leaves no file at ``path``: the temporary file is removed on
    any exception, and by :func:`stop_on_signal` on SIGTERM, SIGINT or SIGHUP (installed by the
    CLI); only a process killed outright (SIGKILL, power loss) leaves the hidden
    ``.<name>.*.tmp``. Nothing half-written ever looks like a valid output. The data are flushed
    to disk (fsync) before the rename, and the folder after it. The file gets mode 0644."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    _WRITING.add(tmp)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)  # mkstemp creates 0600; outputs are ordinary readable files
        with open(tmp, "rb") as fh:  # on disk before the rename makes it visible
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        _WRITING.discard(tmp)
    dir_fd = os.open(path.parent, os.O_RDONLY)  # the rename itself on disk too
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)
    return path


def _check_kind(kind: str) -> None:
    if kind not in ARTEFACT_KINDS:
        raise ValueError(f"unknown artefact kind {kind!r}; known: {', '.join(sorted(ARTEFACT_KINDS))}")


def read_artefact(path: str | os.PathLike, kind: str | None = None) -> xr.Dataset:
    """Load an artefact fully into memory (the file is closed on return).

    With ``kind`` given (one of :data:`ARTEFACT_KINDS`), the file must have been written with
    that schema name.
    """
    if kind is not None:
        _check_kind(kind)
    path = Path(path)
    if not path.is_file():
        raise ArtefactError(f"artefact not found: {path}")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:  # truncated, empty or not netCDF at all
        raise ArtefactError(f"cannot read artefact {path} (not a complete netCDF file?): {exc}") from exc
    if kind is not None and ds.attrs.get("hypoidlab_kind") != kind:
        raise ArtefactError(
            f"{path}: expected a '{kind}' artefact, found '{ds.attrs.get('hypoidlab_kind', '')}' (pass the "
            f"{kind} artefact, or rebuild this one if an older version wrote it)"
        )
    return ds


def recorded_inputs(ds: xr.Dataset) -> list[str]:
    """sha256 of the input files an artefact was made from, as its provenance records them
    (``hypoidlab_inputs_sha256``; empty for an artefact that records none)."""
    return json.loads(ds.attrs.get("hypoidlab_inputs_sha256", "[]") or "[]")


def require_made_from(ds: xr.Dataset, path: str | os.PathLike, source: str | os.PathLike, what: str) -> None:
    """Stop unless the file ``source`` (e.g. the case file given to a stage) is, by content, one
    of the inputs the artefact ``ds`` (read from ``path``) was made from, as its provenance
    (``hypoidlab_inputs_sha256``) records: an artefact of another gear is refused before any
    work. An artefact that records no inputs passes."""
    recorded = recorded_inputs(ds)
    if recorded and file_sha256(source) not in recorded:
        names = ", ".join(json.loads(ds.attrs.get("hypoidlab_inputs", "[]") or "[]"))
        raise ArtefactError(f"{path} was made from {names}, not from the {what} {source} (whose content "
                            f"differs): rebuild it from this {what}, or give the {what} it was made from")


def require_common_origin(a: xr.Dataset, path_a, b: xr.Dataset, path_b, what: str) -> None:
    """Stop unless the artefacts ``a`` (read from ``path_a``) and ``b`` share an input file by
    content (e.g. a blank and the surfaces both made from one case file), as their provenance
    records; ``what`` names the expected common input. Artefacts recording no inputs pass."""
    ra, rb = recorded_inputs(a), recorded_inputs(b)
    if ra and rb and not set(ra) & set(rb):
        raise ArtefactError(f"{path_a} and {path_b} were not made from the same {what}: rebuild them "
                            "from one")


def variable(data, dims, units: str, long_name: str, **attrs) -> xr.Variable:
    """Shorthand for an ``xr.Variable`` with the mandatory CF attributes."""
    return xr.Variable(dims, np.asarray(data), attrs={"units": units, "long_name": long_name, **attrs})
