"""Exceptions raised by inducedgait.

Context travels in keyword fields (``file``, ``column``, ``frame``, ``key``) so that a message reads
``walk.csv: column knee_x, frame 212: NaN`` and callers can still inspect the parts.
"""

from __future__ import annotations

__all__ = ["InducedGaitError", "InputError", "ModelError", "SolveError"]


class InducedGaitError(Exception):
    """Base class of every error that inducedgait raises on purpose.

    Parameters
    ----------
    message : str
        What is wrong, in a few words.
    file, column : str, optional
        Where: the file and the trial-table column concerned.
    frame : int, optional
        The frame concerned, as the file numbers it (a C3D's frame number, a TRC's
        ``Frame#``, a table's data row from 0).
    key : str, optional
        The model-file key concerned, e.g. ``segments.foot.mass``.

    Examples
    --------
    >>> str(InducedGaitError("NaN", file="walk.csv", column="knee_x", frame=212))
    'walk.csv: column knee_x, frame 212: NaN'
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        column: str | None = None,
        frame: int | None = None,
        key: str | None = None,
    ) -> None:
        self.message = message
        self.file = file
        self.column = column
        self.frame = frame
        self.key = key
        super().__init__(str(self))

    def __str__(self) -> str:
        where = [f"column {self.column}"] if self.column is not None else []
        if self.key is not None:
            where.append(f"key {self.key}")
        if self.frame is not None:
            where.append(f"frame {self.frame}")
        parts = [self.file] if self.file is not None else []
        if where:
            parts.append(", ".join(where))
        return ": ".join([*parts, self.message])


class InputError(InducedGaitError, ValueError):
    """Bad input data or options: a missing column, a NaN, an impossible value.

    Parameters
    ----------
    message : str
        What is wrong.
    file, column : str, optional
        The file and column concerned.
    frame : int, optional
        The frame concerned, as the file numbers it (a C3D's frame number, a TRC's
        ``Frame#``, a table's data row from 0).
    key : str, optional
        The model-file key concerned.

    Examples
    --------
    >>> isinstance(InputError("x"), ValueError)
    True
    """


class ModelError(InputError):
    """A bad body model: a missing segment, an unknown key, a non-positive mass.

    Parameters
    ----------
    message : str
        What is wrong.
    file, column : str, optional
        The file and column concerned.
    frame : int, optional
        The frame concerned, as the file numbers it (a C3D's frame number, a TRC's
        ``Frame#``, a table's data row from 0).
    key : str, optional
        The model-file key concerned.

    Examples
    --------
    >>> str(ModelError("must be > 0", file="m.toml", key="segments.foot.mass"))
    'm.toml: key segments.foot.mass: must be > 0'
    """


class SolveError(InducedGaitError):
    """The equations of motion are singular at a frame (e.g. coincident points).

    Parameters
    ----------
    message : str
        What is wrong.
    file, column : str, optional
        The file and column concerned.
    frame : int, optional
        The frame concerned, as the file numbers it (a C3D's frame number, a TRC's
        ``Frame#``, a table's data row from 0).
    key : str, optional
        The model-file key concerned.

    Examples
    --------
    >>> str(SolveError("singular system", frame=3))
    'frame 3: singular system'
    """
