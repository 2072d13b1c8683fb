"""The command-line flags, made from :class:`~inducedgait.core.options.Options`.

Every option of an analysis becomes one flag (``body_mass`` → ``--body-mass KG``) of every
command it applies to (:data:`~inducedgait.core.options.NOT_APPLICABLE` says which not and
why), with its help, unit and default from the option's metadata; :func:`options_from` turns the
parsed flags back into :class:`Options`. This module imports only the standard library and the
options, so that ``--help`` starts at once.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import Field
from typing import Any, NoReturn

from ..core.options import DEFAULTS, Options, flag, option_fields

__all__ = [
    "GROUPS",
    "add_options",
    "argument_type",
    "help_without_default",
    "options_from",
]

#: Headings of the option groups in ``--help``.
GROUPS = {
    "reading": "C3D and TRC files",
    "body": "body model (give one)",
    "signal": "signal processing",
    "interval": "interval",
    "analysis": "analysis",
}


class Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line, and whose values may start with ``-``.

    ``--opt value`` and ``--opt=value`` both work for every option, also where the value
    starts with a minus sign (``--progression -x``, ``--belt-speed -1.1``): a flag that takes
    one value takes the next word as it, unless that word is one of the parser's own flags.

    Parameters
    ----------
    *args, **kwargs
        As :class:`argparse.ArgumentParser`.

    Examples
    --------
    >>> parser = Parser(prog="inducedgait")
    >>> _ = parser.add_argument("--progression")
    >>> parser.parse_args(["--progression", "-x"]).progression
    '-x'
    >>> parser.parse_args(["--what"])
    Traceback (most recent call last):
    ...
    SystemExit: 2
    """

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"error: {message} (see {self.prog} --help)\n")

    def parse_known_args(self, args=None, namespace=None):
        words = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(self._values_joined(words), namespace)

    def _values_joined(self, words: list[str]) -> list[str]:
        """``--opt -x`` as ``--opt=-x`` where ``--opt`` takes one value and ``-x`` is no flag."""
        joined: list[str] = []
        i = 0
        while i < len(words):
            word = words[i]
            action = self._option_string_actions.get(word)
            takes_one = action is not None and action.nargs is None and bool(action.option_strings)
            if (
                takes_one
                and word.startswith("--")
                and i + 1 < len(words)
                and words[i + 1].startswith("-")
                and words[i + 1] != "--"
                and words[i + 1].split("=")[0] not in self._option_string_actions
            ):
                joined.append(f"{word}={words[i + 1]}")
                i += 2
                continue
            joined.append(word)
            i += 1
        return joined


def argument_type(parse: Callable[[str], Any]) -> Callable[[str], Any]:
    """An argparse type from an option's parser: its ValueError becomes a usage error.

    Parameters
    ----------
    parse : callable
        Text -> value, raising ValueError.

    Returns
    -------
    callable
        The same, raising :class:`argparse.ArgumentTypeError` with the message.

    Examples
    --------
    >>> argument_type(Options.option("cutoff").parse)("none") is None
    True
    """

    def convert(text: str) -> Any:
        try:
            return parse(text)
        except ValueError as error:
            raise argparse.ArgumentTypeError(str(error)) from None

    # argparse names the type in some messages.
    convert.__name__ = getattr(parse, "__name__", "value")
    return convert


def _help(option_field: Field) -> str:
    """An option's help: its sentence, then its default and unit where the sentence lacks them.

    An option whose default is "not given" says what that means in its own sentence
    (``default: detected``); the tests check that every option's help names its default.
    """
    option = option_field.metadata["option"]
    default = DEFAULTS.as_text()[option_field.name]
    if isinstance(option_field.default, bool) or "default:" in option.help:
        default = ""  # a flag, or a sentence that says its default itself
    # A pure number (unit "1") shows its default bare.
    unit = f" {option.unit}" if option.unit and option.unit != "1" else ""
    if default:
        shown = f" (default {default}{unit})"
    else:
        shown = f" (in {option.unit})" if option.unit else ""
    if option.const is not None:
        shown += f" (the flag alone: {option.const})"
    # argparse formats help with %: a literal percent sign is written twice.
    return (option.help + shown).replace("%", "%%")


def help_without_default(name: str) -> str:
    """An option's help sentence without its default, for a command whose default differs.

    Parameters
    ----------
    name : str
        The option's field name.

    Returns
    -------
    str
        As argparse shows it (``%`` doubled), with the unit where the option has one.

    Examples
    --------
    >>> help_without_default("side")
    'the leg to read from a C3D or TRC file'
    """
    option = Options.option(name)
    unit = f" (in {option.unit})" if option.unit else ""
    return (option.help + unit).replace("%", "%%")


def add_options(parser: argparse.ArgumentParser, command: str) -> None:
    """Add the flags of every option that ``command`` takes, grouped as :data:`GROUPS`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    command : str
        One of :data:`~inducedgait.core.options.COMMANDS`.

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> add_options(parser, "inverse")
    >>> options = options_from(parser.parse_args(["--body-mass", "70", "--cutoff", "none"]))
    >>> options.body_mass, options.cutoff
    (70.0, None)
    """
    groups: dict[str, Any] = {}
    for option_field in option_fields(command):
        option = option_field.metadata["option"]
        if option.group not in groups:
            group = parser.add_argument_group(GROUPS[option.group])
            # A model file or a body mass, not both.
            groups[option.group] = (
                group.add_mutually_exclusive_group() if option.group == "body" else group
            )
        target = groups[option.group]
        if isinstance(option_field.default, bool):
            target.add_argument(
                flag(option_field.name), action="store_true", help=_help(option_field)
            )
            continue
        # An option with a const may be given bare (``--uncertainty``) or with a value.
        optional = {} if option.const is None else {"nargs": "?", "const": option.const}
        target.add_argument(
            flag(option_field.name),
            metavar=option.metavar,
            type=argument_type(option.parse),
            default=getattr(DEFAULTS, option_field.name),
            help=_help(option_field),
            **optional,
        )


def options_from(arguments: argparse.Namespace) -> Options:
    """The :class:`Options` of parsed flags (those a command lacks keep their defaults).

    Parameters
    ----------
    arguments : argparse.Namespace
        From a parser with :func:`add_options`.

    Returns
    -------
    Options
        The parsed options.

    Raises
    ------
    InputError
        If the values do not go together (e.g. a model and a body mass).

    Examples
    --------
    >>> parser = argparse.ArgumentParser()
    >>> add_options(parser, "analyze")
    >>> options_from(parser.parse_args(["--contact", "mtp"])).contact.name
    'mtp'
    """
    given = vars(arguments)
    return Options(**{f.name: given[f.name] for f in option_fields() if f.name in given})
