# SPDX-License-Identifier: GPL-2.0-only
"""The Python package's import name (issue 15): `isopack_analysis`, found through the PYTHONPATH that
./isopack env exports, from any folder, with nothing of the user's environment; the code never relies
on a module named `analysis` (another project's, or the folder analysis/ as a namespace package)."""
import ast
import os
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ISOPACK = str(ROOT / "isopack")
PACKAGE = ROOT / "analysis" / "isopack_analysis"

# every module imports, the package is the checkout's, and no `analysis` is on the path
IMPORT_ALL = """
import importlib, importlib.util, pkgutil, sys
import isopack_analysis
names = [m.name for m in pkgutil.iter_modules(isopack_analysis.__path__) if m.name != "__main__"]
for name in names:
    importlib.import_module("isopack_analysis." + name)
print(isopack_analysis.__file__)
print(len(names))
print(importlib.util.find_spec("analysis"))
print(sorted(m for m in sys.modules if m == "analysis" or m.startswith("analysis.")))
"""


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
    assert int(count) == len([p for p in PACKAGE.glob("*.py") if p.stem not in ("__init__", "__main__")])
    assert spec == "None" and loaded == "[]"


def test_its_commands_run_as_python_m_isopack_analysis(tmp_path):
    shell = run_with_only(isopack_env_exports(), '"$ISOPACK_PYTHON" -m isopack_analysis --help && '
                          '"$ISOPACK_PYTHON" -m isopack_analysis.dataset --help', tmp_path)
    assert shell.returncode == 0, shell.stderr
    assert shell.stdout.startswith("usage: isopack_analysis ")
    assert "usage: isopack_analysis.dataset " in shell.stdout


def test_the_entry_script_starts_the_package_under_its_name():
    """./isopack analyze, study and demo reach their modules (their --help, which runs nothing)."""
    script = Path(ISOPACK).read_text()
    modules = set(re.findall(r'"\$PYTHON" -m (\S+)', script)) - {"pytest"}
    assert modules == {"isopack_analysis", "isopack_analysis.demo", "isopack_analysis.study"}
    for command, usage in (("analyze", "usage: isopack_analysis "), ("study", "usage: isopack study "),
                           ("demo", "usage: isopack demo ")):
        result = subprocess.run([ISOPACK, command, "--help"], capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stderr
        assert result.stdout.startswith(usage), result.stdout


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
    assert PACKAGE / "cli.py" in files
    offending = [f"{p.relative_to(ROOT)}: {name}" for p in files for name in imported_modules(p)
                 if name == "analysis" or name.startswith("analysis.")]
    assert offending == []
    # inside the package, its modules import one another relatively (the package works under any name)
    absolute = [f"{p.relative_to(ROOT)}: {name}" for p in PACKAGE.glob("*.py") for name in imported_modules(p)
                if name.split(".")[0] == "isopack_analysis"]
    assert absolute == []


def test_the_folder_analysis_holds_only_the_package():
    """analysis/ is on PYTHONPATH: anything else in it would be importable at the top level."""
    tracked = subprocess.run(["git", "-C", str(ROOT), "ls-files", "analysis"], capture_output=True, text=True,
                             check=True).stdout.split()
    assert tracked and all(name.startswith("analysis/isopack_analysis/") for name in tracked), tracked
    assert not os.path.exists(ROOT / "analysis" / "__init__.py")


def package_imports():
    """{module: the package's modules it imports}, from every import statement (in functions too)."""
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    graph = {}
    for path in PACKAGE.glob("*.py"):
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                if node.module:
                    edges.add(node.module.split(".")[0])
                else:
                    edges.update(alias.name for alias in node.names if alias.name in modules)
        graph[path.stem] = edges - {path.stem}
    return graph


def test_the_package_has_no_import_cycle():
    """runrecord and runner once imported each other (issue 15): no module reaches itself again."""
    graph = package_imports()
    assert "jobs" in graph["runner"] and "jobs" in graph["runrecord"] and "runner" not in graph["runrecord"]

    def reaches(start, target, seen):
        for name in graph.get(start, ()):
            if name == target or (name not in seen and reaches(name, target, seen | {name})):
                return True
        return False
    assert [name for name in sorted(graph) if reaches(name, name, {name})] == []
