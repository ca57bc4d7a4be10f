"""An independent KUKA KRL reader for the verifier.

Reads ``NAME.src`` (and ``NAME.dat`` beside it for declared positions), runs the first
``DEF`` and the sub-programs it calls (local, or ``.src`` files of the same directory):
``PTP``/``LIN``/``CIRC`` to aggregates (``{X .., Y .., Z ..}``, partial ones keep the other
components) or declared ``E6POS``/``POS``/``FRAME`` names, ``LIN_REL``/``PTP_REL``,
``$OUT[n]=TRUE|FALSE`` and ``TRIGGER WHEN DISTANCE=0|1 ... DO $OUT[n]=...`` (0: at the
start of the next motion, 1: at its end). ``ANOUT ON``/``OFF`` (a cyclic analog output, for
example a pump rate that follows the speed) neither moves nor switches extrusion; it is
checked against KRL's form, ``ANOUT ON signal = factor * element [+|- offset] [DELAY=t]
[MINIMUM=a] [MAXIMUM=b]`` and ``ANOUT OFF signal`` (limits within -1.0 to 1.0, at most
four outputs on at once), and its signal should be declared ``SIGNAL name $ANOUT[n]``
(else a note: it may be in ``$CONFIG.DAT``). A motion to
joint angles makes the position unknown; other motion (``SPLINE``, ``SLIN``, ``CIRC_REL``,
...), calls to unknown
sub-programs, assignments to declared positions and a ``$BASE``/``$TOOL`` change after
motion began are recorded as unsupported. Coordinates are read in the base, which must be
the workspace frame. ``PTP`` is checked as a straight line (its real path is not); the
approximation (``C_DIS``) is not modelled. Flow control is read once, in order.
"""

from __future__ import annotations

import re
from pathlib import Path

from beadpath.verify.model import ParsedProgram, ParseError, VMove, arc_through

__all__ = ["ANOUT_MAX", "parse_krl"]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_AGG = re.compile(r"\{([^}]*)\}")
_COMP = re.compile(rf"\b([A-Za-z]\w*)\s+({_NUM})")
_DECL = re.compile(r"^(?:DECL\s+)?(?:GLOBAL\s+)?(E6POS|POS|FRAME|E6AXIS|AXIS)\s+(\w+)\s*=\s*(\{.*\})", re.I)
_OUT = re.compile(r"\$OUT\s*\[\s*(\d+)\s*\]\s*=\s*(TRUE|FALSE)", re.I)
_FLOW = re.compile(r"^(IF|FOR|WHILE|LOOP|REPEAT|SWITCH)\b", re.I)
#: A value in ``ANOUT``: a constant, a variable or signal name, or a system variable.
_VALUE = rf"(?:{_NUM}|\$?[A-Za-z_]\w*(?:\[\s*\d+\s*\])?)"
_ANOUT_ON = re.compile(
    rf"^ANOUT\s+ON\s+(\w+)\s*=\s*{_VALUE}\s*\*\s*{_VALUE}(?:\s*[-+]\s*{_VALUE})?((?:\s+\w+\s*=\s*\S+)*)\s*$",
    re.I,
)
_ANOUT_OFF = re.compile(r"^ANOUT\s+OFF\s+(\w+)\s*$", re.I)
_ANOUT_SIGNAL = re.compile(r"^SIGNAL\s+(\w+)\s+\$ANOUT\s*\[\s*\d+\s*\]\s*$", re.I)
#: Cyclic analog outputs KRL runs at once.
ANOUT_MAX = 4
_AXIS = re.compile(r"[AE]\d")
#: Statements that neither move the robot nor switch extrusion (declarations, waits, flow
#: keywords, system variables other than the frames): read and ignored.
_HARMLESS = re.compile(
    r"^(WAIT|HALT|BAS|DECL|INT|REAL|BOOL|CHAR|E6POS|POS|FRAME|E6AXIS|AXIS|IF|THEN|ELSE|ENDIF|FOR|"
    r"ENDFOR|WHILE|ENDWHILE|LOOP|ENDLOOP|REPEAT|UNTIL|SWITCH|CASE|DEFAULT|ENDSWITCH|EXIT|CONTINUE|"
    r"RETURN|GLOBAL|INTERRUPT|PULSE|SIGNAL|ENUM|STRUC|ANOUT)\b",
    re.I,
)


def _unsupported(s: str, positions: dict[str, dict[str, float]], moved: bool) -> str:
    """Why verify cannot follow statement ``s`` ('' when it is harmless): a frame changed
    after motion, an assignment to a declared position, or anything not understood."""
    if re.match(r"^\$(BASE|TOOL)\s*=", s, re.I):
        return "changes the frame after motion began" if moved else ""
    if s.startswith("$") or _HARMLESS.match(s):
        return ""
    a = re.match(r"^(\w+)(?:\.\w+)?\s*=", s)
    if a:
        return f"assigns the position {a.group(1)}" if a.group(1).lower() in positions else ""
    return "statement not understood (it may move)"


def _anout_problem(s: str, on: set[str]) -> str:
    """What is wrong with the ``ANOUT`` statement ``s`` ('' when it is KRL's form), given the
    signals ``on`` (updated: ON adds, OFF removes)."""
    off = _ANOUT_OFF.match(s)
    if off:
        name = off.group(1).lower()
        if name not in on:
            return f"ANOUT OFF {off.group(1)} without an ANOUT ON of it"
        on.discard(name)
        return ""
    m = _ANOUT_ON.match(s)
    if m is None:
        return "ANOUT not in KRL's form ANOUT ON signal = factor * element [DELAY=t] [MINIMUM=a] [MAXIMUM=b]"
    seen: dict[str, str] = {}
    for key, value in re.findall(r"(\w+)\s*=\s*(\S+)", m.group(2)):
        key = key.upper()
        if key not in ("DELAY", "MINIMUM", "MAXIMUM"):
            return f"ANOUT option {key} (only DELAY, MINIMUM and MAXIMUM)"
        if key in seen:
            return f"ANOUT option {key} given twice"
        if not re.fullmatch(_VALUE, value):
            return f"ANOUT {key}={value}: not a number or variable"
        seen[key] = value
    limits = {k: float(v) for k, v in seen.items() if k != "DELAY" and re.fullmatch(_NUM, v)}
    for k, v in limits.items():
        if not -1.0 <= v <= 1.0:
            return f"ANOUT {k}={v:g}: outside -1.0 to 1.0"
    if len(limits) == 2 and limits["MINIMUM"] >= limits["MAXIMUM"]:
        return f"ANOUT MINIMUM={limits['MINIMUM']:g} is not below MAXIMUM={limits['MAXIMUM']:g}"
    on.add(m.group(1).lower())
    if len(on) > ANOUT_MAX:
        return f"more than {ANOUT_MAX} ANOUT ON at once"
    return ""


def _lines(text: str) -> list[tuple[int, str]]:
    out = []
    for ln, raw in enumerate(text.splitlines(), start=1):
        s = raw.split(";", 1)[0].strip()
        if s and not s.startswith("&"):
            out.append((ln, s))
    return out


def _agg(text: str) -> dict[str, float]:
    body = text.strip()[1:-1]
    if ":" in body.split(",")[0]:
        body = body.split(":", 1)[1]
    return {k.upper(): float(v) for k, v in _COMP.findall(body)}


def parse_krl(path: str | Path, output: int = 1) -> ParsedProgram:
    """Read a KRL program from ``path`` (a ``.src``); extrusion is ``$OUT[output]``."""
    path = Path(path)
    file = str(path)
    if not path.is_file():
        raise ParseError("cannot read: no such file", file)
    positions: dict[str, dict[str, float]] = {}
    defs: dict[str, list[tuple[str, int, str]]] = {}
    order: list[str] = []
    loaded: set[Path] = set()
    flow = [0]
    analog: set[str] = set()  # signals declared on $ANOUT
    anout_on: set[str] = set()
    undeclared: set[str] = set()

    def load_dat(p: Path) -> None:
        if p.exists():
            try:
                lines = _lines(p.read_text(encoding="utf-8"))
            except (OSError, UnicodeDecodeError) as exc:
                raise ParseError(f"cannot read: {exc}", str(p)) from None
            for _, s in lines:
                d = _DECL.match(s)
                if d and d.group(1).upper() in ("E6POS", "POS", "FRAME", "E6AXIS", "AXIS"):
                    positions[d.group(2).lower()] = _agg(d.group(3))
                sig = _ANOUT_SIGNAL.match(s)
                if sig:
                    analog.add(sig.group(1).lower())

    def load_src(p: Path) -> None:
        loaded.add(p.resolve())
        try:
            src = p.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ParseError(f"cannot read: {exc}", str(p)) from None
        load_dat(p.with_suffix(".dat"))
        cur: str | None = None
        for ln, s in _lines(src):
            m = re.match(r"^(?:GLOBAL\s+)?DEF\s+(\w+)\s*\(", s, re.I)
            if m:
                cur = m.group(1).lower()
                defs[cur] = []
                order.append(cur)
                continue
            if re.match(r"^(END|ENDFCT)\b", s, re.I) or re.match(r"^(?:GLOBAL\s+)?DEFFCT\b", s, re.I):
                cur = None
                continue
            if cur is None:
                continue
            d = _DECL.match(s)
            if d:
                positions[d.group(2).lower()] = _agg(d.group(3))
                continue
            sig = _ANOUT_SIGNAL.match(s)
            if sig:
                analog.add(sig.group(1).lower())
            if _FLOW.match(s):
                flow[0] += 1
            defs[cur].append((str(p), ln, s))

    load_src(path)
    if not defs:
        raise ParseError("no DEF found (not a KRL program?)", file)

    def find(name: str):
        if name in defs:
            return defs[name]
        for other in sorted(path.parent.glob("*")):
            if other.suffix.lower() == ".src" and other.resolve() not in loaded:
                load_src(other)
                if name in defs:
                    return defs[name]
        return None

    prog = ParsedProgram(format="krl")
    st = {"on": False, "pos": None, "pending": [], "seen": False}
    others: set[int] = set()  # outputs the program switches that are not `output`
    full = {"X": None, "Y": None, "Z": None}

    def target(arg: str, f: str, ln: int, rel: bool) -> dict[str, float]:
        arg = arg.strip()
        if arg.startswith("{"):
            comps = _agg(arg)
        elif arg.lower() in positions:
            comps = positions[arg.lower()]
        else:
            raise ParseError(f"unknown position {arg[:40]!r}", f, ln)
        if rel:
            return (
                {k: (full[k] or 0.0) + comps.get(k, 0.0) for k in "XYZ"} if None not in full.values() else {}
            )
        return comps

    def motion(f: str, ln: int, s: str, comps: dict[str, float], via=None) -> None:
        if comps and not any(k in comps for k in "XYZ") and any(_AXIS.fullmatch(k) for k in comps):
            full.update(X=None, Y=None, Z=None)  # to joint angles: the position is unknown
            prog.skip(f, ln, s, st["on"], "to joint angles")
            return
        before = dict(full)
        for k in "XYZ":
            if k in comps:
                full[k] = comps[k]
        printing = st["on"]
        for dist, value in st["pending"]:
            if dist == 0:
                printing = value
                st["on"] = value
        for dist, value in st["pending"]:
            if dist != 0:
                printing = printing or value
                st["on"] = value
        st["pending"] = []
        if None in before.values() or None in full.values():
            prog.skip(f, ln, s, printing, arrives=None not in full.values())
            return
        start = (before["X"], before["Y"], before["Z"])
        end = (full["X"], full["Y"], full["Z"])
        arc = arc_through(start[:2], via[:2], end[:2]) if via is not None else None
        prog.moves.append(VMove(f, ln, s, start, end, printing, arc))  # type: ignore[arg-type]

    def run(stmts, depth: int) -> None:
        if depth > 50:
            raise ParseError("sub-program calls nested deeper than 50", file)
        for f, ln, s in stmts:
            m = re.match(r"^(PTP_REL|LIN_REL|PTP|LIN|CIRC)\b\s*(.*)$", s, re.I)
            if m:
                kind, rest = m.group(1).upper(), m.group(2)
                rel = kind.endswith("_REL")
                if kind == "CIRC":
                    parts = [p for p in re.findall(r"\{[^}]*\}|[A-Za-z_]\w*", rest)]
                    if len(parts) < 2:
                        raise ParseError(f"CIRC needs an auxiliary and an end point: {s!r}", f, ln)
                    aux = target(parts[0], f, ln, False)
                    end = target(parts[1], f, ln, False)
                    via = tuple(aux.get(k, full[k] or 0.0) for k in "XYZ")
                    motion(f, ln, s, end, via)
                else:
                    tok = re.match(r"^(\{[^}]*\}|\w+)", rest.strip())
                    if tok is None:
                        raise ParseError(f"{kind} without a target: {s!r}", f, ln)
                    motion(f, ln, s, target(tok.group(1), f, ln, rel))
                continue
            t = re.match(r"^TRIGGER\s+WHEN\s+DISTANCE\s*=\s*(\d)\b.*\bDO\b(.*)$", s, re.I)
            if t:
                o = _OUT.search(t.group(2))
                if o and int(o.group(1)) == output:
                    st["pending"].append((int(t.group(1)), o.group(2).upper() == "TRUE"))
                    st["seen"] = True
                elif o:
                    others.add(int(o.group(1)))
                continue
            o = _OUT.match(s)
            if o:
                if int(o.group(1)) == output:
                    st["on"] = o.group(2).upper() == "TRUE"
                    st["seen"] = True
                else:
                    others.add(int(o.group(1)))
                continue
            c = re.match(r"^(\w+)\s*\(.*\)$", s)
            if c and not re.match(r"^(BAS|WAIT|IF|FOR|WHILE)$", c.group(1), re.I):
                body = find(c.group(1).lower())
                if body is not None:
                    run(body, depth + 1)
                else:
                    prog.unsupported(f, ln, s, f"{c.group(1)} is not a sub-program of this program")
                continue
            if re.match(r"^ANOUT\b", s, re.I):
                why = _anout_problem(s, anout_on)
                name = s.split("=")[0].split()[-1]
                if not why and name.lower() not in analog:
                    undeclared.add(name)
                if why:
                    prog.unsupported(f, ln, s, why)
                continue
            why = _unsupported(s, positions, bool(prog.moves or prog.approach))
            if why:
                prog.unsupported(f, ln, s, why)

    run(defs[order[0]], 0)
    if flow[0]:
        prog.notes.append(f"{flow[0]} IF/FOR/WHILE/LOOP blocks were read once, in order, not simulated")
    if not st["seen"]:
        note = f"$OUT[{output}] is never set: every move is treated as travel"
        if others:
            names = ", ".join(f"$OUT[{n}]" for n in sorted(others)[:5])
            note += (
                f"; the program switches {names}: name its extrusion output with --settings "
                "(krl.output, or the profile the program was written with)"
            )
        prog.notes.append(note)
    if undeclared:
        names = ", ".join(sorted(undeclared))
        prog.notes.append(
            f"ANOUT signal {names} is not declared here (SIGNAL name $ANOUT[n]; maybe in $CONFIG.DAT)"
        )
    return prog
