"""An independent ABB RAPID reader for the verifier.

Reads modules (the given file; ``PROC``s it calls but does not define are looked up in
the other ``.mod``/``.modx`` files of its directory) and runs ``main`` (or the first
``PROC``) statement by statement: ``MoveL``/``MoveC``/``MoveJ``, ``TriggL``/``TriggC``,
``SetDO``/``Set``/``Reset``, ``TriggIO`` and ``TriggEquip`` (the event where the
equipment acts, its lag ahead of it not modelled), ``TriggSpeed`` (an analog output
that follows the speed: noted, it does not switch extrusion), procedure calls, ``robtarget`` declarations and
``Offs(...)``; instructions that neither move nor extrude (:data:`HARMLESS`) are skipped;
any other instruction (``MoveLDO``, ``SearchL``, an unknown procedure, an assignment of a
position) is recorded as unsupported.
Coordinates are read in the work object, which must be the workspace frame. ``MoveJ`` is
checked as a straight line (its real path is not); zones are not modelled (a corner may
be cut by up to the zone radius). Flow control (``IF``, ``FOR``, ``WHILE``) is not
simulated: its body is read once, in order, and a note says so.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from beadpath.verify.files import read_text
from beadpath.verify.model import ParsedProgram, ParseError, VMove, arc_through

__all__ = ["HARMLESS", "parse_rapid"]

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_POS = re.compile(rf"^\[\s*\[\s*({_NUM})\s*,\s*({_NUM})\s*,\s*({_NUM})\s*\]")
_STRUCT = re.compile(
    r"^(LOCAL\s+)?(MODULE|ENDMODULE|PROC|ENDPROC|FUNC|ENDFUNC|TRAP|ENDTRAP|IF|ELSEIF|ELSE|ENDIF|"
    r"FOR|ENDFOR|WHILE|ENDWHILE|TEST|CASE|DEFAULT|ENDTEST|ERROR|BACKWARD|UNDO)\b",
    re.IGNORECASE,
)
_DECL = re.compile(
    r"^(?:LOCAL\s+|TASK\s+)?(CONST|PERS|VAR)\s+(\w+)\s+(\w+)\s*(?:\{[^}]*\})?\s*(?::=\s*(.*))?$",
    re.IGNORECASE | re.DOTALL,
)


_ASSIGN = re.compile(r"^\w+(?:\.\w+|\{[^}]*\})*\s*:=")

#: Instructions that do not move the robot nor switch extrusion: read and ignored. Any
#: other instruction that is neither handled nor a procedure of the program is recorded
#: as unsupported.
HARMLESS = frozenset(
    [
        "confl",
        "confj",
        "singarea",
        "velset",
        "accset",
        "pathacclim",
        "waittime",
        "waituntil",
        "waitdi",
        "waitdo",
        "waitrob",
        "tpwrite",
        "tperase",
        "tpshow",
        "errwrite",
        "setao",
        "setgo",
        "return",
        "stop",
        "exit",
        "break",
        "incr",
        "decr",
        "clear",
        "triggint",
        "idelete",
        "connect",
        "isignaldi",
        "isignaldo",
    ]
)


@dataclass
class _Stmt:
    file: str
    line: int
    text: str


@dataclass
class _Module:
    procs: dict[str, list[_Stmt]] = field(default_factory=dict)
    order: list[str] = field(default_factory=list)
    targets: dict[str, tuple[float, float, float]] = field(default_factory=dict)
    flow: int = 0


def _split_args(s: str) -> list[str]:
    out, depth, cur, q = [], 0, "", False
    for ch in s:
        if ch == '"':
            q = not q
        if not q and ch in "[(":
            depth += 1
        elif not q and ch in "])":
            depth -= 1
        if ch == "," and depth == 0 and not q:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def _read_module(text: str, file: str, mod: _Module) -> None:
    """Statements per PROC and the robtarget declarations of one file."""
    proc: str | None = None
    buf, start = "", 0
    for ln, raw in enumerate(text.splitlines(), start=1):
        line, q = "", False
        for ch in raw:
            if ch == '"':
                q = not q
            if ch == "!" and not q:
                break
            line += ch
        s = line.strip()
        if not s:
            continue
        if not buf:
            m = _STRUCT.match(s)
            if m:
                word = m.group(2).upper()
                if word == "PROC":
                    name = re.match(r"^(?:LOCAL\s+)?PROC\s+(\w+)", s, re.IGNORECASE)
                    if name is None:
                        raise ParseError(f"cannot read PROC header {s!r}", file, ln)
                    proc = name.group(1).lower()
                    mod.procs[proc] = []
                    mod.order.append(proc)
                elif word in ("ENDPROC", "FUNC", "TRAP"):
                    proc = None
                elif word in ("IF", "FOR", "WHILE", "TEST"):
                    mod.flow += 1
                continue
            start = ln
        buf += " " + s
        while ";" in buf:
            stmt, buf = buf.split(";", 1)
            stmt = " ".join(stmt.split())
            if stmt:
                st = _Stmt(file, start, stmt)
                d = _DECL.match(stmt)
                if d:
                    if d.group(2).lower() == "robtarget" and d.group(4):
                        p = _POS.match(d.group(4).strip())
                        if p:
                            mod.targets[d.group(3).lower()] = tuple(float(p.group(i)) for i in (1, 2, 3))
                elif proc is not None:
                    mod.procs[proc].append(st)
            buf = buf.strip()
            start = ln
    if buf.strip():
        raise ParseError(f"statement without ';': {buf.strip()[:60]!r}", file, start)


def _target(arg: str, mod: _Module, st: _Stmt) -> tuple[float, float, float]:
    arg = arg.strip()
    p = _POS.match(arg)
    if p:
        return tuple(float(p.group(i)) for i in (1, 2, 3))  # type: ignore[return-value]
    m = re.match(r"^Offs\s*\((.*)\)$", arg, re.IGNORECASE)
    if m:
        parts = _split_args(m.group(1))
        if len(parts) != 4:
            raise ParseError(f"Offs needs 4 arguments in {st.text!r}", st.file, st.line)
        base = _target(parts[0], mod, st)
        try:
            dx, dy, dz = (float(v) for v in parts[1:])
        except ValueError:
            raise ParseError(f"Offs offsets must be numbers in {st.text!r}", st.file, st.line) from None
        return (base[0] + dx, base[1] + dy, base[2] + dz)
    name = arg.lower()
    if name in mod.targets:
        return mod.targets[name]
    raise ParseError(f"unknown robtarget {arg[:40]!r}", st.file, st.line)


def parse_rapid(path: str | Path, signal: str = "doExtrude") -> ParsedProgram:
    """Read a RAPID program starting at the module file ``path``; extrusion is the digital
    output ``signal`` (``SetDO`` or ``TriggIO ... \\DOp:=signal``)."""
    path = Path(path)
    text = read_text(path)
    mod = _Module()
    _read_module(text, str(path), mod)
    if not mod.procs:
        raise ParseError("no PROC found (not a RAPID module?)", str(path))
    loaded = {path.resolve()}

    def find(name: str) -> list[_Stmt] | None:
        if name in mod.procs:
            return mod.procs[name]
        for other in sorted(path.parent.iterdir()):
            if other.suffix.lower() in (".mod", ".modx", ".prg", ".rapid") and other.resolve() not in loaded:
                loaded.add(other.resolve())
                try:
                    _read_module(other.read_text(encoding="utf-8"), str(other), mod)
                except (OSError, UnicodeDecodeError) as exc:
                    raise ParseError(f"cannot read: {exc}", str(other)) from None
                if name in mod.procs:
                    return mod.procs[name]
        return None

    prog = ParsedProgram(format="rapid")
    sig = signal.lower()
    triggers: dict[str, tuple[bool, bool]] = {}  # name -> (at start, value)
    state = {"on": False, "pos": None, "seen": False}
    speed_ao: list[str] = []  # analog outputs that follow the TCP speed (TriggSpeed)
    others: list[str] = []  # digital outputs the program switches that are not `signal`

    def other(name: str) -> None:
        if name.lower() != sig and name not in others:
            others.append(name)

    def move(st: _Stmt, end, printing: bool, via=None) -> None:
        start = state["pos"]
        if start is None:
            prog.skip(st.file, st.line, st.text, printing, arrives=True)
        else:
            arc = None
            if via is not None:
                arc = arc_through(start[:2], via[:2], end[:2])
            prog.moves.append(VMove(st.file, st.line, st.text, start, end, printing, arc))
        state["pos"] = end

    def run(stmts: list[_Stmt], depth: int) -> None:
        if depth > 50:
            raise ParseError("procedure calls nested deeper than 50", stmts[0].file if stmts else "")
        for st in stmts:
            m = re.match(r"^(\w+)\s*(.*)$", st.text, re.DOTALL)
            if not m:
                prog.unsupported(st.file, st.line, st.text, "statement not understood")
                continue
            word, rest = m.group(1).lower(), m.group(2)
            args = _split_args(rest)
            while args and args[0].startswith("\\"):
                args = args[1:]
            if word in ("movel", "movej", "movec", "triggl", "triggc"):
                circ = word in ("movec", "triggc")
                need = 5 if circ else 4
                if len(args) < need:
                    raise ParseError(f"{m.group(1)} needs {need} arguments: {st.text!r}", st.file, st.line)
                via = _target(args[0], mod, st) if circ else None
                end = _target(args[1] if circ else args[0], mod, st)
                before = state["on"]
                if word.startswith("trigg"):
                    targ = args[3 if circ else 2]
                    names = [targ.split("\\")[0].strip(), *re.findall(r"\\T\d\s*:=\s*(\w+)", targ)]
                    after = before
                    printing = before
                    for n in names:
                        t = triggers.get(n.strip().lower())
                        if t is None:
                            continue
                        at_start, value = t
                        after = value
                        printing = value if at_start else (printing or value)
                    state["on"] = after
                    move(st, end, printing, via)
                else:
                    move(st, end, before, via)
            elif word == "moveabsj":
                state["pos"] = None
                prog.skip(st.file, st.line, st.text, state["on"], "to joint angles")
            elif word in ("setdo", "pulsedo"):
                if len(args) >= 2 and args[0].lower() == sig:
                    state["on"] = args[1].strip() in ("1", "high")
                    state["seen"] = True
                elif args:
                    other(args[0].strip())
            elif word in ("set", "reset"):
                if args and args[0].lower() == sig:
                    state["on"] = word == "set"
                    state["seen"] = True
                elif args:
                    other(args[0].strip())
            elif _ASSIGN.match(st.text):
                target = st.text.split(":=", 1)[0].strip().split(".")[0].split("{")[0].lower()
                if target in mod.targets or re.search(r"robt|offs|reltool|\[\s*\[", st.text, re.I):
                    prog.unsupported(st.file, st.line, st.text, "assigns a position verify does not follow")
            elif word == "triggspeed":
                # an analog output proportional to the TCP speed (the pump rate): it neither
                # moves nor switches the extrusion output
                if len(args) > 3 and args[3].strip() not in speed_ao:
                    speed_ao.append(args[3].strip())
            elif word in ("triggio", "triggequip"):
                # TriggEquip: the event's place on the path is where the equipment acts (the
                # bead starts or ends); its EquipLag only tells the controller to switch early
                dop = re.search(r"\\DOp\s*:=\s*(\w+)\s*,\s*(\w+)", rest, re.IGNORECASE)
                if dop and args and dop.group(1).lower() == sig:
                    at_start = re.search(r"\\Start\b", rest, re.IGNORECASE) is not None
                    triggers[args[0].lower()] = (at_start, dop.group(2) in ("1", "high"))
                    state["seen"] = True
                elif dop:
                    other(dop.group(1))
            elif word not in HARMLESS:
                body = find(word)
                if body is not None:
                    run(body, depth + 1)
                else:
                    prog.unsupported(
                        st.file, st.line, st.text, f"{m.group(1)} is not understood (it may move)"
                    )

    entry = "main" if "main" in mod.procs else mod.order[0]
    run(mod.procs[entry], 0)
    if mod.flow:
        prog.notes.append(f"{mod.flow} IF/FOR/WHILE/TEST blocks were read once, in order, not simulated")
    if not state["seen"]:
        note = f"signal {signal!r} is never set: every move is treated as travel"
        if others:
            note += (
                f"; the program switches {', '.join(others[:5])}: name its extrusion output with "
                "--settings (rapid.signal, or the profile the program was written with)"
            )
        prog.notes.append(note)
    if speed_ao:
        prog.notes.append(f"the analog output {', '.join(speed_ao)} follows the TCP speed (TriggSpeed)")
    return prog
