"""The combined dataset: every trial normalised to its gait cycles, in one ``combined.parquet``.

One tidy table, a row per trial × cycle × source × quantity × item × sample, with columns
``trial, normalised_over, cycle, cycle_percent, source, quantity, item, value``. Quantities are
those of the CSV files: ``ax, ay`` (m/s²), ``alpha`` (rad/s²), ``p_linear, p_angular`` (W) of
each segment and ``fx, fy`` (N) of each joint and ``ground`` (:data:`UNITS`). Each complete gait
cycle (heel strike to the next heel strike of the analysed foot) is resampled on 101 samples,
0 … 100 %, by linear interpolation (:func:`~inducedgait.core.events.normalise`); a trial without
a complete cycle (the squat of :func:`~inducedgait.example_trial`) is resampled over its whole
length instead, and ``normalised_over`` says ``whole trial`` there and in ``summary.csv``.

The heel strikes are the analysis's own (``result.attrs["heel_strikes"]``, found once by
:func:`~inducedgait.core.events.heel_strikes`), the same as ``analyze --normalise`` uses.

Each trial's part is made with its other outputs (:func:`normalised_table`) and written to its
folder as ``normalised.parquet`` (:func:`write_parquet`); :class:`CombinedDataset` appends the
parts while the batch runs, in the trials' order, and puts ``combined.parquet`` in place only
when the batch completes.
"""

from __future__ import annotations

import contextlib
import itertools
import json
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ...core.events import normalise
from ...io.writers import AtomicFile, write_atomic

if TYPE_CHECKING:
    import pyarrow as pa
    import xarray as xr

__all__ = [
    "N_SAMPLES",
    "UNITS",
    "CombinedDataset",
    "combined_available",
    "cycles_of",
    "normalised_table",
    "write_parquet",
]

#: Samples of a normalised cycle, 0 … 100 %.
N_SAMPLES = 101
#: Units of the combined dataset's quantities.
UNITS = {
    "ax": "m/s^2",
    "ay": "m/s^2",
    "alpha": "rad/s^2",
    "p_linear": "W",
    "p_angular": "W",
    "fx": "N",
    "fy": "N",
}
#: Dictionary-encode only the label columns (encoding the values costs time and saves nothing).
_LABELS = ["trial", "normalised_over", "source", "quantity", "item"]


#: What the batch says where it cannot write the combined dataset.
WITHOUT_PYARROW = (
    "combined.parquet not written: the combined dataset needs pyarrow (pip install "
    "'inducedgait[batch]'); each trial's tables are in its folder"
)


def combined_available() -> bool:
    """Whether pyarrow can be imported, so that the combined dataset can be written.

    Without it (``pip install .`` alone) a batch still analyses every trial and writes its
    tables and ``summary.csv``; only ``normalised.parquet`` and ``combined.parquet`` are left
    out (:data:`WITHOUT_PYARROW`).

    Returns
    -------
    bool
        True where ``import pyarrow.parquet`` works.

    Examples
    --------
    >>> combined_available()  # the test environment has it
    True
    """
    try:
        import pyarrow.parquet  # noqa: F401
    except ImportError:
        return False
    return True


def _cycles(result: xr.Dataset) -> tuple[list[tuple[float, float]], str]:
    """The spans resampled, heel strike to heel strike (s), or the whole trial; and which."""
    time_ = result["time"].values
    strikes = result.attrs["heel_strikes"]
    cycles = [(float(a), float(b)) for a, b in itertools.pairwise(strikes)]
    if not cycles:
        return [(float(time_[0]), float(time_[-1]))], "whole trial"
    return cycles, "gait cycle"


def cycles_of(result: xr.Dataset) -> tuple[int, str]:
    """The number of cycles :func:`normalised_table` resamples and what they span.

    Parameters
    ----------
    result : xarray.Dataset
        The trial's :func:`~inducedgait.analyze` result.

    Returns
    -------
    n_cycles : int
        The gait cycles; 1 when it is the whole trial.
    normalised_over : {"gait cycle", "whole trial"}
        What each cycle spans.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> cycles_of(analyze(example_trial(duration=2.0, rate=50.0), body_mass=70.0))
    (1, 'whole trial')
    """
    cycles, over = _cycles(result)
    return len(cycles), over


def normalised_table(result: xr.Dataset, trial: str) -> tuple[pa.Table, int, str]:
    """The trial's part of the combined dataset, its cycles and what they span.

    Parameters
    ----------
    result : xarray.Dataset
        The trial's :func:`~inducedgait.analyze` result.
    trial : str
        The trial's name in the ``trial`` column (its file's stem).

    Returns
    -------
    table : pyarrow.Table
        The rows of the combined dataset (module docstring), labels dictionary-encoded, the
        units in the schema's metadata (``units``, JSON).
    n_cycles : int
        The gait cycles resampled; 1 when it is the whole trial.
    normalised_over : {"gait cycle", "whole trial"}
        What each cycle spans.

    Examples
    --------
    >>> from inducedgait import analyze, example_trial
    >>> result = analyze(example_trial(duration=2.0, rate=50.0), body_mass=70.0)
    >>> table, n_cycles, over = normalised_table(result, "squat")
    >>> table.num_rows == N_SAMPLES * result.sizes["source"] * 28, n_cycles, over
    (True, 1, 'whole trial')
    """
    import pyarrow as pa

    time_ = result["time"].values
    cycles, over = _cycles(result)
    segments = [str(s) for s in result.segment.values]
    joints = [str(j) for j in result.joint.values]

    def frames_first(name: str, item: str) -> np.ndarray:
        return result[name].transpose("time", "source", item, ...).values

    acceleration = frames_first("acceleration", "segment")
    force = frames_first("reaction_force", "joint")
    blocks = [
        ("ax", acceleration[..., 0], segments),
        ("ay", acceleration[..., 1], segments),
        ("alpha", frames_first("angular_acceleration", "segment"), segments),
        ("p_linear", frames_first("power_linear", "segment"), segments),
        ("p_angular", frames_first("power_angular", "segment"), segments),
        ("fx", force[..., 0], joints),
        ("fy", force[..., 1], joints),
    ]
    values = np.concatenate([block for _, block, _ in blocks], axis=2)  # time, source, column
    quantities = list(UNITS)
    items = list(dict.fromkeys(segments + joints))
    quantity_code = np.concatenate(
        [np.full(len(names), quantities.index(q)) for q, _, names in blocks]
    )
    item_code = np.concatenate([[items.index(name) for name in names] for _, _, names in blocks])
    sources = [str(s) for s in result.source.values]
    n_source, n_column = values.shape[1:]
    per_cycle = n_source * n_column * N_SAMPLES
    parts = []
    for start, end in cycles:
        percent, resampled = normalise(time_, values, start, end, n_samples=N_SAMPLES)
        parts.append(resampled.transpose(1, 2, 0).ravel())  # source, column, sample
    n_rows = per_cycle * len(cycles)
    column = np.tile(np.repeat(np.arange(n_column), N_SAMPLES), n_source * len(cycles))

    def categories(codes: np.ndarray, names: list[str]) -> pa.DictionaryArray:
        return pa.DictionaryArray.from_arrays(
            pa.array(codes.astype(np.int32)), pa.array(names, pa.string())
        )

    table = pa.table(
        {
            "trial": categories(np.zeros(n_rows), [trial]),
            "normalised_over": categories(np.zeros(n_rows), [over]),
            "cycle": np.repeat(np.arange(len(cycles), dtype=np.int32), per_cycle),
            "cycle_percent": np.tile(percent, n_rows // N_SAMPLES),
            "source": categories(
                np.tile(np.repeat(np.arange(n_source), n_column * N_SAMPLES), len(cycles)),
                sources,
            ),
            "quantity": categories(quantity_code[column], quantities),
            "item": categories(item_code[column], items),
            "value": np.concatenate(parts),
        }
    )
    return table.replace_schema_metadata({"units": json.dumps(UNITS)}), len(cycles), over


def write_parquet(table: pa.Table, target: Path) -> None:
    """Write a trial's part of the combined dataset atomically (not flushed to the disk).

    Parameters
    ----------
    table : pyarrow.Table
        The part (:func:`normalised_table`).
    target : Path
        The file, ``normalised.parquet`` in the trial's folder; the folder must exist.

    Examples
    --------
    >>> import tempfile
    >>> import pyarrow as pa
    >>> import pyarrow.parquet as pq
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     write_parquet(pa.table({"value": [0.5]}), Path(folder) / "normalised.parquet")
    ...     back = pq.read_table(Path(folder) / "normalised.parquet")
    >>> back.column("value").to_pylist()
    [0.5]
    """
    import pyarrow.parquet as pq

    # No statistics: a trial's file is only read whole, into combined.parquet (3× faster).
    options = {"use_dictionary": _LABELS, "write_statistics": False}
    write_atomic(target, lambda handle: pq.write_table(table, handle, **options), durable=False)


class CombinedDataset:
    """``combined.parquet``, written while the batch runs.

    A trial's part is appended as soon as it and every trial before it (in the order given)
    have their rows in the summary, so the table keeps the trials' order and little is left
    to do when the last one finishes; the file is renamed into place by :meth:`close` only.

    Parameters
    ----------
    out : Path
        The batch's output folder, holding each trial's ``normalised.parquet`` in its folder.
    rows : sequence of dict or None
        The summary's rows in the trials' order, ``None`` for a trial not finished yet; read,
        not copied, by :meth:`append_ready` (the batch fills it in as trials finish).

    Examples
    --------
    >>> import tempfile
    >>> import pyarrow.parquet as pq
    >>> from inducedgait import analyze, example_trial
    >>> result = analyze(example_trial(duration=2.0, rate=50.0), body_mass=70.0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     (Path(folder) / "squat").mkdir()
    ...     part = normalised_table(result, "squat")[0]
    ...     write_parquet(part, Path(folder) / "squat" / "normalised.parquet")
    ...     rows = [None, {"trial": "bad", "status": "failed"}]
    ...     combined = CombinedDataset(Path(folder), rows)
    ...     rows[0] = {"trial": "squat", "status": "ok"}
    ...     combined.append_ready()
    ...     combined.close()
    ...     trials = pq.read_table(Path(folder) / "combined.parquet").column("trial").unique()
    >>> trials.to_pylist()
    ['squat']
    """

    def __init__(self, out: Path, rows: Sequence[dict | None]) -> None:
        self.out = out
        self.rows = rows
        self.next = 0
        self.file: AtomicFile | None = None
        self.writer = None

    def append_ready(self) -> None:
        """Append every part that is now next in order."""
        import pyarrow.parquet as pq

        while self.next < len(self.rows) and (done := self.rows[self.next]) is not None:
            self.next += 1
            if done["status"] != "ok":
                continue
            table = pq.read_table(self.out / done["trial"] / "normalised.parquet")
            if self.writer is None:
                # Committed by close() or discarded by abort().
                self.file = AtomicFile(self.out / "combined.parquet")
                # Statistics of the labels let readers skip row groups (one per trial).
                options = {"use_dictionary": _LABELS, "write_statistics": [*_LABELS, "cycle"]}
                self.writer = pq.ParquetWriter(self.file.handle, table.schema, **options)
            self.writer.write_table(table)

    def close(self) -> None:
        """Finish the file and rename it into place (all trials must have their rows)."""
        if self.writer is None:
            return
        self.writer.close()
        self.file.commit()

    def abort(self) -> None:
        """Drop the unfinished file."""
        if self.writer is not None:
            with contextlib.suppress(Exception):
                self.writer.close()
        if self.file is not None:
            self.file.discard()
