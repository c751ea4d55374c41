"""The command line: version, and the stage list of the help in workflow order."""

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hypoidlab import __version__
from hypoidlab.cli import CHAINS, _stage_modules

HYPOIDLAB = str(Path(sys.executable).parent / "hypoidlab")


def test_version():
    out = subprocess.run([HYPOIDLAB, "--version"], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"hypoidlab {__version__}"


def test_help_lists_every_stage_once_in_workflow_order():
    listed = [stage for _, chain in CHAINS for stage in chain]
    assert sorted(listed) == sorted(_stage_modules())
    out = subprocess.run([HYPOIDLAB, "--help"], capture_output=True, text=True, check=True).stdout
    assert "spur-geometry -> spur-compliance -> spur-ltca -> spur-verify" in out


def _stage_process(body: str, out) -> subprocess.Popen:
    """A Python process with the CLI's signal handlers that runs ``body`` (sys.argv[1] = ``out``)."""
    script = "import sys\nfrom hypoidlab.cli import stop_cleanly_on_signals\nstop_cleanly_on_signals()\n"
    script += body
    return subprocess.Popen([sys.executable, "-c", script, str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


@pytest.mark.parametrize("sig, status", [(signal.SIGTERM, 143), (signal.SIGINT, 130), (signal.SIGHUP, 129)])
def test_a_signal_during_a_write_leaves_no_file(tmp_path, sig, status):
    """A stage cancelled (Snakemake, a cluster time limit, Ctrl-C, a closed terminal) while
    writing its artefact exits at once with 128 + signum and leaves neither the output nor the
    hidden temporary file."""
    proc = _stage_process(
        "import time\n"
        "from hypoidlab.io import write_atomic\n"
        "def slow(tmp):\n"
        "    open(tmp, 'w').write('half')\n"
        "    print('writing', flush=True)\n"
        "    time.sleep(60)\n"
        "write_atomic(sys.argv[1], slow)\n", tmp_path / "out.nc")
    assert proc.stdout.readline().strip() == "writing"
    assert len(list(tmp_path.iterdir())) == 1  # the temporary file exists while writing
    t0 = time.perf_counter()
    proc.send_signal(sig)
    assert proc.wait(timeout=30) == status and time.perf_counter() - t0 < 10
    assert list(tmp_path.iterdir()) == []
    assert f"stopped by {sig.name}" in proc.stderr.read()


def test_sigterm_inside_the_netcdf_library_exits(tmp_path):
    """SIGTERM while xarray/netCDF4 writes a real artefact (0.5 s into a write of ~3 s: the signal
    lands while the HDF5 library holds its lock; unwinding from there used to wait on that lock
    forever): the process exits as soon as the library returns, without a file left."""
    proc = _stage_process(
        "import numpy as np, xarray as xr\n"
        "from hypoidlab.io import write_artefact\n"
        "x = np.random.default_rng(0).normal(size=(200, 250, 250))\n"
        "ds = xr.Dataset({'x': (('a', 'b', 'c'), x, {'units': '1', 'long_name': 'noise'})})\n"
        "write_artefact(ds, sys.argv[1], title='t', stage='test', kind='fourier')\n", tmp_path / "out.nc")
    deadline = time.monotonic() + 60
    while not any(p.name.endswith(".tmp") for p in tmp_path.iterdir()):
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.005)
    time.sleep(0.5)
    proc.terminate()
    assert proc.wait(timeout=60) == 143
    assert list(tmp_path.iterdir()) == []


def test_outputs_checked_before_any_work(tmp_path, capsys):
    """An output that is a folder, lies in a folder that cannot be written, is one of the inputs
    or is given twice stops the stage before it reads anything, naming the option."""
    from hypoidlab.cli import main

    case = tmp_path / "case.yaml"
    case.write_text("name: x\n")
    (tmp_path / "locked").mkdir(mode=0o500)
    base = ["fourier", "--params", "{}", "--meshing", str(case)]
    csv = ["--tvms-csv", str(tmp_path / "k.csv"), "--lte-csv", str(tmp_path / "e.csv")]
    cases = [
        ([*base, "--out", str(tmp_path), *csv], "--out .* is a folder"),
        ([*base, "--out", str(case), *csv], "--out .*case.yaml is also the input --meshing"),
        ([*base, "--out", str(tmp_path / "f.nc"), "--tvms-csv", str(tmp_path / "k.csv"),
          "--lte-csv", str(tmp_path / "k.csv")], "--lte-csv and --tvms-csv are the same file"),
    ]
    if os.geteuid() != 0:  # root writes anywhere
        cases.append(([*base, "--out", str(tmp_path / "locked" / "sub" / "f.nc"), *csv],
                      "cannot write into .*locked"))
    for argv, message in cases:
        assert main(argv) == 2
        assert re.search(message, capsys.readouterr().err)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.yaml", "locked"]
    # option values that are no paths at all (JSON text longer than a file name) are not inputs
    import argparse

    from hypoidlab.cli import check_outputs

    check_outputs(argparse.Namespace(params="{" + "x" * 400 + "}", out=str(tmp_path / "ok.nc")))


def test_main_in_process_keeps_the_callers_signal_handlers(tmp_path):
    """The CLI's handlers are for the stage's process: called in-process (as the tests do),
    main() puts the caller's handlers back."""
    from hypoidlab.cli import main

    before = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)}
    assert main(["fourier", "--params", "{}", "--meshing", str(tmp_path / "none.nc"), "--out",
                 str(tmp_path / "f.nc"), "--tvms-csv", str(tmp_path / "k.csv"),
                 "--lte-csv", str(tmp_path / "e.csv")]) == 2
    assert {s: signal.getsignal(s) for s in before} == before
