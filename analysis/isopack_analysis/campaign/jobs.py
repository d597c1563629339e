# SPDX-License-Identifier: GPL-2.0-only
"""What a job of a study is (one sample of one series), the decks it runs and the pressures of its
cycle: what the runner runs and the run record records (runner.py, runrecord.py), both standing on
this module and not on each other."""
import math
from dataclasses import dataclass, field

from ..reference import TABLE_I

# The fewest beads of a job: with fewer, the periodic cell is less than two diameters across at
# jamming (n pi a^3 / 6 / 0.64 < (2 a)^3), where a bead touches its own images and the assembly never
# reaches equilibrium. lammps-inputs/variables.tsv says the same (n, integer>=10).
MIN_BEADS = 10


@dataclass
class Job:
    """One sample of one series. `source` names the series whose assembled state it cycles (A0 and
    the short A cycles start from A's), or None when it assembles its own."""
    series: str
    sample: int
    protocol: str
    n: int
    seed: int
    pmax: float = 1e8
    mu: float = 0.3
    source: str = None
    extra: dict = field(default_factory=dict)    # more deck variables (both decks)
    cycle: bool = True
    path: str = None              # a stress path (triaxial, oedometric, shear) run instead of the cycle
    path_pressure: float = None   # its stress P; default the pressure of the start state

    @property
    def name(self):
        return f"{self.series}-{self.sample}"

    @property
    def pressure(self):
        return float(self.extra.get("P0", TABLE_I[self.protocol]["P"]))    # Table I's pressure

    def assembled_stem(self, series=None):
        return f"{series or self.series}-{self.sample}-00-assemble"

    @property
    def path_stress(self):
        return float(self.path_pressure if self.path_pressure is not None else self.pressure)


def set_path(jobs, path, pressure=None):
    """The jobs run the stress path `path` (at `pressure`, or their start state's) instead of the cycle."""
    for job in jobs:
        job.path = path
        job.path_pressure = pressure
        job.cycle = False


def protocol_seed(protocol, sample):
    """Independent gas for every protocol and sample (A0 and the short cycles share A's)."""
    return 1000 * sample + "ABCD".index(protocol) + 1


def job_decks(job):
    """The decks a job runs: assemble.lmp unless it starts from another series' state, then its stress
    path's deck (triaxial.lmp, ...) if it has one, else cycle.lmp unless it only assembles."""
    if job.path:
        second = [f"{job.path}.lmp"]
    else:
        second = ["cycle.lmp"] if job.cycle else []
    return ([] if job.source else ["assemble.lmp"]) + second


def recorded_states(job):
    """How many isotropic states a job records: its assembled state unless it starts from another series',
    then every level of its cycle after the first (the assembled one); a stress path's are not counted."""
    assembled = 0 if job.source else 1
    cycle = len(cycle_pressures(job.pressure, job.pmax)) - 1 if job.cycle and not job.path else 0
    return assembled + cycle


def cycle_pressures(p0, pmax):
    """The imposed pressures of a cycle, as cycle.lmp computes them."""
    up = round(2.0 * math.log10(pmax / p0))
    levels = [p0 * 10.0 ** (0.5 * k) for k in range(up + 1)]
    return levels + levels[-2::-1]
