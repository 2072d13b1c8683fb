"""One self-contained HTML report of an analysis, with an animated stick figure.

:func:`write_report` writes ``report.html`` into a folder: the trial, the settings used, the
data notes and the model; the paper's checks with pass or fail; the paper's Fig. 1 (stick
figures) and Fig. 2 (power) and the ground-reaction figure of :mod:`inducedgait.plots`, each
with a sentence on how to read it (with ``--uncertainty`` also their bands, the trunk's
acceleration with its bands and the sensitivity table); and an animated stick figure
(plain JavaScript on a ``<canvas>``) whose arrows show the CoM accelerations of a source chosen
in a menu. Everything is inside the one file: figures as base64 PNG, the animation's numbers as
JSON, script and style inline; it opens from disk with no network. Every figure is also written
beside it as PNG (``figure_format="svg"`` or ``"both"`` for the vector SVG).

* :mod:`~inducedgait.report.page`: :func:`write_report`, the page and its files.
* :mod:`~inducedgait.report.render`: the figures drawn into their files, each once per format,
  in several processes where asked.
* :mod:`~inducedgait.report.summary`: the trial, its settings, notes and model; the checks.
* :mod:`~inducedgait.report.uncertainty`: with ``--uncertainty``, what the bands are and the
  sensitivity table.
* :mod:`~inducedgait.report.animation`: :func:`animation_data` and the animation's section,
  whose script is the package file ``animation.js``.
* ``report.css``: the page's style sheet, a package file.

This package imports matplotlib; ``import inducedgait`` does not import it.
"""

from .animation import animation_data
from .page import write_report

__all__ = ["animation_data", "write_report"]
