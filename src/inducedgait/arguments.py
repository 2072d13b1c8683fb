"""Argument types shared by the command lines (``cli.py`` and ``batch.py``)."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

__all__ = ["cutoff", "number_of", "positive_whole"]


def number_of(kind: str, accept: Callable[[float], bool]) -> Callable[[str], float]:
    """An argparse type: a finite number that ``accept`` takes, else a one-line error.

    Parameters
    ----------
    kind : str
        What is expected, for the message, e.g. ``"a positive number"``.
    accept : callable
        Whether a finite value is allowed.

    Returns
    -------
    callable
        ``str -> float``, raising :class:`argparse.ArgumentTypeError`.

    Examples
    --------
    >>> number_of("a number >= 1", lambda value: value >= 1)("2.5")
    2.5
    """

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}") from None
        if not (math.isfinite(value) and accept(value)):
            raise argparse.ArgumentTypeError(f"expected {kind}, got {text!r}")
        return value

    return parse


# Types made by number_of (documented there), used by both command lines.
positive = number_of("a positive number", lambda value: value > 0)
non_negative = number_of("a number >= 0", lambda value: value >= 0)
finite = number_of("a finite number", lambda value: True)


def cutoff(text: str) -> float | None:
    """A low-pass cutoff in Hz, or ``none`` for no filtering.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    float or None
        Units: Hz.

    Examples
    --------
    >>> cutoff("6"), cutoff("none")
    (6.0, None)
    """
    if text.strip().lower() == "none":
        return None
    return number_of("a positive frequency in Hz or 'none'", lambda value: value > 0)(text)


def positive_whole(text: str) -> int:
    """A whole number of at least 1 (e.g. a number of workers).

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    int
        The number.

    Examples
    --------
    >>> positive_whole("2")
    2
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive whole number, got {text!r}")
    return value
