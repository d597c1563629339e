# SPDX-License-Identifier: GPL-2.0-only
"""The decks name the outputs of compute packing and compute contact/local, never by index (issue 25, item 4):
lammps-inputs/packing_outputs.lmp and contact_outputs.lmp (tied to src/packing_outputs.h and
src/contact_outputs.h by the C++ tests *.OutputNamesFileIsTheComputes) give the names, and here the rows
the decks write are tied to the summaries' headers, the contact dumps' column names to the table."""
import re
from pathlib import Path

import pytest

from isopack_analysis.io.readers import CONTACT_REQUIRED
from isopack_analysis.io.summary import PATHS_COLUMNS, SUMMARY_COLUMNS

DECKS = Path(__file__).resolve().parents[2] / "lammps-inputs"
NAMED = re.compile(r"c_(pk|cl)\[\$\{(packing|contact)_(\w+)\}\]")
VALUE = re.compile(r"\$\(v_pk_(\w+):")    # a row's entry of compute packing, through state_values.lmp


def outputs(name, prefix):
    """{NAME: index} of the variables prefix_NAME of lammps-inputs/<name>."""
    text = (DECKS / name).read_text()
    return {m.group(1): int(m.group(2)) for m in re.finditer(rf"^variable {prefix}_(\w+)\s+string (\d+)$", text, re.M)}


def row_fields(deck):
    """The tab-separated fields of the string variable `row` that `deck` writes."""
    text = (DECKS / deck).read_text()
    return re.search(r'^variable row string "(.*)"$', text, re.M).group(1).split("\t")


def test_the_tables_number_every_output_once():
    for name, prefix, count in (("packing_outputs.lmp", "packing", 22), ("contact_outputs.lmp", "contact", 13)):
        table = outputs(name, prefix)
        assert sorted(table.values()) == list(range(1, count + 1)), name


def test_no_deck_names_these_outputs_by_index():
    by_index = [f"{path.name}: {line.strip()[:80]}" for path in sorted(DECKS.glob("*.lmp"))
                for line in path.read_text().splitlines() if re.search(r"c_(pk|cl)\[\d", line)]
    assert by_index == []


@pytest.mark.parametrize("deck, columns", [("record.lmp", SUMMARY_COLUMNS), ("path_record.lmp", PATHS_COLUMNS)])
def test_each_packing_output_of_a_row_is_its_column_of_the_header(deck, columns):
    """A row's field c_pk[${packing_NAME}] stands in the column NAME of summary.tsv (paths.tsv): the summary
    header, the compute's table and the deck say the same."""
    fields = row_fields(deck)
    assert len(fields) == len(columns)
    values = dict(re.findall(r"^variable pk_(\w+)\s+equal c_pk\[\$\{packing_(\w+)\}\]$",
                             (DECKS / "state_values.lmp").read_text(), re.M))
    assert values and all(name == entry for name, entry in values.items())    # v_pk_NAME is the entry NAME
    assert set(values) <= set(outputs("packing_outputs.lmp", "packing"))
    named = [(column, match.group(1)) for column, field in zip(columns, fields) for match in [VALUE.search(field)]
             if match]
    assert len(named) >= 4 and all(name in values for _, name in named)
    assert [column for column, name in named] == [name for _, name in named]


def test_the_contact_dumps_columns_are_the_names_of_the_table():
    text = (DECKS / "dump_state.lmp").read_text().replace("&\n", " ")
    dumped = [m.group(3) for m in NAMED.finditer(text)]
    colnames = dict((int(k), name) for k, name in re.findall(r"colname (\d+) (\w+)", text))
    table = outputs("contact_outputs.lmp", "contact")
    assert dumped == sorted(table, key=table.get)                       # every column, in the compute's order
    assert [colnames[k] for k in range(1, len(dumped) + 1)] == dumped   # each under its own name
    assert set(CONTACT_REQUIRED) <= set(dumped)
