# SPDX-License-Identifier: GPL-2.0-only
"""How numbers are printed: the one table of decimals of paper II's quantities (Table I, the landmarks, the
sweeps' tables, the comparisons), and 'mean ± sd' over samples."""
import numpy as np

from ..measure.cycles import sample_average

# decimals of each quantity as a fraction; in percent (PERCENT) two fewer: x0 0.052 is 5.2 %
DIGITS = {"phi": 4, "zstar": 3, "x0": 3, "Z2": 3, "M1": 3, "M2": 3}
PERCENT = {"x0"}
# decimals of a difference between runs (compare): finer, since differences are small
DIFFERENCE_DIGITS = dict(DIGITS, phi=5, x0=4, M1=4, M2=4, dphi=6, steps=0)


def format_average(mean, std, digits, scale=1.0):
    """'mean ± std' at `digits` decimals after multiplying by `scale`; the mean alone when std is None
    (or not finite), '-' without a mean."""
    if mean is None or not np.isfinite(mean):
        return "-"
    text = f"{mean * scale:.{digits}f}"
    return text + (f" ± {std * scale:.{digits}f}" if std is not None and np.isfinite(std) else "")


def format_samples(values, digits, scale=1.0):
    """The average over samples as the drivers print it: mean ± sd, the mean alone for one sample."""
    mean, std = sample_average(values)
    single = np.count_nonzero(np.isfinite(np.asarray(values, float))) == 1
    return format_average(mean, None if single else std, digits, scale)


def quantity_cell(column, mean, std, percent=True):
    """'mean ± std' of Table I's quantity `column` at its decimals, x0 in percent unless `percent` is False."""
    scale = 100.0 if percent and column in PERCENT else 1.0
    return format_average(mean, std, quantity_digits(column, percent), scale)


def quantity_samples(values, column, percent=True):
    """format_samples of Table I's quantity `column` at its decimals, x0 in percent unless `percent` is False."""
    scale = 100.0 if percent and column in PERCENT else 1.0
    return format_samples(values, quantity_digits(column, percent), scale)


def quantity_digits(column, percent=True):
    return DIGITS[column] - (2 if percent and column in PERCENT else 0)
