# SPDX-License-Identifier: GPL-2.0-only
"""Where the checkout's files are, and which commit it is: for the drivers, the run records and the datasets.

The package lives in analysis/isopack_analysis/ of the checkout: `import isopack_analysis` needs
analysis/ on the Python path (`eval "$(./isopack env)"` puts it there; python_env() for a child)."""
import os
import subprocess

from .. import AnalysisError

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))    # analysis/
CHECKOUT = os.path.dirname(PACKAGE_PARENT)                                      # the checkout this package is in


def root_dir():
    return os.environ.get("ISOPACK_ROOT") or CHECKOUT


def deck_dir():
    """lammps-inputs/ of the checkout; the package installed by pip has no decks: ISOPACK_ROOT names a checkout."""
    decks = os.path.join(root_dir(), "lammps-inputs")
    if not os.path.isdir(decks):
        raise AnalysisError(f"{decks}: no decks there (the package installed by pip has none): set ISOPACK_ROOT "
                            "to an IsoPack checkout, or run ./isopack from one")
    return decks


def python_env():
    """os.environ with this package's folder first on PYTHONPATH: for a child `python3 -m isopack_analysis COMMAND`."""
    path = os.environ.get("PYTHONPATH")
    return {**os.environ, "PYTHONPATH": PACKAGE_PARENT + (os.pathsep + path if path else "")}


def git_commit():
    """The checkout's commit (git rev-parse --short HEAD at the repository root), or 'unknown'."""
    try:
        result = subprocess.run(["git", "-C", root_dir(), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True)
    except OSError:
        return "unknown"
    return result.stdout.strip() if result.returncode == 0 else "unknown"
