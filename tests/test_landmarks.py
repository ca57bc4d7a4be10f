"""A* with landmarks (ALT, issue 19 part 2): the `landmarks` parameter of `astar` on a
kept `bp.Site` and on `bp.GridMap` gives the plain search's lengths and costs, across
obstacle changes too; bad counts are refused naming the field."""

from __future__ import annotations

import math

import beadpath as bp
import numpy as np
import pytest
from beadpath.errors import InvalidInputError


def _lengths(r: bp.PlanResult) -> list[tuple[str, float | None]]:
    return [(leg.status, leg.metrics.get("length") if leg.metrics else None) for leg in r.legs]


def _same(a: bp.PlanResult, b: bp.PlanResult) -> None:
    assert a.status == b.status
    for (sa, la), (sb, lb) in zip(_lengths(a), _lengths(b), strict=True):
        assert sa == sb
        if la is not None:
            assert lb is not None and math.isclose(la, lb, rel_tol=1e-9)


@pytest.mark.parametrize("count", [1, 4])
def test_site_with_landmarks_plans_what_a_fresh_plan_plans(count):
    scene = bp.Scene.paper("closed", "random", 64, seed=3)
    site = bp.Site(scene)
    for _ in range(2):  # built with the planner, then kept
        _same(site.plan("astar", grid_size=8, landmarks=count), bp.plan(site.scene(), "astar", grid_size=8))
    # a disc added across the first leg: the old fields could overestimate; the plan
    # must be the fresh one of the changed scene (twice: without, then with new fields)
    (x0, y0), (x1, y1) = scene.structure.vertices[:2]
    site.add_circle((x0 + x1) / 2, (y0 + y1) / 2, 40.0)
    fresh = bp.plan(site.scene(), "astar", grid_size=8)
    for _ in range(2):
        _same(site.plan("astar", grid_size=8, landmarks=count), fresh)
    site.remove(0)
    _same(site.plan("astar", grid_size=8, landmarks=count), bp.plan(site.scene(), "astar", grid_size=8))


def test_the_first_plan_after_the_landmarks_are_built_is_a_warm_one():
    # the build primes the search memory (mapped ahead of the first query): the first
    # plan's legs are the warm plan's, point for point, with the same expansions
    site = bp.Site(bp.Scene.paper("closed", "random", 64, seed=5))
    first, warm = (site.plan("astar", grid_size=6, landmarks=3) for _ in range(2))
    for a, b in zip(first.legs, warm.legs, strict=True):
        assert a.status == b.status and a.stats["expansions"] == b.stats["expansions"]
        assert np.array_equal(a.points, b.points)
    occ = np.random.default_rng(7).random((150, 110)) < 0.25
    occ[0, 0] = occ[149, 109] = False
    grid = bp.GridMap(occ, landmarks=3)
    p, q = grid.path((0, 0), (149, 109)), grid.path((0, 0), (149, 109))
    assert p.cells is not None and np.array_equal(p.cells, q.cells)
    assert p.cost == q.cost and p.expansions == q.expansions


def test_a_one_shot_plan_with_landmarks_is_the_plain_plan():
    scene = bp.Scene.paper("open", "periodic", 128)
    _same(bp.plan(scene, "astar", landmarks=2), bp.plan(scene, "astar"))


def test_grid_map_with_landmarks_costs_what_it_costs_without():
    rng = np.random.default_rng(19)
    occ = rng.random((120, 90)) < 0.3
    occ[0, 0] = occ[119, 89] = occ[60, 3] = False
    plain, alt = bp.GridMap(occ), bp.GridMap(occ, landmarks=4)
    cells = [(0, 0), (119, 89), (60, 3)] + [tuple(c) for c in np.argwhere(~occ)[::977]]
    for a in cells:
        for b in cells[:4]:
            p, q = plain.path(a, b), alt.path(a, b)
            assert p.status == q.status
            if p.cells is not None:
                assert math.isclose(p.cost, q.cost, rel_tol=1e-12)


@pytest.mark.parametrize("bad", [-1, 17, 2.5, "four", True])
def test_bad_landmark_counts_are_refused(bad):
    with pytest.raises(InvalidInputError) as e:
        bp.GridMap(np.zeros((4, 4), bool), landmarks=bad)
    assert e.value.field == "landmarks"
    if not isinstance(bad, str | bool):
        with pytest.raises(InvalidInputError) as e:
            bp.Site(bp.Scene.paper("open", "periodic", 9)).plan("astar", landmarks=bad)
        assert e.value.field == "landmarks"
