"""Where the checkout's files are, and which commit it is: for the drivers, the run records and the datasets."""
import os
import subprocess


def root_dir():
    return os.environ.get("ISOPACK_ROOT") or os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def deck_dir():
    return os.path.join(root_dir(), "lammps-inputs")


def git_commit():
    """The checkout's commit (git rev-parse --short HEAD at the repository root), or 'unknown'."""
    try:
        result = subprocess.run(["git", "-C", root_dir(), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True)
    except OSError:
        return "unknown"
    return result.stdout.strip() if result.returncode == 0 else "unknown"
