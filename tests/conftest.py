"""Shared fixtures: the shared data directory and a few scenes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest


def shared_dir() -> Path | None:
    """``$BEADPATH_SHARED``, or the first ``shared/`` beside an ancestor of this file."""
    env = os.environ.get("BEADPATH_SHARED")
    if env:
        return Path(env)
    for parent in Path(__file__).resolve().parents:
        cand = parent.parent / "shared"
        if (cand / "data").is_dir():
            return cand
        cand = parent / "shared"
        if (cand / "data").is_dir():
            return cand
    return None


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The MovingAI maps of the shared data directory (skips when it is missing)."""
    root = shared_dir()
    if root is None or not (root / "data" / "movingai").is_dir():
        pytest.skip("shared/data/movingai not found; set BEADPATH_SHARED")
    return root / "data" / "movingai"
