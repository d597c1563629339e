# SPDX-License-Identifier: GPL-2.0-only
"""The Python package (issues 15 and 25): its import name `isopack_analysis`, found through the PYTHONPATH
that ./isopack env exports, from any folder, with nothing of the user's environment, never a module named
`analysis`; installed by pip from analysis/ without a network, one console command isopack-analysis whose
every subcommand ./isopack reaches; laid out by concern in layers that import only downwards, without a
cycle, no module over 350 lines."""
import ast
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from isopack_analysis.cli.main import COMMANDS, main

ROOT = Path(__file__).resolve().parents[2]
ISOPACK = str(ROOT / "isopack")
PACKAGE = ROOT / "analysis" / "isopack_analysis"

# every module imports, the package is the checkout's, and no `analysis` is on the path
IMPORT_ALL = """
import importlib, importlib.util, pkgutil, sys
import isopack_analysis
names = [m.name for m in pkgutil.walk_packages(isopack_analysis.__path__, "isopack_analysis.")
         if not m.ispkg and not m.name.endswith("__main__")]
for name in names:
    importlib.import_module(name)
print(isopack_analysis.__file__)
print(len(names))
print(importlib.util.find_spec("analysis"))
print(sorted(m for m in sys.modules if m == "analysis" or m.startswith("analysis.")))
"""
# the layers, lowest first: a module imports from its own layer and those below only
LAYERS = ("", "io", "measure", "report", "campaign", "cli")    # "": __init__ and reference.py
MAX_LINES = 350


def modules():
    """{dotted name below the package ('io.readers', 'reference'): path} of every module but __main__."""
    found = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        if parts[-1] == "__main__":
            continue
        found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return found


def isopack_env_exports():
    result = subprocess.run([ISOPACK, "env"], capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    return result.stdout


def run_with_only(exports, command, cwd):
    """`command` (bash) in a shell whose environment is only what ./isopack env exported."""
    return subprocess.run(["env", "-i", "/bin/bash", "--noprofile", "--norc", "-c", f"{exports}\n{command}"],
                          cwd=cwd, capture_output=True, text=True, timeout=300)


def test_package_imports_under_its_name_with_only_the_environment_of_isopack_env(tmp_path):
    exports = isopack_env_exports()
    assert re.search(r"^export PYTHONPATH=.*" + re.escape(str(ROOT / "analysis")), exports, re.M), exports
    (tmp_path / "import_all.py").write_text(IMPORT_ALL)
    shell = run_with_only(exports, '"$ISOPACK_PYTHON" import_all.py', tmp_path)    # a folder of the user's
    assert shell.returncode == 0, shell.stderr
    location, count, spec, loaded = shell.stdout.splitlines()
    assert Path(location) == PACKAGE / "__init__.py"
    assert int(count) == len([name for name, path in modules().items() if path.stem != "__init__"])
    assert spec == "None" and loaded == "[]"


def test_its_commands_run_as_python_m_isopack_analysis(tmp_path):
    shell = run_with_only(isopack_env_exports(), '"$ISOPACK_PYTHON" -m isopack_analysis help && '
                          '"$ISOPACK_PYTHON" -m isopack_analysis dataset --help', tmp_path)
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout.startswith("usage: isopack-analysis COMMAND ")
    assert "usage: isopack-analysis dataset " in shell.stdout


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_subcommand_has_its_help(name, capsys):
    with pytest.raises(SystemExit) as stop:
        main([name, "--help"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.startswith("usage: ")


def test_an_unknown_subcommand_is_refused_with_the_list(capsys):
    assert main(["analyse"]) == 2
    error = capsys.readouterr().err
    assert "unknown command 'analyse'" in error and all(name in error for name in COMMANDS)


def test_the_entry_script_reaches_every_subcommand():
    """./isopack analyze is `report`, `analysis COMMAND` any command, demo and study theirs; the analysis alone
    builds nothing (its --help answers with a plugin build folder that does not exist)."""
    script = Path(ISOPACK).read_text()
    assert set(re.findall(r'"\$PYTHON" -m (\S+)', script)) - {"pytest"} == {"isopack_analysis"}
    no_build = dict(os.environ, ISOPACK_BUILD_DIR="/nonexistent/isopack-build")
    for words, usage in ((["analyze"], "usage: isopack-analysis report "),
                         (["analysis", "compare"], "usage: isopack-analysis compare "),
                         (["analysis", "summary"], "usage: isopack-analysis summary ")):
        result = subprocess.run([ISOPACK, *words, "--help"], capture_output=True, text=True, timeout=600, env=no_build)
        assert result.returncode == 0, result.stderr
        assert result.stdout.startswith(usage), result.stdout
    assert not os.path.exists("/nonexistent/isopack-build")
    for command, usage in (("study", "usage: isopack study "), ("demo", "usage: isopack demo ")):
        result = subprocess.run([ISOPACK, command, "--help"], capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stderr
        assert result.stdout.startswith(usage), result.stdout


def test_pip_installs_the_console_command_without_a_network(tmp_path, fixture_run):
    """pip install --user of analysis/ (a copy: pip leaves build/ and egg-info beside the sources) with the
    Debian packages as they are; the command it installs reports on the fixture run."""
    source = tmp_path / "analysis"
    shutil.copytree(ROOT / "analysis", source, ignore=shutil.ignore_patterns("__pycache__", "build", "*.egg-info"))
    home = tmp_path / "home"
    env = dict(os.environ, HOME=str(home), PYTHONPATH="", PIP_NO_INDEX="1")
    pip = subprocess.run([sys.executable, "-m", "pip", "install", "--user", "--break-system-packages",
                          "--no-build-isolation", "--no-warn-script-location", str(source)],
                         capture_output=True, text=True, timeout=600, env=env)
    assert pip.returncode == 0, pip.stdout + pip.stderr
    command = home / ".local" / "bin" / "isopack-analysis"
    out = tmp_path / "out"
    result = subprocess.run([str(command), "report", fixture_run, "--out", str(out), "--only", "fig01_phi"],
                            capture_output=True, text=True, timeout=600, env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert (out / "report.md").is_file() and (out / "figures" / "fig01_phi.png").is_file()
    # the drivers answer --help without the decks, and say where the decks are when they need them
    env_no_root = {k: v for k, v in env.items() if k != "ISOPACK_ROOT"}
    assert subprocess.run([str(command), "study", "--help"], capture_output=True, text=True, env=env_no_root,
                          cwd=tmp_path).returncode == 0
    study = subprocess.run([str(command), "study", "--series", "A", "--samples", "1", "--n", "100", "--out",
                            str(tmp_path / "run")], capture_output=True, text=True, env=env_no_root, cwd=tmp_path)
    assert study.returncode == 2 and "set ISOPACK_ROOT to an IsoPack checkout" in study.stderr, study.stderr
    where = subprocess.run([sys.executable, "-c", "import isopack_analysis; print(isopack_analysis.__file__)"],
                           capture_output=True, text=True, env=env, cwd=tmp_path).stdout
    assert where.startswith(str(home)), where


def imported_modules(path):
    """The absolute module names a Python file imports."""
    names = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            names.append(node.module)
    return names


def test_no_python_file_imports_a_module_named_analysis():
    files = [p for folder in ("analysis", "tests/python", "bench", "tools") for p in (ROOT / folder).rglob("*.py")]
    assert PACKAGE / "cli" / "main.py" in files
    offending = [f"{p.relative_to(ROOT)}: {name}" for p in files for name in imported_modules(p)
                 if name == "analysis" or name.startswith("analysis.")]
    assert offending == []
    # inside the package, its modules import one another relatively (the package works under any name)
    absolute = [f"{p.relative_to(ROOT)}: {name}" for p in PACKAGE.rglob("*.py") for name in imported_modules(p)
                if name.split(".")[0] == "isopack_analysis"]
    assert absolute == []


def test_the_folder_analysis_holds_only_the_package():
    """analysis/ is on PYTHONPATH: anything else in it would be importable at the top level."""
    tracked = subprocess.run(["git", "-C", str(ROOT), "ls-files", "analysis"], capture_output=True, text=True,
                             check=True).stdout.split()
    others = [name for name in tracked if not name.startswith("analysis/isopack_analysis/")]
    assert tracked and others == ["analysis/README.md", "analysis/pyproject.toml"], others
    assert not os.path.exists(ROOT / "analysis" / "__init__.py")


def package_imports():
    """{module: the package's modules it imports}, dotted below the package, from every import statement
    (in functions too); `from . import x` counts x when x is a module, else the package itself."""
    known = modules()
    graph = {}
    for name, path in known.items():
        package = name.split(".")[:-1] if path.stem != "__init__" else name.split(".") if name else []
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if not isinstance(node, ast.ImportFrom) or node.level == 0:
                continue
            base = package[:len(package) - (node.level - 1)] + (node.module.split(".") if node.module else [])
            for alias in node.names:
                target = ".".join(base + [alias.name])
                edges.add(target if target in known else ".".join(base))
        graph[name] = edges - {name}
    return graph


def layer(name):
    top = name.split(".")[0]
    return LAYERS.index(top if top in LAYERS else "")


def test_the_package_has_no_import_cycle():
    """runrecord and runner once imported each other (issue 15): no module reaches itself again."""
    graph = package_imports()
    assert "campaign.jobs" in graph["campaign.runner"] and "campaign.jobs" in graph["campaign.runrecord"]
    assert "campaign.runner" not in graph["campaign.runrecord"]

    def reaches(start, target, seen):
        for name in graph.get(start, ()):
            if name == target or (name not in seen and reaches(name, target, seen | {name})):
                return True
        return False
    assert [name for name in sorted(graph) if reaches(name, name, {name})] == []


def test_no_import_runs_back_up_the_layers():
    """io below measure below report below campaign below cli: files, physics, reporting, running, commands."""
    graph = package_imports()
    assert {name.split(".")[0] for name in graph} >= set(LAYERS[1:])
    upward = [f"{name} imports {target}" for name, targets in sorted(graph.items()) for target in sorted(targets)
              if layer(target) > layer(name)]
    assert upward == []


def test_no_module_is_longer_than_350_lines():
    lengths = {name: len(path.read_text().splitlines()) for name, path in modules().items()}
    assert {name: n for name, n in lengths.items() if n > MAX_LINES} == {}
