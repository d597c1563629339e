# SPDX-License-Identifier: GPL-2.0-only
"""Tables, figures and report.md from measured quantities; the one formatting table."""
