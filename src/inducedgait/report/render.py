"""The report's figures drawn into their files: each figure once per format, in parallel.

Drawing the figures is most of a report's time (matplotlib lays out and draws every tick label
and title glyph by glyph), so each figure is drawn once for each file asked of it and no more:
by default a PNG alone (:data:`~inducedgait.core.options.FIGURE_FORMAT`), the vector SVG on
request (``--figure-format svg`` or ``both``). The PNG is written by Pillow from the drawn
pixels: RGB where the figure is opaque (every figure of the report is), at zlib's fastest
level, the same pixels as ``savefig(format="png", dpi=100)`` in about half the encoding time
and a smaller file.

:func:`render_all` draws a list of figures, in ``jobs`` processes where that is more than one:
forked copies of this process and this one each take the next figure not yet taken (each
makes and draws it from the results it already holds; nothing is sent to a worker), and each
worker sends its files back through a pipe. A worker that fails for any reason (a fault, a
signal, no fork on this system, no answer long after the last figure was taken) leaves what it
took to be drawn here, as with one process, so that the outcome, an error included, is that of
one process.
"""

from __future__ import annotations

import io
import os
import pickle
import select
import signal
import struct
import time
import warnings
from collections.abc import Callable, Sequence

import numpy as np

from ..core.options import FIGURE_FORMAT, FIGURE_FORMATS
from ..errors import InducedGaitError, InputError

__all__ = ["DPI", "figure_formats", "render", "render_all", "report_jobs"]

#: Resolution of the PNG figures, embedded and beside the report. Units: dots per inch.
DPI = 100
#: zlib's level for the PNG files: its fastest, whose RGB files are smaller than matplotlib's
#: RGBA ones at level 6.
_PNG_LEVEL = 1
#: The most processes a report draws its figures in (a report has 5 to 16 figures).
MAX_JOBS = 4
#: A figure's number in the queue of :func:`render_all`.
_TOKEN = struct.Struct("<I")
#: A worker not done this long (or ten times this process's own share) after this process
#: finished its share is taken as stuck: ended, its share drawn here. Units: s.
_LATE = 60.0

#: A figure drawn: file suffix -> bytes; or the message why it could not be drawn.
Drawn = dict[str, bytes] | str


def figure_formats(figure_format: str = FIGURE_FORMAT) -> tuple[str, ...]:
    """The files a report writes of each figure, by their suffixes.

    Parameters
    ----------
    figure_format : {"png", "svg", "both"}, default "png"
        One of :data:`~inducedgait.core.options.FIGURE_FORMATS`.

    Returns
    -------
    tuple of str
        ``("png",)``, ``("svg",)`` or ``("png", "svg")``; the first is shown in the page.

    Raises
    ------
    InputError
        On another format.

    Examples
    --------
    >>> figure_formats("both")
    ('png', 'svg')
    """
    if figure_format not in FIGURE_FORMATS:
        raise InputError(
            f"figure format must be one of {', '.join(FIGURE_FORMATS)}, got {figure_format!r}"
        )
    return ("png", "svg") if figure_format == "both" else (figure_format,)


def render(figure, formats: Sequence[str] = ("png",)) -> dict[str, bytes]:
    """A figure's files, each format drawn once; the layout of the first kept for the others.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        A figure of :mod:`inducedgait.plots`.
    formats : sequence of {"png", "svg"}, default ("png",)
        The files to make.

    Returns
    -------
    dict of str to bytes
        Suffix -> the file's bytes: PNG at :data:`DPI` dots per inch, SVG without a date (the
        same figure, the same bytes).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> figure = Figure(figsize=(2, 1))
    >>> files = render(figure, ("png", "svg"))
    >>> files["png"][:4], files["svg"].startswith(b"<?xml")
    (b'\\x89PNG', True)
    """
    files = {}
    for kind in formats:
        if kind == "png":
            files[kind] = _png(figure)
        else:
            buffer = io.BytesIO()
            figure.savefig(buffer, format="svg", metadata={"Date": None})
            files[kind] = buffer.getvalue()
        figure.set_layout_engine("none")  # the next format keeps the positions found
    return files


def _png(figure) -> bytes:
    """The figure drawn at :data:`DPI`, as PNG: the pixels of ``savefig(format="png")``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    figure.set_dpi(DPI)
    canvas = FigureCanvasAgg(figure)
    canvas.draw()
    pixels = np.asarray(canvas.buffer_rgba())
    opaque = bool((pixels[..., 3] == 255).all())
    image = Image.fromarray(np.ascontiguousarray(pixels[..., :3]) if opaque else pixels)
    buffer = io.BytesIO()
    image.save(buffer, format="png", compress_level=_PNG_LEVEL, dpi=(DPI, DPI))
    return buffer.getvalue()


def _drawn(make: Callable, formats: Sequence[str]) -> Drawn:
    """One figure made and drawn; where it cannot be drawn, the message why."""
    try:
        return render(make(), formats)
    except InducedGaitError as error:  # its place in the page says why; the rest is drawn
        return str(error)


def report_jobs() -> int:
    """How many processes a report from the command line draws its figures in.

    Returns
    -------
    int
        The processors this process may run on, at most :data:`MAX_JOBS`; 1 where the
        system cannot fork.

    Examples
    --------
    >>> 1 <= report_jobs() <= MAX_JOBS
    True
    """
    if not hasattr(os, "fork") or not hasattr(os, "sched_getaffinity"):
        return 1
    return max(1, min(MAX_JOBS, len(os.sched_getaffinity(0))))


def render_all(
    makers: Sequence[Callable], formats: Sequence[str] = ("png",), *, jobs: int = 1
) -> list[Drawn]:
    """Make and draw figures, in ``jobs`` processes: the same as one, only sooner.

    Parameters
    ----------
    makers : sequence of callable
        Each makes one figure (raising :class:`~inducedgait.errors.InducedGaitError` where it
        cannot).
    formats : sequence of {"png", "svg"}, default ("png",)
        The files of each figure.
    jobs : int, default 1
        Processes to draw in: this one and ``jobs - 1`` forked copies of it, each taking the
        next figure not yet taken until none is left.

    Returns
    -------
    list
        Per maker, in order: its files (suffix -> bytes, as :func:`render`) or the message
        why it could not be drawn.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> drawn = render_all([lambda: Figure(figsize=(2, 1))] * 3, jobs=2)
    >>> [sorted(files) for files in drawn]
    [['png'], ['png'], ['png']]
    """
    jobs = max(1, min(jobs, len(makers)))
    if jobs == 1 or not hasattr(os, "fork"):
        return [_drawn(make, formats) for make in makers]
    # The figures' numbers in a pipe that every process takes the next one from, so that none
    # waits for another that drew the heavier figures (the power figure is five of the others).
    queue, fill = os.pipe()
    os.write(fill, b"".join(_TOKEN.pack(index) for index in range(len(makers))))
    os.close(fill)
    workers: list[_Worker] = []
    drawn: dict[int, Drawn] = {}
    try:
        workers = [worker for _ in range(jobs - 1) if (worker := _fork(makers, queue, formats))]
        started = time.monotonic()
        drawn |= _draw_queued(makers, queue, formats)
        # The workers are each at their last figure: ten times this long means one is stuck.
        deadline = time.monotonic() + max(_LATE, 10 * (time.monotonic() - started))
        for worker in workers:
            drawn |= worker.collect(deadline) or {}
        for index in set(range(len(makers))) - set(drawn):  # a worker's that failed
            drawn[index] = _drawn(makers[index], formats)
    finally:
        os.close(queue)
        for worker in workers:
            worker.stop()
    return [drawn[index] for index in range(len(makers))]


def _draw_queued(makers, queue: int, formats) -> dict[int, Drawn]:
    """Draw the figures whose numbers this process takes from ``queue``, until it is empty."""
    drawn = {}
    # A read takes one whole token: all were written before the first read, and a pipe's
    # reads do not interleave.
    while token := os.read(queue, _TOKEN.size):
        (index,) = _TOKEN.unpack(token)
        drawn[index] = _drawn(makers[index], formats)
    return drawn


class _Worker:
    """A forked copy of this process drawing its share: its pid and the pipe to read."""

    def __init__(self, pid: int, pipe: int) -> None:
        self.pid: int | None = pid
        self.pipe: int | None = pipe

    def collect(self, deadline: float) -> dict[int, Drawn] | None:
        """What it drew, or None where it failed or is not done by ``deadline`` (monotonic s).

        A worker that is late (stuck, say, on a lock that another thread held when it was
        forked) is ended; either way it is reaped.
        """
        chunks = []
        while True:
            wait = deadline - time.monotonic()
            if wait <= 0 or not select.select([self.pipe], [], [], wait)[0]:
                self.stop()
                return None
            chunk = os.read(self.pipe, 1 << 20)
            if not chunk:
                break
            chunks.append(chunk)
        os.close(self.pipe)
        self.pipe = None
        _, status = os.waitpid(self.pid, 0)
        self.pid = None
        data = b"".join(chunks)
        return pickle.loads(data) if status == 0 and data else None

    def stop(self) -> None:
        """End it where it still runs (after an error here) and reap it."""
        if self.pipe is not None:
            os.close(self.pipe)
            self.pipe = None
        if self.pid is not None:
            os.kill(self.pid, signal.SIGKILL)
            os.waitpid(self.pid, 0)
            self.pid = None


def _fork(makers, queue: int, formats) -> _Worker | None:
    """A forked copy of this process drawing from ``queue``; None where it cannot be forked."""
    read, write = os.pipe()
    try:
        with warnings.catch_warnings():  # Python 3.12+ warns of a fork with threads about
            warnings.simplefilter("ignore", DeprecationWarning)
            pid = os.fork()
    except OSError:
        os.close(read)
        os.close(write)
        return None
    if pid:
        os.close(write)
        return _Worker(pid, read)
    # The copy: draw its share, send it, and leave without running any of the caller's code.
    status = 1
    try:
        os.close(read)  # a Ctrl-C (KeyboardInterrupt) ends it below; the caller says so
        answer = pickle.dumps(_draw_queued(makers, queue, formats))
        with os.fdopen(write, "wb") as pipe:
            pipe.write(answer)
        status = 0
    finally:
        os._exit(status)
