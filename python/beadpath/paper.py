"""The paper's presets: its planners and headline cases, and how the demo picks their scenes.

The scene shapes themselves (800 x 800 mm, bead 20 mm, clearance 20 mm, the open wall and
the closed hexagon) come from :meth:`beadpath.scene.Scene.paper`; this module holds the
choices made on top of them (which planners, which four cases, which seed).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = [
    "DEMO_CASES",
    "DEMO_SEED",
    "FEASIBLE_SEEDS",
    "PAPER_PLANNERS",
    "default_seed",
    "demo_scene",
    "planner_order",
]

#: The paper's four planners; ``demo`` runs those of them that are registered.
PAPER_PLANNERS: tuple[str, ...] = ("dijkstra", "astar", "rrt", "prm")

#: The paper's four headline cases: (name, structure, arrangement, obstacle count).
DEMO_CASES: tuple[tuple[str, str, str, int], ...] = (
    ("random-open-256", "open", "random", 256),
    ("random-closed-64", "closed", "random", 64),
    ("periodic-open-128", "open", "periodic", 128),
    ("periodic-closed-128", "closed", "periodic", 128),
)

#: First seed tried for the demo scenes, and the planners' seed.
DEMO_SEED = 1

#: The first feasible scene seed of random paper scenes (every leg has a clear path:
#: ``tangent`` exact on each, clearance 20 mm), by (structure, arrangement, count). Copied
#: from the project's search of seeds from 1 (``shared/data/feasible-seeds.json``: the
#: first ten feasible seeds of each case; e.g. closed random 64: 5, 6, 9, 11, ...; seed 1
#: of that case is infeasible). ``beadpath scene paper`` defaults to these.
FEASIBLE_SEEDS: dict[tuple[str, str, int], int] = {
    ("open", "random", 128): 1,
    ("open", "random", 256): 1,
    ("closed", "random", 32): 1,
    ("closed", "random", 64): 5,
}


def default_seed(structure: str, arrangement: str, count: int) -> tuple[int, bool]:
    """The default seed of a paper scene and whether it is known to be feasible.

    A random case of :data:`FEASIBLE_SEEDS` gets its first feasible seed; a periodic
    arrangement ignores the seed (1, feasible or not is the arrangement's); any other
    random case gets 1, not checked (``beadpath plan`` tells)."""
    if arrangement == "random" and (structure, arrangement, count) in FEASIBLE_SEEDS:
        return FEASIBLE_SEEDS[(structure, arrangement, count)], True
    return 1, False


#: How many seeds :func:`demo_scene` tries before it falls back to :data:`DEMO_SEED`.
_SEED_TRIES = 1000


def demo_scene(structure: str, arrangement: str, count: int) -> tuple[Scene, int]:
    """The demo scene of a headline case and its seed.

    The paper reports its headline cases on instances where every vertex is clear (no
    planner can print through a vertex inside an obstacle's clearance), so the demo takes
    the first seed from :data:`DEMO_SEED` whose scene has all vertices clear.
    """
    from beadpath.scene import Scene

    for seed in range(DEMO_SEED, DEMO_SEED + _SEED_TRIES):
        scene = Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=seed)  # type: ignore[arg-type]
        if not scene.blocked_vertices():
            return scene, seed
    scene = Scene.paper(structure=structure, arrangement=arrangement, count=count, seed=DEMO_SEED)  # type: ignore[arg-type]
    return scene, DEMO_SEED


def planner_order(registered: list[str]) -> list[str]:
    """``registered`` planner names with the paper's four first (those registered), then the rest."""
    names = [n for n in PAPER_PLANNERS if n in registered]
    return names + [n for n in registered if n not in PAPER_PLANNERS]
