# SPDX-License-Identifier: GPL-2.0-only
"""Physics from states: paper II's quantities (metrics, rattlers, backbone, order, moduli, cycles, curves, fabric, stress paths, structure)."""
