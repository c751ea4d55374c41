"""The artefact contract: metadata enforced, provenance, atomic and deterministic writes."""

import csv
import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from hypoidlab import __version__
from hypoidlab.io import (
    ArtefactError,
    config_hash,
    read_artefact,
    require_common_origin,
    require_made_from,
    write_artefact,
)


def _dataset():
    return xr.Dataset(
        {"tvms": (("roll",), np.linspace(1e8, 2e8, 5), {"units": "N m-1", "long_name": "stiffness"})},
        coords={"roll": ("roll", np.arange(5.0), {"units": "rad", "long_name": "roll angle"})},
    )


def _write(path, ds=None, **kw):
    kw.setdefault("kind", "fourier")
    return write_artefact(_dataset() if ds is None else ds, path, title="t", stage="unit", **kw)


def test_roundtrip_carries_provenance(tmp_path):
    (tmp_path / "x").mkdir()
    (tmp_path / "x" / "in.nc").write_bytes(b"abc")
    path = write_artefact(_dataset(), tmp_path / "a.nc", title="t", stage="unit",
                          config_section={"b": 1, "a": [1, 2]}, inputs=[tmp_path / "x" / "in.nc"],
                          kind="fourier")
    ds = read_artefact(path, kind="fourier")
    assert ds.attrs["Conventions"] == "CF-1.10"
    assert ds.attrs["hypoidlab_version"] == __version__
    assert ds.attrs["hypoidlab_config_sha256"] == config_hash({"a": [1, 2], "b": 1})
    assert json.loads(ds.attrs["hypoidlab_inputs"]) == ["in.nc"]
    # sha256("abc"), FIPS 180-2 appendix B.1
    assert json.loads(ds.attrs["hypoidlab_inputs_sha256"]) == [
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"]
    np.testing.assert_array_equal(ds["tvms"].values, _dataset()["tvms"].values)
    with pytest.raises(ArtefactError, match="expected a 'meshing' artefact"):
        read_artefact(path, kind="meshing")


def test_input_hash_follows_the_file_content(tmp_path):
    src = tmp_path / "in.nc"
    shas = []
    for k, text in enumerate((b"v1", b"v2")):  # the same path rewritten between two writes
        src.write_bytes(text)
        out = _write(tmp_path / f"o{k}.nc", inputs=[src])
        shas.append(json.loads(read_artefact(out).attrs["hypoidlab_inputs_sha256"])[0])
    assert shas == [hashlib.sha256(b"v1").hexdigest(), hashlib.sha256(b"v2").hexdigest()]


def test_an_artefact_of_another_input_is_refused(tmp_path):
    case = tmp_path / "truck.yaml"
    case.write_text("name: truck\n")
    out = _write(tmp_path / "surfaces.nc", inputs=[case])
    ds = read_artefact(out)
    copy = tmp_path / "elsewhere" / "same.yaml"  # the same content anywhere passes
    copy.parent.mkdir()
    copy.write_text("name: truck\n")
    require_made_from(ds, out, copy, "case")
    other = tmp_path / "other.yaml"
    other.write_text("name: other\n")
    with pytest.raises(ArtefactError, match=r"surfaces\.nc was made from truck\.yaml, not from the case "):
        require_made_from(ds, out, other, "case")
    bare = read_artefact(_write(tmp_path / "bare.nc"))
    require_made_from(bare, "bare.nc", other, "case")  # no recorded inputs: nothing to check
    # two artefacts of one case (blank and surfaces) share it; one of another case does not
    settings = tmp_path / "settings.nc"
    settings.write_bytes(b"settings")
    blank = read_artefact(_write(tmp_path / "blank.nc", inputs=[copy]))
    surfaces = read_artefact(_write(tmp_path / "surfaces2.nc", inputs=[case, settings]))
    require_common_origin(blank, "blank.nc", surfaces, "surfaces2.nc", "case file")
    foreign = read_artefact(_write(tmp_path / "blank_other.nc", inputs=[other]))
    with pytest.raises(ArtefactError, match=r"blank_other\.nc and surfaces2\.nc were not made from the same"):
        require_common_origin(foreign, "blank_other.nc", surfaces, "surfaces2.nc", "case file")
    require_common_origin(bare, "bare.nc", surfaces, "surfaces2.nc", "case file")


def test_missing_input_is_refused_and_nothing_written(tmp_path):
    with pytest.raises(ArtefactError, match=r"input files not found: .*gone\.nc"):
        _write(tmp_path / "out" / "a.nc",
                       inputs=[tmp_path / "gone.nc"])
    assert not (tmp_path / "out").exists()


def test_missing_units_is_refused_and_nothing_written(tmp_path):
    ds = _dataset()
    ds["bad"] = ("roll", np.zeros(5))
    with pytest.raises(ArtefactError, match=r"bad \(units\)"):
        _write(tmp_path / "b.nc", ds)
    # present but empty counts as missing (dimensionless is "1")
    ds["bad"].attrs.update(units=" ", long_name="")
    with pytest.raises(ArtefactError, match=r"bad \(units\), bad \(long_name\)"):
        _write(tmp_path / "b.nc", ds)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError):
        _write(tmp_path / "c.nc")
    assert list(tmp_path.iterdir()) == []


def test_artefact_kind_must_be_a_known_schema(tmp_path):
    with pytest.raises(ValueError, match=r"unknown artefact kind 'spur_geometry'; known: .*spur-geometry"):
        write_artefact(_dataset(), tmp_path / "k.nc", title="t", stage="unit", kind="spur_geometry")
    with pytest.raises(TypeError, match="kind"):
        write_artefact(_dataset(), tmp_path / "k.nc", title="t", stage="unit")
    path = write_artefact(_dataset(), tmp_path / "k.nc", title="t", stage="unit", kind="meshing")
    with pytest.raises(ValueError, match="unknown artefact kind 'mesh'"):
        read_artefact(path, kind="mesh")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["k.nc"]


def test_deterministic_content(tmp_path):
    a = _write(tmp_path / "a.nc", config_section={"k": 1})
    b = _write(tmp_path / "b.nc", config_section={"k": 1})
    da, db = read_artefact(a), read_artefact(b)
    assert da.identical(db)
    assert hashlib.sha256(a.read_bytes()).hexdigest() == hashlib.sha256(b.read_bytes()).hexdigest()


def test_fourier_csv_is_atomic_and_readable(tmp_path):
    """The coefficient tables go through the same atomic writer: mode 0644, and a row that cannot be
    written leaves neither the target nor a temporary file behind."""
    from hypoidlab.stages.fourier import write_csv

    path = write_csv([["order", "a"], ["1", "2.5"]], tmp_path / "t.csv")
    assert path.read_text() == "order,a\n1,2.5\n"
    assert path.stat().st_mode & 0o777 == 0o644
    with pytest.raises(csv.Error):
        write_csv([["ok"], 5], tmp_path / "u.csv")  # 5 is not a row
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]


def test_figures_are_written_atomically(tmp_path):
    """save_figure goes through the atomic writer: a savefig that fails half-way leaves neither a
    truncated figure nor a temporary file."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from hypoidlab.plotting import save_figure

    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    paths = save_figure(fig, "ok", tmp_path)
    assert [p.name for p in paths] == ["ok.png", "ok.pdf"] and all(p.stat().st_mode & 0o777 == 0o644
                                                                   for p in paths)

    def broken(path, **kw):
        Path(path).write_bytes(b"\x89PNG half")
        raise RuntimeError("interrupted")

    fig.savefig = broken
    with pytest.raises(RuntimeError):
        save_figure(fig, "bad", tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ok.pdf", "ok.png"]
    plt.close(fig)


def test_git_commit_names_the_project_checkout_only(tmp_path):
    """The recorded commit is that of the checkout holding src/hypoidlab, '-dirty' when src/
    differs from it, and 'unknown' for a copy nested in another repository."""
    pkg = Path(__file__).resolve().parents[1] / "src" / "hypoidlab"

    def git(where, *args):
        return subprocess.run(["git", "-C", str(where), "-c", "user.name=t", "-c", "user.email=t@t", *args],
                              capture_output=True, text=True, check=True).stdout.strip()

    def recorded(project):
        code = "from hypoidlab.io import git_commit; print(git_commit())"
        env = {"PYTHONPATH": str(project / "src"), "PATH": os.environ["PATH"]}
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                              check=True).stdout.strip()

    outer = tmp_path / "outer"
    project = outer / "project"
    shutil.copytree(pkg, project / "src" / "hypoidlab", ignore=shutil.ignore_patterns("__pycache__"))
    git(outer, "init", "-q")
    git(outer, "add", ".")
    git(outer, "commit", "-qm", "outer")
    assert recorded(project) == "unknown"  # nested copy: not the project's own checkout
    git(project, "init", "-q")
    git(project, "add", ".")
    git(project, "commit", "-qm", "project")
    head = git(project, "rev-parse", "HEAD")
    assert recorded(project) == head
    with open(project / "src" / "hypoidlab" / "io.py", "a") as fh:
        fh.write("\n# edited\n")
    assert recorded(project) == head + "-dirty"


@pytest.mark.parametrize("content", [b"", b"not a netCDF file", b"\x89HDF\r\n\x1a\n"])
def test_corrupt_artefact_named(tmp_path, content):
    path = tmp_path / "broken.nc"
    path.write_bytes(content)
    with pytest.raises(ArtefactError, match=r"cannot read artefact .*broken.nc"):
        read_artefact(path)


def test_truncated_artefact_named(tmp_path):
    path = write_artefact(_dataset(), tmp_path / "a.nc", title="t", stage="unit", config_section={},
                          inputs=[], kind="fourier")
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(ArtefactError, match="cannot read artefact"):
        read_artefact(path)
