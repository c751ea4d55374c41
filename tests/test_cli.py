"""The command line: version, and the stage list of the help in workflow order."""

import subprocess
import sys
from pathlib import Path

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


def test_sigterm_during_a_write_leaves_no_temporary_file(tmp_path):
    """A stage cancelled with SIGTERM (Snakemake, a cluster time limit) while writing its artefact
    exits with 143 and leaves neither the output nor the hidden temporary file."""
    script = (
        "import sys, time\n"
        "from hypoidlab.cli import exit_cleanly_on_sigterm\n"
        "from hypoidlab.io import write_atomic\n"
        "exit_cleanly_on_sigterm()\n"
        "def slow(tmp):\n"
        "    open(tmp, 'w').write('half')\n"
        "    print('writing', flush=True)\n"
        "    time.sleep(60)\n"
        "write_atomic(sys.argv[1], slow)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", script, str(tmp_path / "out.nc")],
                            stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    assert len(list(tmp_path.iterdir())) == 1  # the temporary file exists while writing
    proc.terminate()
    assert proc.wait(timeout=30) == 143
    assert list(tmp_path.iterdir()) == []
