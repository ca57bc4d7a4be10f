"""grid_path reproduces the MovingAI optimal lengths (shared/data/movingai, see its README)."""

from __future__ import annotations

import math
from pathlib import Path

import beadpath as bp
import numpy as np
import pytest

SQRT2 = 2**0.5


def load_map(path: Path) -> np.ndarray:
    """A .map file as a bool array (True = blocked): '.' and 'G' passable, all else blocked."""
    lines = path.read_text().splitlines()
    assert lines[0].startswith("type")
    height = int(lines[1].split()[1])
    width = int(lines[2].split()[1])
    assert lines[3].strip() == "map"
    rows = lines[4 : 4 + height]
    grid = np.array([[ch not in ".G" for ch in row[:width]] for row in rows], dtype=bool)
    assert grid.shape == (height, width)
    return grid


def load_scen(path: Path) -> list[tuple[tuple[int, int], tuple[int, int], float]]:
    """Scenarios as ((row, col) start, (row, col) goal, optimal length)."""
    out = []
    for line in path.read_text().splitlines()[1:]:
        f = line.split("\t") if "\t" in line else line.split()
        if len(f) < 9:
            continue
        sx, sy, gx, gy = (int(v) for v in f[4:8])
        out.append(((sy, sx), (gy, gx), float(f[8])))
    return out


def check_path(grid: np.ndarray, res: bp.GridPathResult, start, goal) -> None:
    cells = res.cells
    assert cells is not None and tuple(cells[0]) == start and tuple(cells[-1]) == goal
    assert not grid[cells[:, 0], cells[:, 1]].any()
    steps = np.diff(cells, axis=0)
    assert np.abs(steps).max(initial=0) <= 1 and (np.abs(steps).sum(axis=1) > 0).all()
    cost = 0.0
    for (r, c), (dr, dc) in zip(cells[:-1], steps, strict=True):
        if dr and dc:
            assert not grid[r + dr, c] and not grid[r, c + dc], "corner cut"
            cost += SQRT2
        else:
            cost += 1.0
    assert cost == pytest.approx(res.cost, rel=1e-9)


@pytest.mark.parametrize("planner", ["astar", "dijkstra"])
@pytest.mark.parametrize(("name", "limit"), [("arena", None), ("lak507d", 300)])
def test_movingai_optimal_lengths(movingai_dir, planner, name, limit):
    grid = load_map(movingai_dir / f"{name}.map")
    scens = load_scen(movingai_dir / f"{name}.map.scen")[:limit]
    assert scens
    for start, goal, optimal in scens:
        res = bp.grid_path(grid, start, goal, planner)
        if start == goal:
            assert res.status == "exact" and res.cost == 0
        elif optimal == 0:
            assert res.status == "infeasible" and res.reason
        else:
            assert res.status == "exact", (start, goal, res.reason)
            assert res.cost == pytest.approx(optimal, rel=1e-4), (start, goal)
            check_path(grid, res, start, goal)


def test_grid_path_blocked_and_disconnected():
    grid = np.zeros((5, 5), dtype=bool)
    grid[:, 2] = True
    res = bp.grid_path(grid, (0, 0), (4, 4))
    assert res.status == "infeasible" and res.cells is None and res.reason
    grid[2, 2] = False
    res = bp.grid_path(grid, (0, 0), (4, 4), "dijkstra")
    assert res.status == "exact"
    check_path(grid, res, (0, 0), (4, 4))


def test_no_corner_cutting():
    grid = np.array([[False, True], [True, False]])
    assert bp.grid_path(grid, (0, 0), (1, 1)).status == "infeasible"


def test_grid_map_answers_many_queries_like_grid_path():
    rng = np.random.default_rng(7)
    occ = rng.random((60, 80)) < 0.25
    free = np.argwhere(~occ)
    m = bp.GridMap(occ)
    assert m.shape == (60, 80)
    for _ in range(40):
        s, g = (tuple(int(v) for v in free[i]) for i in rng.integers(0, len(free), 2))
        for planner in ("astar", "dijkstra"):
            one = bp.grid_path(occ, s, g, planner)
            many = m.path(s, g, planner)
            assert one.status == many.status
            assert one.cost == many.cost or (math.isinf(one.cost) and math.isinf(many.cost))


def test_grid_map_bad_cells_name_the_field():
    m = bp.GridMap(np.zeros((4, 4), bool))
    with pytest.raises(bp.InvalidInputError, match="goal"):
        m.path((0, 0), (4, 0))
    with pytest.raises(bp.InvalidInputError, match="start"):
        m.path((-1, 0), (1, 1))
