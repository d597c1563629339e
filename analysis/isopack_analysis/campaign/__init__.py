# SPDX-License-Identifier: GPL-2.0-only
"""Running studies: jobs and their decks, launching LAMMPS, the run record and lock, progress lines, the drivers (demo, study, sweep) and dataset export."""
