"""The shared style of the figures and the report; matplotlib stays inside plots/ and report/."""

import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "inducedgait"
#: The rooms that draw: importing them may import matplotlib.
DRAWING_ROOMS = {"plots", "report"}


def test_only_the_drawing_rooms_import_matplotlib():
    # Every other module, imported together in a fresh interpreter, leaves matplotlib unloaded:
    # it is imported when a figure is made (cli and batch import the report inside functions).
    modules = sorted(
        ".".join(("inducedgait", *p.relative_to(PACKAGE).with_suffix("").parts)).removesuffix(
            ".__init__"
        )
        for p in PACKAGE.rglob("*.py")
        if p.relative_to(PACKAGE).parts[0] not in DRAWING_ROOMS
    )
    code = (
        f"import sys\nfor name in {modules!r}:\n    __import__(name)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib' "
        "or m.startswith(('inducedgait.plots', 'inducedgait.report'))))"
    )
    output = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert len(modules) > 30, modules
    assert output == "[]"


def contrast_on_white(color: str) -> float:
    """WCAG 2.1 contrast ratio of a colour against white (relative luminance of sRGB)."""
    channels = [int(color[i : i + 2], 16) / 255 for i in (1, 3, 5)]
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in channels]
    luminance = 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2]
    return 1.05 / (luminance + 0.05)


def test_every_source_colour_and_both_legs_stand_out_on_the_white_page():
    from inducedgait.plots.style import SIDE_COLORS, source_colors

    # the sources every analysis has, and more muscles than any palette has colours
    names = ["gravity", "velocity", "ankle", "knee", "hip", "contralateral", "total"]
    names += [f"muscle_{i}" for i in range(24)]
    colors = source_colors(names)
    low = {name: round(contrast_on_white(c), 2) for name, c in colors.items()}
    low = {name: ratio for name, ratio in low.items() if ratio < 3.0}  # WCAG: graphics 3:1
    assert low == {}
    assert all(contrast_on_white(c) >= 3.0 for c in SIDE_COLORS.values())
    # the gait-lab convention stays: left red, right blue
    left, right = (
        [int(SIDE_COLORS[s][i : i + 2], 16) for i in (1, 3, 5)] for s in ("left", "right")
    )
    assert left[0] > left[2] and right[2] > right[0]
    # no two sources share a colour until the palette of the others comes round again
    distinct = list(colors.values())[: 7 + 9]
    assert len(set(distinct)) == len(distinct)
    # the formula: black on white is 21:1, white on white 1:1, #767676 the 4.5:1 grey
    assert round(contrast_on_white("#000000"), 6) == 21.0
    assert contrast_on_white("#FFFFFF") == 1.0
    assert round(contrast_on_white("#767676"), 2) == 4.54
