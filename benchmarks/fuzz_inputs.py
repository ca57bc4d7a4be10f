"""Mutation fuzzing of every file entry point: hostile input must be normal input.

``python -m benchmarks.fuzz_inputs [--mutants N] [--seed S] [--formats a,b] [--out DIR]``
writes valid files with the independent tools (ezdxf, ifcopenshell, laspy, Pillow,
json/YAML; beadpath's own plan, export and settings for its formats), mutates each one
``N`` times (seeded: the same seed, the same mutants) and runs every mutant through the
commands and the API calls that read such a file. A finding is:

- ``exit``: a CLI exit code the command never gives for bad input (not 0, 2, or the
  command's own "no" code);
- ``traceback``: ``Traceback`` in the CLI's stderr;
- ``no field``: an exit-2 message that names nothing (no ``invalid FIELD = VALUE``, no
  ``FILE:LINE:``, no file and no ``key``/``field``), or an API error whose ``field`` is None;
- ``leak``: an error message that passes on a Python exception (``KeyError: 'goal'``);
- ``long message``: an exit-2 run whose stderr has a line longer than
  :data:`LONGEST_MESSAGE` (a value the input made huge, quoted whole);
- ``api``: an API call raised an exception that is not a :class:`~beadpath.errors.BeadpathError`;
- ``crash``: the process died (a signal: an abort, a segfault);
- ``timeout``: no answer within ``--timeout`` seconds;
- ``memory``: a ``MemoryError`` under the address-space limit (``--memory`` MB);
- ``overwrite``: an output named like the input changed the input.

The mutants run in a worker subprocess (one interpreter for many mutants, as
``tests/corpus/driver.py`` does) whose address space is limited by ``resource.setrlimit``;
it is restarted after a crash or a timeout. Each distinct finding (its kind, target and
the place it was raised) is written to ``--out`` with the mutant that gave it, and
re-run in a fresh ``python -m beadpath.cli`` to confirm it. ``tests/test_fuzz_inputs.py``
runs a small seeded run of this; ``docs/contributing.md`` has the long run's command.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import random
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import traceback
import zlib
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
CORPUS = ROOT / "tests" / "corpus"

# --------------------------------------------------------------------------- valid inputs

SCENE = {
    "name": "fuzz",
    "workspace": {"width": 800, "height": 800},
    "bead_width": 20,
    "clearance": 10,
    "structure": {"kind": "open", "vertices": [[100, 100], [400, 420], [700, 700]]},
    "obstacles": {
        "circles": [[400, 200, 10], [250, 300, 0]],
        "polygons": [[[500, 600], [560, 600], [560, 640]]],
    },
    "planner": {"name": "tangent", "seed": 0},
}

PRINT_SCENE = {
    "name": "fuzz-print",
    "workspace": {"width": 800, "height": 800},
    "bead_width": 20,
    "structures": [
        {"id": "a", "kind": "closed", "vertices": [[100, 100], [300, 100], [300, 300], [100, 300]]},
        {"id": "b", "kind": "open", "vertices": [[400, 400], [700, 700]], "layers": 1},
    ],
    "print": {"layers": 2, "layer_height": 10},
    "obstacles": {"circles": [[550, 300, 20]]},
}

EVENTS = {
    "sensor": {"range": 150.0, "fov": 360.0},
    "lookahead": 20.0,
    "speed": 50.0,
    "hidden": {"circles": [[300, 300, 5], [600, 650, 0]]},
    "events": [
        {"at_length": 200.0, "add": {"circles": [[500, 520, 10]]}},
        {"at_time": 5.0, "remove": [0]},
    ],
}

STREAM = [
    {"add": {"circles": [[500, 520, 10]]}},
    {"remove": [0]},
    {"move": {"id": 1, "by": [10, 0]}},
    {"add": {"circles": [[300, 120, 25]]}, "hidden": True},
]

#: The wall (a structure, mm) imported beside a file that has none (a map, a scan, an IFC model).
WALLS = {
    "ifc": [[1000, 15000], [20000, 15500]],
    "ros": [[-800, 1100], [2800, 1200]],
    "las": [[100, 2000], [3800, 2500]],
    "ply": [[100, 2000], [3800, 2500]],
}


def _wall(d: Path, fmt: str) -> None:
    line = {"type": "LineString", "coordinates": WALLS[fmt]}
    doc = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": {"role": "structure"}, "geometry": line}],
    }
    (d / "wall.geojson").write_text(json.dumps(doc), encoding="utf-8")


def _dump_yaml(data: Any) -> str:
    import yaml

    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None)


def _cli(*argv: str) -> None:
    subprocess.run([sys.executable, "-m", "beadpath.cli", *argv], check=True, capture_output=True)


def _dxf(d: Path) -> Path:
    import ezdxf

    doc = ezdxf.new("R2010")
    doc.header["$INSUNITS"] = 4
    msp = doc.modelspace()
    blk = doc.blocks.new("COL")
    blk.add_circle((0, 0), 30)
    msp.add_lwpolyline(
        [(0, 0), (2000, 0), (2000, 1500), (0, 1500)], close=True, dxfattribs={"layer": "WORKSPACE"}
    )
    msp.add_lwpolyline([(200, 200), (1800, 1300)], dxfattribs={"layer": "STRUCTURE"})
    msp.add_circle((600, 400), 80, dxfattribs={"layer": "COLUMNS"})
    msp.add_lwpolyline([(900, 900), (1100, 900, 0, 0, 0.5), (1100, 1100)], dxfattribs={"layer": "WALLS"})
    msp.add_line((100, 1200), (500, 1250), dxfattribs={"layer": "PIPES"})
    msp.add_arc((1500, 300), 100, 0, 200, dxfattribs={"layer": "WALLS"})
    msp.add_ellipse((1400, 1000), (120, 0, 0), 0.5, dxfattribs={"layer": "WALLS"})
    msp.add_spline([(300, 700), (400, 800), (500, 700), (600, 800)], dxfattribs={"layer": "WALLS"})
    msp.add_blockref("COL", (1200, 500), dxfattribs={"layer": "COLUMNS", "xscale": 2, "rotation": 30})
    hatch = msp.add_hatch(dxfattribs={"layer": "PIT"})
    hatch.paths.add_polyline_path([(1600, 600), (1800, 600), (1800, 800), (1600, 800)], is_closed=True)
    msp.add_text("note", dxfattribs={"layer": "TEXT"}).set_placement((10, 10))
    path = d / "site.dxf"
    doc.saveas(path)
    return path


def _ifc(d: Path) -> Path:
    from benchmarks.import_ifc import write_floor

    _wall(d, "ifc")
    path = d / "site.ifc"
    write_floor(path, 2, 2)
    return path


def _geojson(d: Path) -> Path:
    from shapely.geometry import LineString, Point, Polygon, mapping

    feats = [
        ({"role": "workspace"}, Polygon([(0, 0), (2000, 0), (2000, 1500), (0, 1500)])),
        ({"role": "structure"}, LineString([(200, 200), (1800, 1300)])),
        ({"role": "obstacle", "radius": 40}, Point(600, 400)),
        (
            {"role": "obstacle"},
            Polygon([(900, 900), (1100, 900), (1100, 1100)], [[(950, 950), (1050, 950), (1050, 1000)]]),
        ),
        ({"role": "obstacle", "width": 30, "name": "pipe"}, LineString([(100, 1200), (500, 1250)])),
    ]
    doc = {
        "type": "FeatureCollection",
        "features": [{"type": "Feature", "properties": p, "geometry": mapping(g)} for p, g in feats],
    }
    path = d / "site.geojson"
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


def _ros(d: Path, suffix: str) -> Path:
    import numpy as np
    from PIL import Image

    _wall(d, "ros")
    img = np.full((60, 80), 254, np.uint8)
    img[:3, :] = img[-3:, :] = 0
    img[20:30, 30:40] = 0
    img[40:50, 60:70] = 205
    Image.fromarray(img).save(d / f"map{suffix}")
    path = d / f"map-{suffix[1:]}.yaml"
    path.write_text(
        f"image: map{suffix}\nresolution: 0.05\norigin: [-1.0, -0.5, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
        encoding="utf-8",
    )
    return path


def _points():
    import numpy as np

    rng = np.random.default_rng(0)
    floor = np.column_stack([rng.uniform(0, 4, 300), rng.uniform(0, 3, 300), rng.normal(0, 0.002, 300)])
    post = np.column_stack([rng.uniform(1, 1.2, 100), rng.uniform(1, 1.2, 100), rng.uniform(0, 1, 100)])
    return np.vstack([floor, post])


def _las(d: Path, suffix: str) -> Path:
    from benchmarks.import_cloud import write

    _wall(d, "las")
    return write(d / f"scan{suffix}", _points())


def _ply(d: Path, binary: bool) -> Path:
    _wall(d, "ply")
    xyz = _points()
    fmt = "binary_little_endian" if binary else "ascii"
    head = f"ply\nformat {fmt} 1.0\ncomment fuzz\nelement vertex {len(xyz)}\n"
    head += "property float x\nproperty float y\nproperty float z\nend_header\n"
    path = d / ("scan-bin.ply" if binary else "scan.ply")
    if binary:
        path.write_bytes(head.encode() + xyz.astype("<f4").tobytes())
    else:
        path.write_text(head + "".join(f"{x:.4f} {y:.4f} {z:.4f}\n" for x, y, z in xyz), encoding="ascii")
    return path


@dataclass
class Base:
    """The valid inputs every target needs beside the mutated one (made once per run)."""

    dir: Path
    scene: Path = field(init=False)
    print_scene: Path = field(init=False)
    toolpath: Path = field(init=False)
    print_toolpath: Path = field(init=False)
    events: Path = field(init=False)

    def __post_init__(self) -> None:
        """Write the scenes and the events, plan them."""
        self.dir.mkdir(parents=True, exist_ok=True)
        self.scene = self.dir / "scene.yaml"
        self.scene.write_text(_dump_yaml(SCENE), encoding="utf-8")
        self.print_scene = self.dir / "print.yaml"
        self.print_scene.write_text(_dump_yaml(PRINT_SCENE), encoding="utf-8")
        _cli("plan", str(self.scene), "--out", str(self.dir / "plan"), "--no-plot")
        _cli(
            "plan",
            str(self.print_scene),
            "--out",
            str(self.dir / "print"),
            "--no-plot",
            "--planner",
            "tangent",
        )
        self.events = self.dir / "events.yaml"
        self.events.write_text(_dump_yaml(EVENTS), encoding="utf-8")
        self.toolpath = self.dir / "plan" / "toolpath.json"
        self.print_toolpath = self.dir / "print" / "toolpath.json"


def _program(base: Base, fmt: str, ext: str) -> Callable[[Path], Path]:
    def make(d: Path) -> Path:
        out = d / f"program_{fmt}{ext}"
        _cli(
            "export",
            str(base.toolpath),
            "--format",
            fmt,
            "--output",
            str(out),
            "--settings",
            "abb-robot" if fmt == "rapid" else ("kuka-robot" if fmt == "krl" else "generic-marlin"),
        )
        return out

    return make


def seeds(base: Base) -> dict[str, list[Callable[[Path], Path]]]:
    """Per format, the functions that write its valid seed files into a directory."""
    import yaml

    def text(name: str, content: str) -> Callable[[Path], Path]:
        def make(d: Path) -> Path:
            (d / name).write_text(content, encoding="utf-8")
            return d / name

        return make

    def copy(src: Path, name: str) -> Callable[[Path], Path]:
        def make(d: Path) -> Path:
            shutil.copyfile(src, d / name)
            return d / name

        return make

    profiles = ROOT / "python" / "beadpath" / "export" / "profiles"
    study = yaml.safe_load((CORPUS / "base" / "study.yaml").read_text(encoding="utf-8"))
    return {
        "scene": [
            text("scene.yaml", _dump_yaml(SCENE)),
            text("scene.json", json.dumps(SCENE)),
            copy(ROOT / "examples" / "site-columns-and-walls.yaml", "site.yaml"),
            text("print.yaml", _dump_yaml(PRINT_SCENE)),
        ],
        "settings": [copy(p, p.name) for p in sorted(profiles.glob("*.yaml"))],
        "study": [text("study.yaml", _dump_yaml(study))],
        "toolpath": [copy(base.toolpath, "toolpath.json"), copy(base.print_toolpath, "print-toolpath.json")],
        "program": [
            _program(base, "gcode", ".gcode"),
            _program(base, "rapid", ".mod"),
            _program(base, "krl", ".src"),
            _program(base, "csv", ".csv"),
            _program(base, "json", ".json"),
        ],
        "events": [text("events.yaml", _dump_yaml(EVENTS)), text("events.json", json.dumps(EVENTS))],
        "stream": [text("stream.jsonl", "".join(json.dumps(e) + "\n" for e in STREAM))],
        "dxf": [_dxf],
        "ifc": [_ifc],
        "geojson": [_geojson],
        "ros": [lambda d: _ros(d, ".pgm"), lambda d: _ros(d, ".png")],
        "las": [lambda d: _las(d, ".las"), lambda d: _las(d, ".laz")],
        "ply": [lambda d: _ply(d, False), lambda d: _ply(d, True)],
    }


# --------------------------------------------------------------------------- mutations

#: Numbers that break naive readers.
HOSTILE_NUMBERS = [
    "0",
    "-0",
    "-1",
    "-1e308",
    "1e308",
    "1e999",
    "-1e999",
    "nan",
    "NaN",
    "inf",
    "-inf",
    ".inf",
    ".nan",
    "1e-320",
    "4294967296",
    "18446744073709551616",
    "99999999999999999999999",
    "-2147483649",
    "1e15",
    "0x10",
    "1_000",
    "2.5",
]
#: Strings that reach programs and terminals.
HOSTILE_TEXT = [
    "",
    "\x00",
    "a\nb",
    "\x1b[31mred\x1b[0m",
    "\u202egnp.exe",
    "名前",
    "e\u0301",
    "\ud7ff",
    "../../x",
    "{layers}",
    "{0}",
    "%s%n",
    ";",
    '"',
    "'",
    "\\",
    "x" * 5000,
    " ",
    "\t",
    "\r\n",
    "NUL",
    "COM1",
]


def _hostile_value(rng: random.Random) -> Any:
    pick = rng.randrange(12)
    if pick == 0:
        return rng.choice([float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 5e-324])
    if pick == 1:
        return rng.choice([-1, 0, 2**31, 2**63, 2**64, 10**30, -(10**30), 10**9])
    if pick == 2:
        return rng.choice(HOSTILE_TEXT)
    if pick == 3:
        return rng.choice([True, False, None])
    if pick == 4:
        return rng.choice([[], {}, [[]], [None], {"": 1}, [1, 2, 3, 4, 5]])
    if pick == 5:  # deep nesting
        v: Any = 1
        for _ in range(rng.choice([50, 500, 5000])):
            v = [v] if rng.random() < 0.7 else {"a": v}
        return v
    if pick == 6:  # a big list
        return [[rng.uniform(-10, 810), rng.uniform(-10, 810), rng.uniform(0, 5)]] * rng.choice(
            [1000, 100_000]
        )
    if pick == 7:
        return rng.uniform(-1e6, 1e6)
    if pick == 8:
        return -rng.uniform(0, 1000)
    if pick == 9:
        return str(rng.uniform(0, 100))
    if pick == 10:
        return rng.choice(HOSTILE_NUMBERS)
    return rng.randrange(-5, 5)


def _nodes(data: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [path]
    if len(path) > 30:  # a deep nest made by an earlier change: its top is enough
        return out
    if isinstance(data, dict):
        for k, v in data.items():
            out += _nodes(v, (*path, k))
    elif isinstance(data, list) and len(data) < 2000:
        for i, v in enumerate(data):
            out += _nodes(v, (*path, i))
    return out


def _set(data: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    parent = data
    for k in path[:-1]:
        parent = parent[k]
    parent[path[-1]] = value
    return data


def _delete(data: Any, path: tuple[Any, ...]) -> Any:
    if not path:
        return data
    parent = data
    for k in path[:-1]:
        parent = parent[k]
    del parent[path[-1]]
    return data


def mutate_tree(data: Any, rng: random.Random) -> Any:
    """One to three structural changes to parsed YAML/JSON: a node replaced by a hostile
    value, deleted, duplicated or given an unknown sibling key."""
    data = json.loads(json.dumps(data, default=str))  # a copy (and dates as text)
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        nodes = _nodes(data)
        path = rng.choice(nodes)
        op = rng.randrange(10)
        if op < 6 or not path:
            data = _set(data, path, _hostile_value(rng))
        elif op < 8:
            data = _delete(data, path)
        elif op == 8:
            parent = data
            for k in path[:-1]:
                parent = parent[k]
            if isinstance(parent, dict):
                parent[rng.choice(["x", "__class__", "🙂", "extra"])] = _hostile_value(rng)
            elif isinstance(parent, list):
                parent.extend([parent[path[-1]]] * rng.choice([1, 10, 10_000]))
        else:
            parent = data
            for k in path[:-1]:
                parent = parent[k]
            if isinstance(parent, list):
                parent.reverse()
            elif isinstance(parent, dict) and path[-1] in parent:
                parent[path[-1]] = [parent[path[-1]]]
    return data


def _numbers(text: bytes, rng: random.Random) -> bytes:
    spans = [m.span() for m in re.finditer(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?", text[:200_000])]
    if not spans:
        return text
    for _ in range(rng.choice([1, 1, 2, 4])):
        a, b = rng.choice(spans)
        text = text[:a] + rng.choice(HOSTILE_NUMBERS).encode() + text[b:]
        spans = [m.span() for m in re.finditer(rb"-?\d+(\.\d+)?([eE][-+]?\d+)?", text[:200_000])]
        if not spans:
            break
    return text


def mutate_bytes(data: bytes, rng: random.Random) -> bytes:
    """A byte-level change: bit flips, a truncation, a chunk deleted, repeated or replaced,
    hostile numbers put in place of numbers, a line repeated (duplicate keys), control
    characters or unicode inserted."""
    if not data:
        return b"\x00"
    op = rng.randrange(9)
    n = len(data)
    if op == 0:
        b = bytearray(data)
        for _ in range(rng.choice([1, 2, 8, 32])):
            b[rng.randrange(n)] ^= 1 << rng.randrange(8)
        return bytes(b)
    if op == 1:
        return data[: rng.randrange(n)]
    if op == 2:
        a = rng.randrange(n)
        return data[:a] + data[a + rng.randrange(1, 64) :]
    if op == 3:
        a = rng.randrange(n)
        chunk = data[a : a + rng.randrange(1, 256)]
        return data[:a] + chunk * rng.choice([2, 10, 1000]) + data[a:]
    if op in (4, 5):
        return _numbers(data, rng)
    if op == 6:
        lines = data.split(b"\n")
        i = rng.randrange(len(lines))
        lines.insert(i, lines[i])
        return b"\n".join(lines)
    if op == 7:
        a = rng.randrange(n + 1)
        ins = rng.choice(HOSTILE_TEXT).encode("utf-8", "surrogatepass")
        return data[:a] + ins + data[a:]
    a = rng.randrange(n)
    return data[:a] + bytes(rng.randrange(256) for _ in range(rng.randrange(1, 16))) + data[a + 8 :]


def _png_chunk(kind: bytes, body: bytes) -> bytes:
    return (
        struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body) & 0xFFFFFFFF)
    )


def mutate_header(data: bytes, suffix: str, rng: random.Random) -> bytes:
    """A format-aware change of a binary header: giant counts and sizes, NaN scales."""
    huge = rng.choice([0, 1, 2**31 - 1, 2**32 - 1, 10**9, 65535])
    if suffix in (".las", ".laz") and len(data) > 227:
        b = bytearray(data)
        spot = rng.choice(["count", "offset", "header", "reclen", "scale", "offsetxyz", "bounds", "vlrs"])
        if spot == "count":
            struct.pack_into("<I", b, 107, huge)
        elif spot == "offset":
            struct.pack_into("<I", b, 96, huge)
        elif spot == "header":
            struct.pack_into("<H", b, 94, huge & 0xFFFF)
        elif spot == "reclen":
            struct.pack_into("<H", b, 105, huge & 0xFFFF)
        elif spot == "vlrs":
            struct.pack_into("<I", b, 100, huge)
        else:
            at = {"scale": 131, "offsetxyz": 155, "bounds": 179}[spot] + 8 * rng.randrange(3)
            struct.pack_into("<d", b, at, rng.choice([0.0, -1.0, float("nan"), float("inf"), 1e300, 1e-300]))
        return bytes(b)
    if suffix == ".png" and data[:8] == b"\x89PNG\r\n\x1a\n":
        w, h = rng.choice([(huge, 1), (1, huge), (huge, huge), (0, 5)])
        ihdr = struct.pack(">II", w & 0xFFFFFFFF, h & 0xFFFFFFFF) + data[24:29]
        return data[:8] + _png_chunk(b"IHDR", ihdr) + data[33:]
    if suffix == ".pgm" and data[:2] == b"P5":
        _, _, rest = data.partition(b"255\n")
        return f"P5\n{huge} {rng.choice([huge, 1, 60])}\n".encode() + b"255\n" + rest
    if suffix == ".ply":
        return re.sub(rb"element vertex \d+", b"element vertex %d" % huge, data, count=1)
    return mutate_bytes(data, rng)


def mutant(path: Path, rng: random.Random) -> bytes:
    """One mutant of the valid file at ``path`` (its bytes)."""
    import yaml

    data = path.read_bytes()
    suffix = path.suffix.lower()
    if suffix in (".yaml", ".yml", ".json", ".geojson") and rng.random() < 0.6:
        try:
            tree = json.loads(data) if suffix in (".json", ".geojson") else yaml.safe_load(data)
        except Exception:
            tree = None
        if tree is not None:
            tree = mutate_tree(tree, rng)
            if suffix in (".json", ".geojson") or rng.random() < 0.3:
                try:
                    return json.dumps(tree, allow_nan=True).encode()
                except (ValueError, RecursionError):
                    pass
            try:
                return yaml.safe_dump(tree, sort_keys=False, allow_unicode=rng.random() < 0.5).encode(
                    "utf-8", "surrogatepass"
                )
            except (yaml.YAMLError, RecursionError, UnicodeEncodeError):
                pass
    if suffix in (".las", ".laz", ".png", ".pgm", ".ply") and rng.random() < 0.5:
        return mutate_header(data, suffix, rng)
    return mutate_bytes(data, rng)


# --------------------------------------------------------------------------- targets


@dataclass(frozen=True)
class Target:
    """A command line (``cli``, with ``{file}``, ``{out}``, ``{scene}``, ... filled in) or an
    API call (``api``: a name in :data:`API`) that reads one format; ``ok`` the exit
    codes it may give (2 for bad input is always allowed); ``output`` the index in the
    command line of an output path that may be set to the input (the overwrite check)."""

    name: str
    cli: tuple[str, ...] = ()
    api: str = ""
    ok: tuple[int, ...] = (0,)
    output: int | None = None
    stdin: str = ""


PLAN = ("plan", "{file}", "--out", "{out}", "--no-plot", "--time-limit", "2")
IMPORT = ("scene", "import", "{file}", "--output", "{out}/scene.yaml")
IMPORT_WALL = ("scene", "import", "{file}", "{dir}/wall.geojson", "--output", "{out}/scene.yaml")


def targets() -> dict[str, list[Target]]:
    """Per format, what reads it."""
    export = ("export", "{toolpath}", "--settings", "{file}", "--output", "{out}/print.x")
    program_out = ("view", "{file}", "--scene", "{scene}", "--output", "{out}/view.html")
    return {
        "scene": [
            Target("plan", PLAN, ok=(0, 1), output=3),
            Target("scene info", ("scene", "info", "{file}", "--json")),
            Target("scene plot", ("scene", "plot", "{file}", "--output", "{out}/scene.svg"), output=4),
            Target("Scene.load+plan", api="scene_plan"),
            Target("Site", api="scene_site"),
        ],
        "settings": [
            Target("export gcode", (*export[:-1], "{out}/print.gcode")),
            Target("export rapid", (*export[:-1], "{out}/print.mod", "--format", "rapid")),
            Target("export krl", (*export[:-1], "{out}/print.src", "--format", "krl")),
            Target(
                "verify --settings",
                ("verify", "{program}", "--scene", "{scene}", "--settings", "{file}"),
                ok=(0, 1),
            ),
            Target("load_settings", api="settings"),
        ],
        "study": [
            Target(
                "study run",
                (
                    "study",
                    "run",
                    "{file}",
                    "--out",
                    "{out}",
                    "--executor",
                    "serial",
                    "--no-progress",
                    "--no-report",
                ),
                ok=(0, 1),
            ),
            Target("load_config", api="study"),
        ],
        "toolpath": [
            Target("export", ("export", "{file}", "--output", "{out}/print.gcode"), output=3),
            Target("export rapid", ("export", "{file}", "--format", "rapid", "--output", "{out}/print.mod")),
            Target("export svg", ("export", "{file}", "--format", "svg", "--output", "{out}/print.svg")),
            Target("view", ("view", "{file}", "--output", "{out}/view.html"), output=3),
            Target(
                "verify --toolpath",
                ("verify", "{program}", "--scene", "{scene}", "--toolpath", "{file}"),
                ok=(0, 1),
            ),
            Target("load_toolpath", api="toolpath"),
        ],
        "program": [
            Target(
                "verify", ("verify", "{file}", "--scene", "{scene}", "--toolpath", "{toolpath}"), ok=(0, 1)
            ),
            Target(
                "verify unchecked",
                ("verify", "{file}", "--scene", "{scene}", "--allow-unchecked", "--by-layer"),
                ok=(0, 1),
            ),
            Target("view", program_out, output=5),
            Target("verify_file", api="program"),
        ],
        "events": [
            Target(
                "simulate",
                (
                    "simulate",
                    "{scene}",
                    "--events",
                    "{file}",
                    "--out",
                    "{out}",
                    "--no-animation",
                    "--no-offline",
                    "--time-limit",
                    "2",
                ),
                ok=(0, 1),
            ),
            Target("online", ("online", "{scene}", "--events", "{file}", "--time-scale", "0"), ok=(0, 1)),
            Target("load_events", api="events"),
        ],
        "stream": [
            Target(
                "online",
                ("online", "{scene}", "--events", "{events}", "--time-scale", "0"),
                ok=(0, 1),
                stdin="{file}",
            ),
            Target(
                "online --strict",
                ("online", "{scene}", "--events", "{events}", "--time-scale", "0", "--strict"),
                ok=(0, 1),
                stdin="{file}",
            ),
        ],
        **{
            fmt: [
                Target("scene import", IMPORT_WALL if fmt in WALLS else IMPORT, output=-1),
                Target("import+plan", api="import_plan"),
            ]
            for fmt in ("dxf", "ifc", "geojson", "ros", "las", "ply")
        },
    }


# --------------------------------------------------------------------------- the API calls


def _api_scene_plan(path: Path) -> None:
    import beadpath as bp

    scene = bp.Scene.load(path)
    bp.plan(scene, time_limit=2) if scene.structure is not None else bp.plan_print(scene, time_limit=2)


def _api_scene_site(path: Path) -> None:
    import beadpath as bp

    scene = bp.Scene.load(path)
    if scene.structure is not None:
        site = bp.Site(scene)
        site.plan(time_limit=2)


def _api_settings(path: Path) -> None:
    from beadpath.export.settings import load_settings

    load_settings(path)


def _api_study(path: Path) -> None:
    from beadpath.study.config import load_config

    load_config(path)


def _api_toolpath(path: Path) -> None:
    from beadpath.export.validate import load_toolpath

    load_toolpath(path)


def _api_program(path: Path) -> None:
    import beadpath as bp
    from beadpath.verify import verify_file

    verify_file(path, bp.Scene.load(os.environ["FUZZ_SCENE"]))


def _api_events(path: Path) -> None:
    from beadpath.online.events import load_events

    load_events(path)


def _api_import_plan(path: Path) -> None:
    import beadpath as bp
    from beadpath.io import import_files
    from beadpath.io.assemble import merge_parts

    wall = path.parent / "wall.geojson"
    scene = merge_parts(import_files([path, wall] if wall.exists() else [path])).to_scene(bead_width=20)
    if scene.structure is not None:
        bp.plan(scene, "tangent", time_limit=2)


API: dict[str, Callable[[Path], None]] = {
    "scene_plan": _api_scene_plan,
    "scene_site": _api_scene_site,
    "settings": _api_settings,
    "study": _api_study,
    "toolpath": _api_toolpath,
    "program": _api_program,
    "events": _api_events,
    "import_plan": _api_import_plan,
}

# --------------------------------------------------------------------------- the worker


def _work(job: dict[str, Any]) -> dict[str, Any]:
    if "api" in job:
        from beadpath.errors import BeadpathError, InvalidInputError

        try:
            API[job["api"]](Path(job["file"]))
        except BeadpathError as exc:
            named = not isinstance(exc, InvalidInputError) or exc.field is not None
            return {"code": 2, "stderr": str(exc)[:4000], "named": named}
        except MemoryError:
            return {"code": -2, "stderr": traceback.format_exc()[-4000:]}
        except BaseException:  # every other exception is the finding
            return {"code": -1, "stderr": traceback.format_exc()[-4000:]}
        return {"code": 0, "stderr": ""}
    driver = _driver()
    stdin = Path(job["stdin"]).read_bytes() if job.get("stdin") else b""
    answer = driver.run(job["cli"], stdin)
    code, text = answer["code"], str(answer["stderr"])
    return {"code": code, "stderr": text if len(text) <= 8000 else text[:4000] + text[-4000:]}


def _driver() -> Any:
    """``tests/corpus/driver.py`` (the corpus's in-process runner of a command line)."""
    import importlib.util

    if "beadpath_corpus_driver" not in sys.modules:
        spec = importlib.util.spec_from_file_location("beadpath_corpus_driver", CORPUS / "driver.py")
        assert spec is not None and spec.loader is not None
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        sys.modules["beadpath_corpus_driver"] = module
    return sys.modules["beadpath_corpus_driver"]


def worker() -> None:
    """Answer jobs (JSON lines on stdin) on the fd ``FUZZ_REPLY_FD`` (stdout and stderr go to /dev/null)."""
    reply = os.fdopen(int(os.environ["FUZZ_REPLY_FD"]), "w")
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    import beadpath.cli.main  # noqa: F401 - imported once, before the first job

    for line in sys.stdin:
        answer = _work(json.loads(line))
        reply.write(json.dumps(answer) + "\n")
        reply.flush()


class Worker:
    """The worker subprocess under an address-space limit, restarted after a crash or a hang."""

    def __init__(self, memory_mb: int, timeout: float, env: dict[str, str]) -> None:
        self.memory, self.timeout, self.env = memory_mb, timeout, env
        self.proc: subprocess.Popen[bytes] | None = None
        self.reply: Any = None

    def _limit(self) -> None:
        limit = self.memory * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))

    def _start(self) -> None:
        r, w = os.pipe()
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "benchmarks.fuzz_inputs", "--worker"],
            stdin=subprocess.PIPE,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            pass_fds=(w,),
            preexec_fn=self._limit,
            cwd=ROOT,
            env={**self.env, "FUZZ_REPLY_FD": str(w)},
        )
        os.close(w)
        self.reply = os.fdopen(r, "r")

    def run(self, job: dict[str, Any]) -> dict[str, Any]:
        """The job's answer; ``{"code": "timeout"}`` or ``{"code": "signal N"}`` when it did not give one."""
        if self.proc is None or self.proc.poll() is not None:
            self._start()
        assert self.proc is not None and self.proc.stdin is not None
        box: list[str] = []
        reader = threading.Thread(target=lambda: box.append(self.reply.readline()), daemon=True)
        try:
            self.proc.stdin.write((json.dumps(job) + "\n").encode())
            self.proc.stdin.flush()
        except BrokenPipeError:
            pass
        reader.start()
        reader.join(self.timeout)
        if reader.is_alive():
            self.close()
            reader.join()
            return {"code": "timeout", "stderr": ""}
        if not box or not box[0]:
            rc = self.proc.wait()
            self.proc = None
            return {"code": f"signal {-rc}" if rc < 0 else f"died {rc}", "stderr": ""}
        return json.loads(box[0])

    def close(self) -> None:
        """Stop the worker (its own process, by id)."""
        if self.proc is not None:
            with contextlib.suppress(ProcessLookupError):
                self.proc.kill()
            self.proc.wait()
            self.proc = None


# --------------------------------------------------------------------------- findings

_NAMED = re.compile(r"invalid \S+( = |: )|unknown \w+ |:\d+: |\bkey\b|field|\w+\[\d+\]|\w+ = ")
#: A file named at the head of a message (``error: site.dxf: ...``): a whole-file error names it.
_FILE = re.compile(r"[\w.-]+\.\w{2,8}(:\d+)?: ")
#: Python's exception names in a message: an error passed on as Python said it, not as the input's.
_LEAK = re.compile(
    r"\b(KeyError|TypeError|IndexError|AttributeError|OverflowError|ZeroDivisionError|RecursionError)\b"
)
#: Most characters of an error message: a longer one quotes what the input made long.
LONGEST_MESSAGE = 3000


def names_field(message: str) -> bool:
    """Whether an error message names what is wrong (a field, a key, a line, the file)."""
    return bool(_NAMED.search(message) or _FILE.search(message))


def _where(stderr: str) -> str:
    """Where a traceback was raised (its last ``File ..., line N``) or the message's head."""
    frames = re.findall(r'File "([^"]+)", line (\d+)', stderr)
    last = stderr.strip().splitlines()[-1] if stderr.strip() else ""
    kind = last.split(":")[0][:60]
    if frames:
        f, n = frames[-1]
        return f"{kind} at {Path(f).name}:{n}"
    return re.sub(r"\d+(\.\d+)?", "N", last)[:80]


def judge(target: Target, answer: dict[str, Any]) -> tuple[str, str] | None:
    """The finding (kind, where) of one answer, or None."""
    code, stderr = answer["code"], answer.get("stderr", "")
    if code == "timeout":
        return "timeout", ""
    if isinstance(code, str):
        return "crash", code
    if code == -2 or "MemoryError" in stderr:
        return "memory", _where(stderr)
    if target.api:
        if code == -1:
            return "api", _where(stderr)
        if code == 2 and not answer.get("named", True):
            return "no field", _where(stderr)
        if code == 2 and _LEAK.search(stderr):
            return "leak", _LEAK.search(stderr).group(0)
        return None
    if "Traceback" in stderr or code == -1:
        return "traceback", _where(stderr)
    if code not in (2, *target.ok):
        return "exit", f"code {code}: {_where(stderr)}"
    if code == 2 and not names_field(stderr):
        return "no field", _where(stderr)
    if code == 2 and _LEAK.search(stderr):
        return "leak", _LEAK.search(stderr).group(0)
    if code == 2 and max(map(len, stderr.splitlines()), default=0) > LONGEST_MESSAGE:
        return "long message", _where(stderr)[:40]
    return None


@dataclass
class Finding:
    """One distinct finding: its kind, format, target, where; the first mutant and how many."""

    kind: str
    fmt: str
    target: str
    where: str
    file: str
    argv: list[str]
    stderr: str
    stdin: str = ""
    count: int = 1
    confirmed: str = ""


@dataclass
class FuzzRun:
    """What a run found: the distinct findings, the runs per format (mutants times the
    targets that read them) and the valid seed files a target refused (should be none)."""

    findings: list[Finding]
    ran: Counter[str]
    rejected: list[str]


def _fill(argv: tuple[str, ...], values: dict[str, str]) -> list[str]:
    return [re.sub(r"\{(\w+)\}", lambda m: values[m.group(1)], a) for a in argv]


def confirm(f: Finding, env: dict[str, str]) -> str:
    """Re-run a CLI finding in a fresh ``python -m beadpath.cli``: its exit code and stderr's tail."""
    if not f.argv:
        return ""
    try:
        p = subprocess.run(
            [sys.executable, "-m", "beadpath.cli", *f.argv],
            capture_output=True,
            text=True,
            timeout=60,
            env=env,
            stdin=open(f.stdin, "rb") if f.stdin else subprocess.DEVNULL,  # noqa: SIM115
        )
    except subprocess.TimeoutExpired:
        return "timeout"
    return f"exit {p.returncode}: {p.stderr.strip()[-300:]}"


def run(
    formats: list[str] | None = None,
    mutants: int = 200,
    seed: int = 0,
    out: Path | None = None,
    timeout: float = 30.0,
    memory_mb: int = 4096,
    log: Callable[[str], None] = print,
    check_confirm: bool = True,
) -> FuzzRun:
    """Fuzz ``formats`` (all by default) with ``mutants`` mutants each, after running every
    valid seed file as it is (each must be accepted: else the mutants test nothing)."""
    tmp = out if out is not None else Path(tempfile.mkdtemp(prefix="beadpath-fuzz-"))
    if out is not None:
        shutil.rmtree(out, ignore_errors=True)
        out.mkdir(parents=True)
    env = {**os.environ, "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    try:
        base = Base(tmp / "base")
        (tmp / "base" / "program").mkdir()
        program = _program(base, "gcode", ".gcode")(tmp / "base" / "program")
        env["FUZZ_SCENE"] = str(base.scene)
        table = seeds(base)
        tgs = targets()
        rng = random.Random(seed)
        w = Worker(memory_mb, timeout, env)
        found: dict[tuple[str, str, str, str], Finding] = {}
        ran: Counter[str] = Counter()
        rejected: list[str] = []
        try:
            for fmt in formats or list(table):
                sd = tmp / "seeds" / fmt
                sd.mkdir(parents=True)
                valid = [make(sd) for make in table[fmt]]
                for i in range(-len(valid), mutants):  # the valid files first, as they are
                    src = valid[i % len(valid)]
                    mdir = tmp / "m" / fmt / str(i)
                    mdir.mkdir(parents=True)
                    for sib in src.parent.iterdir():  # a map's image, beside its yaml
                        if sib != src and sib.is_file():
                            os.symlink(sib, mdir / sib.name)
                    mfile = mdir / src.name
                    if i < 0:
                        mfile.write_bytes(src.read_bytes())
                    elif fmt == "ros" and rng.random() < 0.4:  # mutate the image, keep the yaml
                        img = src.parent / re.findall(r"image: (\S+)", src.read_text(encoding="utf-8"))[0]
                        (mdir / img.name).unlink()
                        (mdir / img.name).write_bytes(mutant(img, rng))
                        mfile.write_bytes(src.read_bytes())
                    else:
                        mfile.write_bytes(mutant(src, rng))
                    before = mfile.read_bytes()
                    for t in tgs[fmt]:
                        odir = mdir / ("o-" + re.sub(r"\W", "_", t.name))
                        odir.mkdir()
                        values = {
                            "file": str(mfile),
                            "out": str(odir),
                            "scene": str(base.scene),
                            "toolpath": str(base.toolpath),
                            "print_toolpath": str(base.print_toolpath),
                            "program": str(program),
                            "events": str(base.events),
                            "dir": str(mdir),
                        }
                        if t.api:
                            job: dict[str, Any] = {"api": t.api, "file": str(mfile)}
                            argv: list[str] = []
                        else:
                            argv = _fill(t.cli, values)
                            if t.output is not None and i >= 0 and rng.random() < 0.05:
                                argv[t.output] = str(mfile)  # the output is the input
                            job = {"cli": argv, "stdin": _fill((t.stdin,), values)[0] if t.stdin else ""}
                        answer = w.run(job)
                        if i < 0:
                            if answer["code"] not in t.ok:
                                rejected.append(f"{fmt} {src.name} {t.name}: {answer['code']}")
                                log(
                                    f"SEED {src.name} {t.name}: {answer['code']} "
                                    f"{answer.get('stderr', '')[-300:]}"
                                )
                            continue
                        ran[fmt] += 1
                        verdict = judge(t, answer)
                        if verdict is None and mfile.read_bytes() != before:
                            verdict = ("overwrite", " ".join(argv))
                            mfile.write_bytes(before)
                        if verdict is None:
                            continue
                        key = (verdict[0], fmt, t.name, verdict[1])
                        if key in found:
                            found[key].count += 1
                            continue
                        keep = tmp / "findings" / f"{len(found):03d}-{fmt}"
                        shutil.copytree(mdir, keep, symlinks=False, ignore=shutil.ignore_patterns("o-*"))
                        argv = [a.replace(str(mdir), str(keep)) for a in argv]
                        found[key] = Finding(
                            *key,
                            file=str(keep / mfile.name),
                            argv=argv,
                            stderr=answer.get("stderr", "")[-1500:],
                            stdin=str(keep / mfile.name) if t.stdin else "",
                        )
                        log(f"FINDING {verdict[0]} {fmt} {t.name}: {verdict[1]} ({keep})")
                    if mdir.exists():
                        shutil.rmtree(mdir, ignore_errors=True)
                log(f"{fmt}: {mutants} mutants, {ran[fmt]} runs")
        finally:
            w.close()
        if check_confirm:
            for f in found.values():
                f.confirmed = confirm(f, env)
        return FuzzRun(list(found.values()), ran, rejected)
    finally:
        if out is None:
            shutil.rmtree(tmp, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    """The command line: run, print the findings, write them to ``--out`` (JSON + mutants)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--mutants", type=int, default=200, help="mutants per format")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--formats", default="", help="comma-separated; default every format")
    ap.add_argument("--timeout", type=float, default=30.0, help="seconds a run may take")
    ap.add_argument("--memory", type=int, default=4096, help="address-space limit of the worker (MB)")
    ap.add_argument("--out", type=Path, default=None, help="where to keep findings.json and the mutants")
    args = ap.parse_args(argv)
    if args.worker:
        worker()
        return 0
    signal.signal(signal.SIGINT, signal.default_int_handler)
    start = time.perf_counter()
    formats = [f for f in args.formats.split(",") if f] or None
    result = run(formats, args.mutants, args.seed, args.out, args.timeout, args.memory)
    found, ran = result.findings, result.ran
    secs = time.perf_counter() - start
    print(
        f"{sum(ran.values())} runs of {args.mutants} mutants per format in {secs:.0f} s: "
        + ", ".join(f"{k} {v}" for k, v in ran.items())
    )
    for f in found:
        print(
            f"- {f.kind} [{f.fmt} / {f.target}] x{f.count}: {f.where}\n    {f.file}\n"
            f"    {f.confirmed or f.stderr[-200:]!r}"
        )
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "findings.json").write_text(
            json.dumps([f.__dict__ for f in found], indent=1), encoding="utf-8"
        )
    print(f"{len(found)} distinct findings; {len(result.rejected)} valid files refused")
    return 1 if found or result.rejected else 0


if __name__ == "__main__":
    raise SystemExit(main())
