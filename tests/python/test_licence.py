# SPDX-License-Identifier: GPL-2.0-only
"""The licence and the citation (issue 25, item 1): LICENSE is the GPL version 2 of LAMMPS, every tracked
source file says so on its first line (after a shebang), and CITATION.cff names the software and the papers
it implements."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SPDX = "SPDX-License-Identifier: GPL-2.0-only"
COMMENT = {".cpp": "//", ".h": "//", ".py": "#", ".sh": "#", ".lmp": "#", ".slurm": "#", ".toml": "#"}
# the papers the code implements (Agnolin & Roux 2007, papers I, II, III) and LAMMPS, by DOI
DOIS = ("10.1103/PhysRevE.76.061302", "10.1103/PhysRevE.76.061303", "10.1103/PhysRevE.76.061304",
        "10.1016/j.cpc.2021.108171")


def tracked_files():
    return subprocess.run(["git", "-C", str(ROOT), "ls-files"], capture_output=True, text=True,
                          check=True).stdout.split()


def comment_mark(name):
    """The comment that opens a line of the source file `name`, None if it is not a source file: C++,
    Python, shell, LAMMPS decks, CMakeLists.txt, and any script with a shebang."""
    path = ROOT / name
    if path.name == "CMakeLists.txt":
        return "#"
    if path.suffix in COMMENT:
        return COMMENT[path.suffix]
    with open(path, "rb") as handle:
        return "#" if handle.read(2) == b"#!" else None


def header_problem(name):
    mark = comment_mark(name)
    if mark is None:
        return None
    lines = (ROOT / name).read_text(encoding="utf-8").split("\n")
    at = 1 if lines[0].startswith("#!") else 0
    want = f"{mark} {SPDX}"
    found = lines[at] if at < len(lines) else ""
    return None if found == want else f"{name}:{at + 1}: {found[:60]!r}, not {want!r}"


def test_every_tracked_source_file_starts_with_the_spdx_header():
    names = tracked_files()
    sources = [name for name in names if comment_mark(name)]
    # the kinds of source the project has are all seen (a rule that matched nothing would pass silently)
    for example in ("src/contact_law.h", "src/isopack_plugin.cpp", "tests/unit/test_contact_law.cpp",
                    "analysis/isopack_analysis/cli/main.py", "analysis/pyproject.toml", "tests/python/conftest.py", "bench/bench_moduli.py",
                    "lammps-inputs/cycle.lmp", "CMakeLists.txt", "isopack", ".ci/run", "tools/setup.sh",
                    "tools/mpi-prefix", "bench/cluster/study.slurm"):
        assert example in sources, example
    problems = [problem for problem in map(header_problem, sources) if problem]
    assert problems == [], "add the licence line (after the shebang of a script):\n" + "\n".join(problems)


def test_the_check_finds_a_file_without_the_header(tmp_path, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    (tmp_path / "a.py").write_text('"""no licence line"""\n')
    (tmp_path / "b.sh").write_text(f"#!/bin/sh\n# {SPDX}\n")
    (tmp_path / "c.cpp").write_text(f"# {SPDX}\n")    # the wrong comment for C++
    (tmp_path / "d.tsv").write_text("not a source\n")
    assert header_problem("a.py") and header_problem("c.cpp")
    assert header_problem("b.sh") is None and header_problem("d.tsv") is None


def test_licence_is_the_gpl_version_2():
    text = (ROOT / "LICENSE").read_text()
    assert "GNU GENERAL PUBLIC LICENSE" in text and "Version 2, June 1991" in text
    assert "END OF TERMS AND CONDITIONS" in text    # the whole text, not a pointer to it


def test_citation_file_names_the_software_and_its_papers():
    text = (ROOT / "CITATION.cff").read_text(encoding="utf-8")
    for doi in DOIS:
        assert f"doi: {doi}" in text, doi
    yaml = pytest.importorskip("yaml")
    cff = yaml.safe_load(text)
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["title"].startswith("IsoPack") and cff["license"] == "GPL-2.0-only"
    assert cff["message"] and cff["authors"]
    assert sorted(reference["doi"] for reference in cff["references"]) == sorted(DOIS)
    for reference in cff["references"]:
        assert reference["type"] == "article" and reference["title"] and reference["authors"]
        assert re.fullmatch(r"\d{4}", str(reference["year"])) and isinstance(reference["start"], str)
        assert all(author.get("family-names") for author in reference["authors"])
        assert re.fullmatch(r"10\.\d{4,9}(\.\d+)?/[A-Za-z0-9:/_;\-.()\[\]\\]+", reference["doi"])    # the schema's
