"""The ./isopack entry script: env prints usable exports, lmp runs decks with the plugin loaded."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ISOPACK = str(ROOT / "isopack")

DECK = """
units si
atom_style sphere
boundary p p p
comm_modify vel yes
region box block 0 0.004 0 0.004 0 0.004
create_box 1 box
create_atoms 1 single 0.001 0.001 0.001
create_atoms 1 single 0.003 0.003 0.003
set type 1 diameter 1e-3
set type 1 density 2500
pair_style gran/hertz/mindlin
pair_coeff * * 70e9 0.3 0.3 0.5
run 0
print "ISOPACK_PROCS $(v_nprocs)"
"""


def run(*args, **kwargs):
    return subprocess.run([ISOPACK, *args], capture_output=True, text=True, timeout=300, **kwargs)


def test_env_prints_sourceable_exports():
    result = run("env")
    assert result.returncode == 0, result.stderr
    exports = dict(line[len("export "):].split("=", 1) for line in result.stdout.splitlines()
                   if line.startswith("export "))
    for name in ("ISOPACK_LMP", "ISOPACK_PLUGIN", "LAMMPS_PLUGIN_PATH", "LD_LIBRARY_PATH", "PYTHONPATH"):
        assert name in exports, name
    assert os.access(exports["ISOPACK_LMP"], os.X_OK)
    assert Path(exports["ISOPACK_PLUGIN"]).name == "isopackplugin.so"
    assert Path(exports["ISOPACK_PLUGIN"]).parent == Path(exports["LAMMPS_PLUGIN_PATH"])
    # a shell that sources the output runs the project's LAMMPS with the plugin auto-loaded
    shell = subprocess.run(["bash", "-c", f'eval "$({ISOPACK} env)" && echo "plugin list" | "$ISOPACK_LMP" -log none'],
                           capture_output=True, text=True, timeout=300)
    assert shell.returncode == 0, shell.stderr
    assert "pair style plugin gran/hertz/mindlin" in shell.stdout
    assert "fix style plugin press/quasistatic" in shell.stdout


def test_env_lets_python_import_lammps_with_plugin():
    code = ("import lammps; lmp = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none']); "
            "print(lmp.has_style('pair', 'gran/hertz/mindlin'), lmp.version())")
    shell = subprocess.run(["bash", "-c", f'eval "$({ISOPACK} env)" && "$ISOPACK_PYTHON" -c "{code}"'],
                           capture_output=True, text=True, timeout=300)
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout.split() == ["True", "20250204"]


@pytest.mark.parametrize("ranks", [1, 2])
def test_lmp_runs_a_deck_with_the_plugin(tmp_path, ranks):
    deck = tmp_path / "two_beads.lmp"
    deck.write_text("variable nprocs getenv OMPI_COMM_WORLD_SIZE\n" + DECK.replace("$(v_nprocs)", "${nprocs}"))
    args = (["-np", "2"] if ranks == 2 else []) + ["-in", str(deck), "-log", "none"]
    result = run("lmp", *args, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Loaded 1 plugins from" in result.stdout
    if ranks == 2:
        assert "ISOPACK_PROCS 2" in result.stdout


@pytest.mark.parametrize("ranks", [1, 2])
def test_lmp_refuses_a_missing_input_file_at_once(tmp_path, ranks):
    """Under mpirun, LAMMPS's ranks spun for ever on a missing -in file (the issue 16 probe)."""
    args = (["-np", "2"] if ranks == 2 else []) + ["-in", "missing.lmp", "-log", "none"]
    result = subprocess.run([ISOPACK, "lmp", *args], capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert result.returncode != 0
    assert f"input file 'missing.lmp' (-in) does not exist (working directory {tmp_path})" in result.stderr


def test_lmp_rejects_bad_rank_count():
    result = run("lmp", "-np", "two", "-h")
    assert result.returncode != 0
    assert "-np expects a positive integer, got 'two'" in result.stderr


def test_unknown_command_is_refused():
    result = run("frobnicate")
    assert result.returncode != 0
    assert "unknown command 'frobnicate'" in result.stderr
