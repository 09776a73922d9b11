"""Typed command-line options: every value is checked before anything is computed or allocated.

Each factory returns an ``argparse`` ``type=`` callable; a bad value ends as
``flexdyn CMD: error: argument --NAME: ...`` on one line with exit code 2
(see :class:`OneLineParser`). Limits are generous for real work and keep a typo
(``--duration 1e20``) from asking for more memory or time than the machine has.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import NoReturn

__all__ = ["OneLineParser", "count", "finite", "seed"]


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line on stderr (exit code 2)."""

    def error(self, message: str) -> NoReturn:
        text = " ".join(message.split())
        sys.stderr.write(f"{self.prog}: error: {text} (see {self.prog} --help)\n")
        raise SystemExit(2)


def finite(
    lo: float = -math.inf, hi: float = math.inf, *, lo_open: bool = False
) -> Callable[[str], float]:
    """A finite float in ``[lo, hi]`` (``(lo, hi]`` with ``lo_open``)."""

    def parse(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(x):
            raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
        if x < lo or (lo_open and x == lo) or x > hi:
            left = "(" if lo_open else "["
            raise argparse.ArgumentTypeError(f"{text!r}: must lie in {left}{lo:g}, {hi:g}]")
        return x

    return parse


def count(lo: int = 1, hi: int = 10**6) -> Callable[[str], int]:
    """A whole number in ``[lo, hi]``."""

    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if not lo <= n <= hi:
            raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number from {lo} to {hi}")
        return n

    return parse


def seed(text: str) -> int:
    """A random seed: a whole number from 0 to 2**63 - 1."""
    return count(0, 2**63 - 1)(text)
