"""The events of an online print (issue 17, part 3; ``docs/online.md``): what the site
holds beyond the scene, what the sensor on the head sees, and what changes while the
structure is printed.

An events file (YAML or JSON) reads::

    sensor: {range: 150, fov: 360, noise: 0}  # mm from the nozzle; omit for a perfect map
    lookahead: 20                               # mm of path committed ahead of the nozzle
    speed: 50                                   # mm/s along the path (turns at_time into length)
    hidden: {circles: [[x, y, r]], polygons: []}   # there from the start, seen within range
    events:
      - {at_length: 350, add: {circles: [[x, y, r]]}}   # known when 350 mm are printed
      - {at_time: 20, add: {polygons: [...]}, hidden: true}  # there from 20 s, seen within range
      - {at_length: 900, remove: [3]}                   # obstacle ids (see below)
      - {at_length: 950, move: {id: 4, by: [10, 0]}}    # moved: a new id, the old one gone

Obstacle ids: the scene's obstacles as ``beadpath scene info`` numbers them (circles,
then polygons), then the hidden ones (circles, then polygons), then each event's added
obstacles in the order of the file (circles, then polygons), then each moved obstacle's
new place in the order of the file. :func:`parse_event` reads one event (a JSON line of
``beadpath online``), :func:`load_events` a whole file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, ValidationError, model_validator

from beadpath.errors import InvalidInputError, scene_error_from_validation
from beadpath.scene import Circle, NonNegative, Polygon, Positive, _scene_error, _Strict

__all__ = [
    "MAX_EVENTS",
    "Event",
    "Events",
    "Move",
    "Sensor",
    "Shapes",
    "load_events",
    "parse_event",
]

#: The most events a file (or a stream) may hold.
MAX_EVENTS = 100_000

#: The most obstacles an events file adds in all (hidden and added together).
MAX_ADDED = 100_000

Finite2 = tuple[
    Annotated[float, Field(allow_inf_nan=False, strict=True)],
    Annotated[float, Field(allow_inf_nan=False, strict=True)],
]


class Shapes(_Strict):
    """Obstacles in the scene's own form: circles ``[x, y, r]`` and simple polygons."""

    circles: list[Circle] = Field(default_factory=list, max_length=MAX_ADDED)
    polygons: list[Polygon] = Field(default_factory=list, max_length=MAX_ADDED)

    def count(self) -> int:
        """How many obstacles."""
        return len(self.circles) + len(self.polygons)


class Sensor(_Strict):
    """The sensor on the head: it sees a hidden obstacle once some point of it is within
    ``range`` mm of the nozzle and within ``fov`` degrees of the heading (centred on it;
    360 sees all round). A seen obstacle is placed with an error of at most ``noise`` mm
    (uniform in a disc, from the simulation's seed), and the planner grows it by
    ``margin`` mm (``noise`` when not given), so the true obstacle lies inside what is
    planned around whenever ``margin >= noise``."""

    range: Positive = Field(description="Sensing distance from the nozzle (mm).")
    fov: Annotated[float, Field(gt=0, le=360, allow_inf_nan=False, strict=True)] = Field(
        360.0, description="Field of view centred on the heading (degrees)."
    )
    noise: NonNegative = Field(0.0, description="Largest position error of a seen obstacle (mm).")
    margin: NonNegative | None = Field(
        None, description="Growth of a seen obstacle before planning (mm; default: noise)."
    )

    @property
    def grow(self) -> float:
        """The margin the planner adds to a seen obstacle (mm)."""
        return self.noise if self.margin is None else self.margin


class Move(_Strict):
    """Move obstacle ``id`` by ``by = [dx, dy]`` mm."""

    id: Annotated[int, Field(ge=0, strict=True)]
    by: Finite2


class Event(_Strict):
    """One change: at a printed length (mm of the structure printed) or a time (s from
    the start, at the events' speed); none of them: now (a stream's event). ``add``
    obstacles are known when they appear (``hidden: true``: there, but seen only
    within the sensor's range); ``remove`` takes obstacles away by id; ``move`` moves
    one (known when it moves)."""

    at_length: NonNegative | None = None
    at_time: NonNegative | None = None
    add: Shapes | None = None
    hidden: bool = False
    remove: list[Annotated[int, Field(ge=0, strict=True)]] = Field(default_factory=list, max_length=MAX_ADDED)
    move: Move | None = None

    @model_validator(mode="after")
    def _one_trigger(self) -> Event:
        if self.at_length is not None and self.at_time is not None:
            raise _scene_error("at_time", self.at_time, "give at_length or at_time, not both")
        if self.add is None and not self.remove and self.move is None:
            raise _scene_error("add", None, "an event adds, removes or moves an obstacle")
        return self


class Events(_Strict):
    """An events file (see the module docs)."""

    sensor: Sensor | None = None
    lookahead: NonNegative = Field(20.0, description="Path committed ahead of the nozzle (mm).")
    speed: Positive = Field(50.0, description="Nozzle speed along the path (mm/s).")
    hidden: Shapes = Field(default_factory=Shapes)
    events: list[Event] = Field(default_factory=list, max_length=MAX_EVENTS)

    @model_validator(mode="after")
    def _sizes(self) -> Events:
        added = self.hidden.count() + sum(e.add.count() for e in self.events if e.add is not None)
        if added > MAX_ADDED:
            raise _scene_error("events", f"{added} obstacles", f"at most {MAX_ADDED:,} added in all")
        if self.hidden.count() and self.sensor is None:
            raise _scene_error("hidden", f"{self.hidden.count()} obstacles", "hidden obstacles need a sensor")
        for i, e in enumerate(self.events):
            if e.add is not None and e.hidden and self.sensor is None:
                raise _scene_error(f"events[{i}].hidden", True, "a hidden obstacle needs a sensor")
        return self

    def trigger_length(self, e: Event) -> float | None:
        """The printed length (mm) at which ``e`` happens, ``None`` for now."""
        if e.at_time is not None:
            return e.at_time * self.speed
        return e.at_length

    @classmethod
    def from_dict(cls, data: Any, source: str | None = None) -> Events:
        """Validate a plain dict; :class:`InvalidInputError` naming the field."""
        if not isinstance(data, dict):
            raise InvalidInputError.of("events", type(data).__name__, "an events file must be a mapping")
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise _events_error(exc, source) from None


def _events_error(exc: ValidationError, source: str | None) -> InvalidInputError:
    err = scene_error_from_validation(exc, source)
    return InvalidInputError(str(err), field=err.field, value=err.value, reason=err.reason)


def load_events(path: str | Path) -> Events:
    """Read an events file (``.yaml``/``.yml``/``.json``) with the scene's file limits."""
    from beadpath.io.text import load_json, load_yaml

    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".yaml", ".yml", ".json"):
        raise InvalidInputError.of("events path", repr(str(p)), "extension must be .yaml, .yml or .json")
    data = (
        load_json(p, "events", InvalidInputError)
        if suffix == ".json"
        else load_yaml(p, "events", InvalidInputError)
    )
    if data is None:
        data = {}
    return Events.from_dict(data, source=str(p))


#: The longest JSON line :func:`parse_event` reads (bytes).
MAX_LINE = 1 << 20


def parse_event(line: str, where: str = "event") -> Event:
    """One event from a JSON line (a stream's): :class:`InvalidInputError` naming
    ``where`` and the field for bad JSON, an unknown key or a bad value."""
    if len(line) > MAX_LINE:
        raise InvalidInputError.of(where, f"a line of {len(line):,} characters", f"at most {MAX_LINE:,}")
    try:
        data = json.loads(line, parse_constant=_no_constant)
    except (ValueError, RecursionError) as exc:
        raise InvalidInputError.of(where, repr(line[:80]), f"not JSON ({exc})") from None
    if not isinstance(data, dict):
        raise InvalidInputError.of(where, repr(line[:80]), "an event is a JSON object")
    try:
        return Event.model_validate(data)
    except ValidationError as exc:
        err = scene_error_from_validation(exc)
        field = f"{where}.{err.field}" if err.field else where
        msg = str(err).replace("invalid ", f"invalid {where}.", 1) if err.field else str(err)
        raise InvalidInputError(msg, field=field, value=err.value, reason=err.reason) from None


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a number JSON allows")
