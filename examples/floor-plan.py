"""Write examples/floor-plan.yaml: a random floor plan to print (issue 16's demo).

Run from the repository root:  python examples/floor-plan.py

The scene is :func:`beadpath.generate.floor_plan` of the arguments below, coordinates
rounded to 0.1 mm, with a comment header saying what it holds.
"""

from __future__ import annotations

import textwrap
from pathlib import Path
from typing import Any

import beadpath as bp
import yaml
from beadpath.generate import floor_plan, junctions

OUT = Path(__file__).resolve().parent / "floor-plan.yaml"

#: The generator's arguments.
ARGS: dict[str, Any] = {
    "seed": 7,
    "walls": 7,
    "obstacles": 36,
    "partial": 0.5,
    "rooms": 1,
    "layers": 8,
    "bead_width": 40.0,
    "cell": (1400.0, 2200.0),
    "on_walls": 0.12,
}


def _rounded(x: Any) -> Any:
    if isinstance(x, float):
        return float(round(x, 1))
    if isinstance(x, list):
        return [_rounded(v) for v in x]
    if isinstance(x, dict):
        return {k: v if k == "meta" else _rounded(v) for k, v in x.items()}
    return x


def scene_dict() -> dict[str, Any]:
    """The example's scene as a dict (the generator's, rounded)."""
    args = dict(ARGS)
    data = _rounded(floor_plan(args.pop("seed"), name="floor-plan", **args))
    return data


def header(data: dict[str, Any]) -> str:
    """The comment header of the YAML file: what the scene holds, how to plan it."""
    s = data["structures"]
    j = junctions(data)
    n_obst = len(data["obstacles"].get("circles", [])) + len(data["obstacles"].get("polygons", []))
    forms: dict[str, int] = {}
    for src in data["obstacles"].get("sources", []):
        forms[src["note"]] = forms.get(src["note"], 0) + 1
    legs = sum(len(x["vertices"]) - (x["kind"] == "open") for x in s)
    low = [x["id"] for x in s if "layers" in x and "start_layer" not in x]
    late = [x["id"] for x in s if "start_layer" in x]
    h = data["print"]["layer_height"]
    n = data["print"]["layers"]
    text = (
        f"A floor plan to print (issue 16): {len(s)} structures, {legs} legs. The building's shell "
        f"(closed, id shell), {sum(x['id'].startswith('w') for x in s)} open walls (w0 ...) meeting "
        f"it and each other in {j['T']} T, {j['L']} L (corners included) and {j['X']} X junctions "
        "(every junction is a vertex of each structure that meets there) and a free-standing "
        f"closed room. {n} layers of {h:g} mm ({n * h:g} mm); the low walls {', '.join(low) or '-'} "
        f"have fewer layers, {', '.join(late) or 'none'} starts on layer 1. {n_obst} obstacles "
        f"(circles and boxes), {sum(forms.values())} of them with a height range in "
        f"obstacles.sources (item and note name them: low {forms.get('low', 0)}, high "
        f"{forms.get('high', 0)}, band {forms.get('band', 0)}, above the print "
        f"{forms.get('above', 0)}): each meets only the layers whose band [k h, (k + 1) h] its "
        "range overlaps. A few small circles stand across a wall's leg: that wall goes round them."
    )
    lines = ["# " + line for line in textwrap.wrap(text, 92)]
    lines += [
        "#",
        "#   beadpath plan examples/floor-plan.yaml --planner tangent --out out/",
        "#",
        f"# Written by examples/floor-plan.py (beadpath.generate.floor_plan, seed {ARGS['seed']}); mm.",
    ]
    return "\n".join(lines) + "\n"


class _Flow(yaml.SafeDumper):
    """Lists of numbers in flow style: ``[x, y]``."""


_Flow.add_representer(
    list,
    lambda d, v: d.represent_sequence(
        "tag:yaml.org,2002:seq", v, flow_style=all(not isinstance(x, (list, dict)) for x in v)
    ),
)


def main() -> Path:
    data = scene_dict()
    bp.Scene.from_dict(data)  # valid as written
    OUT.write_text(header(data) + yaml.dump(data, Dumper=_Flow, sort_keys=False), encoding="utf-8")
    return OUT


if __name__ == "__main__":
    print(main())
