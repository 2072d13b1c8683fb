"""The report's first screen: every number one of the tables', both legs, partial results."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import inducedgait
from inducedgait.cli import main
from inducedgait.report import write_report
from inducedgait.results.summary import source_readings, work_table
from inducedgait.results.tables import tables
from inducedgait.results.validation import LIMITS, validation_summary
from inducedgait.synthetic.walking import WALKING_BODY_MASS, walking_trials

from .test_report import browser, walk_report  # noqa: F401 (fixtures)

PIG = Path(__file__).resolve().parents[2] / "shared" / "data" / "pig-flatfoot" / "walk.c3d"


@pytest.fixture(scope="module")
def walk():
    right, left = walking_trials()
    common = {"body_mass": WALKING_BODY_MASS, "muscles": "soleus-gastrocnemius", "cutoff": None}
    return (
        inducedgait.analyze(right, contralateral=left, **common),
        inducedgait.analyze(left, contralateral=right, **common),
    )


def test_readings_are_the_tables_values(walk):
    result = walk[0]
    accelerations = tables(result)["induced_accelerations.csv"]
    hat = accelerations[accelerations["segment"] == "hat"]
    work = work_table(result)
    readings = source_readings(result, work)
    assert not readings.empty
    for row in readings.itertuples():
        own = hat[(hat["source"] == row.source) & hat["time"].between(row.start, row.end)]
        # the peak is the table's largest value in the stance, at its time
        assert row.peak_forward == own["ax"].max()
        assert row.peak_forward_at == own.loc[own["ax"].idxmax(), "time"]
        assert row.peak_up == own["ay"].max()
        # the forward run holds the peak, is forward throughout, and ends where it stops
        if np.isfinite(row.forward_start):
            run = own[own["time"].between(row.forward_start, row.forward_end)]
            assert (run["ax"] > 0).all()
        stance = work[(work["stance"] == row.stance) & (work["phase"] == "stance")]
        cell = stance[(stance["source"] == row.source) & (stance["part"] == "leg")]
        assert row.work_leg == cell["work"].item()


def page_values(page: str, section: str) -> list[float]:
    part = page[page.index(f'<section id="{section}">') :]
    part = part[: part.index("</section>")]
    return [float(v) for v in re.findall(r'data-value="([^"]+)"', part)]


def test_every_number_of_the_answer_is_one_of_the_tables(walk, tmp_path):
    result = walk[0]
    page = write_report(result, tmp_path).read_text(encoding="utf-8")
    values = page_values(page, "answer")
    assert len(values) > 10
    accelerations = tables(result)["induced_accelerations.csv"]
    checks = validation_summary(result)
    known = set(accelerations["ax"]) | set(accelerations["ay"]) | set(work_table(result)["work"])
    known |= set(checks["max"]) | {row.max - LIMITS[row.check].value for row in checks.itertuples()}
    assert [v for v in values if v not in known] == []
    # the demo walk's two misses, as validate finds them: the ankle's power, 27.6 W
    assert page.count("power check: misses by") == 2
    assert "brakes the HAT in" in page and "accelerates it forward" in page


def test_both_legs_side_by_side_left_red_right_blue(walk, tmp_path):
    right, left = walk
    page = write_report({"right": right, "left": left}, tmp_path).read_text(encoding="utf-8")
    answer = page[page.index('<section id="answer">') : page.index('<section id="validation">')]
    assert 'class="legs n2"' in answer
    assert '<h3 style="color:#1565C0">Right leg</h3>' in answer
    assert '<h3 style="color:#C62828">Left leg</h3>' in answer
    names = sorted(p.name for p in tmp_path.iterdir())
    assert "stick_right.png" in names and "stick_left.png" in names
    # each leg's numbers are its own tables'
    for result in (right, left):
        work = set(work_table(result)["work"])
        assert any(v in work for v in page_values(page, "answer"))


def test_a_figure_that_cannot_be_drawn_is_a_note_in_its_place(walk, tmp_path, monkeypatch):
    from inducedgait.errors import InputError
    from inducedgait.report import page as page_module

    def broken(*args, **kwargs):
        raise InputError("no stance to draw")

    monkeypatch.setattr(page_module, "work_figure", broken)
    page = write_report(walk[0], tmp_path).read_text(encoding="utf-8")
    assert 'id="figure-work" class="missing"' in page
    assert "not drawn.</b> no stance to draw" in page
    assert not (tmp_path / "work.png").exists()
    assert (tmp_path / "stick.png").exists()


@pytest.mark.skipif(not PIG.exists(), reason="../shared/data/pig-flatfoot is not there")
def test_a_lab_file_is_analysed_for_both_legs_by_default(tmp_path, capsys):
    assert main(["analyze", str(PIG), "--out", str(tmp_path / "both")]) == 0
    printed = capsys.readouterr().out
    assert "right leg: analysed" in printed and "left leg: analysed" in printed
    for side in ("right", "left"):
        names = sorted(p.name for p in (tmp_path / "both" / side).iterdir())
        assert names == [
            "induced_accelerations.csv",
            "muscle_forces.csv",  # the default soleus and gastrocnemius (issue 21)
            "muscle_potentials.csv",
            "muscles.csv",
            "power.csv",
            "reactions.csv",
            "work.csv",
        ]
    # the right stance would be cut by the left foot, unmeasured beside the plates: the
    # right leg goes without the left's load, and says so
    assert "right leg: without the left leg's load" in printed
    right = pd.read_csv(tmp_path / "both" / "right" / "work.csv")
    assert sorted(set(right["stance"])) == [1]
    # --side keeps the one-leg layout
    assert main(["analyze", str(PIG), "--side", "right", "--out", str(tmp_path / "one")]) == 0
    one = pd.read_csv(tmp_path / "one" / "work.csv")
    pd.testing.assert_frame_equal(one, right)


def test_with_bands_the_answer_gives_the_peaks_band_from_the_tables(tmp_path):
    right, _ = walking_trials()
    result = inducedgait.analyze(
        right, body_mass=WALKING_BODY_MASS, muscles="soleus-gastrocnemius", uncertainty=20
    )
    readings = source_readings(result)
    soleus = readings[readings["source"] == "soleus"].iloc[0]
    table = tables(result)["induced_accelerations.csv"]
    row = table[
        (table["source"] == "soleus")
        & (table["segment"] == "hat")
        & (table["time"] == soleus.peak_forward_at)
    ]
    # the band at the peak is the table's 5 % and 95 % columns there
    assert soleus.peak_forward_q05 == row["ax_q05"].item()
    assert soleus.peak_forward_q95 == row["ax_q95"].item()
    page = write_report(result, tmp_path).read_text(encoding="utf-8")
    answer = page[page.index('<section id="answer">') :]
    assert "(90 % band" in answer[: answer.index("</section>")]


RUN = re.compile(
    r'<span class="run" data-component="(\w)" data-start="([^"]+)" data-end="([^"]+)" '
    r'data-at="([^"]+)">'
)


def answer_runs(page: str) -> list[tuple[str, str, float, float, float, str]]:
    """(source, component, start, end, peak time, text) of every run the answer names."""
    part = page[page.index('<section id="answer">') :]
    part = part[: part.index("</section>")]
    found = []
    for chunk in part.split(' data-source="')[1:]:
        source = chunk[: chunk.index('"')]
        pieces = RUN.split(chunk)[1:]  # per run: component, start, end, at, its text onwards
        for i in range(0, len(pieces), 5):
            component, start, end, at, text = pieces[i : i + 5]
            text = re.sub(r"<[^>]+>", "", text.split("</li>")[0])
            found.append((source, component, float(start), float(end), float(at), text))
    return found


def test_each_source_says_its_largest_effect_first_with_its_run_and_peak(walk, tmp_path):
    result = walk[0]
    page = write_report(result, tmp_path).read_text(encoding="utf-8")
    runs = answer_runs(page)
    table = tables(result)["induced_accelerations.csv"]
    hat = table[table["segment"] == "hat"]
    readings = source_readings(result)
    stance = readings[readings["stance"] == 1]
    assert {source for source, *_ in runs} >= {"soleus", "gastrocnemius", "gravity"}
    seen = {}
    for source, component, start, end, at, text in runs:
        own = hat[(hat["source"] == source)].set_index("time")["a" + component]
        row = stance[stance["source"] == source].iloc[0]
        own = own[(own.index >= row.start) & (own.index <= row.end)]
        # the peak is the table's largest of that sign in the stance, and inside the run
        peak = own[at]
        same = own[np.sign(own) == np.sign(peak)]
        assert peak == (same.max() if peak > 0 else same.min())
        assert start <= at <= end
        # the run holds the sign throughout and stops where it changes or the stance ends
        inside = own[(own.index >= start) & (own.index <= end)]
        assert (np.sign(inside) == np.sign(peak)).all()
        before, after = own[own.index < start], own[own.index > end]
        assert before.empty or np.sign(before.iloc[-1]) != np.sign(peak)
        assert after.empty or np.sign(after.iloc[0]) != np.sign(peak)
        # the words say the direction; one frame is "at", never "12–12 %"
        words = {
            ("x", True): "forward",
            ("x", False): "brakes",
            ("y", True): "supports",
            ("y", False): "pulls it down",
        }
        assert words[(component, peak > 0)] in text
        if start == end:
            assert " in " not in text.split(",")[0], text
        assert re.search(r"\b(\d+)–\1[ \u00a0]%", text) is None
        seen.setdefault((source, component), []).append(abs(peak))
    # the largest effect of each component comes first
    for peaks in seen.values():
        assert peaks == sorted(peaks, reverse=True)
    # both directions where the source has both: the demo's gastrocnemius brakes the HAT
    # more than it pushes it forward, and the answer says so first
    gastrocnemius = [r for r in runs if r[0] == "gastrocnemius" and r[1] == "x"]
    row = stance[stance["source"] == "gastrocnemius"].iloc[0]
    if row.peak_forward > 0 and row.peak_backward < 0:
        assert len(gastrocnemius) == 2
    first = "brakes" if -row.peak_backward > row.peak_forward else "forward"
    assert first in gastrocnemius[0][5]
    # the forward run is the one source_readings gives
    soleus = next(r for r in runs if r[0] == "soleus" and "forward" in r[5])
    assert (soleus[2], soleus[3]) == (
        row_of(stance, "soleus").forward_start,
        row_of(stance, "soleus").forward_end,
    )


def row_of(readings, source):
    return readings[readings["source"] == source].iloc[0]


def test_the_answer_reads_every_muscle_in_its_sets_order_then_gravity_then_the_moments():
    from inducedgait.report.answer import answer_section

    right, _ = walking_trials()
    result = inducedgait.analyze(right, body_mass=WALKING_BODY_MASS, muscles="lower-limb")
    muscles = [str(m) for m in result.muscle.values]
    assert len(muscles) == 9
    text = answer_section(
        {"": result},
        {"": source_readings(result)},
        {"": validation_summary(result)},
        {"": ["soleus", "gastrocnemius", "gravity"]},  # the figures' sources
    )
    listed = re.findall(r'<li data-source="([^"]+)">', text)
    assert listed == [*muscles, "gravity"]
    line = text[text.index('<li class="moments">') :]
    line = line[: line.index("</li>")]
    assert re.findall(r'<span data-source="([^"]+)">', line) == ["ankle", "knee", "hip"]


def test_the_passes_are_one_short_line_and_each_miss_a_line_of_its_own(walk, tmp_path):
    result = walk[0]
    page = write_report(result, tmp_path).read_text(encoding="utf-8")
    answer = page[page.index('<section id="answer">') :]
    answer = answer[: answer.index("</section>")]
    checks = validation_summary(result)
    judged = checks[(checks["window"] == "after 100 ms") & (checks["result"] != "not judged")]
    passed = judged[judged["result"] == "pass"]
    missed = judged[judged["result"] == "fail"]
    assert len(passed) and len(missed)  # the demo walk has both
    (line,) = re.findall(r"<li><b>pass: .*?</li>", answer)
    assert f"<b>pass: {len(passed)} of {len(judged)}</b>" in line
    numbers = [float(v) for v in re.findall(r'data-value="([^"]+)"', line)]
    force = passed[passed["check"].isin(["grf_x", "grf_y"])]["max"].max()
    power = passed[passed["check"] == "power"]["max"].max()
    assert numbers == [force, power]  # the largest of each kind, nothing else
    assert 'href="#validation"' in line and 'id="validation"' in page
    misses = re.findall(r"<li><b>(?:force|power) check: misses by.*?</li>", answer)
    assert len(misses) == len(missed)
    for row, text in zip(missed.itertuples(), misses, strict=True):
        values = [float(v) for v in re.findall(r'data-value="([^"]+)"', text)]
        assert values == [row.max - LIMITS[row.check].value, row.max]
        assert f"at {row.max_at:.3f} s" in text and LIMITS[row.check].text in html_text(text)


def html_text(text: str) -> str:
    import html

    return html.unescape(re.sub(r"<[^>]+>", "", text))


@pytest.fixture(scope="module")
def one_leg():
    right, _ = walking_trials()
    return inducedgait.analyze(right, body_mass=WALKING_BODY_MASS, muscles=None, cutoff=None)


def checks_words(result, other=None):
    from inducedgait.report.answer import answer_section

    legs = {"right": result} | ({"left": other} if other is not None else {})
    text = answer_section(
        legs,
        {side: source_readings(r) for side, r in legs.items()},
        {side: validation_summary(r) for side, r in legs.items()},
        {side: ["gravity"] for side in legs},
    )
    part = text[text.index('<div class="checks-words') :]
    return html_text(part[: part.index("</div>")])


def test_a_force_miss_without_the_other_leg_names_the_cause_and_the_fix(one_leg, walk):
    from inducedgait.plots.style import hat_unsupported

    checks = validation_summary(one_leg)
    missed = checks[
        (checks["window"] == "after 100 ms")
        & (checks["result"] == "fail")
        & checks["check"].isin(["grf_x", "grf_y"])
    ]
    assert not missed.empty  # the demo's walk without its other leg misses the force check
    assert hat_unsupported(one_leg) and not hat_unsupported(walk[0])
    words = checks_words(one_leg)
    assert "Likely cause here: no other leg was given" in words
    for fix in ("--contralateral OTHER.csv", "other-side", "half-cycle"):
        assert fix in words
    for row in missed.itertuples():  # where in its stance each miss lies
        share = 100.0 * (row.max_at - row.start) / (row.end - row.start)
        assert f"{row.max_at:.3f} s, {share:.0f} % into stance {row.stance}" in words
    # with the other leg's analysis at hand, where its foot is at each miss's time
    left = walk[1]
    words = checks_words(one_leg, left)
    for t in missed["max_at"]:
        i = int(np.argmin(np.abs(left.time.values - t)))
        state = "in swing" if left.contact_state.values[i] == "swing" else "on the ground too"
        assert f"at {t:.3f} s the left foot is {state}" in words
    # the other leg given (here: said so), the same miss is not blamed on it
    words = checks_words(one_leg.assign_attrs(model_kind="bilateral"))
    assert "force check: misses by" in words and "Likely cause" not in words


def test_warnings_that_scale_every_number_are_on_the_first_screen_one_line_each(one_leg):
    from inducedgait.report.answer import answer_section

    notes = [
        "points in mm (POINT:UNITS): converted to m",
        "warning: the file's body mass, 66.5 kg, is +21% off what the plates weigh, "
        "54.9 ± 6.2 kg (weighed on the trial's plates (4.18–4.65 s)): the wrong subject's mass?",
        "body mass not given (no --model, --body-mass, nor one in the file): estimated from "
        "the trial's own plates, 54.9 ± 6.2 kg; Winter's table scaled to 54.9 kg",
        "right leg from the lab's joint centres and markers (shoulder ← no shoulder marker: "
        "0.520 m up the pelvis' vertical axis from the hip (HAT length 0.288 of a body height "
        "estimated from the leg, Winter 2009))",
    ]
    result = one_leg.assign_attrs(notes=notes)
    text = answer_section(
        {"right": result, "left": result},
        {side: source_readings(result) for side in ("right", "left")},
        {side: validation_summary(result) for side in ("right", "left")},
        {side: ["gravity"] for side in ("right", "left")},
    )
    box = text[text.index('<div class="warnings">') : text.index('<div class="legs')]
    lines = [html_text(line) for line in re.findall(r"<li>(.*?)</li>", box)]
    assert lines[:3] == [
        "right leg: the file's body mass, 66.5 kg, is +21% off what the plates weigh, "
        "54.9 ± 6.2 kg: the wrong subject's mass? (data notes)",
        "right leg: body mass not given: estimated from the trial's own plates, 54.9 ± 6.2 kg; "
        "Winter's table scaled to 54.9 kg (data notes)",
        "right leg: the HAT is estimated (no shoulder marker): the shoulder put 0.520 m up "
        "the pelvis' vertical axis from the hip, the trunk taken to move with the pelvis "
        "(data notes)",
    ]
    assert len(lines) == 6 and lines[3].startswith("left leg: ")
    assert 'href="#notes-right"' in box and 'href="#notes-left"' in box
    # a result with no such note has no box
    plain = one_leg.assign_attrs(notes=notes[:1])
    assert '<div class="warnings">' not in answer_section(
        {"": plain},
        {"": source_readings(plain)},
        {"": validation_summary(plain)},
        {"": ["gravity"]},
    )


def test_the_answer_names_only_tables_the_command_writes(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    page = (tmp_path / "report.html").read_text(encoding="utf-8")
    how = html_text(re.search(r'<p class="how">(.*?)</p>', page).group(1))
    written = how[how.index("analyze writes (") :].split(")")[0]
    named = re.findall(r"[\w]+\.csv", written)
    assert named and all((tmp_path / name).exists() for name in named), (named, how)
    # the checks' numbers: the table on the page, and the file of the command that writes it
    assert "validate writes it as validation_summary.csv" in how
    assert not (tmp_path / "validation_summary.csv").exists()


def test_a_stance_cut_by_unmeasured_frames_is_no_complete_stance_and_says_why(one_leg):
    from inducedgait.report.summary import summary_section
    from inducedgait.results.stances import stance_frames

    time = one_leg.time.values
    contact = one_leg.contact.values.astype(bool)
    starts = np.flatnonzero(np.diff(contact.astype(int)) == 1) + 1
    ends = np.flatnonzero(np.diff(contact.astype(int)) == -1) + 1
    # every stance cut at its end: the foot runs off the plate's edge (unmeasured), as the
    # pig-flatfoot left foot does
    analysed = one_leg["analysed"].values.copy()
    states = one_leg["contact_state"].values.copy()
    cuts = []
    for end in ends:
        analysed[end - 3 : end + 2] = False
        states[end - 3 : end + 2] = "unmeasured"
        cuts.append((end - 3, end + 1))
    contact = contact.copy()
    for end in ends:
        contact[end - 3 : end + 2] = False
    cut = one_leg.assign(
        analysed=("time", analysed),
        contact_state=("time", states),
        contact=("time", contact),
    )
    assert stance_frames(cut) == [] and contact.any()
    section = html_text(summary_section(cut))
    assert "the foot never touches the ground" not in section
    assert "no complete stance: ground contact" in section
    for start, (a, b) in zip(starts, cuts, strict=True):
        assert f"ground contact {time[start]:.3f}–{time[a - 1]:.3f} s is cut" in section
        assert f"{time[a]:.3f}–{time[b]:.3f} s: this foot on the ground where no plate" in section


#: The checks table's cells that wrap: every number, limit and time span is one line.
CHECK_CELLS = """(() => {
  const wrapped = [];
  for (const cell of document.querySelectorAll("table.checks td:not(:nth-child(3))")) {
    const range = document.createRange();
    range.selectNodeContents(cell);
    const lines = new Set([...range.getClientRects()].map((r) => Math.round(r.top)));
    if (lines.size > 1) wrapped.push(cell.textContent);
  }
  return {wrapped, n: document.querySelectorAll("table.checks td").length};
})()"""


@pytest.mark.parametrize(
    ("media", "width"),
    [("screen", 1280), ("screen", 703), ("print", 703)],  # 703 px: A4 less 12 mm margins
    ids=["1280-px", "narrow", "A4-print"],
)
def test_no_number_limit_or_time_span_of_the_checks_table_wraps(
    walk_report,  # noqa: F811 (the fixture of test_report)
    browser,  # noqa: F811
    media,
    width,
):
    browser.send(
        "Emulation.setDeviceMetricsOverride",
        {"width": width, "height": 900, "deviceScaleFactor": 1, "mobile": False},
    )
    browser.send("Emulation.setEmulatedMedia", {"media": media})
    browser.send("Page.navigate", {"url": walk_report.resolve().as_uri()})
    browser.wait_for("Page.loadEventFired")
    found = browser.evaluate(CHECK_CELLS)
    assert found["n"] > 0
    assert found["wrapped"] == []
