"""The Python metrics equal `compute packing` on the same equilibrated state: two independent
implementations of doc/model.md section 6 (a disagreement is a bug in one of them).

Needs the project's LAMMPS (ISOPACK_LMP, set by ./isopack test or `eval "$(./isopack env)"`) with the
plugin's pair gran/hertz/mindlin and compute packing; skipped, with the reason, otherwise. The state is
the fixture's frictionless A0 assembled state: the positions are written as a data file and LAMMPS
recomputes every contact from them (run 0: T = 0, as in the frictionless state)."""
import os
import shutil
import subprocess

import numpy as np
import pytest

from isopack_analysis.launch import mpi_prefix
from isopack_analysis.metrics import state_metrics
from isopack_analysis.readers import read_dump, read_summary, state_paths
from isopack_analysis.state import Material, load_state

STATE = "A0-1-00-assemble"
# compute packing's global vector, 1-based (doc/compute_packing.md) -> the Python name
ENTRIES = {1: "phi", 2: "z", 3: "zstar", 4: "x0", 5: "contacts", 6: "meanN", 7: "Z2", 8: "Z53", 9: "Z53t",
           14: "wtilde", 15: "P_eq7", 16: "P_virial", 17: "threshold", 19: "n", 21: "h32"}


def lammps_command(ranks):
    lmp = os.environ.get("ISOPACK_LMP")
    if not lmp or not os.path.exists(lmp):
        pytest.skip("ISOPACK_LMP not set: run through ./isopack test or eval \"$(./isopack env)\"")
    prefix = mpi_prefix(ranks)
    if prefix and not shutil.which(prefix[0]):
        pytest.skip(f"{prefix[0]} not found")
    return prefix + [lmp]


def write_data(path, grains_dump):
    d = read_dump(grains_dump)
    diameter = 2 * d.column("radius")
    density = d.column("mass") / (np.pi / 6 * diameter ** 3)
    with open(path, "w") as out:
        out.write(f"fixture state {STATE}\n\n{len(d)} atoms\n1 atom types\n\n")
        for axis, lo, hi in zip("xyz", d.box_lo, d.box_hi):
            out.write(f"{lo:.17g} {hi:.17g} {axis}lo {axis}hi\n")
        out.write("\nAtoms # sphere\n\n")
        for k in range(len(d)):
            out.write(f"{int(d.column('id')[k])} 1 {diameter[k]:.17g} {density[k]:.17g} "
                      + " ".join(f"{d.column(c)[k]:.17g}" for c in "xyz") + " 0 0 0\n")


def deck(data, row):
    values = " ".join(f"$(c_p[{k}]:%.17g)" for k in sorted(ENTRIES))
    plugin = ""
    if not os.environ.get("LAMMPS_PLUGIN_PATH") and os.environ.get("ISOPACK_PLUGIN"):
        plugin = f"plugin load {os.environ['ISOPACK_PLUGIN']}\n"
    return (f"{plugin}units si\natom_style sphere\natom_modify map array\nboundary p p p\ncomm_modify vel yes\n"
            f"read_data {data}\nneighbor 1e-5 bin\n"
            f"pair_style gran/hertz/mindlin\npair_coeff * * {row['E']:.17g} {row['nu']:.17g} {row['mu']:.17g} 0.5\n"
            f"compute p all packing pressure {row['P']:.17g}\nthermo_style custom step c_p[1]\n"
            f"run 0 post no\nprint \"PACKING {values}\"\n")


def run_compute_packing(tmp_path, fixture_run, ranks):
    row = next(r for r in read_summary(fixture_run) if r["state"] == STATE)
    data = tmp_path / "state.data"
    write_data(data, state_paths(fixture_run, STATE)[0])
    (tmp_path / "in.packing").write_text(deck(data, row))
    command = lammps_command(ranks) + ["-in", "in.packing", "-log", "none", "-echo", "none"]
    result = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output[-3000:]
    line = [ln for ln in output.splitlines() if ln.startswith("PACKING ")][-1]
    return row, dict(zip(sorted(ENTRIES), map(float, line.split()[1:])))


@pytest.mark.parametrize("ranks", [1, 2])
def test_python_metrics_equal_compute_packing(tmp_path, fixture_run, ranks):
    row, lammps = run_compute_packing(tmp_path, fixture_run, ranks)
    grains, contacts = load_state(fixture_run, STATE)
    mine = state_metrics(grains, contacts, Material(row["E"], row["nu"]), pressure=row["P"])
    assert mine["x0"] > 0    # the state has a rattler: the rattler count is tested too
    for index, name in ENTRIES.items():
        assert lammps[index] == pytest.approx(mine[name], rel=1e-8, abs=1e-300), (index, name)


def test_the_readme_minimal_deck_runs(tmp_path, fixture_run):
    """README's "A minimal deck" as printed, on a data file of the fixture's state and for a few steps:
    its commands and thermo entries exist (Φ, z*, x0 of compute packing are those of the state)."""
    readme = open(os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(__file__))), "README.md")).read()
    text = readme.split("## A minimal deck", 1)[1].split("```\n", 2)[1]
    assert "read_data packing.data" in text and "run 1000000" in text
    write_data(tmp_path / "packing.data", state_paths(fixture_run, STATE)[0])
    plugin = "" if os.environ.get("LAMMPS_PLUGIN_PATH") else f"plugin load {os.environ.get('ISOPACK_PLUGIN')}\n"
    (tmp_path / "in.minimal").write_text(plugin + text.replace("run 1000000", "run 20"))
    result = subprocess.run(lammps_command(1) + ["-in", "in.minimal", "-log", "none"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    output = result.stdout.splitlines()
    assert result.returncode == 0, (result.stdout + result.stderr)[-3000:]
    header = output.index(next(line for line in output if line.split()[:2] == ["Step", "f_cell"]))
    assert output[header].split() == ["Step", "f_cell", "c_state[1]", "c_state[3]", "c_state[4]"]
    step, equilibrium, phi, zstar, x0 = map(float, output[header + 1].split())
    grains, contacts = load_state(fixture_run, STATE)
    mine = state_metrics(grains, contacts, Material(70e9, 0.3), pressure=1e5)
    assert (phi, zstar, x0) == pytest.approx((mine["phi"], mine["zstar"], mine["x0"]), rel=1e-6)
