# SPDX-License-Identifier: GPL-2.0-only
"""The ./isopack entry script: env prints usable exports, lmp runs decks with the plugin loaded."""
import os
import re
import subprocess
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
    shell = subprocess.run(["bash", "-c", f'eval "$({ISOPACK} env)" && "$ISOPACK_PYTHON" -c "{code}" '
                            '&& echo "$ISOPACK_LAMMPS_VERSION"'],
                           capture_output=True, text=True, timeout=300)
    assert shell.returncode == 0, shell.stderr
    has_style, version, in_use = shell.stdout.split()
    assert has_style == "True"
    assert version == in_use    # the LAMMPS that Python loads is the one ./isopack env names
    assert in_use == os.environ.get("ISOPACK_LAMMPS_VERSION", "20250204")


def setup_versions():
    """(tag, LAMMPS version string) of every version tools/setup.sh builds, the default first."""
    script = ('source tools/setup.sh; echo "$ISOPACK_LAMMPS_DEFAULT"; for v in $ISOPACK_LAMMPS_VERSIONS; do '
              'ISOPACK_LAMMPS_VERSION=$v; select_lammps_version; echo "$v|$LAMMPS_VERSION_NAME|$LAMMPS_TREE"; done')
    lines = subprocess.run(["bash", "-c", script], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.splitlines()
    return lines[0], [tuple(line.split("|")) for line in lines[1:]]


def test_env_names_the_lammps_in_use():
    result = run("env")
    assert result.returncode == 0, result.stderr
    tag = os.environ.get("ISOPACK_LAMMPS_VERSION", "20250204")
    names = {v: name for v, name, _ in setup_versions()[1]}
    first = result.stdout.splitlines()[0]
    assert first.startswith(f"# LAMMPS {names[tag]} (ISOPACK_LAMMPS_VERSION={tag}, Debian lammps {tag}+"), first
    assert f"export ISOPACK_LAMMPS_VERSION={tag}" in result.stdout.splitlines()


def test_versions_of_the_setup_are_those_of_the_plugins_guard():
    """tools/setup.sh and src/host_check.h (whose error message names them) list the same versions."""
    default, versions = setup_versions()
    assert default == versions[0][0] == "20250204"
    guard = (ROOT / "src" / "host_check.h").read_text()
    listed = re.search(r"static const std::vector<TestedVersion> versions\{(.*)\};", guard).group(1)
    assert re.findall(r'\{"([^"]+)", "(\d+)"\}', listed) == [(name, tag) for tag, name, _ in versions]
    for tag, name, tree in versions:    # the folder of the source tree is named after LAMMPS's version
        day, month, year = name.split()
        assert tree == f"lammps-{day}{month}{year}"


def setup_facts():
    """Every version's facts as tools/setup.sh has them: tag, name, Debian version and suite, tarball, MB, sha256."""
    fields = ("LAMMPS_VERSION_TAG", "LAMMPS_VERSION_NAME", "LAMMPS_DEB_VERSION", "LAMMPS_DEB_SUITE",
              "LAMMPS_TARBALL", "LAMMPS_TARBALL_MB", "LAMMPS_SHA256")
    echo = "|".join(f"${name}" for name in fields)
    script = (f'source tools/setup.sh; for v in $ISOPACK_LAMMPS_VERSIONS; do ISOPACK_LAMMPS_VERSION=$v; '
              f'select_lammps_version; echo "{echo}"; done')
    lines = subprocess.run(["bash", "-c", script], cwd=ROOT, capture_output=True, text=True,
                           check=True).stdout.splitlines()
    return [line.split("|") for line in lines]


def test_the_docs_tables_of_versions_are_those_of_the_setup():
    """doc/install.md's table (tarballs, sha256) and doc/testing.md's tested matrix name the versions of
    tools/setup.sh, the default first."""
    default, _ = setup_versions()
    install = (ROOT / "doc" / "install.md").read_text()
    rows = [line for line in install.splitlines() if re.match(r"\s*\| `\d{8}`", line)]
    expected = [f"| `{tag}`{' (default)' if tag == default else ''} | {name} | `lammps {deb}` ({suite}) | "
                f"`{tarball}`, {mb} MB, `{sha}` |" for tag, name, deb, suite, tarball, mb, sha in setup_facts()]
    assert [row.strip() for row in rows] == expected
    testing = (ROOT / "doc" / "testing.md").read_text()
    matrix = re.findall(r"^\| (\d+ \w+ \d{4})[^|]* \| `(\d{8})`", testing, re.M)
    assert matrix == [(name, tag) for tag, name, *_ in setup_facts()]


def test_other_lammps_versions_are_refused_with_the_list():
    result = run("build", env={**os.environ, "ISOPACK_LAMMPS_VERSION": "20240829"})
    assert result.returncode != 0
    assert "ISOPACK_LAMMPS_VERSION=20240829 is not a version IsoPack builds (20250204, 20260704" in result.stderr
    assert "ISOPACK_LAMMPS_SRC=" in result.stderr


def test_each_lammps_version_has_a_plugin_build_of_its_own():
    dirs = set()
    for tag, _, _ in setup_versions()[1]:
        env = {k: v for k, v in os.environ.items() if k != "ISOPACK_LAMMPS_SRC"}
        env["ISOPACK_LAMMPS_VERSION"] = tag
        out = subprocess.run(["bash", "-c", "source tools/setup.sh; plugin_build_dir /x/build/"], cwd=ROOT, env=env,
                             capture_output=True, text=True, check=True)
        dirs.add(out.stdout.strip())
    assert dirs == {"/x/build", "/x/build-20260704"}


def test_the_readme_gives_the_two_commands_on_its_first_screen():
    """A newcomer meets the main job and the test command within the README's first 50 lines, and CI runs
    that test command (issue 25)."""
    lines = (ROOT / "README.md").read_text().splitlines()
    start = lines.index("```") + 1
    assert start < 50
    commands = [line.split("#")[0].strip() for line in lines[start:lines.index("```", start)]]
    assert commands == ["./isopack demo", "./isopack test"]
    assert "./isopack test" in (ROOT / ".ci" / "run").read_text()


def test_without_dpkg_the_debian_package_check_is_skipped():
    """A machine without dpkg (a user's own LAMMPS on another system) builds without the check, and is told."""
    script = f'source "{ROOT}/tools/setup.sh" && PATH=/nonexistent ensure_system_packages && echo checked'
    result = subprocess.run(["bash", "-c", script], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and result.stdout == "checked\n", result.stderr
    assert "no dpkg on this machine: the Debian package check is skipped" in result.stderr


def test_the_plain_cmake_recipe_leaves_the_tests_out_without_googletest(tmp_path):
    """doc/install.md's `cmake -S . -B build -DLAMMPS_SOURCE_DIR=... -DLAMMPS_BINARY_DIR=...`: ISOPACK_TESTS is on
    when GoogleTest is found (this machine) and off when it is not (CMake told not to find it)."""
    plugin = os.environ.get("ISOPACK_PLUGIN")
    if not plugin:
        pytest.skip("ISOPACK_PLUGIN is not set: run through ./isopack test")
    cache = (Path(plugin).parents[1] / "CMakeCache.txt").read_text()
    lammps = {key: re.search(rf"^{key}:PATH=(.*)$", cache, re.M).group(1) for key in ("LAMMPS_SOURCE_DIR", "LAMMPS_BINARY_DIR")}
    for extra, expected in (([], "ON"), (["-DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON"], "OFF")):
        build = tmp_path / expected
        result = subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build)] + [f"-D{k}={v}" for k, v in lammps.items()]
                                + extra, capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, result.stdout + result.stderr
        assert f"ISOPACK_TESTS:BOOL={expected}" in (build / "CMakeCache.txt").read_text()
    assert "GoogleTest not found, the test suites are not built" in result.stdout
