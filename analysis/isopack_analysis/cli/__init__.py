# SPDX-License-Identifier: GPL-2.0-only
"""The console command `isopack-analysis` and its subcommands."""
