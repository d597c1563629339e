# SPDX-License-Identifier: GPL-2.0-only
"""Stress paths (isopack_analysis.measure.stress_paths): paths.tsv read into curves, peak and critical states,
friction and dilatancy angles, K0 and Jaky, the report section, and the stress of a state recomputed
from hand-built dumps. The paths.tsv files are written here from analytic curves."""
import os

import numpy as np
import pytest

from isopack_analysis import AnalysisError
from isopack_analysis.report import path_report
from isopack_analysis.measure import stress_paths as sp
from isopack_analysis.report import path_tables
from isopack_analysis.cli.report import main as analysis_main

P = 1.0e5
PHI0 = 0.63
STRAINS = np.arange(31) * 0.01          # 0 ... 0.30
PEAK_STRAIN, BUMP, EPS0 = 0.10, 0.15, 0.01
OEDOMETRIC_TARGETS = [1e4, 10 ** 4.5, 1e5, 10 ** 5.5, 1e5, 10 ** 4.5, 1e4]
K0_LOADING, K0_UNLOADING = 0.45, 0.62


def material():
    return {"mu": 0.3, "E": 7e10, "nu": 0.2, "diameter": 1e-3, "density": 2500.0}


def base_row(series, sample, path, index, inertia, **values):
    row = {name: 0.0 for name in sp.PATHS_COLUMNS}
    row.update(material(), series=series, sample=sample, path=path, index=index, state=f"{series}-{sample}-{path}-{index:03d}",
               I=inertia, steps=100, wall_s=1.0, tested=0, equilibrated=0, phi=PHI0, z=5.0, zstar=5.5, x0=0.05,
               fabric_xx=1 / 3, fabric_yy=1 / 3, fabric_zz=1 / 3)
    row.update(values)
    return row


def with_invariants(row):
    tensor = np.array([[row["sigma_xx"], row["sigma_xy"], row["sigma_xz"]],
                       [row["sigma_xy"], row["sigma_yy"], row["sigma_yz"]],
                       [row["sigma_xz"], row["sigma_yz"], row["sigma_zz"]]])
    row["p"], row["q"] = sp.invariants(tensor)
    return row


def triaxial_ratio(strain, plateau):
    """q/p = M tanh(eps/eps0) + a Gaussian peak at PEAK_STRAIN (saturated tanh there: the peak is exact)."""
    return plateau * np.tanh(strain / EPS0) + BUMP * np.exp(-((strain - PEAK_STRAIN) / 0.02) ** 2)


def triaxial_rows(series, sample, plateau, volumetric_slope, inertia=1e-3):
    rows = []
    for k, strain in enumerate(STRAINS):
        eta = triaxial_ratio(strain, plateau)
        axial = P * (3 + 2 * eta) / (3 - eta)    # sigma_xx = sigma_yy = P: q/p = 3 (s_zz - P)/(s_zz + 2P)
        volumetric = volumetric_slope * strain
        lateral_strain = 0.5 * (volumetric - strain)
        rows.append(with_invariants(base_row(
            series, sample, "triaxial", k, inertia, control=strain, P=P, sigma_xx=P, sigma_yy=P, sigma_zz=axial,
            strain_x=lateral_strain, strain_y=lateral_strain, strain_z=strain, strain_v=volumetric,
            phi=PHI0 * np.exp(volumetric), zstar=4.5 + strain, anisotropy=0.1 * strain)))
    return rows


def shear_rows(series, sample, plateau, inertia=1e-3, dilation=0.05):
    rows = []
    for k, gamma in enumerate(STRAINS):
        friction = plateau * np.tanh(gamma / EPS0) + BUMP * np.exp(-((gamma - PEAK_STRAIN) / 0.02) ** 2)
        shear = -np.sign(inertia) * friction * P    # the pressure tensor: sigma_xy < 0 for a positive rate
        strain_y = -dilation * gamma
        rows.append(with_invariants(base_row(
            series, sample, "shear", k, inertia, control=gamma, P=P, sigma_xx=P, sigma_yy=P, sigma_zz=P,
            sigma_xy=shear, strain_y=strain_y, strain_v=strain_y, gamma_xy=gamma)))
    return rows


def oedometric_rows(series, sample):
    rows = []
    for k, target in enumerate(OEDOMETRIC_TARGETS):
        ratio = K0_LOADING if k <= 3 else K0_UNLOADING
        rows.append(with_invariants(base_row(
            series, sample, "oedometric", k, 0.0, control=target, P=target, tested=1, equilibrated=int(k != 2),
            sigma_xx=ratio * target, sigma_yy=ratio * target, sigma_zz=target)))
    return rows


def write_paths(directory, rows, header=sp.PATHS_COLUMNS):
    os.makedirs(directory, exist_ok=True)
    lines = ["\t".join(header)] + ["\t".join(str(row[name]) for name in sp.PATHS_COLUMNS) for row in rows]
    (directory / "paths.tsv").write_text("\n".join(lines) + "\n")
    return str(directory)


@pytest.fixture
def run(tmp_path):
    rows = (triaxial_rows("A", 1, 0.60, -0.2) + triaxial_rows("A", 2, 0.70, -0.2) + shear_rows("A", 1, 0.35)
            + oedometric_rows("A", 1) + oedometric_rows("A", 2) + triaxial_rows("B", 1, 0.50, 0.1))
    return write_paths(tmp_path / "run", rows)


def curves_of(run_dir, path, series="A"):
    return [c for c in sp.read_curves([run_dir]) if c.path == path and c.series == series]


def test_rows_are_typed_and_grouped_into_curves(run):
    rows = sp.read_paths(run)
    assert isinstance(rows[0]["sample"], int) and isinstance(rows[0]["control"], float)
    assert rows[0]["state"] == "A-1-triaxial-000"
    keys = sorted((c.series, c.sample, c.path) for c in sp.read_curves([run]))
    assert keys == [("A", 1, "oedometric"), ("A", 1, "shear"), ("A", 1, "triaxial"), ("A", 2, "oedometric"),
                    ("A", 2, "triaxial"), ("B", 1, "triaxial")]
    assert all(np.all(np.diff(c["index"]) == 1) for c in sp.read_curves([run]))


def test_invariants_of_the_rows():
    row = triaxial_rows("A", 1, 0.6, 0.0)[20]
    assert row["q"] == pytest.approx(row["sigma_zz"] - P, rel=1e-12)    # sqrt(3 J2) = q_tx when axisymmetric
    assert row["p"] == pytest.approx((row["sigma_zz"] + 2 * P) / 3, rel=1e-12)


def test_peak_is_the_bump(run):
    curve = curves_of(run, "triaxial")[0]
    result = sp.peak(curve)
    assert result["strain"] == pytest.approx(PEAK_STRAIN)
    assert result["value"] == pytest.approx(0.60 + BUMP, rel=1e-7)
    assert sp.stress_ratio(curve) == pytest.approx(triaxial_ratio(STRAINS, 0.60), rel=1e-12)


def test_critical_state_is_the_mean_over_the_window(run):
    curve = curves_of(run, "triaxial")[0]
    critical = sp.critical_state(curve, window=0.35)     # strains 0.195 ... 0.30: 0.20 ... 0.30
    assert critical["states"] == 11 and critical["window"] == pytest.approx((0.20, 0.30))
    assert critical["value"][0] == pytest.approx(0.60, abs=1e-6)
    assert critical["zstar"][0] == pytest.approx(4.75) and critical["zstar"][1] > 0
    half = sp.critical_state(curve, window=0.5)           # 0.15 ... 0.30
    assert half["states"] == 16 and half["zstar"][0] == pytest.approx(4.5 + 0.225)
    with pytest.raises(AnalysisError, match="window"):
        sp.critical_state(curve, window=0.0)


def test_friction_angle_from_the_stress_ratio(run):
    curve = curves_of(run, "triaxial")[0]
    critical = sp.critical_state(curve)
    sin_phi = 3 * 0.60 / (6 + 0.60)                          # q/p = 6 sin phi / (3 - sin phi)
    assert critical["phi_angle"][0] == pytest.approx(np.degrees(np.arcsin(sin_phi)), abs=1e-4)
    peak_ratio = 0.60 + BUMP
    assert sp.peak(curve)["phi_angle"] == pytest.approx(np.degrees(np.arcsin(3 * peak_ratio / (6 + peak_ratio))))


def test_dilatancy_angle_is_positive_for_dilation(run):
    dilating = curves_of(run, "triaxial")[0]                 # eps_v = -0.2 eps_axial
    contracting = curves_of(run, "triaxial", "B")[0]         # eps_v = +0.1 eps_axial
    assert sp.dilatancy(dilating) == pytest.approx(np.full(len(STRAINS), -0.2))
    assert sp.peak(dilating)["psi"] == pytest.approx(np.degrees(np.arcsin(0.2)))
    assert sp.peak(contracting)["psi"] == pytest.approx(-np.degrees(np.arcsin(0.1)))


def test_shear_friction_sign(run, tmp_path):
    curve = curves_of(run, "shear")[0]
    assert np.all(curve["sigma_xy"][1:] < 0)                 # a positive rate: the pressure tensor's xy < 0
    assert sp.critical_state(curve)["value"][0] == pytest.approx(0.35, abs=1e-6)
    assert sp.critical_state(curve)["phi_angle"][0] == pytest.approx(np.degrees(np.arctan(0.35)), abs=1e-4)
    assert sp.dilatancy(curve) == pytest.approx(np.full(len(STRAINS), 0.05))
    assert sp.peak(curve)["psi"] == pytest.approx(np.degrees(np.arctan(0.05)))
    reverse = sp.read_curves([write_paths(tmp_path / "reverse", shear_rows("A", 1, 0.35, inertia=-1e-3))])[0]
    assert np.all(reverse["sigma_xy"][1:] > 0)
    assert sp.critical_state(reverse)["value"][0] == pytest.approx(0.35, abs=1e-6)


def test_samples_are_averaged(run):
    summary = sp.group_summary(curves_of(run, "triaxial"))
    peaks = [0.60 + BUMP, 0.70 + BUMP]
    assert summary["samples"] == 2
    assert summary["peak_value"] == pytest.approx((np.mean(peaks), np.std(peaks, ddof=1)))
    assert summary["critical_value"][0] == pytest.approx(0.65, abs=1e-6)
    controls, mean, spread, counts = sp.average_at_controls(curves_of(run, "triaxial"), sp.stress_ratio)
    assert list(counts) == [2] * len(STRAINS)
    assert mean[-1] == pytest.approx(0.65, abs=1e-6) and spread[-1] == pytest.approx(np.std([0.6, 0.7], ddof=1))


def test_earth_pressure_ratio_and_jaky(run):
    curve = curves_of(run, "oedometric")[0]
    loading, unloading = sp.loading_unloading(curve)
    assert list(np.flatnonzero(loading)) == [0, 1, 2, 3]
    assert sp.earth_pressure_ratio(curve)[loading] == pytest.approx(K0_LOADING)
    assert sp.earth_pressure_ratio(curve)[unloading] == pytest.approx(K0_UNLOADING)
    angles = sp.series_friction_angles(sp.read_curves([run]))
    sin_phi = np.mean([np.degrees(np.arcsin(3 * m / (6 + m))) for m in (0.6, 0.7)])
    assert angles["A"]["critical"] == pytest.approx(sin_phi, abs=1e-4)
    table = "\n".join(path_tables.oedometric_table(sp.read_curves([run])))
    assert f"{sp.jaky(angles['A']['critical']):.3f}" in table
    assert "| A | 1e+05 | 0.450 ± 0.000 | 0.620 ± 0.000 | 2 |" in table
    assert "| A | 1e+04 | 0.450 ± 0.000 | 0.620 ± 0.000 | 2 |" in table


def test_report_section_flags_untested_rows(run):
    text = "\n".join(path_tables.report_section(sp.read_curves([run])))
    assert "### Triaxial compression" in text and "### Simple shear" in text and "### Oedometric" in text
    assert text.count("not tested for equilibrium (strain-controlled)") == 3    # A and B triaxial, A shear
    assert "| A | 0.001 | 2 | 0.800 ± 0.071 | 0.1000 ± 0.0000 |" in text


@pytest.mark.parametrize("edit, message", [
    (lambda lines: lines[:2] + [lines[2].rsplit("\t", 3)[0]] + lines[3:], r"paths.tsv:3: 42 fields, the header has 45"),
    (lambda lines: lines[:3] + [lines[3].replace("\t0.63\t", "\tabc\t", 1)] + lines[4:],
     r"paths.tsv:4: column 'phi' holds 'abc'"),
    (lambda lines: [lines[0].replace("sigma_xy", "tau_xy")] + lines[1:], r"paths.tsv:1: header is not"),
    (lambda lines: lines[:2] + [lines[2].replace("\ttriaxial\t", "\tbiaxial\t")] + lines[3:], r"path 'biaxial'"),
])
def test_torn_and_malformed_rows_are_named(tmp_path, edit, message):
    run_dir = write_paths(tmp_path / "run", triaxial_rows("A", 1, 0.6, 0.0))
    path = os.path.join(run_dir, "paths.tsv")
    lines = open(path).read().splitlines()
    open(path, "w").write("\n".join(edit(lines)) + "\n")
    with pytest.raises(AnalysisError, match=message):
        sp.read_paths(run_dir)


def test_a_run_without_paths_has_nothing_to_do(tmp_path):
    assert sp.read_paths(str(tmp_path)) == [] and path_tables.report_section(sp.read_curves([str(tmp_path)])) == []


def test_directory_with_only_paths_gets_a_report(run, tmp_path, capsys):
    out = tmp_path / "out"
    assert analysis_main([run, "--out", str(out)]) == 0
    report = (out / "report.md").read_text()
    assert "## Stress paths" in report and "paths_triaxial.png" in report
    for stem in path_tables.FIGURE_STEMS.values():
        assert (out / "figures" / f"{stem}.png").stat().st_size > 0
    assert path_report.main([run, "--out", str(tmp_path / "cmd"), "--window", "0.5"]) == 0
    printed = capsys.readouterr().out
    assert "### Triaxial compression" in printed and "last 0.50" in printed


def test_path_figures_in_a_journals_column_width(run, tmp_path, capsys):
    """path-report --width column: every path figure 3.375 in wide (337 px at 100 dpi), as report's; report
    --width passes it to the paths' figures too; a width that is no width is refused by name."""
    import matplotlib.image
    assert path_report.main([run, "--out", str(tmp_path / "cmd"), "--width", "column"]) == 0
    assert analysis_main([run, "--out", str(tmp_path / "report"), "--width", "3.375"]) == 0
    for out in ("cmd", "report"):
        for stem in path_tables.FIGURE_STEMS.values():
            assert matplotlib.image.imread(str(tmp_path / out / "figures" / f"{stem}.png")).shape[1] == 337
    with pytest.raises(SystemExit):
        path_report.main([run, "--out", str(tmp_path / "bad"), "--width", "0.1"])
    assert "--width expects column, page, drawn or a width in inches from 1 to 20, got '0.1'" in capsys.readouterr().err


def test_run_with_summary_and_paths_gets_both(tmp_path, fixture_run):
    import shutil
    run_dir = tmp_path / "run"
    shutil.copytree(fixture_run, run_dir)
    write_paths(run_dir, triaxial_rows("A", 1, 0.6, -0.1))
    out = tmp_path / "out"
    assert analysis_main([str(run_dir), "--out", str(out), "--only", "fig01_phi"]) == 0
    report = (out / "report.md").read_text()
    assert "## Table I" in report and "## Stress paths" in report


# ---------------------------------------------------------------- recomputation from dumps

L = np.array([4e-3, 3e-3, 5e-3])
RADIUS, OVERLAP = 0.5e-3, 1e-6
MASS = 1.3e-6
VELOCITIES = np.array([[1e-3, 2e-3, 0.0], [0.0, -1e-3, 3e-3]])
NORMAL, VISCOUS, TANGENTIAL = 2.0, 0.1, np.array([0.0, 0.3, -0.2])


def box_lines(tilt):
    if tilt is None:
        return ["ITEM: BOX BOUNDS pp pp pp"] + [f"0 {length!r}" for length in L]
    xy, xz, yz = tilt
    low = [min(0, xy, xz, xy + xz), min(0, yz), 0]
    high = [max(0, xy, xz, xy + xz), max(0, yz), 0]
    return ["ITEM: BOX BOUNDS xy xz yz pp pp pp"] + [f"{low[k]!r} {L[k] + high[k]!r} {t!r}" for k, t in enumerate(tilt)]


def write_two_grains(run_dir, state, tilt=None):
    """Grain 1 right of grain 2 along x, touching with overlap h: n = (1, 0, 0) from id2 to id1."""
    states = run_dir / "states"
    states.mkdir(parents=True, exist_ok=True)
    distance = 2 * RADIUS - OVERLAP
    x2 = 1e-3
    grains = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ATOMS", "2"] + box_lines(tilt) + [
        "ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz"]
    for k, x in enumerate((x2 + distance, x2)):
        grains.append(f"{k + 1} 1 {RADIUS!r} {MASS!r} {x!r} 1.5e-3 2.5e-3 " + " ".join(map(repr, VELOCITIES[k]))
                      + " 0 0 0")
    contacts = ["ITEM: TIMESTEP", "0", "ITEM: NUMBER OF ENTRIES", "1"] + box_lines(tilt) + [
        "ITEM: ENTRIES batom1 batom2 N Nv Tx Ty Tz ratio h nx ny nz sliding",
        f"1 2 {NORMAL!r} {VISCOUS!r} " + " ".join(map(repr, TANGENTIAL)) + f" 0.18 {OVERLAP!r} 1 0 0 0"]
    (states / f"{state}.grains").write_text("\n".join(grains) + "\n")
    (states / f"{state}.contacts").write_text("\n".join(contacts) + "\n")
    return distance


@pytest.mark.parametrize("tilt", [None, (0.4e-3, -0.2e-3, 0.1e-3)])
def test_stress_of_two_grains(tmp_path, tilt):
    distance = write_two_grains(tmp_path, "A-1-shear-003", tilt)
    volume = np.prod(L)
    kinetic = MASS * VELOCITIES.T @ VELOCITIES
    force = np.array([NORMAL + VISCOUS, 0.0, 0.0]) + TANGENTIAL
    expected = {"xx": kinetic[0, 0] + distance * force[0], "yy": kinetic[1, 1], "zz": kinetic[2, 2],
                "yz": kinetic[1, 2], "xz": kinetic[0, 2] + distance * force[2], "xy": kinetic[0, 1] + distance * force[1]}
    result = sp.recompute_stress_and_packing(str(tmp_path), "A-1-shear-003", P)
    for name, value in expected.items():
        assert result[f"sigma_{name}"] == pytest.approx(value / volume, rel=1e-12), name
    assert result["sigma_xy"] > 0 > result["sigma_xz"]       # r_x F_y and r_x F_z: the row's Voigt order
    assert result["p"] == pytest.approx((expected["xx"] + expected["yy"] + expected["zz"]) / (3 * volume))
    assert result["phi"] == pytest.approx(2 * 4 / 3 * np.pi * RADIUS ** 3 / volume)
    assert (result["z"], result["x0"], result["zstar"]) == (1.0, 0.0, 1.0)


def test_dump_check_against_the_row(tmp_path):
    write_two_grains(tmp_path, "A-1-triaxial-000")
    recomputed = sp.recompute_stress_and_packing(str(tmp_path), "A-1-triaxial-000", P)
    row = base_row("A", 1, "triaxial", 0, 1e-3, P=P, **{k: v for k, v in recomputed.items() if k.startswith("sigma")
                                                         or k in ("p", "q", "phi")})
    assert sp.dump_check([row], str(tmp_path))[:2] == pytest.approx((0.0, 0.0), abs=1e-12)
    row["sigma_xy"] *= -1.0                                  # the sign a wrong convention would give
    assert sp.dump_check([row], str(tmp_path))[0] > 1e-2


def test_fabric_of_a_recorded_state(tmp_path):
    write_two_grains(tmp_path, "A-1-shear-003")
    result = sp.recompute_state(str(tmp_path), "A-1-shear-003", P)
    assert result["fabric_xx"] == pytest.approx(1.0) and result["fabric_yy"] == pytest.approx(0.0)
    assert result["fabric_anisotropy"] == pytest.approx(1.0)    # sqrt(3/2 F':F') of a single direction
