# SPDX-License-Identifier: GPL-2.0-only
"""isopack-analysis compare: a shift of the means beyond their standard errors is found, sampling noise is
not, the scale runs bound what counts as immaterial, and ΔΦ over the cycle is last minus assembled."""
import json
import os

import numpy as np
import pytest

from isopack_analysis.report import compare

COLUMNS = ["series", "sample", "leg", "P", "state", "E", "nu", "steps"] + list(compare.QUANTITIES)
LEGS = [("00", "assemble", 1e4), ("01", "up", 3.16e4), ("02", "down", 1e4)]


def write_run(path, phi_of, samples=5):
    """A run directory whose summary has series A, `samples` samples, one cycle up and down; phi of
    state k, sample s is phi_of(k, s), every other quantity 1 + phi."""
    os.makedirs(path)
    lines = ["\t".join(COLUMNS)]
    for s in range(1, samples + 1):
        for k, (index, leg, pressure) in enumerate(LEGS):
            phi = phi_of(k, s)
            values = {"series": "A", "sample": s, "leg": leg, "P": pressure, "state": f"A-{s}-{index}-{leg}",
                      "E": 7e10, "nu": 0.3, "steps": 1000 * (k + 1), "phi": phi}
            values.update({q: 1.0 + phi for q in compare.QUANTITIES if q != "phi"})
            lines.append("\t".join(str(values[c]) for c in COLUMNS))
    with open(os.path.join(path, "summary.tsv"), "w") as handle:
        handle.write("\n".join(lines) + "\n")
    return str(path)


NOISE = np.array([0.3, -1.1, 0.8, -0.2, 0.2]) * 1e-3    # sd 7.4e-4, SE of a mean 3.3e-4


def phi_reference(k, s):
    return 0.63 + 1e-4 * k + NOISE[s - 1]


def rows_by_state(rows, quantity):
    return {r[1]: r for r in rows if r[2] == quantity}


def test_a_shift_of_many_standard_errors_is_found_and_noise_is_not(tmp_path):
    reference = compare.values_by_state(write_run(tmp_path / "ref", phi_reference))
    shifted = compare.values_by_state(write_run(tmp_path / "shift", lambda k, s: phi_reference(k, s) + (5e-3 if k == 1 else 0.0)))
    reordered = compare.values_by_state(write_run(tmp_path / "noise", lambda k, s: phi_reference(k, 6 - s if s < 5 else s) + 1e-5))
    rows = rows_by_state(compare.compare(reference, shifted), "phi")
    diff, error, n = rows["01-up"][3:6]
    assert n == 5 and diff == pytest.approx(5e-3) and error == pytest.approx(np.sqrt(2) * np.std(NOISE, ddof=1) / np.sqrt(5))
    assert compare.verdict(diff, error, float("nan")) == (False, None)
    assert compare.verdict(*rows["00-assemble"][3:5], float("nan"))[0]
    for state, row in rows_by_state(compare.compare(reference, reordered), "phi").items():
        assert compare.verdict(row[3], row[4], float("nan"))[0], state


def test_the_paired_test_finds_a_shift_the_sample_noise_hides(tmp_path):
    """Every sample shifted by 1e-4 (a third of the SE of a mean): within the combined standard errors of two
    means, far beyond the standard error of the paired differences; Student's chance for 5 samples."""
    jitter = np.array([1.0, -2.0, 0.5, 1.5, -1.0]) * 1e-6
    reference = compare.values_by_state(write_run(tmp_path / "ref", phi_reference))
    shifted = compare.values_by_state(write_run(tmp_path / "shift", lambda k, s: phi_reference(k, s) + 1e-4 + jitter[s - 1]))
    unpaired = rows_by_state(compare.compare(reference, shifted), "phi")["01-up"]
    paired = rows_by_state(compare.compare(reference, shifted, paired=True), "phi")["01-up"]
    assert compare.verdict(*unpaired[3:5], float("nan"))[0]
    assert paired[3] == pytest.approx(1e-4) and paired[4] == pytest.approx(np.std(jitter, ddof=1) / np.sqrt(5))
    assert not compare.verdict(*paired[3:5], float("nan"))[0]
    assert compare.chance(5, paired=True) == pytest.approx(0.1161, abs=1e-4) and compare.chance(5) == compare.CHANCE
    line = [l for l in compare.summary_lines("shift", compare.compare(reference, shifted, paired=True), 1.0, True)
            if l.startswith("| A | phi |")][0]
    assert line.split("|")[4] == f" 3 ({3 * compare.chance(5, True):.1f}) "


def write_seeds(run_dir, seeds):
    """A run record (run.json) naming the seed of each job A-s, as the drivers write it."""
    jobs = {f"A-{s}": {"protocol": "A", "n": 100, "seed": seed} for s, seed in seeds.items()}
    with open(os.path.join(run_dir, "run.json"), "w") as handle:
        json.dump({"format": 1, "jobs": jobs}, handle)


def test_the_pairing_is_paired_when_the_run_records_give_the_same_seeds(tmp_path, capsys):
    """auto: paired when both run.json give every common job the same seed; unpaired, saying why, when a seed
    differs or a run has no record; --pairing decides. The shift of the paired test above is found only
    by the paired test."""
    jitter = np.array([1.0, -2.0, 0.5, 1.5, -1.0]) * 1e-6
    reference = write_run(tmp_path / "ref", phi_reference)
    shifted = write_run(tmp_path / "shift", lambda k, s: phi_reference(k, s) + 1e-4 + jitter[s - 1])
    assert compare.pairing(reference, shifted) == (False, f"{reference} has no run.json to show its seeds "
                                                           "(--pairing paired if its samples are pairs)")
    seeds = {s: 1000 + s for s in range(1, 6)}
    write_seeds(reference, seeds)
    write_seeds(shifted, {**seeds, 3: 7})
    assert compare.pairing(reference, shifted) == (False, "seeds differ (A-3)")
    write_seeds(shifted, seeds)
    assert compare.pairing(reference, shifted) == (True, "the 5 jobs both hold have the same seeds in both run.json")
    assert compare.pairing(reference, shifted, "unpaired") == (False, "--pairing unpaired")

    def beyond(argv):
        assert compare.main(argv) == 0
        out = capsys.readouterr().out
        line = [l for l in out.splitlines() if l.startswith("| A | phi |")][0]
        return out.splitlines()[0], int(line.split("|")[4].split()[0])
    first, paired_count = beyond([reference, shifted])
    assert first.startswith("pairing: paired: mean of RUN - REF") and paired_count == 3
    first, unpaired_count = beyond([reference, shifted, "--pairing", "unpaired"])
    assert first.startswith("pairing: unpaired: difference of the means") and unpaired_count == 0


def test_the_scale_runs_bound_the_acceptable_difference(tmp_path):
    reference = compare.values_by_state(write_run(tmp_path / "ref", phi_reference))
    scale = compare.values_by_state(write_run(tmp_path / "zeta", lambda k, s: phi_reference(k, s) + 2e-4))
    run = compare.values_by_state(write_run(tmp_path / "run", lambda k, s: phi_reference(k, s) + 3e-4 * (k == 2)))
    rows = rows_by_state(compare.compare(reference, run, [scale]), "phi")
    assert rows["02-down"][6] == pytest.approx(2e-4)
    assert compare.verdict(*rows["02-down"][3:5], rows["02-down"][6]) == (True, False)
    assert compare.verdict(*rows["01-up"][3:5], rows["01-up"][6]) == (True, True)


def test_phi_change_over_the_cycle_and_the_steps_ratio(tmp_path):
    reference = compare.values_by_state(write_run(tmp_path / "ref", phi_reference))
    assert reference[("A", "cycle")]["dphi"] == {s: pytest.approx(2e-4) for s in range(1, 6)}
    faster = write_run(tmp_path / "fast", phi_reference)
    with open(os.path.join(faster, "summary.tsv")) as handle:
        text = handle.read()
    rows = text.splitlines()
    header = rows[0].split("\t")
    halved = [rows[0]] + ["\t".join(str(float(v) / 2) if header[i] == "steps" else v
                                    for i, v in enumerate(r.split("\t"))) for r in rows[1:]]
    with open(os.path.join(faster, "summary.tsv"), "w") as handle:
        handle.write("\n".join(halved) + "\n")
    assert compare.steps_ratio(reference, compare.values_by_state(faster)) == pytest.approx(0.5)


def test_state_names_that_are_not_the_decks_are_refused():
    assert compare.state_key("A0-3-12-down") == ("A0", "12-down")
    with pytest.raises(ValueError, match="SERIES-SAMPLE-INDEX-LEG"):
        compare.state_key("A-1-up")


def test_a_state_against_itself_contact_by_contact_differs_nowhere(fixture_run):
    contacts = compare.read_contacts(fixture_run, "A-1-01-up")
    assert compare.contact_difference(contacts, contacts, 0.0)[:3] == (0, 0.0, 0.0)
    shifted = {pair: (n * 1.01, t, s) for pair, (n, t, s) in contacts.items()}
    differ, normal, _, _ = compare.contact_difference(contacts, shifted, 0.0)
    mean = sum(n for n, _, _ in contacts.values()) / len(contacts)
    assert differ == 0 and normal == pytest.approx(0.01 * max(n for n, _, _ in contacts.values()) / mean)
    lines = compare.contact_lines(fixture_run, [fixture_run], "A-1-01-up")
    assert lines[-1].split("|")[3:5] == [" 0 ", " 0.0e+00 "]


def test_the_committed_validation_rows_give_doc_validations_verdict():
    """validation/relax1000 (doc/validation.md, "Relaxation schemes and the time step"): A's and D's
    cycles from paper's assembled states at dtfrac 0.15 differ nowhere beyond 2 standard errors; with
    FIRE the friction mobilisation M2 does at most of D's states."""
    root = os.path.join(os.path.dirname(__file__), "..", "..", "validation", "relax1000")
    paper = compare.values_by_state(os.path.join(root, "paper"))
    for name, series, most_beyond in (("pair-dt15", "A", 0), ("pair-dt15", "D", 0)):
        rows = compare.compare(paper, compare.values_by_state(os.path.join(root, name), [series]))
        beyond = [r for r in rows if not compare.verdict(r[3], r[4], float("nan"))[0]]
        assert len(rows) >= 6 * 17 and len(beyond) <= most_beyond, (name, series, beyond)
    fire = compare.compare(paper, compare.values_by_state(os.path.join(root, "pair-fire"), ["D"]))
    m2 = [r for r in fire if r[2] == "M2"]
    assert sum(1 for r in m2 if not compare.verdict(r[3], r[4], float("nan"))[0]) >= 10
    assert max(r[3] for r in m2) > 0.015
