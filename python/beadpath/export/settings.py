"""Print settings: layers, speeds, bead, feedstock and per-format options (pydantic v2).

Settings are YAML files. A file may start from a shipped machine profile with
``base: NAME`` (see :func:`profile_names`) and override any key; nested mappings are
merged key by key. A bad value raises :class:`SettingsError` naming the field path, e.g.
``invalid feedstock.diameter = -1.75: Input should be greater than 0``.
"""

from __future__ import annotations

import math
import re
import string
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from beadpath.errors import SettingsError, format_field, join_problems
from beadpath.export.process import Process
from beadpath.export.timing import Motion
from beadpath.io.text import load_yaml

__all__ = [
    "MAX_LENGTH",
    "MAX_SPEED",
    "PROFILE_DIR",
    "TEMPLATE_FIELDS",
    "Bead",
    "Feedstock",
    "GcodeOptions",
    "KrlOptions",
    "PrintSettings",
    "RapidOptions",
    "SettingsError",
    "default_profile",
    "load_settings",
    "profile_lines",
    "profile_names",
    "settings_from_dict",
]

#: Directory of the shipped machine profiles (``NAME.yaml``).
PROFILE_DIR = Path(__file__).with_name("profiles")

#: Placeholders a start/end template may use (``str.format`` syntax, e.g. ``{safe_z:.3f}``).
TEMPLATE_FIELDS: tuple[str, ...] = (
    "name",
    "layers",
    "layer_height",
    "bead_width",
    "print_speed",
    "travel_speed",
    "print_feed",
    "travel_feed",
    "safe_z",
    "top_z",
)

#: Largest length (mm) a setting may take; speeds are at most :data:`MAX_SPEED`.
MAX_LENGTH = 1e5
#: Largest speed (mm/s) a setting may take (100 m/s).
MAX_SPEED = 1e5

# strict: a bool is not a number, nor "5" (pydantic's lax mode reads ``true`` as 1.0)
Positive = Annotated[float, Field(gt=0, le=MAX_LENGTH, allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, le=MAX_LENGTH, allow_inf_nan=False, strict=True)]
Finite = Annotated[float, Field(ge=-MAX_LENGTH, le=MAX_LENGTH, allow_inf_nan=False, strict=True)]
Speed = Annotated[float, Field(gt=0, le=MAX_SPEED, allow_inf_nan=False, strict=True)]
Fraction = Annotated[float, Field(ge=0, le=10, allow_inf_nan=False, strict=True)]
Angle = Annotated[float, Field(ge=-360, le=360, allow_inf_nan=False, strict=True)]

#: Sample values of the placeholders, to try a template's format specs once.
_SAMPLE = {name: (1 if name == "layers" else "x" if name == "name" else 1.0) for name in TEMPLATE_FIELDS}


def _err(field: str, value: Any, reason: str) -> PydanticCustomError:
    return PydanticCustomError(
        "settings", "{field} = {value}: {reason}", {"field": field, "value": value, "reason": reason}
    )


def _check_template(field: str, text: str) -> None:
    """Refuse a template that :meth:`str.format` could not fill from :data:`TEMPLATE_FIELDS`:
    a bad brace, an unknown or positional placeholder, an attribute or index (``{name.x}``,
    ``{name[0]}``: no access to anything but the value) or a bad format spec."""
    try:
        parts = list(string.Formatter().parse(text))
    except ValueError as exc:
        raise _err(field, repr(text[:40]), f"bad template: {exc}") from None
    for _, name, spec, conversion in parts:
        if name is None:
            continue
        if name not in TEMPLATE_FIELDS:
            raise _err(
                field, "{" + name + "}", f"unknown placeholder; use one of {', '.join(TEMPLATE_FIELDS)}"
            )
        if spec and ("{" in spec or "}" in spec):
            raise _err(field, "{" + name + ":" + spec + "}", "nested placeholders are not allowed")
        try:
            ("{0" + (f"!{conversion}" if conversion else "") + (f":{spec}" if spec else "") + "}").format(
                _SAMPLE[name]
            )
        except (ValueError, TypeError) as exc:
            raise _err(field, "{" + name + ":" + (spec or "") + "}", f"bad format spec: {exc}") from None


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class Bead(_Strict):
    """Cross-section of the printed bead.

    ``rectangle``: width x layer height. ``stadium``: a rectangle with semicircular sides
    of diameter = layer height, area ``(w - h) h + pi h^2 / 4`` (needs ``w >= h``).
    ``width`` defaults to the scene's ``bead_width``.
    """

    shape: Literal["rectangle", "stadium"] = Field(default="rectangle", description="Cross-section shape.")
    width: Positive | None = Field(default=None, description="Bead width (mm); default the scene's.")


class Feedstock(_Strict):
    """What the E axis measures: ``filament`` of ``diameter`` (E = mm of filament) or
    ``volumetric`` (E = mm^3, for a pump)."""

    kind: Literal["filament", "volumetric"] = Field(default="filament", description="filament or volumetric.")
    diameter: Positive = Field(default=1.75, description="Filament diameter (mm); unused when volumetric.")

    @property
    def area(self) -> float:
        """Cross-section that one unit of E feeds (mm^2); 1 when volumetric."""
        return 1.0 if self.kind == "volumetric" else math.pi * self.diameter**2 / 4


class GcodeOptions(_Strict):
    """G-code (Marlin / RepRap) options."""

    e_mode: Literal["relative", "absolute"] = Field(
        default="relative", description="relative (M83) or absolute (M82 + G92 E0) extrusion."
    )
    arcs: Literal["polyline", "g2g3"] = Field(
        default="polyline", description="Arcs as G1 polylines or as G2/G3 with I/J."
    )
    xy_decimals: int = Field(strict=True, default=4, ge=2, le=8, description="Decimals of X, Y, Z, I, J.")
    e_decimals: int = Field(strict=True, default=5, ge=5, le=9, description="Decimals of E (>= 5).")
    start: str = Field(default="", description="Start template (placeholders: TEMPLATE_FIELDS).")
    end: str = Field(default="", description="End template.")

    @model_validator(mode="after")
    def _templates(self) -> GcodeOptions:
        _check_template("gcode.start", self.start)
        _check_template("gcode.end", self.end)
        return self


#: RAPID's reserved words (a name may not be one; RAPID is case-insensitive).
RAPID_RESERVED = frozenset(
    w.lower()
    for w in str.split(
        "ALIAS AND BACKWARD CASE CONNECT CONST DEFAULT DIV DO ELSE ELSEIF ENDFOR ENDFUNC ENDIF "
        "ENDMODULE ENDPROC ENDRECORD ENDTEST ENDTRAP ENDWHILE ERROR EXIT FALSE FOR FROM FUNC GOTO IF "
        "INOUT LOCAL MOD MODULE NOSTEPIN NOT NOVIEW OR PERS PROC RAISE READONLY RECORD RETRY RETURN "
        "STEP SYSMODULE TEST THEN TO TRAP TRUE TRYNEXT UNDO VAR VIEWONLY WHILE WITH XOR"
    )
)
#: KRL's reserved words (a name may not be one; KRL is case-insensitive).
KRL_RESERVED = frozenset(
    w.lower()
    for w in str.split(
        "AND ANIN ANOUT B_AND B_NOT B_OR B_EXOR BOOL BRAKE C_DIS C_ORI C_PTP C_VEL CASE CAST_FROM "
        "CAST_TO CHAR CIRC CIRC_REL CONST CONTINUE DECL DEF DEFAULT DEFDAT DEFFCT DELAY DIGIN DO ELSE "
        "END ENDDAT ENDFCT ENDFOR ENDIF ENDLOOP ENDSWITCH ENDWHILE ENUM EXIT EXOR EXT EXTFCT FALSE FOR "
        "GLOBAL GOTO HALT IF IMPORT INT INTERRUPT IS LIN LIN_REL LOOP MAXIMUM MINIMUM NOT OR PRIO "
        "PTP PTP_REL PUBLIC PULSE REAL REPEAT RESUME RETURN SEC SIGNAL STRUC SWITCH THEN TO TRIGGER "
        "TRUE UNTIL WAIT WHEN WHILE"
    )
)


def _name(field: str, value: Any, limit: int, language: str, reserved: frozenset[str]) -> str:
    """``value`` if it is a name ``language`` accepts (a letter, then letters, digits or
    ``_``, at most ``limit`` characters, not a reserved word); else a settings error naming
    ``field`` (the value shown as ``repr``, cut to 40 characters)."""
    shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
    ok = isinstance(value, str) and len(value) <= limit and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", value)
    if not ok:
        raise _err(
            field,
            shown,
            f"must be a {language} name: a letter, then letters, digits or _, at most {limit} characters",
        )
    if value.lower() in reserved:
        raise _err(field, shown, f"is a reserved word of {language}")
    return value


def _distinct(names: dict[str, str], own: dict[str, str], generated: str) -> None:
    """Refuse two of ``names`` (field -> name) that are equal (case-insensitive), or one
    equal to a name the program declares itself: ``own`` (lower-case name -> what it is)
    or one the regular expression ``generated`` matches in full (lower case)."""
    seen: dict[str, str] = {}
    for field, name in names.items():
        low = name.lower()
        if low in seen:
            raise _err(field, repr(name), f"is also {seen[low]}; the names must differ")
        if low in own:
            raise _err(field, repr(name), f"is {own[low]}; choose another name")
        if re.fullmatch(generated, low):
            raise _err(
                field, repr(name), "is a name the program or the controller declares; choose another name"
            )
        seen[low] = field


#: Names the RAPID program declares itself (besides ``print_layer_N`` and ``MODULE_N``):
#: kept equal to :data:`beadpath.export.rapid.OWN_NAMES` by a test.
_RAPID_OWN = (
    "main", "vPrint", "vTravel", "zBead", "trOn", "trOff", "trStop", "trFlow", "trFlowOff",
)  # fmt: skip


class RapidOptions(_Strict):
    """ABB RAPID options. ``tooldata``/``wobjdata`` are placeholders the user sets on the
    controller (written as ``PERS`` with the values given here); ``start`` is the safe start
    pose, a ``jointtarget`` of ``start_joints``, reached by ``MoveAbsJ`` before the first
    linear move. Names are RAPID names (a letter, then letters, digits or ``_``; not a
    reserved word), all different, and none the program's own (``main``, ``vPrint``, ...)."""

    module: str = Field(
        default="BeadpathPrint",
        description="Main module name (program modules: NAME_1, NAME_2, ...); at most 16 characters.",
    )
    tool: str = Field(default="tExtruder", description="tooldata name.")
    tool_tcp: tuple[Finite, Finite, Finite] = Field(default=(0.0, 0.0, 200.0), description="TCP (mm).")
    tool_mass: Positive = Field(default=5.0, description="Tool mass (kg).")
    wobj: str = Field(default="wobjSite", description="wobjdata name.")
    wobj_origin: tuple[Finite, Finite, Finite] = Field(
        default=(0.0, 0.0, 0.0), description="Origin of the workspace frame in the user frame (mm)."
    )
    quaternion: tuple[Finite, Finite, Finite, Finite] = Field(
        default=(0.0, 1.0, 0.0, 0.0),
        description="Tool orientation q1..q4 (q1 scalar); default tool z pointing down.",
    )
    extrusion: Literal["do", "triggl"] = Field(
        default="do", description="Switch extrusion by SetDO or by TriggL with TriggIO."
    )
    signal: str = Field(default="doExtrude", description="Digital output that switches extrusion.")
    flow_signal: str = Field(
        default="aoFlow",
        description="Analog output of the pump rate when process.pump.flow is matched: TriggSpeed "
        "(extrusion: triggl) keeps it proportional to the TCP speed, SetAO (extrusion: do) sets it "
        "per move from the motion profile.",
    )
    flow_at_print: Positive = Field(
        default=100.0,
        description="The flow signal's logical value at print_speed (default 100: percent of the pump "
        "rate at print speed); the output is this times the speed over print_speed.",
    )
    start: str = Field(default="jStart", description="jointtarget name of the safe start pose.")
    start_joints: tuple[Angle, Angle, Angle, Angle, Angle, Angle] = Field(
        default=(0.0, 0.0, 0.0, 0.0, 90.0, 0.0),
        description="Joint angles (deg) of the start pose: axes 1-6; default the wrist turned "
        "to point the tool down. Check it for your cell.",
    )
    zone_fraction: Fraction = Field(
        default=0.1, description="Zone radius as a fraction of the bead width (0 = fine)."
    )
    line_budget: int = Field(
        strict=True, default=5000, ge=50, description="Most lines per module before splitting."
    )
    decimals: int = Field(strict=True, default=3, ge=1, le=6, description="Decimals of coordinates.")
    arcs: Literal["polyline", "movec"] = Field(default="polyline", description="Arcs as MoveL or MoveC.")

    @model_validator(mode="after")
    def _unit(self) -> RapidOptions:
        n = math.sqrt(sum(q * q for q in self.quaternion))
        if abs(n - 1) > 1e-6:
            raise _err("rapid.quaternion", list(self.quaternion), f"must have norm 1 (has {n:.6g})")
        return self

    @field_validator("module", "tool", "wobj", "signal", "flow_signal", "start", mode="before")
    @classmethod
    def _names(cls, v: Any, info: ValidationInfo) -> str:
        limit = 16 if info.field_name == "module" else 32
        return _name(f"rapid.{info.field_name}", v, limit, "RAPID", RAPID_RESERVED)

    @model_validator(mode="after")
    def _distinct_names(self) -> RapidOptions:
        own = {n.lower(): f"the program's own {n}" for n in _RAPID_OWN}
        # the program's procedures and modules, and RAPID's predefined data (tool0, v100, z10, fine)
        generated = r"print_layer_\d+(_\d+)?|tool0|wobj0|load0|fine|vmax|v\d+|z\d+|"
        generated += re.escape(self.module.lower()) + r"_\d+"
        _distinct(
            {
                f"rapid.{k}": getattr(self, k)
                for k in ("module", "tool", "wobj", "signal", "flow_signal", "start")
            },
            own,
            generated,
        )
        return self


class KrlOptions(_Strict):
    """KUKA KRL options (``$BASE = BASE_DATA[base]``, ``$TOOL = TOOL_DATA[tool]``);
    ``start`` is the safe start pose, an ``E6AXIS`` of ``start_axes`` declared in the
    ``.dat`` and reached by ``PTP`` first. Names are KRL names (a letter, then letters,
    digits or ``_``; not a reserved word) and none the program's own (``BP_...``)."""

    name: str = Field(default="bp_print", description="Program name; at most 20 characters.")
    start: str = Field(default="BP_HOME", description="E6AXIS name of the safe start pose.")
    start_axes: tuple[Angle, Angle, Angle, Angle, Angle, Angle] = Field(
        default=(0.0, -90.0, 90.0, 0.0, 0.0, 0.0),
        description="Axis angles A1-A6 (deg) of the start pose; default KUKA's usual HOME. "
        "Check it for your cell.",
    )
    base: int = Field(strict=True, default=1, ge=1, le=32, description="BASE_DATA index.")
    tool: int = Field(strict=True, default=1, ge=1, le=16, description="TOOL_DATA index.")
    orientation: tuple[Angle, Angle, Angle] = Field(
        default=(0.0, 90.0, 0.0), description="A, B, C (deg) of the tool; default tool x pointing down."
    )
    output: int = Field(
        strict=True, default=1, ge=1, le=4096, description="$OUT index that switches extrusion."
    )
    flow_output: int = Field(
        strict=True,
        default=1,
        ge=1,
        le=32,
        description="$ANOUT index of the pump rate when process.pump.flow is matched (declared as the "
        "signal BP_FLOW; ANOUT ON keeps it proportional to $VEL_ACT).",
    )
    flow_at_print: float = Field(
        default=0.8,
        gt=0,
        le=1,
        allow_inf_nan=False,
        strict=True,
        description="The flow output's value at print_speed (of its range, -1 to 1: 0.8 = 8 V of 10).",
    )
    cdis_fraction: Fraction = Field(default=0.1, description="$APO.CDIS as a fraction of the bead width.")
    line_budget: int = Field(
        strict=True, default=5000, ge=50, description="Most motion lines per sub-program."
    )
    decimals: int = Field(strict=True, default=3, ge=1, le=6, description="Decimals of coordinates.")
    arcs: Literal["polyline", "circ"] = Field(default="polyline", description="Arcs as LIN or CIRC.")

    @field_validator("name", "start", mode="before")
    @classmethod
    def _names(cls, v: Any, info: ValidationInfo) -> str:
        limit = 20 if info.field_name == "name" else 24
        return _name(f"krl.{info.field_name}", v, limit, "KRL", KRL_RESERVED)

    @model_validator(mode="after")
    def _distinct_names(self) -> KrlOptions:
        generated = r"bp_(layers|layer_height|bead_width|vel_print|vel_travel|cdis|start|flow)|"
        _distinct(
            {"krl.name": self.name, "krl.start": self.start},
            {},
            generated + re.escape(self.name.lower()) + r"_p\d+",
        )
        return self


class PrintSettings(_Strict):
    """How to print a toolpath: layers, speeds, bead, feedstock and per-format options.

    Layer ``k`` (0-based) prints at ``z = z_offset + (k + 1) * layer_height``. Give
    ``layers`` or ``wall_height`` (a whole multiple of the layer height), not both.
    ``layer_height`` defaults to half the bead width.
    """

    name: str = Field(default="custom", description="Profile name, for comments.")
    layer_height: Positive | None = Field(default=None, description="Layer height (mm); default w / 2.")
    layers: int | None = Field(strict=True, default=None, ge=1, le=100000, description="Number of layers.")
    wall_height: Positive | None = Field(default=None, description="Wall height (mm), instead of layers.")
    z_offset: Finite = Field(default=0.0, description="Z of the bed (mm).")
    print_speed: Speed = Field(default=50.0, description="Print speed (mm/s).")
    travel_speed: Speed = Field(default=150.0, description="Travel speed (mm/s).")
    travel_lift: NonNegative = Field(default=5.0, description="Z lift above the layer for travel (mm).")
    bead: Bead = Field(default_factory=Bead)
    feedstock: Feedstock = Field(default_factory=Feedstock)
    open_wall: Literal["travel", "alternate"] = Field(
        default="travel",
        description="Open structure: travel back to the start (along the path, lifted) or print "
        "every other layer in the opposite direction.",
    )
    arc_tolerance: Positive = Field(
        default=0.02, description="Most distance of a polyline vertex from its arc (mm)."
    )
    gcode: GcodeOptions = Field(default_factory=GcodeOptions)
    rapid: RapidOptions = Field(default_factory=RapidOptions)
    krl: KrlOptions = Field(default_factory=KrlOptions)
    motion: Motion = Field(default_factory=Motion, description="The machine's motion limits (timing).")
    process: Process = Field(
        default_factory=Process,
        description="Pump lead and lag, retraction, priming, layer times, orientation, flow (process.py).",
    )
    #: The keys the settings file itself gave (dotted), not its ``base`` profile's; None:
    #: every key set when the settings were made.
    _explicit: frozenset[str] | None = PrivateAttr(default=None)

    def explicit(self) -> frozenset[str]:
        """The keys given explicitly (dotted: ``layers``, ``bead.width``): the settings
        file's own keys for settings read by :func:`settings_from_dict` (a ``base``
        profile's are not), else every key set when the settings were made. A print's
        plan refuses an explicit key that contradicts its layers."""
        if self._explicit is not None:
            return self._explicit
        keys = set(self.model_fields_set)
        for name in ("bead", "feedstock", "gcode", "rapid", "krl", "motion", "process"):
            if name in keys:
                keys |= {f"{name}.{k}" for k in getattr(self, name).model_fields_set}
        return frozenset(keys)

    @model_validator(mode="after")
    def _process(self) -> PrintSettings:
        if self.process.retract.length > 0 and self.feedstock.kind == "volumetric":
            raise _err(
                "process.retract.length",
                f"{self.process.retract.length:g}",
                "a volumetric feedstock (a pump) does not retract; use process.pump.lag",
            )
        pump = self.process.pump
        if pump.flow_command and pump.flow != "matched":
            raise _err(
                "process.pump.flow_command", repr(pump.flow_command), "needs process.pump.flow: matched"
            )
        return self

    @model_validator(mode="after")
    def _layers(self) -> PrintSettings:
        if self.layers is not None and self.wall_height is not None:
            raise _err("layers", self.layers, "give layers or wall_height, not both")
        if self.wall_height is not None and self.layer_height is not None:
            n = self.wall_height / self.layer_height
            if abs(n - round(n)) > 1e-6 or round(n) < 1:
                raise _err(
                    "wall_height",
                    f"{self.wall_height:g}",
                    f"must be a whole multiple of layer_height = {self.layer_height:g}",
                )
        return self

    # ------------------------------------------------------------ resolved values

    def resolved_layer_height(self, bead_width: float) -> float:
        """The layer height (mm), ``bead_width / 2`` when unset."""
        return self.layer_height if self.layer_height is not None else bead_width / 2

    def resolved_layers(self, bead_width: float) -> int:
        """The number of layers (1 when neither ``layers`` nor ``wall_height`` is set)."""
        if self.layers is not None:
            return self.layers
        if self.wall_height is not None:
            h = self.resolved_layer_height(bead_width)
            n = self.wall_height / h
            if abs(n - round(n)) > 1e-6 or round(n) < 1:
                raise SettingsError(
                    f"invalid wall_height = {self.wall_height:g}: must be a whole multiple of "
                    f"layer_height = {h:g}"
                )
            return round(n)
        return 1

    def resolved_bead_width(self, scene_bead_width: float) -> float:
        """The bead width (mm): ``bead.width`` or the scene's."""
        return self.bead.width if self.bead.width is not None else scene_bead_width

    def bead_area(self, scene_bead_width: float) -> float:
        """Cross-section of the bead (mm^2) for this shape, width and layer height."""
        w = self.resolved_bead_width(scene_bead_width)
        h = self.resolved_layer_height(scene_bead_width)
        return self.area_of(w, h)

    def area_of(self, w: float, h: float) -> float:
        """Cross-section (mm^2) of a bead of this shape, width ``w`` and height ``h``."""
        if self.bead.shape == "rectangle":
            return w * h
        if w < h:
            raise SettingsError(
                f"invalid bead.width = {w:g}: a stadium bead needs width >= layer_height = {h:g}"
            )
        return (w - h) * h + math.pi * h * h / 4

    def layer_z(self, k: int, bead_width: float) -> float:
        """Z of layer ``k`` (0-based)."""
        return self.z_offset + (k + 1) * self.resolved_layer_height(bead_width)


#: Beads at least this wide (mm) default to :data:`PUMP_PROFILE`, narrower ones to
#: :data:`FILAMENT_PROFILE` (``beadpath export`` without ``--settings``).
PUMP_BEAD_WIDTH = 5.0
PUMP_PROFILE = "concrete-pump"
FILAMENT_PROFILE = "generic-marlin"


def default_profile(bead_width: float) -> str:
    """The shipped profile for a bead of ``bead_width`` mm: a pump for 5 mm and more."""
    return PUMP_PROFILE if bead_width >= PUMP_BEAD_WIDTH else FILAMENT_PROFILE


def profile_lines() -> list[str]:
    """For each shipped profile: its name and first comment line, then its machine, feed,
    speeds and the process settings it sets (``beadpath export --list-settings``)."""
    out: list[str] = []
    for name in profile_names():
        text = (PROFILE_DIR / f"{name}.yaml").read_text(encoding="utf-8")
        head = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            head.append(line.lstrip("# ").strip())
        sentence = " ".join(head).split(". ")[0].split(": ")[0].rstrip(".")
        first = sentence if len(sentence) <= 100 else sentence[:97] + "..."
        s = load_settings(name)
        p = s.process
        feed = (
            "pump (E in mm^3)"
            if s.feedstock.kind == "volumetric"
            else f"filament {s.feedstock.diameter:g} mm"
        )
        layers = f"{s.layers} layers" if s.layers else f"walls of {s.wall_height:g} mm"
        lh = f"{s.layer_height:g} mm" if s.layer_height else "w/2"
        bits = [
            f"{feed}, {s.bead.shape} bead, layers {lh}, {layers}",
            f"print {s.print_speed:g} mm/s, travel {s.travel_speed:g} mm/s, acceleration "
            f"{s.motion.acceleration:g} mm/s^2",
        ]
        proc = []
        if p.pump.lead or p.pump.lag:
            proc.append(f"pump lead {p.pump.lead:g} mm / lag {p.pump.lag:g} mm")
        if p.purge.prime:
            proc.append(f"prime {p.purge.prime:g} s")
        if p.retract.length:
            proc.append(f"retract {p.retract.length:g} mm")
        if p.layer_time.min or p.layer_time.max:
            proc.append(f"layer time {p.layer_time.min:g} to {p.layer_time.max:g} s")
        if p.orientation.mode == "tangent":
            proc.append("nozzle along the tangent")
        if p.nozzle.diameter:
            proc.append(f"nozzle {p.nozzle.diameter:g} mm")
        if "rapid:" in text:
            proc.append(
                f"RAPID tool {s.rapid.tool}, wobj {s.rapid.wobj}, {s.rapid.extrusion} on {s.rapid.signal}"
            )
        if "krl:" in text:
            proc.append(f"KRL TOOL_DATA[{s.krl.tool}], BASE_DATA[{s.krl.base}], $OUT[{s.krl.output}]")
        out.append(f"{name:16} {first}")
        out += [f"{'':16}   {b}" for b in bits]
        if proc:
            out.append(f"{'':16}   " + "; ".join(proc))
    out.append(
        f"default: {PUMP_PROFILE} for beads of {PUMP_BEAD_WIDTH:g} mm or more, else {FILAMENT_PROFILE}; "
        "a settings file may start from one with `base: NAME` (docs/export.md)"
    )
    return out


def profile_names() -> list[str]:
    """Names of the shipped machine profiles."""
    return sorted(p.stem for p in PROFILE_DIR.glob("*.yaml"))


def _merge(base: dict[str, Any], over: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _read_yaml(p: Path) -> Any:
    return load_yaml(p, "settings", SettingsError)


def _resolve(data: Any, source: str, depth: int = 0) -> dict[str, Any]:
    if data is None:
        data = {}
    if not isinstance(data, dict):
        name = type(data).__name__
        raise SettingsError(
            f"{source}: invalid settings = {name}: must be a mapping", field="settings", value=name
        )
    base = data.get("base")
    rest = {k: v for k, v in data.items() if k != "base"}
    if base is None:
        return rest
    if depth > 8 or not isinstance(base, str) or base not in profile_names():
        reason = f"must be one of {', '.join(profile_names())}"
        raise SettingsError(
            f"{source}: invalid base = {base!r}: {reason}", field="base", value=repr(base), reason=reason
        )
    parent = _resolve(_read_yaml(PROFILE_DIR / f"{base}.yaml"), base, depth + 1)
    # layers and wall_height are alternatives: the file's choice replaces the profile's.
    for mine, other in (("layers", "wall_height"), ("wall_height", "layers")):
        if rest.get(mine) is not None:
            parent.pop(other, None)
    return _merge(parent, rest)


def settings_from_dict(data: Any, source: str = "settings") -> PrintSettings:
    """Validate a plain mapping (``base:`` resolved); raise :class:`SettingsError` naming the field."""
    merged = _resolve(data, source)
    try:
        settings = PrintSettings.model_validate(merged)
    except ValidationError as exc:
        problems = []
        for err in exc.errors(include_url=False):
            ctx = err.get("ctx") or {}
            if err.get("type") == "settings":
                problems.append((str(ctx.get("field")), str(ctx.get("value")), str(ctx.get("reason"))))
                continue
            field = format_field(err.get("loc", ())) or "settings"
            reason = "unknown key" if err.get("type") == "extra_forbidden" else err.get("msg", "invalid")
            value = repr(err.get("input"))
            if len(value) > 60:
                value = value[:57] + "..."
            problems.append((field, value, reason))
        text = join_problems([f"invalid {f} = {v}: {r}" for f, v, r in problems])
        field, value, reason = problems[0]
        raise SettingsError(f"{source}: {text}", field=field, value=value, reason=reason) from None
    own = data if isinstance(data, dict) else {}
    keys = {k for k, v in own.items() if k != "base" and v is not None}
    for k, v in own.items():
        if isinstance(v, dict):
            keys |= {f"{k}.{sub}" for sub, x in v.items() if x is not None}
    settings._explicit = frozenset(keys)
    return settings


def load_settings(path_or_name: str | Path | None = None) -> PrintSettings:
    """Load settings from a YAML file, or a shipped profile by name; ``None`` = ``generic-marlin``."""
    if path_or_name is None:
        path_or_name = "generic-marlin"
    text = str(path_or_name)
    if text in profile_names() and not Path(text).exists():
        return settings_from_dict({"base": text}, source=text)
    p = Path(path_or_name)
    return settings_from_dict(_read_yaml(p), source=str(p))
