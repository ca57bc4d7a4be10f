"""The result model of a print: many structures, many layers, travels between strokes.

A *print* is what :func:`beadpath.plan_print` returns for a scene with ``structures:``
(or a ``print:`` section): the structures joined into *strokes* (each printed without a
pump stop), each stroke planned once per group of layers that meet the same obstacles
(a :class:`StrokePlan`), and per layer the strokes in print order with the *travels*
between them (:class:`Layer`). toolpath.json of a print has the format
:data:`PRINT_FORMAT` (``docs/formats.md``); a one-structure plan keeps
``beadpath.toolpath/1`` (:class:`beadpath.toolpath.PlanResult`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from beadpath.toolpath import Element, LegResult, elements_of

if TYPE_CHECKING:
    from beadpath.scene import Scene

__all__ = [
    "PRINT_FORMAT",
    "Layer",
    "LayerShift",
    "Pass",
    "PrintResult",
    "Stroke",
    "StrokePart",
    "StrokePlan",
    "Travel",
]

#: The ``format`` value of a print's toolpath.json.
PRINT_FORMAT = "beadpath.toolpath/2"

Point2 = tuple[float, float]


@dataclass(frozen=True)
class StrokePart:
    """Where a stroke's leg comes from: leg ``leg`` of structure ``structure`` (indices
    into the scene's structures and that structure's legs), run from its goal to its
    start when ``reversed``. A structure leg split at a T junction gives two parts with
    the same ``leg``."""

    structure: int
    leg: int
    reversed: bool = False


@dataclass
class Stroke:
    """One continuous bead: design ``vertices`` in print order, ``closed`` (back to the
    first), stroke leg ``k`` from ``vertices[k]`` to ``vertices[k + 1]`` is ``parts[k]``.
    ``bead_width`` and ``clearance`` (mm) are its structures'; it is printed in layers
    ``first_layer`` to ``first_layer + layers - 1``."""

    index: int
    vertices: list[Point2]
    closed: bool
    parts: list[StrokePart]
    bead_width: float
    clearance: float
    first_layer: int
    layers: int


@dataclass
class StrokePlan:
    """A stroke's planned legs for the layers ``layers`` (they meet the same obstacles):
    ``legs[k]`` runs from ``stroke.vertices[k]`` to the next vertex (the planned path, not
    yet rotated to the layer's seam). ``status`` as a structure's (``exact`` when every
    leg is); ``metrics`` aggregates the exact legs."""

    index: int
    stroke: int
    layers: list[int]
    status: str
    legs: list[LegResult]
    metrics: dict[str, float]


@dataclass
class Travel:
    """A move without printing from ``start`` to ``goal`` (mm). ``status`` ``exact`` (a
    clear path: ``elements``, ``points`` (k, 2), ``length`` mm), ``infeasible`` or
    ``failed`` with ``reason`` and ``cause``. ``lift``: the nozzle rises by the print's
    ``lift_height`` for it (over the wet beads; obstacles are still avoided)."""

    start: Point2
    goal: Point2
    status: str
    reason: str
    cause: str
    lift: bool
    elements: list[dict[str, Any]]
    points: np.ndarray
    length: float

    def geometry(self) -> list[Element]:
        """The elements as :class:`~beadpath.toolpath.Line` / :class:`~beadpath.toolpath.Arc`."""
        return elements_of(self.elements, "travel.elements")


@dataclass
class Pass:
    """One item of a layer, in print order: a stroke (``kind == "stroke"``: the
    :class:`StrokePlan` ``plan``, from stroke vertex ``start_vertex`` for a closed
    stroke, from its last vertex backwards when ``reversed`` for an open one) or a
    ``travel``."""

    kind: Literal["stroke", "travel"]
    plan: int = -1
    start_vertex: int = 0
    reversed: bool = False
    travel: Travel | None = None


@dataclass
class Layer:
    """Layer ``index``: printed with the nozzle at ``z`` (mm), its beads in the band
    ``band`` = (bottom, top) mm; ``passes`` in print order (the first pass is the stroke
    the layer starts with; the travel from the previous layer is its first travel when
    there is one). ``status`` ``exact`` when every stroke plan and travel of it is;
    ``metrics`` aggregates its strokes' exact legs, with ``travel_length`` (mm),
    ``travels``, ``lifts`` and ``starts`` (pump starts)."""

    index: int
    z: float
    band: tuple[float, float]
    status: str
    passes: list[Pass]
    metrics: dict[str, float]


@dataclass(frozen=True)
class LayerShift:
    """A leg whose path in ``layer`` lies farther than ``limit`` (``max_layer_shift``, mm)
    from its path in ``layer - 1``: ``shift`` (mm, an upper bound of the Hausdorff distance
    between the two centre lines) for leg ``leg`` of stroke ``stroke`` (``structure`` its
    structure, ``structure_leg`` that structure's leg)."""

    stroke: int
    leg: int
    structure: int
    structure_leg: int
    layer: int
    shift: float
    limit: float


@dataclass
class PrintResult:
    """A planned print.

    ``status``: ``exact`` when every stroke plan and travel is and no layer shift is over
    its limit; else ``infeasible`` when some part is; else ``failed``. ``metrics`` is the
    whole print's (every layer's legs aggregated as a structure's, lengths summed over
    layers; with ``travel_length``, ``travels``, ``lifts``, ``starts``, ``strokes``);
    ``structure_metrics[i]`` is structure ``i``'s over all its layers; ``summary`` has the
    counts before and after joining (``strokes``, ``starts``, ``travel_length`` under
    ``before_join`` and ``after_join``) and the chosen ``order`` (stroke indices).
    ``options`` are the resolved print options (``docs/print.md``).
    """

    status: str
    planner: str
    params: dict[str, float]
    seed: int
    resolution: float
    scene: Scene
    strokes: list[Stroke]
    plans: list[StrokePlan]
    layers: list[Layer]
    shifts: list[LayerShift]
    metrics: dict[str, float]
    structure_metrics: list[dict[str, float]]
    summary: dict[str, Any]
    options: dict[str, Any]
    setup_s: float
    runtime_s: float
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def exact(self) -> bool:
        """True when the whole print can be printed as planned."""
        return self.status == "exact"
