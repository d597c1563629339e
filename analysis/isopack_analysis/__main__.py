# SPDX-License-Identifier: GPL-2.0-only
import sys

from .cli.report import main

sys.exit(main())
