"""summary.tsv of a run directory, made from its states/*.row files (doc/study.md): a state is complete
when its row file is, so the table never holds a torn or repeated row."""
import os
import re

SUMMARY_COLUMNS = ("series sample leg P kappa phi z zstar x0 Z2 M1 M2 wtilde meanN steps wall_s equilibrated "
                   "state Z53 Z53t sliding P_eq7 E nu mu diameter density broken_steps").split()

STEM = re.compile(r"^(?P<series>.+)-(?P<sample>\d+)-(?P<index>\d+)-(?P<leg>assemble|up|down)$")


def stem_key(stem):
    match = STEM.match(stem)
    if not match:
        return (stem, 0, 0)
    return (match["series"], int(match["sample"]), int(match["index"]))


def read_rows(run_dir):
    """Complete rows of states/*.row, in order (series, sample, state index)."""
    states = os.path.join(run_dir, "states")
    rows = []
    if not os.path.isdir(states):
        return rows
    for name in os.listdir(states):
        if not name.endswith(".row"):
            continue
        with open(os.path.join(states, name)) as handle:
            text = handle.read()
        fields = text.rstrip("\n").split("\t")
        if text.endswith("\n") and len(fields) == len(SUMMARY_COLUMNS) - 1:
            fields.append("nan")    # written before the column broken_steps existed
        if not text.endswith("\n") or len(fields) != len(SUMMARY_COLUMNS):
            continue    # a row being written: its state is not complete
        rows.append(fields)
    state_column = SUMMARY_COLUMNS.index("state")
    rows.sort(key=lambda fields: stem_key(fields[state_column]))
    return rows


def rebuild_summary(run_dir):
    """Writes summary.tsv from the row files (atomically); returns the number of rows."""
    os.makedirs(os.path.join(run_dir, "states"), exist_ok=True)
    rows = read_rows(run_dir)
    path = os.path.join(run_dir, "summary.tsv")
    temporary = path + ".tmp"
    with open(temporary, "w") as handle:
        handle.write("\t".join(SUMMARY_COLUMNS) + "\n")
        for fields in rows:
            handle.write("\t".join(fields) + "\n")
    os.replace(temporary, path)
    return len(rows)
