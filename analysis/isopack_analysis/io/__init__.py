# SPDX-License-Identifier: GPL-2.0-only
"""The files a run writes and the datasets hold: readers of summary.tsv, paths.tsv and the dumps, the state files' checks, a state as arrays, the datasets' tables."""
