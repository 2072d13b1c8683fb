"""Shared test settings: Hypothesis profiles and the path to ../shared data."""

import os
from pathlib import Path

import pytest
from hypothesis import settings

# "ci" bounds the examples so that the whole suite stays fast; "thorough" for local runs.
settings.register_profile("ci", max_examples=30, deadline=None)
settings.register_profile("thorough", max_examples=500, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

SHARED_DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "opensim-walk"


@pytest.fixture
def shared_data() -> Path:
    """The measured walking trial in ../shared, or a skip with the reason."""
    if not SHARED_DATA.is_dir():
        pytest.skip(f"shared data not found at {SHARED_DATA}")
    return SHARED_DATA
