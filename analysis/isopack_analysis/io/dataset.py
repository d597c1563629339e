# SPDX-License-Identifier: GPL-2.0-only
"""The files of a reference dataset (doc/analysis.md, "Reference datasets"): its tab-separated tables
(summary.tsv, jobs.tsv), their columns, the markers of the jobs table in its README."""
import csv
import os

MODULI_COLUMNS = ("B", "G", "BV", "GV")     # summary.tsv columns the analysis adds (doc/moduli.md)
JOB_COLUMNS = ["series", "sample", "states", "steps", "wall_s", "commit", "host", "cpu", "exported", "command"]
TABLE_BEGIN = "<!-- jobs table: isopack-analysis dataset jobs DEST writes what follows -->"
TABLE_END = "<!-- end of the jobs table -->"


def moduli_columns(metrics):
    """The summary.tsv cells of the elastic moduli (doc/moduli.md), as text."""
    return {name: f"{metrics.get(name, float('nan')):.10g}" for name in MODULI_COLUMNS}


def read_table(path):
    """A tab-separated table as (header, rows of text); ([], []) when there is none yet."""
    if not os.path.isfile(path):
        return [], []
    with open(path, newline="") as handle:
        reader = csv.DictReader(handle, delimiter="\t")
        return list(reader.fieldnames or []), list(reader)


def write_table(path, header, rows):
    temporary = path + ".tmp"
    with open(temporary, "w", newline="") as out:
        writer = csv.DictWriter(out, header, restval="nan", delimiter="\t", lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    os.replace(temporary, path)


def dataset_bytes(dest):
    return sum(os.path.getsize(os.path.join(folder, name)) for folder, _, names in os.walk(dest) for name in names)
