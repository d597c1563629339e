# SPDX-License-Identifier: GPL-2.0-only
"""python3 -m isopack_analysis COMMAND ...: the console command isopack-analysis without installing it."""
import sys

from .cli.main import main

sys.exit(main())
