"""What counts as a number on the command line and in option values.

Python's ``float`` accepts more than an engineer types: ``0_0.05`` (digit grouping, read as
0.005), non-ASCII digits (``"٣"`` is 3.0), ``infinity`` and ``nan``. pitchroll takes only plain
ASCII decimals, optionally signed, with an optional exponent (``1e-3``, ``-2.5``, ``.5``,
``80``), and only finite values. Every numeric CLI option goes through :data:`NUMBER`
(a click type) or :func:`parse_number`, so that every command reads numbers the same way.
"""

from __future__ import annotations

import math
import re
from typing import Any

import click

from pitchroll.base.errors import OptionError

_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)


def parse_number(text: Any, what: str) -> float:
    """A finite ASCII decimal number, or an :class:`OptionError` naming `what`.

    Parameters
    ----------
    text : str or number
        The value as given.
    what : str
        The option or field, for the message (e.g. ``"--speed"``).

    Examples
    --------
    >>> parse_number(" 1e-3 ", "--beta"), parse_number(80, "--speed")
    (0.001, 80.0)
    """
    if isinstance(text, bool):
        raise OptionError(f"{what} must be a number, got {text!r}")
    if isinstance(text, (int, float)):
        value = float(text)
    else:
        raw = str(text).strip()
        if not _DECIMAL.fullmatch(raw):
            raise OptionError(
                f"{what} must be a plain decimal number (e.g. 80, 0.25, 1e-3), got {text!r}"
            )
        value = float(raw)
    if not math.isfinite(value):
        raise OptionError(f"{what} must be a finite number, got {text!r}")
    return value


class _Number(click.ParamType):
    """click's type for :func:`parse_number` (``type=NUMBER``)."""

    name = "number"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None
                ) -> float:
        where = f"--{param.name.replace('_', '-')}" if param is not None and param.name else "value"
        if param is not None and getattr(param, "opts", None):
            where = max(param.opts, key=len)
        try:
            return parse_number(value, where)
        except OptionError as exc:
            self.fail(str(exc).replace(f"{where} ", "", 1), param, ctx)


#: The click type of every numeric option.
NUMBER = _Number()


#: Most digits of a whole-number option (:class:`Count`) [-]: far beyond any range one has.
MAX_COUNT_DIGITS = 30


class Count(click.ParamType):
    """click's type of a whole number in ``[low, high]`` (``--workers N``, ``--threads N``):
    plain ASCII digits only, the range said in the option's help text, not as click's
    ``[x>=1]``."""

    name = "integer"

    def __init__(self, low: int = 1, high: int | None = None) -> None:
        self.low, self.high = low, high

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None
                ) -> int:
        if isinstance(value, int) and not isinstance(value, bool):
            number = value
        else:
            raw = str(value).strip()
            if not re.fullmatch(r"[+]?\d+", raw, re.ASCII):
                self.fail(f"must be a whole number, got {value!r}", param, ctx)
            digits = raw.lstrip("+").lstrip("0") or "0"
            if len(digits) > MAX_COUNT_DIGITS:  # Python converts at most 4300 digits
                self.fail(f"must be a whole number of at most {MAX_COUNT_DIGITS} digits, got "
                          f"{len(digits)} digits", param, ctx)
            number = int(digits)
        if number < self.low or (self.high is not None and number > self.high):
            allowed = (f"{self.low}-{self.high}" if self.high is not None
                       else f">= {self.low}")
            self.fail(f"must be {allowed}, got {value!r}", param, ctx)
        return number
