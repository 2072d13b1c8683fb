"""Reading a file: regular files only, every OS and decoding failure as one clear error."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ..errors import InducedGaitError, InputError

__all__ = ["read_bytes", "read_text", "require_regular"]

#: What a file that is not a regular one is, by its ``stat`` test.
_SPECIAL = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a named pipe"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
)


def require_regular(
    path: str | os.PathLike[str], *, kind: str, error: type[InducedGaitError] = InputError
) -> None:
    """Refuse a path that exists but is not a regular file (a folder, pipe, socket, device).

    A named pipe or a device would block or never end when read; nothing is opened here (the
    test is on ``os.stat``, which follows symbolic links).

    Parameters
    ----------
    path : str or path-like
        The file.
    kind : str
        What the file should be, for messages: ``"CSV"``, ``"C3D"``, ``"trial"``.
    error : type, default InputError
        The error to raise, with ``file=str(path)``.

    Raises
    ------
    InducedGaitError
        Of type ``error``, naming what the path is.

    Notes
    -----
    A missing path passes: the reader that opens it says so in its own words.

    Examples
    --------
    >>> require_regular("/dev/null", kind="CSV")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: /dev/null: is a character device, not a CSV file (only ...
    >>> require_regular("no/such/walk.csv", kind="CSV")
    """
    try:
        mode = os.stat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):
        return
    except OSError as err:
        raise error(f"cannot read: {err.strerror or err}", file=str(path)) from err
    if stat.S_ISREG(mode):
        return
    what = next((text for test, text in _SPECIAL if test(mode)), "not a regular file")
    why = "" if stat.S_ISDIR(mode) else " (only regular files are read)"
    raise error(f"is {what}, not a {kind} file{why}", file=str(path))


def read_bytes(
    path: str | os.PathLike[str], *, kind: str, error: type[InducedGaitError] = InputError
) -> bytes:
    """The bytes of a regular file, every failure to read it as one clear error.

    Parameters
    ----------
    path : str or path-like
        The file.
    kind : str
        What the file should be, for messages: ``"CSV"``, ``"C3D"``.
    error : type, default InputError
        The error to raise, with ``file=str(path)``.

    Returns
    -------
    bytes
        The file's contents.

    Raises
    ------
    InducedGaitError
        Of type ``error``, if the file is missing, not a regular file or not readable.

    Examples
    --------
    >>> read_bytes("no/such/walk.c3d", kind="C3D")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.c3d: no such file
    """
    name = str(path)
    require_regular(path, kind=kind, error=error)
    try:
        return Path(path).read_bytes()
    except FileNotFoundError as err:
        raise error("no such file", file=name) from err
    except IsADirectoryError as err:
        raise error(f"is a folder, not a {kind} file", file=name) from err
    except PermissionError as err:
        raise error("permission denied", file=name) from err
    except OSError as err:
        raise error(f"cannot read: {err.strerror or err}", file=name) from err


def read_text(
    path: str | os.PathLike[str],
    *,
    kind: str,
    error: type[InducedGaitError] = InputError,
    latin1: bool = False,
) -> str:
    """The UTF-8 text of a file (a byte-order mark is dropped).

    Parameters
    ----------
    path : str or path-like
        The file.
    kind : str
        What the file should be, for messages: ``"CSV"``, ``"TOML"``.
    error : type, default InputError
        The error to raise, with ``file=str(path)``.
    latin1 : bool, default False
        Read a file that is not UTF-8 as Latin-1 instead of refusing it (some motion-capture
        software writes its text files so).

    Returns
    -------
    str
        The file's text.

    Raises
    ------
    InducedGaitError
        Of type ``error``, if the file is missing, a folder, not readable or not UTF-8.

    Examples
    --------
    >>> read_text("no/such/walk.csv", kind="CSV")
    Traceback (most recent call last):
    ...
    inducedgait.errors.InputError: no/such/walk.csv: no such file
    """
    data = read_bytes(path, kind=kind, error=error)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        if latin1:
            return data.decode("latin-1")
        raise error(
            f"not UTF-8 text (byte 0x{data[err.start]:02x} at byte offset {err.start}); "
            f"save it as UTF-8 {kind}",
            file=str(path),
        ) from err
