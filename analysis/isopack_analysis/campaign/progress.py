# SPDX-License-Identifier: GPL-2.0-only
"""Progress of running decks: LAMMPS's screen lines, one line per event, prefixed by the job."""
import functools
import os
import re
import sys
import threading
import time

from ..io.summary import STEM
from . import paths

# The entries of system.lmp's thermo_style that are not fix press/quasistatic's vector; that vector's
# entries go by their names, f_cell[${cell_NAME}] (lammps-inputs/cell_outputs.lmp).
THERMO_NAMES = {"step": "step", "v_Pcell": "P", "f_cell": "settled"}


def thermo_fields(deck_text):
    """The names of the columns of a deck's `thermo_style custom` line, in order."""
    text = re.sub(r"&\s*\n", " ", deck_text)
    line = next(l for l in text.splitlines() if l.split()[:2] == ["thermo_style", "custom"])
    fields = []
    for entry in line.split("#")[0].split()[2:]:
        named = re.fullmatch(r"f_cell\[\$\{cell_(\w+)\}\]", entry)
        fields.append(named[1] if named else THERMO_NAMES[entry])
    return tuple(fields)


@functools.lru_cache(maxsize=None)
def system_thermo_fields():
    """The columns of system.lmp's progress lines (read once, when the first line comes)."""
    with open(os.path.join(paths.deck_dir(), "system.lmp")) as deck:
        return thermo_fields(deck.read())


def parse_thermo(line):
    """A progress line of system.lmp's thermo_style, as a dict, or None."""
    parts = line.split()
    fields = system_thermo_fields()
    if len(parts) != len(fields):
        return None
    try:
        values = [float(p) for p in parts]
    except ValueError:
        return None
    return dict(zip(fields, values))


def describe_thermo(values):
    return (f"step {int(values['step'])}: P {values['P']:.3g} Pa, phi {values['phi']:.5f}, z {values['z']:.2f}, "
            f"far from equilibrium by: stress {values['stress_error']:.1e}, force {values['force']:.1e}, "
            f"energy {values['energy']:.1e}")


def duration(seconds):
    """A time left in words: '2 min', '3.5 h'."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    return f"{seconds / 60:.0f} min" if seconds < 5400 else f"{seconds / 3600:.1f} h"


class Progress:
    """Prints one line per event, prefixed by the job, from several threads."""

    def __init__(self, stream=sys.stdout, quiet_thermo=False):
        self.stream = stream
        self.quiet_thermo = quiet_thermo
        self.lock = threading.Lock()
        self.start = time.time()
        self.total = self.done = self.done_before = 0

    def expect(self, total, done=0):
        """The run records `total` isotropic states, `done` of them there already: each STATE line of
        the others then says which it is, "state k of N", and the time left at the rate so far."""
        with self.lock:
            self.total, self.done, self.done_before, self.counting_since = total, done, done, time.time()

    def state_note(self, line):
        """' [state k of N, about T left]' for a STATE line of an isotropic state when the total is known."""
        words = line.split()
        with self.lock:
            if not self.total or len(words) < 2 or not STEM.match(words[1]):
                return ""
            self.done = min(self.done + 1, self.total)
            per_state = (time.time() - self.counting_since) / max(self.done - self.done_before, 1)
            return f" [state {self.done} of {self.total}, about {duration(per_state * (self.total - self.done))} left]"

    def say(self, job, text):
        with self.lock:
            elapsed = time.time() - self.start
            self.stream.write(f"[{elapsed:7.0f} s] {job:>8}: {text}\n")
            self.stream.flush()

    def line(self, job, line):
        """One line of LAMMPS's screen output."""
        if line.startswith("WARNING: New thermo_style"):
            return    # protocol C changes the progress line and back
        if line.startswith(("STATE ", "LEVEL ", "WARNING", "ERROR", "ASSEMBLED", "RESUMED", "CYCLE DONE")):
            self.say(job, line.strip() + (self.state_note(line) if line.startswith("STATE ") else ""))
            return
        values = parse_thermo(line)
        if values is not None and not self.quiet_thermo:
            self.say(job, describe_thermo(values))
