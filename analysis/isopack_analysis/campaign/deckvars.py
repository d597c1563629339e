# SPDX-License-Identifier: GPL-2.0-only
"""The variables of the decks (lammps-inputs/variables.tsv) and their checks, for the drivers' --var.

The same table, forms and messages as the command check_variables that the decks run first
(src/deck_variables.h; tests/python/test_decks.py holds both to the same words): an unknown name
or a value not of its form is refused before anything is written (doc/study.md, "Variables").
"""
import math
import os
import re
from dataclasses import dataclass

from .paths import deck_dir

NUMBER = re.compile(r"^[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?$")
INTEGER = re.compile(r"^[+-]?[0-9]+$")
NAME = re.compile(r"^[A-Za-z0-9_]+$")
INTERVAL = re.compile(r"^number([(\[])([^,]+),([^,]+)([)\]])$")


@dataclass(frozen=True)
class DeckVariable:
    name: str
    decks: str
    form: str
    meaning: str

    def used_by(self, deck):
        decks = self.decks.split()
        return "all" in decks or deck in decks


def table_path(decks=None):
    return os.path.join(decks or deck_dir(), "variables.tsv")


def load(path=None):
    """The table's rows, in order."""
    table = []
    with open(path or table_path()) as handle:
        for number, line in enumerate(handle, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            fields = line.split("\t")
            if len(fields) != 4 or not all(fields[:3]):
                raise ValueError(f"{path or table_path()}: line {number}: expected 4 tab-separated fields "
                                 "(name, decks, form, meaning)")
            table.append(DeckVariable(*fields))
    return table


def parse_number(text):
    """(value, out_of_range): value is None unless text is a finite number as the decks read it."""
    if not NUMBER.match(text):
        return None, False
    value = float(text)
    return (value, False) if math.isfinite(value) else (None, True)


def form_description(form):
    if form in ("number", "file", "name", "path"):
        return {"number": "a number", "file": "an existing file", "name": "a name of letters, digits and _",
                "path": "a path"}[form]
    for prefix, words in (("number>=", "a number >= "), ("number>", "a number > "), ("integer>=", "an integer >= ")):
        if form.startswith(prefix):
            return words + form[len(prefix):]
    interval = INTERVAL.match(form)
    if interval:
        return f"a number in {interval[1]}{interval[2]}, {interval[3]}{interval[4]}"
    if "|" in form:
        return "one of " + ", ".join(word for word in form.split("|") if word)
    return ""


def value_problem(form, value):
    """The expected form, as a description, if value is not of it; "" if it is."""
    description = form_description(form)
    if not description:
        return f"an unknown form '{form}' in the variables table"
    number, _ = parse_number(value)
    if form == "path":
        ok = bool(value)
    elif form == "file":
        ok = bool(value) and os.path.isfile(value)
    elif form == "name":
        ok = bool(NAME.match(value))
    elif form.startswith("integer>="):
        ok = bool(INTEGER.match(value)) and int(value) >= int(form[len("integer>="):])
    elif form.startswith("number"):
        interval = INTERVAL.match(form)
        if number is None:
            ok = False
        elif form.startswith("number>="):
            ok = number >= float(form[len("number>="):])
        elif form.startswith("number>"):
            ok = number > float(form[len("number>"):])
        elif interval:
            low, high = float(interval[2]), float(interval[3])
            ok = (number >= low if interval[1] == "[" else number > low) and \
                (number <= high if interval[4] == "]" else number < high)
        else:
            ok = True
    else:
        ok = value in form.split("|")
    return "" if ok else description


def variable_message(deck, variable, value):
    """What is wrong with this value of the variable, in the words of check_variables; "" if nothing."""
    value = str(value)
    problem = value_problem(variable.form, value)
    if not problem:
        return ""
    if variable.form == "file":
        return f"{deck}: input file {value} (-var {variable.name}) does not exist"
    out_of_range = parse_number(value)[1]
    return f"{deck}: {variable.name} must be {problem} (got '{value}'" + \
        (": out of the range of a double" if out_of_range else "") + ")"


def edit_distance(a, b):
    row = list(range(len(b) + 1))
    for i in range(1, len(a) + 1):
        diagonal, row[0] = row[0], i
        for j in range(1, len(b) + 1):
            above = row[j]
            row[j] = min(row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1]))
            diagonal = above
    return row[len(b)]


def unknown_message(decks, name, value, table):
    """A name none of `decks` knows (one deck: the words of check_variables)."""
    decks = [decks] if isinstance(decks, str) else list(decks)
    label = " and ".join(decks)
    known = [v.name for v in table if any(v.used_by(deck) for deck in decks)]
    known = list(dict.fromkeys(known))
    closest, best = "", 3
    for candidate in known:
        distance = edit_distance(name, candidate)
        if distance < best:
            closest, best = candidate, distance
    elsewhere = next((v.decks for v in table if v.name == name), "")
    return (f"{label}: unknown variable '{name}' (-var {name} {value})"
            + (f"; it is a variable of {elsewhere}, not of this deck" if elsewhere else "")
            + (f"; did you mean '{closest}'?" if closest and not elsewhere else ".")
            + f" The variables of {label}: {' '.join(known)}")


def problems(variables, decks, table=None):
    """Messages for the variables that none of `decks` knows or whose values are not of their form."""
    table = table if table is not None else load()
    found = []
    for name, value in variables.items():
        entries = [v for v in table if v.name == name and any(v.used_by(deck) for deck in decks)]
        if not entries:
            found.append(unknown_message(decks, name, value, table))
            continue
        deck = next(deck for deck in decks if entries[0].used_by(deck))
        message = variable_message(deck, entries[0], value)
        if message:
            found.append(message)
    return found


def for_deck(variables, deck, table=None):
    """The variables that this deck knows (each deck is given only its own)."""
    table = table if table is not None else load()
    known = {v.name for v in table if v.used_by(deck)}
    return {name: value for name, value in variables.items() if name in known}
