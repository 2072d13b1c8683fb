"""The HTML report: self-contained, every figure inside, the animation's data, atomic, a browser."""

import base64
import fcntl
import html
import importlib.resources
import io
import json
import os
import re
import select
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from numpy.testing import assert_allclose

import inducedgait
import inducedgait.report.page as report_module
import inducedgait.report.render as render_module
from inducedgait import InputError
from inducedgait.plots import arrow_scale, source_colors
from inducedgait.report import animation_data, write_report

SOURCES = ["gravity", "knee", "total"]
FIGURES = ["grf_check", "stick", "power", "work", "grf"]


@pytest.fixture(scope="module")
def result():
    full = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0, muscles=None)
    # The squat's foot never leaves the ground, a stance the record cuts at both ends and so
    # not judged: one complete stance, 0.5–3.5 s, for the checks and the work per stance.
    full = full.assign(contact=full.contact & (full.time >= 0.5) & (full.time <= 3.5))
    # Three sources keep the rendering short; the notes and name test the escaping.
    return full.sel(source=SOURCES).assign_attrs(
        trial="walk <1> & run.csv", notes=["converted mm -> m", "filled 3 frames <gap>"]
    )


@pytest.fixture(scope="module")
def report(result, tmp_path_factory):
    folder = tmp_path_factory.mktemp("report") / "new" / "folder"
    path = write_report(result, folder)
    return path, path.read_text(encoding="utf-8")


def embedded_data(page):
    match = re.search(
        r'<script type="application/json" id="inducedgait-data">(.*?)</script>', page, re.S
    )
    return json.loads(match.group(1))


def test_report_is_one_self_contained_file(report):
    path, page = report
    assert path.name == "report.html" and page.startswith("<!DOCTYPE html>")
    references = re.findall(r"""\b(?:src|href)\s*=\s*["']?([^"'\s>]+)""", page)
    assert references, "the report refers to nothing: the figures are missing"
    for reference in references:
        assert not re.match(r"(?i)(https?:|//|ftp:|file:)", reference), reference
        # data: URIs inside the page, a figure file beside it, or a part of the page
        if reference.startswith("#"):
            assert f'id="{reference[1:]}"' in page, reference
            continue
        assert reference.startswith("data:image/png;base64,") or (path.parent / reference).is_file()
    assert "<link" not in page and "@import" not in page and "url(" not in page
    assert not re.search(r"<script[^>]*\bsrc=", page)


def test_script_and_style_sheet_are_the_package_files_inline(report):
    _, page = report
    package = importlib.resources.files("inducedgait.report")
    for name, element in (("animation.js", "script"), ("report.css", "style")):
        text = package.joinpath(name).read_text(encoding="utf-8")
        assert f"<{element}>\n{text}</{element}>" in page, name


def test_every_figure_is_embedded_and_written_beside_as_png(report):
    path, page = report
    files = sorted(p.name for p in path.parent.iterdir())
    assert files == sorted(["report.html", *(f"{f}.png" for f in FIGURES)])
    for name in FIGURES:
        png = (path.parent / f"{name}.png").read_bytes()
        assert base64.b64encode(png).decode("ascii") in page
        image = matplotlib.image.imread(io.BytesIO(png))
        assert image.shape[0] > 300 and image.shape[1] > 500
        assert float(image[..., :3].std()) > 0.05  # not a blank page
        assert f'id="figure-{name}"' in page
        assert f'<a href="{name}.png">' in page and f"{name}.svg" not in page
    assert page.count('<img alt="') == len(FIGURES)


@pytest.mark.parametrize("figure_format", ["svg", "both"])
def test_svg_on_request_is_the_same_figure_drawn_once_more(result, report, tmp_path, figure_format):
    path = write_report(result, tmp_path, figure_format=figure_format)
    page = path.read_text(encoding="utf-8")
    kinds = ["svg"] if figure_format == "svg" else ["png", "svg"]
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == sorted(["report.html", *(f"{f}.{k}" for f in FIGURES for k in kinds)])
    for name in FIGURES:
        svg = (tmp_path / f"{name}.svg").read_bytes()
        root = ElementTree.fromstring(svg)
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        # the page shows the PNG where there is one, else the vector figure itself
        shown = (tmp_path / f"{name}.png").read_bytes() if "png" in kinds else svg
        kind = "png" if "png" in kinds else "svg+xml"
        assert f"data:image/{kind};base64,{base64.b64encode(shown).decode('ascii')}" in page
        assert all(f'<a href="{name}.{k}">' in page for k in kinds)
    if "png" in kinds:  # the same pixels as the default report's
        for name in FIGURES:
            png = (tmp_path / f"{name}.png").read_bytes()
            assert png == (report[0].parent / f"{name}.png").read_bytes()
    with pytest.raises(InputError, match="figure format must be one of png, svg, both"):
        write_report(result, tmp_path / "x", figure_format="pdf")


def test_the_png_has_the_pixels_of_matplotlibs_own_png():
    from matplotlib.figure import Figure

    figure = Figure(figsize=(3, 2))
    figure.subplots().plot([0, 1, 3], [2, 0, 1], label="a line")
    figure.legend()
    ours = matplotlib.image.imread(io.BytesIO(render_module.render(figure)["png"]))
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=100)
    theirs = matplotlib.image.imread(io.BytesIO(buffer.getvalue()))
    assert ours.shape == (200, 300, 3) and theirs.shape == (200, 300, 4)
    np.testing.assert_array_equal(ours, theirs[..., :3])
    assert (theirs[..., 3] == 1).all()  # opaque: nothing is lost without the alpha channel


def test_figures_drawn_in_two_processes_are_those_of_one(result, report, tmp_path):
    path = write_report(result, tmp_path, jobs=2)
    for name in ["report.html", *(f"{f}.png" for f in FIGURES)]:
        assert (path.parent / name).read_bytes() == (report[0].parent / name).read_bytes(), name


def test_a_worker_that_dies_leaves_its_figures_to_the_caller(monkeypatch):
    from matplotlib.figure import Figure

    pid = os.getpid()

    def make():
        if os.getpid() != pid:
            os._exit(3)  # a worker killed while drawing
        return Figure(figsize=(2, 1))

    def cannot():
        raise InputError("no stance to draw")

    def shown(drawn):
        return [sorted(files) if isinstance(files, dict) else files for files in drawn]

    # whichever process draws a figure, it comes back in its place; what cannot be drawn as
    # the reason why
    drawn = render_module.render_all([Figure, Figure, cannot, Figure, Figure, cannot], jobs=3)
    assert shown(drawn) == [
        ["png"],
        ["png"],
        "no stance to draw",
        ["png"],
        ["png"],
        "no stance to draw",
    ]
    # the worker dies at its first figure: this process draws that one too
    drawn = render_module.render_all([make, make, cannot, make], jobs=2)
    assert shown(drawn) == [["png"], ["png"], "no stance to draw", ["png"]]

    def stuck():
        if os.getpid() != pid:
            time.sleep(600)  # a worker that never answers
        return Figure(figsize=(2, 1))

    monkeypatch.setattr(render_module, "_LATE", 0.5)
    started = time.monotonic()
    drawn = render_module.render_all([stuck, stuck], jobs=2)
    assert shown(drawn) == [["png"], ["png"]]
    assert time.monotonic() - started < 30.0  # ended, not waited for


def test_embedded_animation_data_has_every_frame(report, result):
    _, page = report
    data = embedded_data(page)
    n_frames = result.sizes["time"]
    assert len(data["time"]) == n_frames
    assert_allclose(data["time"], result.time.values, atol=1e-6)
    assert data["sources"] == SOURCES
    assert data["colors"] == {s: source_colors(result.source.values)[s] for s in SOURCES}
    assert data["contact"] == [bool(c) for c in result.contact.values]
    for point in result.point.values:
        # positions are rounded to 0.1 mm
        assert_allclose(
            data["points"][point], result.point_position.sel(point=point).values, atol=5e-5
        )
    for source in SOURCES:
        for segment in result.segment.values:
            values = result.acceleration.sel(source=source, segment=segment).values
            # accelerations are rounded to 0.001 m/s²
            assert_allclose(data["acceleration"][source][segment], values, atol=5e-4)
    assert_allclose(data["cop"], result.cop.values, atol=5e-5)
    # one arrow scale for every source in the animation, over the whole trial
    assert data["scale"] == arrow_scale(result, SOURCES, instants=result.time.values)
    assert f"{data['scale']:g} m/s² per cm" in page


def test_summary_shows_trial_frames_duration_sources_notes_and_model(report, result):
    _, page = report
    assert html.escape("walk <1> & run.csv") in page and "walk <1>" not in page
    assert "401 at 100 Hz" in page
    assert "4.000 s" in page
    for note in result.attrs["notes"]:
        assert f"<li>{html.escape(note)}</li>" in page
    for label in ("gravity", "knee moment", "total"):
        assert label in page
    for segment, mass in zip(result.segment.values, result.segment_mass.values, strict=True):
        assert f"<td>{segment}</td><td>{mass:.3f}</td>" in page
    order = ["answer", "validation", "stick", "animation", "power", "grf", "summary", "settings"]
    positions = [page.index(f'<section id="{key}">') for key in order]
    assert positions == sorted(positions)
    assert '<h3 id="notes">Data notes</h3>' in page and "<h2>Settings used</h2>" in page


def test_settings_used_lists_every_option_with_unit_default_and_meaning(report):
    from inducedgait.core.options import Options, flag, option_fields

    _, page = report
    for option_field in option_fields():
        assert f"<th>{flag(option_field.name)}</th>" in page
        assert html.escape(Options.option(option_field.name).help) in page
    assert "<th>--body-mass</th><td>70 kg</td>" in page
    assert "<th>--cutoff</th><td>6 Hz (default)</td>" in page
    assert "<th>--belt-speed</th><td>not given (default)</td>" in page
    # the report's own settings, and no internal object names anywhere
    assert "<th>stick figure instants</th>" in page
    assert "<DataFrame>" not in page and "&lt;DataFrame&gt;" not in page


def test_the_checks_say_pass_or_fail_with_the_summarys_numbers(report, result):
    from inducedgait.results.validation import validation_summary, verdict

    _, page = report
    found = verdict(validation_summary(result))
    assert f'<p class="verdict {found.status}">' in page
    assert html.escape(found.text) in page
    assert '<td class="pass">pass</td>' in page


def test_a_trial_given_as_a_table_in_python_is_named_in_words(result, tmp_path):
    page = write_report(result.assign_attrs(trial="<DataFrame>"), tmp_path).read_text()
    assert "DataFrame" not in page
    assert "<title>inducedgait report: a table given in Python</title>" in page


def test_the_version_is_on_the_page(report):
    from inducedgait.report.page import version

    _, page = report
    assert f'<span id="version">inducedgait {version()}</span>' in page


def test_each_figure_has_a_reading_guide(report):
    _, page = report
    captions = re.findall(r"<figcaption>(.*?)</figcaption>", page, re.S)
    assert len(captions) == len(FIGURES)
    assert all("How to read it: " in caption for caption in captions)


def test_animation_data_refuses_an_empty_result(result):
    empty = result.copy(deep=True)
    empty["acceleration"] = empty.acceleration * 0.0
    with pytest.raises(InputError, match="nothing to animate"):
        animation_data(empty)


def cheap_figures(monkeypatch, fail_at=None):
    """Stand-ins for the figures and their rendering; rendering fails at call ``fail_at``."""
    calls = []

    def render(figure, formats):
        calls.append(figure)
        if len(calls) == fail_at:
            raise RuntimeError("disk full while rendering")
        return {"png": b"\x89PNG fake"}

    for name in ("grf_check_figure", "stick_figure", "power_figure", "grf_figure"):
        monkeypatch.setattr(report_module, name, lambda *args, name=name, **kwargs: name)
    monkeypatch.setattr(render_module, "render", render)
    return calls


def test_a_failure_while_rendering_writes_nothing(result, tmp_path, monkeypatch):
    calls = cheap_figures(monkeypatch, fail_at=3)
    with pytest.raises(RuntimeError, match="disk full"):
        write_report(result, tmp_path / "out")
    assert calls == ["grf_check_figure", "stick_figure", "power_figure"]
    assert not (tmp_path / "out").exists()


def test_a_failure_while_writing_leaves_no_report_and_no_temporary_file(
    result, tmp_path, monkeypatch
):
    cheap_figures(monkeypatch)
    real_replace = os.replace

    def replace(source, target):
        if Path(target).name == "report.html":
            raise OSError(28, "No space left on device")
        real_replace(source, target)

    monkeypatch.setattr(report_module.os, "replace", replace)
    with pytest.raises(InputError, match="No space left on device"):
        write_report(result, tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert "report.html" not in names
    assert [n for n in names if n.endswith(".tmp")] == []
    # the same call succeeds once the disk does
    monkeypatch.setattr(report_module.os, "replace", real_replace)
    assert write_report(result, tmp_path).is_file()


def test_bad_source_instant_or_folder_raises_before_anything_is_written(result, tmp_path):
    with pytest.raises(InputError, match="unknown source 'soleus'"):
        write_report(result, tmp_path / "a", sources=["soleus"])
    empty = result.copy(deep=True)
    empty["acceleration"] = empty.acceleration.where(empty.source != "gravity", 0.0)
    with pytest.raises(InputError, match="'gravity' induces no acceleration"):
        write_report(empty, tmp_path / "b", sources=["gravity"])
    file = tmp_path / "file"
    file.write_text("x")
    with pytest.raises(InputError, match="not a folder"):
        write_report(result, file)
    with pytest.raises(InputError, match="outside the trial"):
        write_report(result, tmp_path / "c", percent=[150])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file"]


def test_no_legend_of_the_reports_figures_covers_a_line(result, tmp_path, monkeypatch):
    from .figures import data_under_legends, legends_outside_the_figure

    made = []
    real_render = render_module.render

    def render(figure, formats):
        made.append(figure)
        return real_render(figure, formats)

    monkeypatch.setattr(render_module, "render", render)
    write_report(result, tmp_path)
    assert len(made) == len(FIGURES)
    for figure in made:
        assert data_under_legends(figure) == 0, figure.get_suptitle()
        assert legends_outside_the_figure(figure) == [], figure.get_suptitle()
        assert figure.get_figwidth() <= 10.0


# --- a real browser -------------------------------------------------------------------------

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--window-size=1000,900",
    "--remote-debugging-pipe",
]


class Browser:
    """Headless Chromium driven over the DevTools protocol on a pipe (fds 3 and 4).

    Messages are JSON objects, each ended by a NUL byte; no websocket is needed.
    """

    def __init__(self, profile: Path):
        to_browser, self._write = os.pipe()
        self._read, from_browser = os.pipe()
        # The child's ends above fd 9, so that moving them to fds 3 and 4 overwrites neither;
        ends = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_browser, from_browser)]
        for fd in (to_browser, from_browser):
            os.close(fd)
        # A Python trampoline moves them to fds 3 and 4 and becomes Chromium (a POSIX shell
        # cannot redirect fds above 9).
        trampoline = (
            "import os, sys; os.dup2(int(sys.argv[1]), 3); os.dup2(int(sys.argv[2]), 4); "
            "os.execv(sys.argv[3], sys.argv[3:])"
        )
        command = [CHROMIUM, *FLAGS, f"--user-data-dir={profile}"]
        self.process = subprocess.Popen(
            [sys.executable, "-c", trampoline, *map(str, ends), *command],
            pass_fds=ends,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for fd in ends:
            os.close(fd)
        self._buffer = b""
        self._id = 0
        self.events = []
        self.session = None

    def send(self, method, params=None, timeout=30.0):
        self._id += 1
        message = {"id": self._id, "method": method, "params": params or {}}
        if self.session is not None and not method.startswith(("Target.", "Browser.")):
            message["sessionId"] = self.session
        os.write(self._write, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._next(deadline)
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]
            self.events.append(reply)

    def wait_for(self, method, timeout=30.0):
        deadline = time.monotonic() + timeout
        while not any(event.get("method") == method for event in self.events):
            self.events.append(self._next(deadline))

    def evaluate(self, expression):
        reply = self.send("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in reply:
            raise AssertionError(f"{expression}: {reply['exceptionDetails']}")
        return reply["result"].get("value")

    def errors(self):
        found = []
        for event in self.events:
            method, params = event.get("method"), event.get("params", {})
            if method == "Runtime.exceptionThrown":
                found.append(params["exceptionDetails"].get("text"))
            elif method == "Runtime.consoleAPICalled" and params["type"] in ("error", "assert"):
                found.append([arg.get("value") for arg in params["args"]])
            elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
                found.append(params["entry"]["text"])
        return found

    def _next(self, deadline):
        while b"\0" not in self._buffer:
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                raise TimeoutError("Chromium did not answer")
            ready, _, _ = select.select([self._read], [], [], remaining)
            if ready:
                chunk = os.read(self._read, 1 << 20)
                if not chunk:
                    raise RuntimeError("Chromium closed the DevTools pipe")
                self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def close(self):
        try:
            self.send("Browser.close", timeout=5.0)
        except (RuntimeError, TimeoutError, OSError):
            pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._write)
        os.close(self._read)


@pytest.fixture
def browser(tmp_path):
    if not os.access(CHROMIUM, os.X_OK):
        pytest.skip(
            "headless Chromium not found at /usr/bin/chromium (Debian: apt-get install -y "
            "chromium): the report's animation is not run in a browser"
        )
    browser = Browser(tmp_path / "profile")
    try:
        (page,) = [
            t for t in browser.send("Target.getTargets")["targetInfos"] if t["type"] == "page"
        ]
        attached = browser.send(
            "Target.attachToTarget", {"targetId": page["targetId"], "flatten": True}
        )
        browser.session = attached["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            browser.send(f"{domain}.enable")
        yield browser
    finally:
        browser.close()


def canvas_pixels(browser):
    """The canvas as an RGB float array (0–1), from a clipped screenshot."""
    browser.evaluate("document.getElementById('stick-canvas').scrollIntoView()")
    box = browser.evaluate(
        "(() => { const r = document.getElementById('stick-canvas').getBoundingClientRect();"
        " return [r.left + scrollX, r.top + scrollY, r.width, r.height]; })()"
    )
    clip = dict(zip(("x", "y", "width", "height"), box, strict=True), scale=1)
    shot = browser.send("Page.captureScreenshot", {"format": "png", "clip": clip})
    image = matplotlib.image.imread(io.BytesIO(base64.b64decode(shot["data"])))
    return image[..., :3]


def pixels_of(image, hex_color):
    rgb = np.array([int(hex_color[i : i + 2], 16) / 255 for i in (1, 3, 5)])
    # antialiased edges blend; the inside of a 4-px stroke keeps the colour within 3/255
    return int(np.sum(np.all(np.abs(image - rgb) < 3 / 255, axis=-1)))


def wait_until(browser, expression, timeout=10.0):
    deadline = time.monotonic() + timeout
    while not browser.evaluate(expression):
        if time.monotonic() > deadline:
            raise AssertionError(f"still false after {timeout} s: {expression}")
        time.sleep(0.05)


def test_report_runs_in_a_real_browser(report, browser, tmp_path):
    path, _ = report
    browser.send("Page.navigate", {"url": path.resolve().as_uri() + "#autoplay"})
    browser.wait_for("Page.loadEventFired")
    assert browser.evaluate("window.inducedgait.nFrames") == 401
    # #autoplay starts the animation: the frames advance by themselves
    assert browser.evaluate("window.inducedgait.playing()") is True
    wait_until(browser, "window.inducedgait.frame() > 5")
    browser.evaluate("document.getElementById('play-button').click()")
    assert browser.evaluate("window.inducedgait.playing()") is False

    assert browser.evaluate("window.inducedgait.setFrame(150)") == 150
    assert browser.evaluate("document.getElementById('frame-slider').value") == "150"
    label = browser.evaluate("document.getElementById('frame-label').textContent")
    assert "frame 151 of 401, t = 1.500 s" in label
    colors = source_colors(SOURCES)
    browser.evaluate("window.inducedgait.setZoom(5)")
    browser.evaluate("window.inducedgait.setSource('knee')")
    image = canvas_pixels(browser)
    matplotlib.image.imsave(tmp_path / "canvas-knee.png", image)
    assert pixels_of(image, colors["knee"]) > 50  # the knee moment's arrows are drawn
    assert pixels_of(image, colors["gravity"]) == 0
    assert pixels_of(image, "#4d4d4d") > 200  # the stick
    browser.evaluate("window.inducedgait.setSource('gravity')")
    image = canvas_pixels(browser)
    assert pixels_of(image, colors["gravity"]) > 50
    assert pixels_of(image, colors["knee"]) == 0
    label = browser.evaluate("document.getElementById('frame-label').textContent")
    assert label.endswith("arrows: gravity")

    shot = browser.send("Page.captureScreenshot", {"format": "png"})
    page = matplotlib.image.imread(io.BytesIO(base64.b64decode(shot["data"])))
    assert float(page[..., :3].std()) > 0.05  # a page with content, not a blank one
    assert browser.errors() == []
    # the error collector works: a console error is seen
    browser.evaluate("console.error('probe')")
    browser.evaluate("1")
    assert browser.errors() == [["probe"]]


@pytest.fixture(scope="module")
def walk_report(tmp_path_factory):
    """The demo's report: the synthetic walk with the other leg and the paper's muscles."""
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, left = walking_trials()
    result = inducedgait.analyze(
        right,
        body_mass=WALKING_BODY_MASS,
        contralateral=left,
        muscles="soleus-gastrocnemius",
        cutoff=None,
    )
    return write_report(result, tmp_path_factory.mktemp("walk"))


#: What sticks out of the page at its width, and which figures the page shrinks.
LAYOUT = """(() => {
  const width = document.documentElement.clientWidth;
  const wide = [];
  for (const element of document.body.querySelectorAll("*")) {
    const box = element.getBoundingClientRect();
    if (box.width > 0 && (box.right > width + 0.5 || box.left < -0.5)) {
      wide.push(`${element.tagName}#${element.id} ${box.left}-${box.right}`);
    }
  }
  const shrunk = [...document.images]
    .filter((image) => image.naturalWidth > image.getBoundingClientRect().width + 0.5)
    .map((image) => `${image.alt}: ${image.naturalWidth} px shown at ${image.width}`);
  return {window: window.innerWidth, width, scroll: document.documentElement.scrollWidth, wide,
          shrunk, images: document.images.length};
})()"""


@pytest.fixture(scope="module")
def walk_bands_report(tmp_path_factory):
    """The synthetic walk's one leg with the paper's muscles and bands (--uncertainty)."""
    from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

    right, _ = walking_trials()
    result = inducedgait.analyze(
        right, body_mass=WALKING_BODY_MASS, muscles="soleus-gastrocnemius", uncertainty=40
    )
    return write_report(result, tmp_path_factory.mktemp("walk-bands"))


@pytest.mark.parametrize("bands", [False, True], ids=["walk", "walk-bands"])
def test_at_1280_px_nothing_is_wider_than_the_page_and_no_figure_is_shrunk(
    walk_report, walk_bands_report, browser, bands
):
    # The reports are written before the browser starts (module fixtures come first).
    report = walk_bands_report if bands else walk_report
    # With bands: the trunk's acceleration; with muscles (these reports have the paper's
    # pair): their section's bar figure and each muscle's trunk acceleration.
    n_figures = len(FIGURES) + int(bands) + 2
    browser.send(
        "Emulation.setDeviceMetricsOverride",
        {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False},
    )
    browser.send("Page.navigate", {"url": report.resolve().as_uri()})
    browser.wait_for("Page.loadEventFired")
    layout = browser.evaluate(LAYOUT)
    assert layout["window"] == 1280  # the page's width is that less the scroll bar
    assert layout["images"] == n_figures
    assert layout["scroll"] <= layout["width"], layout["wide"]
    assert layout["wide"] == []
    # every figure at its own size: 100 dpi, at most 10 inches, in a column of 1100 px
    assert layout["shrunk"] == []
    assert browser.errors() == []


#: Each table cell's number of lines in the current layout, and the printed page's controls.
CELL_LINES = """(() => {
  const cells = [];
  for (const cell of document.querySelectorAll("td, th")) {
    const style = getComputedStyle(cell);
    const line = parseFloat(style.lineHeight) || 1.3 * parseFloat(style.fontSize);
    const box = cell.getBoundingClientRect();
    const padding = parseFloat(style.paddingTop) + parseFloat(style.paddingBottom);
    const rows = Math.round((box.height - padding) / line);
    const span = cell.rowSpan || 1;
    if (box.height > 0 && rows > 2 * span) {
      cells.push(`${rows} lines: ${cell.textContent.slice(0, 60)}`);
    }
  }
  const shown = ["animation", "play-button", "frame-slider", "zoom-select"].filter((id) => {
    const element = document.getElementById(id);
    return element && element.getBoundingClientRect().height > 0;
  });
  return {cells, shown};
})()"""
#: Paper sizes (inches) and the width their printable part has at 96 px per inch, 12 mm margins.
PAPERS = {"A4": (8.27, 11.69), "Letter": (8.5, 11.0)}


@pytest.mark.parametrize("paper", list(PAPERS))
def test_printed_the_report_fits_its_pages_and_no_table_cell_wraps_beyond_two_lines(
    walk_report, browser, tmp_path, paper
):
    width, height = PAPERS[paper]
    printable = round((width - 2 * 12 / 25.4) * 96)
    browser.send("Page.navigate", {"url": walk_report.resolve().as_uri()})
    browser.wait_for("Page.loadEventFired")
    browser.send("Emulation.setEmulatedMedia", {"media": "print"})
    browser.send(
        "Emulation.setDeviceMetricsOverride",
        {"width": printable, "height": 1000, "deviceScaleFactor": 1, "mobile": False},
    )
    layout = browser.evaluate(CELL_LINES)
    assert layout["shown"] == []  # the animation and its controls are not printed
    assert layout["cells"] == []
    browser.send("Emulation.clearDeviceMetricsOverride")
    printed = browser.send(
        "Page.printToPDF",
        {"paperWidth": width, "paperHeight": height, "printBackground": True},
        timeout=60.0,
    )
    pdf = base64.b64decode(printed["data"])
    (tmp_path / f"report-{paper}.pdf").write_bytes(pdf)
    n_pages = len(re.findall(rb"/Type\s*/Page(?!s)", pdf))
    # Before the print style sheet the demo's report took 11 A4 pages (issue 20); the page
    # now holds the answer, the checks, six figures with their captions, the work table,
    # the trial, its notes and the settings.
    assert 4 <= n_pages <= 10, n_pages


def test_settings_give_units_to_numbers_only_and_the_leg_as_a_fact():
    from inducedgait.report.summary import settings_section

    result = inducedgait.analyze(inducedgait.example_trial(), body_mass=70.0, cutoff=None)
    section = settings_section(result)
    assert "<th>--cutoff</th><td>none</td>" in section  # not "none Hz"
    assert "<th>--body-mass</th><td>70 kg</td>" in section
    assert "<th>--side</th><td>right</td>" in section  # the leg, not "(default)"
