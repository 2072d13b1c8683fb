"""Check that a refactor changes no output: the same commands on two versions, byte for byte.

Run: ``python benchmarks/identical_outputs.py [REF]`` (default ``REF`` = ``main``) from the
repository. It checks out ``REF`` into a temporary git worktree, runs the same command lines
with that version's ``src`` and with this working tree's ``src`` (each first on
``PYTHONPATH``, in a fresh folder of the same name), and compares every CSV file they write
and what they print, byte for byte. Exit status 0 when all agree, 1 otherwise (the first
differing line of each file is printed).

The commands are those of the README on the demo's synthetic walk and on the measured trials
in ``../shared/data`` (skipped with a note when that folder is absent): ``demo``, ``analyze``
(one-leg, half-cycle with muscles and normalised, two-legged, other contact models, per
unit), ``validate``, ``inverse`` and ``batch``. Figures (PNG, SVG, HTML) and files with
timings (``summary.csv``) are not compared.
"""

from __future__ import annotations

import argparse
import difflib
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "data"
WALK = SHARED / "opensim-walk"
PIG = SHARED / "pig-flatfoot" / "walk.c3d"

#: The OpenSim walk's TRC has no ankle or knee markers: stand-ins by a marker map (written into
#: each run's folder), as the tests read it (tests/test_io_opensim.py).
TRC_MAP_FILE = "trc_map.toml"
TRC_MAP = "".join(
    f"""[{side}]
mtp = "{s}.Toe.Lat"
ankle = {{ mean = ["{s}.Heel", "{s}.Midfoot.Lat"] }}
knee = "{s}.Shank.Upper"
shoulder = "{s}.Acromium"
heel = "{s}.Heel"
toe = "{s}.Toe.Tip"
"""
    for side, s in (("right", "R"), ("left", "L"))
)

#: Files whose bytes may differ between two runs of the same version (timings, figures).
NOT_COMPARED = {"summary.csv"}
COMPARED_SUFFIXES = {".csv"}


def commands() -> list[tuple[str, list[str]]]:
    """(name, arguments) of every command line to compare; ``demo/`` is written first."""
    demo = [
        ("demo", ["demo", "--out", "demo"]),
        (
            "analyze-demo",
            [
                "analyze",
                "demo/walk_right.csv",
                "--body-mass",
                "70",
                "--contralateral",
                "demo/walk_left.csv",
            ],
        ),
        (
            "analyze-demo-muscles",
            [
                "analyze",
                "demo/walk_right.csv",
                "--body-mass",
                "70",
                "--contralateral",
                "half-cycle",
                "--muscles",
                "soleus-gastrocnemius",
                "--normalise",
            ],
        ),
        (
            "analyze-demo-bilateral",
            [
                "analyze",
                "demo/walk_right.csv",
                "--body-mass",
                "70",
                "--contralateral",
                "demo/walk_left.csv",
                "--model-kind",
                "bilateral",
            ],
        ),
        (
            "analyze-demo-weld-per-unit",
            [
                "analyze",
                "demo/walk_right.csv",
                "--body-mass",
                "70",
                "--contact",
                "weld",
                "--per-unit",
            ],
        ),
        (
            "validate-demo",
            [
                "validate",
                "demo/walk_right.csv",
                "--body-mass",
                "70",
                "--contralateral",
                "demo/walk_left.csv",
                "--cutoff",
                "none",
            ],
        ),
        ("inverse-demo", ["inverse", "demo/walk_right.csv", "--body-mass", "70", "--start", "0.3"]),
        ("batch-demo", ["batch", "demo/walk_*.csv", "--body-mass", "70", "--validate"]),
    ]
    walk = []
    if WALK.is_dir():
        right, left = str(WALK / "right.csv"), str(WALK / "left.csv")
        model = ["--model", str(WALK / "segments_opensim.toml")]
        walk = [
            ("inverse-walk", ["inverse", right, *model]),
            ("inverse-walk-markers", ["inverse", str(WALK / "right_markers.csv"), *model]),
            ("validate-walk", ["validate", right, *model, "--contralateral", left]),
            (
                "analyze-walk-muscles",
                [
                    "analyze",
                    right,
                    *model,
                    "--contralateral",
                    "half-cycle",
                    "--muscles",
                    "soleus-gastrocnemius",
                    "--normalise",
                ],
            ),
            (
                "analyze-walk-bilateral",
                ["analyze", right, *model, "--contralateral", left, "--model-kind", "bilateral"],
            ),
            (
                "analyze-walk-mtp",
                ["analyze", right, *model, "--contact", "mtp", "--belt-speed", "0"],
            ),
            (
                "analyze-trc",
                [
                    "analyze",
                    str(WALK / "raw" / "subject01_walk.trc"),
                    "--forces",
                    str(WALK / "raw" / "subject01_walk_grf.mot"),
                    "--marker-map",
                    TRC_MAP_FILE,
                    "--body-mass",
                    "72.6",
                    "--contralateral",
                    "other-side",
                ],
            ),
        ]
    pig = []
    if PIG.is_file():
        # As a lab runs it: the file's joint centres, body mass, clock and events.
        pig = [
            ("inverse-pig", ["inverse", str(PIG), "--side", "right", "--body-mass", "66.5"]),
            ("analyze-pig", ["analyze", str(PIG)]),
            ("analyze-pig-left", ["analyze", str(PIG), "--side", "left"]),
            ("validate-pig", ["validate", str(PIG)]),
        ]
    return demo + walk + pig


def run_all(src: Path, folder: Path) -> dict[str, tuple[int, str, str]]:
    """Run every command with ``src`` first on the path, in ``folder``: name -> status, out, err."""
    environment = {**os.environ, "PYTHONPATH": str(src), "MPLBACKEND": "Agg"}
    launcher = "import sys; from inducedgait.cli import main; sys.exit(main())"
    check = subprocess.run(
        [sys.executable, "-c", "import inducedgait; print(inducedgait.__file__)"],
        env=environment,
        capture_output=True,
        text=True,
        check=True,
    )
    if not check.stdout.strip().startswith(str(src)):
        raise SystemExit(f"inducedgait imported from {check.stdout.strip()}, not from {src}")
    (folder / TRC_MAP_FILE).write_text(TRC_MAP)
    results = {}
    for name, arguments in commands():
        out = [] if arguments[0] == "demo" else ["--out", name]
        done = subprocess.run(
            [sys.executable, "-c", launcher, *arguments, *out],
            cwd=folder,
            env=environment,
            capture_output=True,
            text=True,
        )
        results[name] = (done.returncode, done.stdout, done.stderr)
    return results


def outputs(folder: Path) -> dict[str, bytes]:
    """Every compared file under ``folder``, by its relative path."""
    return {
        str(path.relative_to(folder)): path.read_bytes()
        for path in sorted(folder.rglob("*"))
        if path.is_file() and path.suffix in COMPARED_SUFFIXES and path.name not in NOT_COMPARED
    }


def _steady(text: str) -> str:
    """Printed text without what differs from run to run (the batch's timings)."""
    return re.sub(r"\d+(\.\d+)? (s|trials/s)\b", "<time>", text)


def first_difference(a: str, b: str) -> str:
    for line in difflib.unified_diff(a.splitlines(), b.splitlines(), "before", "after", n=0):
        if line.startswith(("-", "+")) and not line.startswith(("---", "+++")):
            return line[:200]
    return "(line endings or trailing bytes)"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ref", nargs="?", default="main", help="git revision to compare with")
    ref = parser.parse_args().ref
    with tempfile.TemporaryDirectory() as temporary:
        base = Path(temporary)
        tree = base / "tree"
        subprocess.run(
            ["git", "worktree", "add", "--detach", str(tree), ref],
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
        try:
            runs = {}
            for label, src in (("before", tree / "src"), ("after", ROOT / "src")):
                folder = base / label
                folder.mkdir()
                runs[label] = (run_all(src, folder), outputs(folder))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT)
        (before, before_files), (after, after_files) = runs["before"], runs["after"]
        problems = []
        for name in before:
            old, new = before[name], after[name]
            if old[0] != new[0]:
                problems.append(f"{name}: exit status {old[0]} before, {new[0]} after")
            for stream, a, b in (("stdout", old[1], new[1]), ("stderr", old[2], new[2])):
                a = _steady(a.replace(str(base / "before"), "<out>"))
                b = _steady(b.replace(str(base / "after"), "<out>"))
                if a != b:
                    problems.append(f"{name}: {stream} differs: {first_difference(a, b)}")
        for path in sorted(set(before_files) | set(after_files)):
            if path not in after_files or path not in before_files:
                problems.append(f"{path}: only {'before' if path in before_files else 'after'}")
            elif before_files[path] != after_files[path]:
                problems.append(
                    f"{path}: differs: "
                    f"{first_difference(before_files[path].decode(), after_files[path].decode())}"
                )
        failed = [name for name, (status, _, _) in after.items() if status != 0]
        n_bytes = sum(len(data) for data in after_files.values())
        print(
            f"{len(before)} commands, {len(after_files)} files ({n_bytes / 1e6:.1f} MB) "
            f"compared with {ref}"
        )
        if failed:
            print("commands that stop with an error (in both versions alike): " + ", ".join(failed))
        for problem in problems:
            print(problem)
        if not problems:
            print("identical: every exit status, printed line and CSV byte")
        return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
