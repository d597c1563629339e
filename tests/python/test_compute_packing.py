# SPDX-License-Identifier: GPL-2.0-only
"""The Python metrics equal `compute packing` on the same equilibrated state: two independent
implementations of doc/model.md section 6 (a disagreement is a bug in one of them).

Needs the project's LAMMPS (ISOPACK_LMP, set by ./isopack test or `eval "$(./isopack env)"`) with the
plugin's pair gran/hertz/mindlin and compute packing; skipped, with the reason, otherwise. The state is
the fixture's frictionless A0 assembled state: the positions are written as a data file and LAMMPS
recomputes every contact from them (run 0: T = 0, as in the frictionless state)."""
import os
import subprocess

import pytest

from lammps_run import lammps_command, plugin_line, printed_values, run_deck, state_deck, write_data
from isopack_analysis.measure.metrics import state_metrics
from isopack_analysis.io.readers import read_summary_rows, state_paths
from isopack_analysis.io.state import Material, load_state

STATE = "A0-1-00-assemble"
# compute packing's global vector, 1-based (doc/compute_packing.md) -> the Python name
ENTRIES = {1: "phi", 2: "z", 3: "zstar", 4: "x0", 5: "contacts", 6: "meanN", 7: "Z2", 8: "Z53", 9: "Z53t",
           14: "wtilde", 15: "P_eq7", 16: "P_virial", 17: "threshold", 19: "n", 21: "h32"}


def run_compute_packing(tmp_path, fixture_run, ranks):
    row = next(r for r in read_summary_rows(fixture_run) if r["state"] == STATE)
    data = tmp_path / "state.data"
    write_data(data, state_paths(fixture_run, STATE)[0], STATE)
    values = " ".join(f"$(c_p[{k}]:%.17g)" for k in sorted(ENTRIES))
    deck = state_deck(data, row, f"compute p all packing pressure {row['P']:.17g}\nthermo_style custom step c_p[1]\n",
                      f"PACKING {values}")
    output = run_deck(tmp_path, "in.packing", deck, ranks)
    return row, dict(zip(sorted(ENTRIES), printed_values(output, "PACKING")))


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
    write_data(tmp_path / "packing.data", state_paths(fixture_run, STATE)[0], STATE)
    (tmp_path / "in.minimal").write_text(plugin_line() + text.replace("run 1000000", "run 20"))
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
