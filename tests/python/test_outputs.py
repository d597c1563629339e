# SPDX-License-Identifier: GPL-2.0-only
"""The command line on the fixture run: every figure (PNG and PDF), Table I, the report."""
import csv
import os

import pytest

from isopack_analysis.report.figures import FIGURES


@pytest.mark.parametrize("stem", sorted(FIGURES))
def test_figure_is_written(analysed_fixture, stem):
    for extension in ("png", "pdf"):
        path = os.path.join(analysed_fixture, "figures", f"{stem}.{extension}")
        assert os.path.getsize(path) > 1000, path


def test_report_links_every_figure_and_table(analysed_fixture):
    report = open(os.path.join(analysed_fixture, "report.md")).read()
    for stem in FIGURES:
        assert f"(figures/{stem}.png)" in report
    for name in ("table1.md", "table1.csv", "states.csv"):
        assert f"({name})" in report
        assert os.path.isfile(os.path.join(analysed_fixture, name))
    assert "contacts of pushed rattlers | 3 | 3" in report


def test_table_one_has_the_run_next_to_the_paper(analysed_fixture, fixture_run):
    with open(os.path.join(analysed_fixture, "table1.csv")) as handle:
        rows = list(csv.DictReader(handle))
    sources = [(r["series"], r["source"]) for r in rows]
    assert sources == [("A", "this run"), ("A", "paper II"), ("A0", "this run"), ("A0", "paper II")]
    # the paper's row of A (and of A0, which starts from A's state), typed again from paper II's Table I
    for paper in (rows[1], rows[3]):
        assert [float(paper[name]) for name in ("P", "phi", "phi_std", "zstar", "zstar_std", "x0", "x0_std", "Z2",
                                                "M1", "M2")] == [1e4, 0.6370, 0.0002, 6.074, 0.0015, 0.013, 0.002,
                                                                 1.53, 0.0, 0.0]
        assert paper["Z2_std"] == paper["M1_std"] == paper["M2_std"] == ""    # the paper gives none
    with open(os.path.join(analysed_fixture, "table1.md")) as handle:
        assert "| A | paper II | 5 | 10 | 0.6370 ± 0.0002 | 6.074 ± 0.002 | 1.3 ± 0.2 | 1.530 | 0.000 | 0.000 |\n" \
            in handle.read()
    run = rows[0]
    assert run["samples"] == "2"
    with open(os.path.join(fixture_run, "summary.tsv")) as handle:
        initial = [r for r in csv.DictReader(handle, delimiter="\t") if r["leg"] == "assemble" and r["series"] == "A"]
    mean_phi = sum(float(r["phi"]) for r in initial) / len(initial)
    assert float(run["phi"]) == pytest.approx(mean_phi, rel=1e-8)


def test_only_option_makes_just_the_named_figure(tmp_path, fixture_run):
    from isopack_analysis.cli.report import main
    assert main([fixture_run, "--out", str(tmp_path), "--only", "fig06_dphi_irr"]) == 0
    assert sorted(os.listdir(tmp_path / "figures")) == ["fig06_dphi_irr.pdf", "fig06_dphi_irr.png"]
