# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis sweep: variants parse and name their folders, and the table reads the committed sweeps."""
import argparse
import os

import pytest

from isopack_analysis.campaign import sweep

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SWEEPS = os.path.join(ROOT, "validation", "sweeps")


def test_a_variant_is_its_variables_and_names_its_folder():
    variables = sweep.parse_variant("imax=1e-4,phi_switch=0.57")
    assert variables == {"imax": "1e-4", "phi_switch": "0.57"}
    assert sweep.variant_label(variables) == "imax1e-4_phi_switch0.57"
    assert sweep.parse_variant("default") == {} and sweep.variant_label({}) == "default"


@pytest.mark.parametrize("text", ["imax", "imax=", "=1e-4", "imax=1e-4,"])
def test_a_malformed_variant_is_refused(text):
    with pytest.raises(argparse.ArgumentTypeError, match="expected NAME=VALUE"):
        sweep.parse_variant(text)


def test_c_jobs_start_from_the_dense_state_of_their_sample():
    jobs = sweep.variant_jobs("C", 4000, 2, {"c_dilation": "0.006"}, "R")
    assert [job.extra["dense"] for job in jobs] == [os.path.abspath(f"R/states/A-{k}-00-assemble.restart")
                                                    for k in (1, 2)]
    assert all(not job.cycle and job.extra["c_dilation"] == "0.006" for job in jobs)


def test_the_table_of_the_committed_d_sweep():
    lines = sweep.table("D", [{"imax": "1e-3"}, {}], os.path.join(SWEEPS, "sweep-D1000"))
    (former,) = [line for line in lines if line.startswith("| imax = 1e-3 | 3 |")]
    (default,) = [line for line in lines if line.startswith("| default | 3 |")]
    assert "0.5808 ± 0.0023" in former and "0.5917 ± 0.0012" in default
    assert lines[-1].startswith("| paper II | 5 | 0.5923 ± 0.0006 |")
