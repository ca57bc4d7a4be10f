"""Write examples/online-hexagon.yaml and examples/online-events.yaml: the paper's closed
hexagon among 64 random point obstacles, half of them hidden until the head's sensor
sees them, and a bucket put down and a column taken away while it prints (issue 17).

Run from the repository root:  python examples/online-hexagon.py

The scene is ``Scene.paper("closed", "random", 64, seed)`` of a feasible seed
(``shared/data/feasible-seeds.json``) with every second obstacle moved into the events'
``hidden`` list; the bucket is put on the first path 150 mm past where it appears.
"""

from __future__ import annotations

from pathlib import Path

import beadpath as bp
import yaml
from beadpath.online.pieces import cut

HERE = Path(__file__).resolve().parent
SEED = 5
BUCKET_AT = 350.0  # mm printed when the bucket is put down
BUCKET_AHEAD = 150.0  # mm further along the first path, where it stands
BUCKET_R = 25.0


def main() -> None:
    full = bp.Scene.paper("closed", "random", 64, SEED)
    circles = [list(map(float, c)) for c in full.obstacles.circles]
    known, hidden = circles[0::2], circles[1::2]
    d = full.to_dict()
    d["name"] = f"online-hexagon-seed{SEED}"
    d["obstacles"] = {"circles": [[round(v, 3) for v in c] for c in known]}
    scene = bp.Scene.from_dict(d)
    # the bucket: on the path the printer would take, beyond the look-ahead
    sim = bp.online.Simulator(scene, bp.online.Events(), "tangent")
    sim.start()
    head, _ = cut(sim.rest, BUCKET_AT + BUCKET_AHEAD)
    x, y = head[-1][0].point(1.0) if hasattr(head[-1][0], "sweep") else head[-1][0].end
    events = {
        "sensor": {"range": 150.0, "fov": 360.0},
        "lookahead": 20.0,
        "speed": 50.0,
        "hidden": {"circles": [[round(v, 3) for v in c] for c in hidden]},
        "events": [
            {
                "at_length": BUCKET_AT,
                "add": {"circles": [[round(float(x), 3), round(float(y), 3), BUCKET_R]]},
            },
            {"at_time": 24.0, "remove": [3]},
        ],
    }
    head_s = "# The paper's closed hexagon among 32 known point obstacles (seed {0}); 32 more are\n"
    head_s += "# hidden in online-events.yaml. Written by examples/online-hexagon.py.\n"
    (HERE / "online-hexagon.yaml").write_text(head_s.format(SEED) + scene.to_yaml(), encoding="utf-8")
    ev_head = (
        "# Events of examples/online-hexagon.yaml (written by examples/online-hexagon.py):\n"
        "# a sensor of 150 mm range, 32 hidden point obstacles, a bucket put down on the path\n"
        f"# when {BUCKET_AT:g} mm are printed, and known obstacle 3 taken away at 24 s.\n"
    )
    text = yaml.safe_dump(events, sort_keys=False, default_flow_style=None)
    (HERE / "online-events.yaml").write_text(ev_head + text, encoding="utf-8")


if __name__ == "__main__":
    main()
