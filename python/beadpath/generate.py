"""Obstacle arrangements: random (seeded) and periodic (lattice) circles; random floor plans.

:func:`random_circles` and :func:`periodic_circles` return a float64 array of shape (n, 3)
with rows ``[x, y, radius]`` (mm), ready for ``Scene.obstacles.circles``.

Reproducibility: :func:`random_circles` uses ``numpy.random.default_rng(seed)`` (PCG64)
and draws all x first, then all y: ``x = rng.uniform(0, width, count)``,
``y = rng.uniform(0, height, count)``. Rejected centres (keep-out) are redrawn in rounds,
again x then y for the rejected ones in index order. So a seed gives the same scene on
every machine and numpy version that keeps PCG64's stream (numpy guarantees this).

:func:`floor_plan` returns a whole print scene (a dict in the ``structures:`` + ``print:``
shape): a building of rooms on an irregular grid, its walls meeting in T, L and X
junctions, a closed outer shell, free-standing closed rooms, and obstacles of which some
have a height range (``obstacles.sources[*].z``) that meets only some layers.

:func:`online_events` draws an online scenario from a scene (hidden obstacles, obstacles
put down while it prints, the sensor): it lives in :mod:`beadpath.online.scenarios`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from beadpath.errors import InvalidInputError, ResourceLimitError

__all__ = [
    "floor_plan",
    "junctions",
    "most_square_lattice",
    "online_events",
    "periodic_circles",
    "random_circles",
]

#: Redraw rounds allowed for keep-out rejection before giving up.
MAX_REDRAW_ROUNDS = 1000


#: Most circles one call may generate (the scene's limit, :data:`beadpath.scene.MAX_CIRCLES`).
MAX_COUNT = 1_000_000


def _real(name: str, value: float) -> float:
    """``value`` as a float: a number, not a bool; :class:`InvalidInputError` naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InvalidInputError.of(name, repr(value), "must be a number")
    try:
        return float(value)
    except OverflowError:
        raise InvalidInputError.of(name, repr(value), "must be finite") from None


def _positive(name: str, value: float) -> float:
    v = _real(name, value)
    if not (math.isfinite(v) and v > 0):
        raise InvalidInputError.of(name, repr(value), "must be finite and > 0")
    return v


def _non_negative(name: str, value: float) -> float:
    v = _real(name, value)
    if not (math.isfinite(v) and v >= 0):
        raise InvalidInputError.of(name, repr(value), "must be finite and >= 0")
    return v


def _count(name: str, value: int, minimum: int = 0, maximum: int = MAX_COUNT) -> int:
    whole = not isinstance(value, (bool, np.bool_)) and isinstance(value, (int, np.integer))
    if not whole or not minimum <= value <= maximum:
        raise InvalidInputError.of(name, repr(value), f"must be a whole number in [{minimum}, {maximum:,}]")
    return int(value)


def random_circles(
    count: int,
    width: float,
    height: float,
    seed: int,
    radius: float = 0.0,
    keep_out: float | None = None,
    vertices: Sequence[Sequence[float]] | np.ndarray | None = None,
) -> np.ndarray:
    """``count`` circles of ``radius`` with centres uniform in ``[0, width] x [0, height]``.

    With ``keep_out`` and ``vertices``, a circle whose region comes closer than ``keep_out``
    to a vertex (``|centre - v| - radius < keep_out``) is redrawn, in at most
    :data:`MAX_REDRAW_ROUNDS` rounds; :class:`InvalidInputError` when that is not enough
    (the keep-out zones cover the workspace). Off by default, as in the paper.

    >>> random_circles(3, 800, 800, seed=1).shape
    (3, 3)
    """
    n = _count("count", count)
    w = _positive("width", width)
    h = _positive("height", height)
    r = _non_negative("radius", radius)
    seed = _count("seed", seed, maximum=2**64 - 1)
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, w, n)
    y = rng.uniform(0.0, h, n)
    if keep_out is not None:
        k = _non_negative("keep_out", keep_out)
        if vertices is None:
            raise InvalidInputError("invalid vertices = None: keep_out needs the vertices to keep out from")
        v = np.asarray(vertices, dtype=np.float64).reshape(-1, 2)
        if not np.all(np.isfinite(v)):
            raise InvalidInputError(f"invalid vertices = {v.tolist()!r}: coordinates must be finite")

        def rejected() -> np.ndarray:
            d = np.hypot(x[:, None] - v[None, :, 0], y[:, None] - v[None, :, 1]) - r
            return np.flatnonzero((d < k).any(axis=1)) if len(v) else np.zeros(0, dtype=np.intp)

        bad = rejected()
        rounds = 0
        while bad.size:
            if rounds >= MAX_REDRAW_ROUNDS:
                raise InvalidInputError(
                    f"invalid keep_out = {keep_out!r}: {bad.size} of {n} centres still within the keep-out "
                    f"after {MAX_REDRAW_ROUNDS} redraws; the keep-out zones leave too little room"
                )
            x[bad] = rng.uniform(0.0, w, bad.size)
            y[bad] = rng.uniform(0.0, h, bad.size)
            bad = rejected()
            rounds += 1
    return np.column_stack([x, y, np.full(n, r)])


def most_square_lattice(count: int) -> tuple[int, int]:
    """``(rows, cols)`` for ``count`` cells: the factor pair ``rows * cols == count`` with
    ``rows <= cols`` closest to square; for a prime ``count`` (> 3), the
    ``ceil(sqrt(count))``-column lattice, which :func:`periodic_circles` truncates to ``count``.

    >>> most_square_lattice(128), most_square_lattice(64), most_square_lattice(7)
    ((8, 16), (8, 8), (3, 3))
    """
    n = _count("count", count, minimum=1)
    rows = max(d for d in range(1, math.isqrt(n) + 1) if n % d == 0)
    if rows == 1 and n > 3:
        cols = math.ceil(math.sqrt(n))
        return math.ceil(n / cols), cols
    return rows, n // rows


def periodic_circles(
    width: float,
    height: float,
    rows: int | None = None,
    cols: int | None = None,
    count: int | None = None,
    spacing: float | None = None,
    offset: tuple[float, float] = (0.0, 0.0),
    radius: float = 0.0,
) -> np.ndarray:
    """Circles on a cell-centred lattice; give exactly one of ``rows`` + ``cols``, ``count``
    or ``spacing``.

    - ``rows`` x ``cols``: centres at ``((i + 0.5) * width / cols, (j + 0.5) * height / rows)``.
    - ``count``: the same with :func:`most_square_lattice` (prime counts: the lattice is
      filled row by row from y = 0 and truncated to ``count``).
    - ``spacing``: ``floor(width / spacing)`` x ``floor(height / spacing)`` centres exactly
      ``spacing`` apart, the lattice centred in the workspace.

    ``offset`` shifts every centre (centres may then leave the workspace). Rows are ordered
    by y, then x within a row.

    >>> periodic_circles(800, 800, rows=2, cols=2)[:, :2].tolist()
    [[200.0, 200.0], [600.0, 200.0], [200.0, 600.0], [600.0, 600.0]]
    """
    w = _positive("width", width)
    h = _positive("height", height)
    r = _non_negative("radius", radius)
    given = [
        name
        for name, v in (
            ("rows/cols", rows if rows is not None else cols),
            ("count", count),
            ("spacing", spacing),
        )
        if v is not None
    ]
    if len(given) != 1:
        raise InvalidInputError(
            f"invalid lattice = {', '.join(given) or 'none'}: "
            "give exactly one of rows + cols, count or spacing"
        )
    try:
        ox, oy = (float(offset[0]), float(offset[1]))
    except (TypeError, ValueError, IndexError):
        raise InvalidInputError(f"invalid offset = {offset!r}: must be a pair (dx, dy)") from None
    if not (math.isfinite(ox) and math.isfinite(oy)):
        raise InvalidInputError(f"invalid offset = {offset!r}: must be finite")
    total: int | None = None
    if spacing is not None:
        s = _positive("spacing", spacing)
        nc, nr = math.floor(w / s), math.floor(h / s)
        if nc < 1 or nr < 1:
            raise InvalidInputError(f"invalid spacing = {spacing!r}: larger than the workspace {w:g} x {h:g}")
        if nc * nr > MAX_COUNT:
            raise ResourceLimitError.of(
                "spacing", repr(spacing), f"{nc * nr:,} circles, over the limit of {MAX_COUNT:,}"
            )
        xs = (w - nc * s) / 2 + (np.arange(nc) + 0.5) * s
        ys = (h - nr * s) / 2 + (np.arange(nr) + 0.5) * s
    else:
        if count is not None:
            total = _count("count", count)
            if total == 0:
                return np.zeros((0, 3))
            nr, nc = most_square_lattice(total)
        else:
            if rows is None or cols is None:
                raise InvalidInputError(
                    f"invalid {'cols' if cols is None else 'rows'} = None: rows and cols go together"
                )
            nr, nc = _count("rows", rows, 1), _count("cols", cols, 1)
            if nr * nc > MAX_COUNT:
                raise ResourceLimitError.of(
                    "rows", f"{nr} x {nc}", f"over the limit of {MAX_COUNT:,} circles"
                )
        xs = (np.arange(nc) + 0.5) * w / nc
        ys = (np.arange(nr) + 0.5) * h / nr
    gx, gy = np.meshgrid(xs, ys)
    centres = np.column_stack([gx.ravel() + ox, gy.ravel() + oy])
    if total is not None:
        centres = centres[:total]
    return np.column_stack([centres, np.full(len(centres), r)])


# --------------------------------------------------------------------------- floor plans

#: Most walls one :func:`floor_plan` call may generate.
MAX_WALLS = 2000


def _composition(rng: np.random.Generator, edges: int, runs: int) -> list[tuple[int, int]]:
    """``runs`` runs of edges on a line of ``edges`` edges, as ``(first edge, edge count)``:
    a gap (>= 0) before the first and after the last, gaps >= 1 between, runs >= 1 (runs
    weigh twice the gaps when the spare edges are dealt out)."""
    parts = 2 * runs + 1
    spare = edges - (2 * runs - 1)
    weights = np.array([1.0 if k % 2 == 0 else 2.0 for k in range(parts)])
    extra = rng.multinomial(spare, weights / weights.sum())
    sizes = [int(extra[k]) + (0 if k in (0, parts - 1) else 1) for k in range(parts)]
    out, at = [], 0
    for k, size in enumerate(sizes):
        if k % 2 == 1:
            out.append((at, size))
        at += size
    return out


def floor_plan(
    seed: int,
    walls: int = 12,
    obstacles: int = 40,
    partial: float = 0.5,
    *,
    rooms: int = 1,
    layers: int = 10,
    bead_width: float = 40.0,
    clearance: float | None = None,
    layer_height: float | None = None,
    cell: tuple[float, float] = (1500.0, 2600.0),
    on_walls: float = 0.15,
    l_walls: float = 0.3,
    crossings: int = 1,
    varied: bool = True,
    print_options: dict[str, Any] | None = None,
    name: str | None = None,
) -> dict[str, Any]:
    """A random floor plan to print: a scene dict with ``structures:`` and ``print:``
    (``docs/formats.md``), ready for :meth:`beadpath.Scene.from_dict`.

    The building is an irregular grid of cells (sides drawn from ``cell``, mm) inside a
    margin of the workspace:

    - the **shell**: its outline, a ``closed`` structure (id ``shell``) with a vertex at
      every grid node on it, so the walls that reach it meet it in T junctions and its
      corners are L junctions;
    - ``walls`` **open walls** (ids ``w0``, ``w1``, ...): runs of grid edges on the
      interior grid lines, with a vertex at every node they pass; where two cross they
      meet in an X junction (both have the vertex), where one ends on another a T, where
      two end together an L (``crossings`` nodes are made X junctions when the grid
      has room). With probability ``l_walls`` a wall's free end turns into
      an L-shaped spur along the crossing grid line (an L inside one structure);
    - ``rooms`` **closed rooms** (ids ``room0``, ...): free-standing rooms inside cells,
      a rectangle with one corner cut at 45 degrees;
    - ``obstacles`` **obstacles**: circles and boxes; a share ``on_walls`` of them small
      circles across a wall's leg (the wall goes round them), the others in the cells
      and around the building, at least ``clearance + bead_width`` from every wall; a
      share ``partial`` of them have a height range in ``obstacles.sources`` that meets
      only some layers (low ones, high ones, a band between, or above the whole print).

    Every junction is a vertex of each structure that meets there, no vertex lies in an
    obstacle's clearance, and parallel walls are a cell apart, so every design is a
    valid print. With ``varied`` a few walls have fewer layers than ``layers`` (low
    walls) and one room starts above layer 0. ``print_options`` are merged into the
    ``print:`` section. The same arguments give the same scene (numpy PCG64 of ``seed``).

    >>> scene = floor_plan(1, walls=6, obstacles=10)
    >>> [s["id"] for s in scene["structures"]][:3]
    ['shell', 'w0', 'w1']
    """
    seed = _count("seed", seed, maximum=2**64 - 1)
    n_walls = _count("walls", walls, maximum=MAX_WALLS)
    n_obst = _count("obstacles", obstacles, maximum=MAX_COUNT)
    n_rooms = _count("rooms", rooms, maximum=MAX_WALLS)
    n_layers = _count("layers", layers, minimum=1, maximum=100_000)
    w = _positive("bead_width", bead_width)
    c = w / 2 if clearance is None else _non_negative("clearance", clearance)
    h = w / 2 if layer_height is None else _positive("layer_height", layer_height)
    share = _real("partial", partial)
    on_share = _real("on_walls", on_walls)
    l_share = _real("l_walls", l_walls)
    for field, v in (("partial", share), ("on_walls", on_share), ("l_walls", l_share)):
        if not 0.0 <= v <= 1.0:
            raise InvalidInputError.of(field, repr(v), "must be in [0, 1]")
    try:
        lo, hi = (float(cell[0]), float(cell[1]))
    except (TypeError, ValueError, IndexError):
        raise InvalidInputError.of("cell", repr(cell), "must be a pair (smallest, largest) side") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 20 * w <= lo <= hi):
        raise InvalidInputError.of(
            "cell", repr(cell), f"must be finite with {20 * w:g} <= smallest <= largest"
        )
    rng = np.random.default_rng(seed)

    # the grid: nv interior vertical lines, nh interior horizontal ones, with enough
    # room for the walls (a line of n edges holds at most (n + 1) // 2 runs)
    lines = max(2, math.ceil(n_walls / 2))
    nv, nh = lines - lines // 2, lines // 2

    def capacity(nv: int, nh: int) -> int:
        return nv * ((nh + 2) // 2) + nh * ((nv + 2) // 2)

    while capacity(nv, nh) < 1.4 * n_walls:  # room for gaps and runs of 2 edges (X junctions)
        nv, nh = (nv, nh + 1) if nh < nv else (nv + 1, nh)
    lines = nv + nh
    nx, ny = nv + 1, nh + 1  # cells along x and y
    margin = max(600.0, 12.0 * w)
    xs = margin + np.concatenate([[0.0], np.cumsum(rng.uniform(lo, hi, nx))])
    ys = margin + np.concatenate([[0.0], np.cumsum(rng.uniform(lo, hi, ny))])
    width, height = float(xs[-1] + margin), float(ys[-1] + margin)

    # walls per interior line: dealt out at random within each line's capacity
    cap = [(nh + 2) // 2] * nv + [(nv + 2) // 2] * nh
    count = [0] * lines
    for _ in range(n_walls):
        free = [i for i in range(lines) if count[i] < cap[i]]
        empty = [i for i in free if count[i] == 0]
        pick = empty or free
        count[int(pick[rng.integers(len(pick))])] += 1

    # a wall is a list of grid nodes (i, j): x index, y index
    used: set[tuple[tuple[int, int], tuple[int, int]]] = set()

    def edge(a: tuple[int, int], b: tuple[int, int]) -> tuple[tuple[int, int], tuple[int, int]]:
        return (a, b) if a < b else (b, a)

    chains: list[list[tuple[int, int]]] = []
    # X junctions: nodes where a run of each line must pass straight through
    through: dict[int, int] = {}  # line -> the edge index its runs must cover with the next
    for _ in range(_count("crossings", crossings, maximum=MAX_WALLS)):
        free_v = [i for i in range(nv) if i not in through and count[i] and ny >= 2 * count[i]]
        free_h = [j for j in range(nv, lines) if j not in through and count[j] and nx >= 2 * count[j]]
        if not free_v or not free_h:
            break
        lv, lh = int(free_v[rng.integers(len(free_v))]), int(free_h[rng.integers(len(free_h))])
        through[lv] = lh - nv + 1  # the node's y index on the vertical line
        through[lh] = lv + 1  # its x index on the horizontal line
    for line in range(lines):
        if count[line] == 0:
            continue
        vertical = line < nv
        k = line + 1 if vertical else line - nv + 1  # the line's grid index
        n_edges = ny if vertical else nx
        runs = _composition(rng, n_edges, count[line])
        node = through.get(line)
        for _ in range(1000 if node is not None else 0):
            if any(first < node < first + size for first, size in runs):
                break
            runs = _composition(rng, n_edges, count[line])
        for first, size in runs:
            nodes = [(k, first + t) if vertical else (first + t, k) for t in range(size + 1)]
            chains.append(nodes)
            used.update(edge(a, b) for a, b in itertools.pairwise(nodes))
    on_shell = {(i, 0) for i in range(nx + 1)} | {(i, ny) for i in range(nx + 1)}
    on_shell |= {(0, j) for j in range(ny + 1)} | {(nx, j) for j in range(ny + 1)}

    def degree(node: tuple[int, int]) -> int:
        return sum(node in e for e in used) + (2 if node in on_shell else 0)

    # L-shaped spurs at free ends, along the crossing grid line
    for chain in chains:
        if rng.random() >= l_share:
            continue
        at_end = bool(rng.integers(2))
        end = chain[-1] if at_end else chain[0]
        prev = chain[-2] if at_end else chain[1]
        if degree(end) != 1:
            continue
        dx, dy = end[0] - prev[0], end[1] - prev[1]
        side = 1 if rng.integers(2) else -1
        step = (dy * side, dx * side)  # perpendicular
        spur = []
        node = end
        for _ in range(int(rng.integers(1, 3))):
            nxt = (node[0] + step[0], node[1] + step[1])
            if not (0 < nxt[0] < nx and 0 < nxt[1] < ny) or edge(node, nxt) in used:
                break
            spur.append(nxt)
            used.add(edge(node, nxt))
            node = nxt
        if spur:
            if at_end:
                chain.extend(spur)
            else:
                chain[:0] = spur[::-1]

    def xy(node: tuple[int, int]) -> list[float]:
        return [float(xs[node[0]]), float(ys[node[1]])]

    shell = (
        [(i, 0) for i in range(nx + 1)]
        + [(nx, j) for j in range(1, ny + 1)]
        + [(i, ny) for i in range(nx - 1, -1, -1)]
        + [(0, j) for j in range(ny - 1, 0, -1)]
    )
    structures: list[dict[str, Any]] = [{"id": "shell", "kind": "closed", "vertices": [xy(v) for v in shell]}]
    low = set()
    if varied and len(chains) >= 3 and n_layers >= 2:
        low = {int(i) for i in rng.choice(len(chains), size=max(1, len(chains) // 6), replace=False)}
    for i, chain in enumerate(chains):
        s: dict[str, Any] = {"id": f"w{i}", "kind": "open", "vertices": [xy(v) for v in chain]}
        if i in low:
            s["layers"] = max(1, n_layers // 2)
        structures.append(s)

    # free-standing rooms in cells no wall spur crosses
    taken: list[tuple[float, float, float, float]] = []
    cells = [(i, j) for i in range(nx) for j in range(ny)]
    rng.shuffle(cells)
    inset = max(8.0 * w, 0.22 * lo)
    for i, j in cells:
        if len(taken) >= n_rooms:
            break
        x0, x1 = float(xs[i]) + inset, float(xs[i + 1]) - inset
        y0, y1 = float(ys[j]) + inset, float(ys[j + 1]) - inset
        if x1 - x0 < 10 * w or y1 - y0 < 10 * w:
            continue
        cut = min(x1 - x0, y1 - y0) * float(rng.uniform(0.2, 0.4))
        verts = [[x0, y0], [x1, y0], [x1, y1 - cut], [x1 - cut, y1], [x0, y1]]
        room: dict[str, Any] = {"id": f"room{len(taken)}", "kind": "closed", "vertices": verts}
        if varied and len(taken) == 0 and n_layers >= 4:
            room["start_layer"] = 1
            room["layers"] = n_layers - 1
        structures.append(room)
        taken.append((float(x0), float(x1), float(y0), float(y1)))

    # obstacles: circles and boxes; their heights
    top = n_layers * h
    circles: list[list[float]] = []
    polygons: list[list[list[float]]] = []
    kinds: list[str] = []  # "circles" / "polygons", in the order drawn
    lines_geo = _wall_segments(structures)
    keep_wall = c + w  # a free obstacle's least distance to a wall's centre line
    n_on = round(on_share * n_obst)
    legs = [
        (a, b)
        for s in structures[: 1 + len(chains)]
        for a, b in itertools.pairwise(s["vertices"] + (s["vertices"][:1] if s["kind"] == "closed" else []))
    ]
    rng.shuffle(legs)
    crossed = 0
    for a, b in legs:
        if crossed >= n_on:
            break
        length = math.dist(a, b)
        r = float(rng.uniform(0.5, 2.0)) * w
        if length < 2 * (r + c + 8 * w):
            continue
        t = float(rng.uniform(0.35, 0.65))
        off = float(rng.uniform(-0.5, 0.5)) * r
        ux, uy = (b[0] - a[0]) / length, (b[1] - a[1]) / length
        cx, cy = a[0] + t * (b[0] - a[0]) - uy * off, a[1] + t * (b[1] - a[1]) + ux * off
        circles.append([cx, cy, r])
        kinds.append("circles")
        crossed += 1
    tries = 0
    while len(kinds) < n_obst:
        tries += 1
        if tries > 200 * max(n_obst, 1):
            raise InvalidInputError.of(
                "obstacles", repr(n_obst), f"only {len(kinds)} fit away from the walls; ask for fewer"
            )
        x, y = float(rng.uniform(0, width)), float(rng.uniform(0, height))
        if rng.random() < 0.5:
            r = float(rng.uniform(1.5, 6.0)) * w
            if not _room_for(x, y, r, lines_geo, taken, keep_wall, width, height):
                continue
            circles.append([x, y, r])
            kinds.append("circles")
        else:
            a2, b2 = float(rng.uniform(1.5, 6.0)) * w, float(rng.uniform(1.5, 6.0)) * w
            yaw = float(rng.uniform(0, math.pi))
            if not _room_for(x, y, math.hypot(a2, b2), lines_geo, taken, keep_wall, width, height):
                continue
            cs, sn = math.cos(yaw), math.sin(yaw)
            corners = [(-a2, -b2), (a2, -b2), (a2, b2), (-a2, b2)]
            polygons.append([[x + u * cs - v * sn, y + u * sn + v * cs] for u, v in corners])
            kinds.append("polygons")
    sources: list[dict[str, Any]] = []
    index = {"circles": 0, "polygons": 0}
    for kind in kinds:
        i = index[kind]
        index[kind] += 1
        if rng.random() >= share:
            continue
        form = ("low", "high", "band", "above")[int(rng.integers(4))]
        u, v = sorted(float(q) for q in rng.uniform(0.15, 0.85, 2))
        z = {
            "low": [0.0, u * top],
            "high": [u * top, 2.0 * top],
            "band": [u * top, max(v, u + 0.1) * top],
            "above": [1.25 * top, 2.0 * top],
        }[form]
        sources.append({"kind": kind, "first": i, "count": 1, "item": f"{kind}[{i}]", "note": form, "z": z})
    obs: dict[str, Any] = {}
    if circles:
        obs["circles"] = circles
    if polygons:
        obs["polygons"] = polygons
    if sources:
        obs["sources"] = sources
    print_section: dict[str, Any] = {"layers": n_layers, "layer_height": h}
    print_section.update(print_options or {})
    scene: dict[str, Any] = {
        "name": name or f"floor-plan-seed{seed}",
        "workspace": {"width": width, "height": height},
        "bead_width": w,
        "structures": structures,
        "print": print_section,
        "obstacles": obs,
        "meta": {
            "generator": {
                "function": "beadpath.generate.floor_plan",
                "seed": seed,
                "walls": n_walls,
                "obstacles": n_obst,
                "partial": share,
                "rooms": n_rooms,
                "layers": n_layers,
                "bead_width": w,
                "cell": [lo, hi],
                "on_walls": on_share,
                "l_walls": l_share,
                "crossings": crossings,
                "varied": varied,
            }
        },
    }
    if clearance is not None:
        scene["clearance"] = c
    return scene


def _wall_segments(structures: list[dict[str, Any]]) -> np.ndarray:
    """Every leg of ``structures`` as rows ``[x0, y0, x1, y1]``."""
    rows = []
    for s in structures:
        v = s["vertices"]
        ring = v + v[:1] if s["kind"] == "closed" else v
        rows.extend([*a, *b] for a, b in itertools.pairwise(ring))
    return np.asarray(rows, np.float64).reshape(-1, 4)


def _room_for(
    x: float,
    y: float,
    r: float,
    segs: np.ndarray,
    rooms: list[tuple[float, float, float, float]],
    keep: float,
    width: float,
    height: float,
) -> bool:
    """True when the disc of radius ``r`` at (x, y) keeps ``keep`` from every segment and
    from every room's box, and its centre lies ``r`` inside the workspace."""
    if not (r <= x <= width - r and r <= y <= height - r):
        return False
    a, b = segs[:, :2], segs[:, 2:]
    ab = b - a
    t = np.clip(((np.array([x, y]) - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-300), 0.0, 1.0)
    q = a + t[:, None] * ab
    if len(q) and (np.hypot(q[:, 0] - x, q[:, 1] - y) - r < keep).any():
        return False
    for x0, x1, y0, y1 in rooms:
        dx, dy = max(x0 - x, 0.0, x - x1), max(y0 - y, 0.0, y - y1)
        if math.hypot(dx, dy) - r < keep:
            return False
    return True


def junctions(scene: dict[str, Any]) -> dict[str, int]:
    """How many junctions of each kind the structures of a :func:`floor_plan` scene dict
    make: a point where legs of the structures meet (a shared vertex, or a leg's end on
    another leg), classed by the directions leaving it: ``X`` (four), ``T`` (three),
    ``L`` (two at an angle), ``I`` (two straight on, between two structures)."""
    ends: dict[tuple[float, float], list[tuple[int, tuple[float, float]]]] = {}
    for k, s in enumerate(scene["structures"]):
        v = [tuple(p) for p in s["vertices"]]
        ring = v + v[:1] if s["kind"] == "closed" else v
        for a, b in itertools.pairwise(ring):
            ends.setdefault(a, []).append((k, b))
            ends.setdefault(b, []).append((k, a))
    out = {"X": 0, "T": 0, "L": 0, "I": 0}
    for p, legs in ends.items():
        dirs = {
            (round((q[0] - p[0]) / math.dist(p, q), 9), round((q[1] - p[1]) / math.dist(p, q), 9))
            for _, q in legs
        }
        owners = {k for k, _ in legs}
        if len(dirs) >= 4:
            out["X"] += 1
        elif len(dirs) == 3:
            out["T"] += 1
        elif len(dirs) == 2:
            (ax, ay), (bx, by) = dirs
            if abs(ax * by - ay * bx) > 1e-9:
                out["L"] += 1
            elif len(owners) > 1:
                out["I"] += 1
    return out


def online_events(scene: Any, **options: Any) -> Any:
    """An online scenario drawn from ``scene``: ``(known scene, Events)``; the options and
    the rules are :func:`beadpath.online.scenarios.online_events`'s (``hidden``, ``late``,
    ``range``, ``fov``, ``noise``, ``margin``, ``seed``, ``lookahead``, ``speed``,
    ``late_radius``, ``late_near``)."""
    from beadpath.online.scenarios import online_events as draw

    return draw(scene, **options)
