"""The docs stay in step with the registry and the CLI."""

from __future__ import annotations

import re
from pathlib import Path

import beadpath as bp

ROOT = Path(__file__).resolve().parents[1]


def test_every_registered_planner_has_a_row_in_planners_md():
    text = (ROOT / "docs" / "planners.md").read_text()
    rows = set(re.findall(r"^\| `([a-z_]+)` \|", text, flags=re.M))
    missing = [p.name for p in bp.planners() if p.name not in rows]
    assert not missing, f"docs/planners.md lacks rows for {missing}"


def test_readme_holds_the_two_setup_commands_and_ci_runs_the_test_one():
    readme = (ROOT / "README.md").read_text()
    ci = (ROOT / ".ci" / "run").read_text()
    assert "pip install -e . && beadpath demo" in readme
    test_cmd = "pip install -e '.[test]' && pytest"
    assert test_cmd in readme
    assert test_cmd in ci
