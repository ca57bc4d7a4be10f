"""Long planning releases the GIL: another Python thread keeps running meanwhile."""

from __future__ import annotations

import threading

import beadpath as bp


def test_planning_releases_the_gil():
    scene = bp.Scene.paper(structure="closed", arrangement="periodic", count=128)
    done = threading.Event()
    result: dict[str, str] = {}

    def work() -> None:
        # a fine grid: a few hundred ms of Rust with the GIL released
        result["status"] = bp.plan(scene, "dijkstra", grid_size=0.5).status
        done.set()

    t = threading.Thread(target=work)
    ticks_while_planning = 0
    t.start()
    while not done.is_set():
        ticks_while_planning += 1  # only runs if the planner thread let go of the GIL
        done.wait(0.001)
    t.join()
    assert result["status"] == "exact"
    # With the GIL held for the whole plan this loop could not run between the start
    # of the plan and its end; it runs hundreds of times when the GIL is released.
    assert ticks_while_planning > 20
