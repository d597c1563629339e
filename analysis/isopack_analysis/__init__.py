# SPDX-License-Identifier: GPL-2.0-only
"""Post-processing of IsoPack runs: paper II's quantities, tables, figures and a report.

Reads what the decks write (doc/data-formats.md) and recomputes every quantity of
doc/model.md section 6 from the grain and contact dumps. See doc/analysis.md.
"""


class AnalysisError(Exception):
    """Bad input (missing file, missing column, empty run): reported as one line, exit status 2."""
