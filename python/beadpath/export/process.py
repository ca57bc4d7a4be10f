"""Process settings (issue 18, part 3): the pump, retraction, priming, layer times,
the nozzle's orientation and the flow, as the settings' ``process`` block (pydantic v2).

Every field has a default that changes nothing, so a profile without ``process`` writes
the program it wrote before. What each field does to a program is in ``docs/export.md``
(*Process settings*); :mod:`beadpath.export.events` applies them to a
:class:`~beadpath.export.program.PrintProgram`.

User text here is a G-code command (``pump.on_command``, ``pump.off_command``, ``pump.flow_command``): one
command of a letter ``M`` and a number followed by words of a letter and a number (or a
``{rate}`` / ``{percent}`` placeholder in the flow command), on one line; anything else
(a second line, a comment, a motion command) is refused naming the field.
"""

from __future__ import annotations

import re
import string
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator
from pydantic_core import PydanticCustomError

__all__ = ["FLOW_FIELDS", "LayerTime", "Nozzle", "Orientation", "Process", "Pump", "Purge", "Retract"]

# bounds as the settings' (kept here so this module needs no import from settings.py)
_Length = Annotated[float, Field(ge=0, le=1e5, allow_inf_nan=False, strict=True)]
_Positive = Annotated[float, Field(gt=0, le=1e5, allow_inf_nan=False, strict=True)]
_Seconds = Annotated[float, Field(ge=0, le=86400, allow_inf_nan=False, strict=True)]
_Coord = Annotated[float, Field(ge=-1e5, le=1e5, allow_inf_nan=False, strict=True)]
_Angle = Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False, strict=True)]

#: Placeholders of ``pump.flow_command``: the pump's rate for the move (``rate``, mm^3/s of
#: bead) and the same in percent of the rate at ``print_speed`` (``percent``).
FLOW_FIELDS: tuple[str, ...] = ("rate", "percent")

_WORD = r"[A-Z][-+]?(?:\d+\.?\d*|\.\d+)"
_COMMAND = re.compile(rf"M\d{{1,4}}(?: {_WORD})*")
#: M commands a pump command may not be: they move the head or change coordinates (as
#: ``beadpath.verify.gcode.MOVING_M``), stop the program or reset the machine.
_FORBIDDEN_M = frozenset({0, 1, 2, 30, 112, 125, 206, 420, 428, 600, 701, 702, 999})


def _err(field: str, value: Any, reason: str) -> PydanticCustomError:
    return PydanticCustomError(
        "settings", "{field} = {value}: {reason}", {"field": field, "value": value, "reason": reason}
    )


def check_command(field: str, text: str, placeholders: tuple[str, ...] = ()) -> str:
    """``text`` if it is one G-code ``M`` command (``M42 P0 S1``: ``M`` and a number, then
    words of a capital letter and a number separated by one space; with ``placeholders``,
    a word's number may be a ``{name}`` or ``{name:spec}`` of them); else a settings error
    naming ``field``. Empty text is no command."""
    if text == "":
        return text
    shown = repr(text) if len(text) <= 40 else repr(text[:37] + "...")
    sample = text
    if placeholders:
        try:
            parts = list(string.Formatter().parse(text))
        except ValueError as exc:
            raise _err(field, shown, f"bad template: {exc}") from None
        for _, name, spec, conv in parts:
            if name is None:
                continue
            if name not in placeholders or conv or (spec and not re.fullmatch(r"\.?\d{0,2}[fgd]?", spec)):
                raise _err(field, shown, f"placeholders are {', '.join('{' + p + '}' for p in placeholders)}")
        sample = text.format(**dict.fromkeys(placeholders, 1.0))
    if not _COMMAND.fullmatch(sample):
        raise _err(
            field,
            shown,
            "must be one G-code M command on one line: M and a number, then words such as P0 S1 "
            "(a capital letter and a number), separated by single spaces",
        )
    if int(sample.split()[0][1:]) in _FORBIDDEN_M:
        raise _err(field, shown, "stops, resets or moves the machine; use a command that switches the pump")
    return text


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class Pump(_Strict):
    """Switching the pump or extruder per bead, and how its flow follows the motion.

    ``lead`` and ``lag`` are the pump's dead time as path distances: the pump is switched
    on ``lead`` mm of travel before a bead starts and off ``lag`` mm before it ends, so the
    material arrives where the bead starts and stops where it ends. In G-code the travel or
    the printing move is split there and ``on`` / ``off`` written between the two parts; a
    robot (RAPID ``TriggEquip``, KRL ``TRIGGER ... DELAY``) switches at the bead's start or
    end with the equipment lag as a time (``lead / travel_speed``, ``lag / print_speed``)."""

    on_command: str = Field(
        default="", description="G-code command switching the pump on (e.g. M42 P0 S1); '' none."
    )
    off_command: str = Field(default="", description="G-code command switching the pump off; '' none.")
    lead: _Length = Field(default=0.0, description="Path distance (mm) before a bead's start to switch on.")
    lag: _Length = Field(default=0.0, description="Path distance (mm) before a bead's end to switch off.")
    flow: Literal["constant", "matched"] = Field(
        default="constant",
        description="constant: one pump rate (the bead widens where the machine slows); matched: "
        "each printing move's speed from the motion profile, written as its F and pump rate.",
    )
    flow_command: str = Field(
        default="",
        description="G-code command setting the pump rate per printing move when flow is matched "
        "(placeholders {rate} mm^3/s, {percent} of the rate at print_speed); '' none.",
    )

    @field_validator("on_command", "off_command", "flow_command")
    @classmethod
    def _command(cls, v: str, info: Any) -> str:
        return check_command(
            f"process.pump.{info.field_name}", v, FLOW_FIELDS if info.field_name == "flow_command" else ()
        )


class Retract(_Strict):
    """Filament retraction (G-code): before a travel of at least ``min_travel`` mm the
    filament is pulled back ``length`` mm at ``speed`` and pushed forward again before the
    next bead. 0 = none; refused for a volumetric feedstock (a pump does not retract)."""

    length: _Length = Field(default=0.0, description="Filament pulled back before a travel (mm); 0 none.")
    speed: _Positive = Field(default=40.0, description="Retraction speed of the filament (mm/s).")
    min_travel: _Length = Field(default=2.0, description="Shortest travel (mm) that retracts.")


class Purge(_Strict):
    """Priming before the first bead and an optional purge line.

    ``prime``: seconds the pump runs at the first bead's start before the nozzle moves
    (G-code: an E-only move of the volume the pump gives in that time at ``print_speed``;
    RAPID / KRL: the output on, then a wait). ``line``: a purge line ``[[x0, y0], [x1,
    y1]]`` printed at the first layer's height before the print; export refuses one that
    leaves the workspace or comes closer than the clearance to an obstacle of the first
    layer, or meets a stroke of the first layer."""

    prime: _Seconds = Field(default=0.0, description="Seconds of pumping at the first bead's start.")
    line: tuple[tuple[_Coord, _Coord], tuple[_Coord, _Coord]] | None = Field(
        default=None, description="Purge line [[x0, y0], [x1, y1]] (mm) printed first; none by default."
    )


class LayerTime(_Strict):
    """The material's window between layers: a layer (its printing and travel, from the
    start of one layer to the start of the next) faster than ``min`` s gets a wait (``wait``:
    G-code ``G4``, RAPID ``WaitTime``, KRL ``WAIT SEC``) before the next layer, or is only
    reported (``report``); one slower than ``max`` s (0: no limit) is reported (the layer
    below may have set: a cold joint)."""

    min: _Seconds = Field(default=0.0, description="Shortest layer time (s); 0 none.")
    max: _Seconds = Field(default=0.0, description="Longest layer time (s); 0 none.")
    action: Literal["wait", "report"] = Field(
        default="wait", description="wait: insert a wait after a fast layer; report: only report it."
    )


class Orientation(_Strict):
    """The nozzle's orientation. ``fixed``: as the format's options say (RAPID
    ``quaternion``, KRL ``orientation``). ``tangent``: turned about z with the path's
    tangent plus ``offset`` deg (a rotary axis in G-code when ``rotary_axis`` is set, the
    robtarget's quaternion in RAPID, the frame's A angle in KRL); the angle is unwound (no
    jump of 360 deg) and, at a corner sharper than ``max_step`` deg, turned in place before
    the next move."""

    mode: Literal["fixed", "tangent"] = Field(default="fixed", description="fixed or tangent.")
    offset: _Angle = Field(default=0.0, description="Added to the tangent's angle (deg).")
    rotary_axis: Literal["", "A", "B", "C", "U", "V", "W"] = Field(
        default="", description="G-code axis of the nozzle's rotation ('' none: G-code stays 3-axis)."
    )
    max_step: Annotated[float, Field(gt=0, le=180, allow_inf_nan=False, strict=True)] = Field(
        default=5.0, description="Largest turn (deg) made while moving; sharper corners turn in place."
    )


class Nozzle(_Strict):
    """The nozzle's bore. A bead narrower than the bore or wider than ``max_ratio`` x the
    bore does not fit it: export warns (``generic-marlin``'s 0.4 mm nozzle and a 20 mm bead:
    83 mm of filament per mm of path)."""

    diameter: _Positive | None = Field(default=None, description="Nozzle bore (mm); none: not checked.")
    max_ratio: Annotated[float, Field(ge=1, le=100, allow_inf_nan=False, strict=True)] = Field(
        default=2.5, description="Widest bead the nozzle prints, in bores."
    )


class Process(_Strict):
    """The process settings (``process:`` in a settings file)."""

    pump: Pump = Field(default_factory=Pump)
    retract: Retract = Field(default_factory=Retract)
    purge: Purge = Field(default_factory=Purge)
    layer_time: LayerTime = Field(default_factory=LayerTime)
    orientation: Orientation = Field(default_factory=Orientation)
    nozzle: Nozzle = Field(default_factory=Nozzle)
