"""The online loop as a streaming process for a real machine (issue 17, part 5;
``beadpath online``, ``docs/online.md``).

A :class:`Stream` drives a :class:`~beadpath.online.simulate.Simulator` against a clock:
the nozzle advances at the events' speed (scaled by ``time_scale``; 0: as fast as
possible), obstacle events arrive as JSON lines (:class:`LineReader` reads them on a
thread, so reading never holds up the motion) and each is applied where the nozzle is
(:meth:`Simulator.push`). Program lines go out as G-code, in the dialect of
:mod:`beadpath.export.gcode` (its header, per-move writer and footer), with a bounded
look-ahead: a line is written only once its piece lies inside the simulator's committed
look-ahead, which is never re-planned, so no line ever written is taken back.

The end is one G-code comment, ``; beadpath: completed: ...`` or ``; beadpath: stopped:
<reason>``. When a change leaves the committed look-ahead unclear the machine must stop
where the nozzle is, though lines past it were already sent: the stream then writes
``M410`` (Marlin's quick stop, which drops the buffered moves) before the status line,
and no end template. A bad line (not JSON, a bad field, an id not on the site, a trigger,
a hidden obstacle without a sensor) is reported on the error stream naming ``stdin line
N`` and the field, counted, and skipped: stopping a print half done for a typing error
wastes the structure and leaves the machine where it is; ``strict`` stops instead
(after the lines already sent). An interrupt or an output that closes ends the program
after the lines already sent. :meth:`Stream.exit_code`: 0 completed, 1 stopped (or the
output closed), 2 a bad line (skipped, or stopped on with ``strict``), 130 interrupted.
"""

from __future__ import annotations

import math
import os
import queue
import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, BinaryIO, Protocol, TextIO

from pydantic import ValidationError

from beadpath.errors import InvalidInputError
from beadpath.export.gcode import GcodeMoves, footer_lines, header_lines, keeps_arcs
from beadpath.export.program import Move, PrintProgram, arc_polyline
from beadpath.export.sanitize import check_numbers, comment
from beadpath.export.settings import PrintSettings, load_settings
from beadpath.online.events import MAX_ADDED, MAX_EVENTS, MAX_LINE, Event, Events, parse_event
from beadpath.online.pieces import Piece, cut, length_of, split
from beadpath.online.simulate import Change, Simulator
from beadpath.scene import Scene
from beadpath.toolpath import Arc, Element, Line, PlanResult

__all__ = [
    "FORMATS",
    "STATUS_PREFIX",
    "Incoming",
    "LineReader",
    "LineSource",
    "Stream",
    "check_format",
]

#: The formats ``beadpath online`` streams.
FORMATS = ("gcode",)

#: The start of the final status line.
STATUS_PREFIX = "; beadpath: "

#: Why a format cannot be streamed a move at a time.
_NOT_STREAMED = {
    "rapid": "a RAPID program is a module the controller loads whole (MODULE ... ENDMODULE, its "
    "speeddata, zonedata and tooldata declared before the first move) and cannot be sent a move "
    "at a time; stream to an ABB robot through its own interface (EGM, a socket server) or "
    "export a finished simulation (`beadpath simulate` then `beadpath export`)",
    "krl": "a KRL program (.src + .dat) is compiled and selected whole on the controller and "
    "cannot be sent a move at a time; stream to a KUKA robot through its own interface (RSI, "
    "EKI) or export a finished simulation (`beadpath simulate` then `beadpath export`)",
}

#: Lengths closer than this are the same (mm).
_EPS = 1e-9
#: Moves shorter than this are not written (mm; the exporter's rule).
_GAP = 1e-6
#: The longest wait between two looks at the clock (s).
_TICK = 0.05


def check_format(fmt: str) -> str:
    """``fmt`` when it can be streamed; :class:`InvalidInputError` naming ``--format`` and
    why not otherwise."""
    if fmt in FORMATS:
        return fmt
    reason = _NOT_STREAMED.get(fmt, f"not a machine program that can be streamed; use {', '.join(FORMATS)}")
    raise InvalidInputError.of("--format", repr(fmt), reason)


@dataclass(frozen=True)
class Incoming:
    """One item from the input: line ``n`` (1-based) with its ``text``, or an ``error``
    (too long, not UTF-8) instead; ``eof`` marks the end of the input."""

    n: int
    text: str = ""
    error: str = ""
    eof: bool = False


class LineSource(Protocol):
    """Where a :class:`Stream` takes its event lines from."""

    def ready(self) -> list[Incoming]:
        """The items that arrived and were not taken yet (never waits)."""
        ...

    def wait(self, timeout: float) -> None:
        """Return when an item arrives or after ``timeout`` s."""
        ...


class LineReader:
    """Lines of a binary stream (standard input) read on a daemon thread and queued, so
    the stream's motion never waits for input; a line longer than ``limit`` bytes is
    reported (and read past) without being held in memory whole.

    A stream with a file descriptor is read with :func:`os.read` on it, not through its
    buffered reader: a thread blocked in the buffered reader holds its lock, and the
    interpreter aborts at exit when it cannot take that lock (an input still open when
    the print ends, or at Ctrl-C)."""

    #: Bytes asked for per read.
    CHUNK = 1 << 16

    def __init__(self, stream: BinaryIO, limit: int = MAX_LINE) -> None:
        self._q: queue.Queue[Incoming] = queue.Queue()
        self._held: deque[Incoming] = deque()
        self._eof = False
        self._limit = limit
        self._stream = stream
        try:
            self._fd: int | None = stream.fileno()
        except (AttributeError, OSError, ValueError):
            self._fd = None
        self._waiting = threading.Event()  # the thread waits in a read, everything before queued
        self._done = threading.Event()  # the thread read the end of the input
        self._thread = threading.Thread(target=self._read, daemon=True)
        self._thread.start()

    def _chunk(self) -> bytes:
        if self._fd is not None:
            return os.read(self._fd, self.CHUNK)
        read1 = getattr(self._stream, "read1", None)
        return read1(self.CHUNK) if read1 is not None else self._stream.read(self.CHUNK)

    def _read(self) -> None:
        n = 0
        buf = bytearray()
        skipping = 0  # bytes of a line too long, read past so far (0: not in one)
        try:
            while True:
                self._waiting.set()
                data = self._chunk()
                self._waiting.clear()
                if not data:
                    break
                buf += data
                while True:
                    k = buf.find(b"\n")
                    if k < 0:
                        if skipping or len(buf) > self._limit:
                            skipping += len(buf)
                            buf.clear()
                        break
                    line = bytes(buf[:k])
                    del buf[: k + 1]
                    n += 1
                    if skipping:
                        self._long(n, skipping + len(line) + 1)
                        skipping = 0
                    else:
                        self._line(n, line + b"\n")
            if skipping:
                self._long(n + 1, skipping)
                n += 1
            elif buf:
                n += 1
                self._line(n, bytes(buf))
        except (OSError, ValueError) as exc:  # a closed or broken input ends it
            n += 1
            self._q.put(Incoming(n, error=f"cannot read the input ({exc})"))
        self._q.put(Incoming(n + 1, eof=True))
        self._done.set()

    def _long(self, n: int, size: int) -> None:
        self._q.put(Incoming(n, error=f"a line of {size:,} bytes; at most {self._limit:,}"))

    def _line(self, n: int, raw: bytes) -> None:
        if len(raw) > self._limit:
            self._long(n, len(raw))
            return
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            self._q.put(Incoming(n, error=f"not UTF-8 ({exc.reason} at byte {exc.start})"))
            return
        self._q.put(Incoming(n, text=text.rstrip("\r\n")))

    def settle(self, timeout: float = 5.0) -> None:
        """Return once every byte the input holds now is read and its lines queued (or
        the input ended, or after ``timeout`` s): what "already arrived" means for
        ``time_scale`` 0. Without a pollable file descriptor it returns at once."""
        import select

        fd = self._fd
        if fd is None:
            return
        end = time.monotonic() + timeout
        while not self._done.is_set() and time.monotonic() < end:
            try:
                readable = bool(select.select([fd], [], [], 0)[0])
            except (OSError, ValueError):
                return
            if not readable and self._waiting.is_set():
                return
            time.sleep(1e-3)

    def ready(self) -> list[Incoming]:
        """See :meth:`LineSource.ready`."""
        out = list(self._held)
        self._held.clear()
        while True:
            try:
                out.append(self._q.get_nowait())
            except queue.Empty:
                return out

    def wait(self, timeout: float) -> None:
        """See :meth:`LineSource.wait` (after the end of the input: sleeps)."""
        if self._held:
            return
        if self._eof:
            time.sleep(timeout)
            return
        try:
            item = self._q.get(timeout=timeout)
        except queue.Empty:
            return
        self._eof = self._eof or item.eof
        self._held.append(item)


class Stream:
    """``scene``'s structure printed online and written as G-code to ``out`` while events
    arrive (see the module docs); status to ``err``.

    ``settings`` are the export settings (a :class:`PrintSettings`, a profile name or a
    settings file; default ``generic-marlin``); the structure is printed once, at layer 0's
    height. The nozzle's speed is the events' ``speed`` when the events give it (the
    program's print feed follows it), else the settings' ``print_speed``. ``time_scale``
    runs the clock that many times faster than real time (0: as fast as possible, taking
    only the lines already arrived). ``options`` are :class:`Simulator`'s. ``clock`` is
    for tests.

    >>> import io, beadpath as bp
    >>> out = io.StringIO()
    >>> st = Stream(bp.Scene.paper("closed", "periodic", 9), out=out, err=io.StringIO(), time_scale=0)
    >>> st.run(LineReader(io.BytesIO(b""))), out.getvalue().splitlines()[-1][:30]
    (0, '; beadpath: completed: 1865.71')
    """

    def __init__(
        self,
        scene: Scene,
        events: Events | None = None,
        planner: str = "tangent",
        *,
        settings: PrintSettings | str | None = None,
        out: TextIO,
        err: TextIO,
        time_scale: float = 1.0,
        strict: bool = False,
        clock: Callable[[], float] = time.monotonic,
        **options: Any,
    ) -> None:
        if isinstance(time_scale, bool) or not isinstance(time_scale, (int, float)):
            raise InvalidInputError.of("--time-scale", repr(time_scale), "must be a number")
        if not math.isfinite(time_scale) or not 0 <= time_scale <= 1e6:
            raise InvalidInputError.of(
                "--time-scale", repr(time_scale), "must be 0 (as fast as possible) .. 1e6"
            )
        s = settings if isinstance(settings, PrintSettings) else load_settings(settings)
        events = Events() if events is None else events
        if not isinstance(events, Events):
            raise InvalidInputError.of("events", type(events).__name__, "expected beadpath.online.Events")
        s = s.model_copy(deep=True)
        given = "speed" in events.model_fields_set
        if given:
            try:
                s.print_speed = events.speed  # the program's feed is the speed the loop models
            except ValidationError:
                raise InvalidInputError.of(
                    "events.speed", f"{events.speed:g}", "too fast for a program's feed (at most 1e5 mm/s)"
                ) from None
        else:
            events = events.model_copy(update={"speed": s.print_speed})
        if events.lookahead <= 0:
            raise InvalidInputError.of(
                "events.lookahead",
                f"{events.lookahead:g}",
                "a stream writes a line once its piece is committed: give a look-ahead > 0 mm",
            )
        self.settings, self.out, self.err = s, out, err
        self.time_scale, self.strict, self.clock = float(time_scale), strict, clock
        self.sim = Simulator(scene, events, planner, **options)
        self.scene, self.events = scene, events
        w = scene.bead_width
        self.z = s.layer_z(0, w)
        self.safe_z = self.z + s.travel_lift
        self.keep_arcs = keeps_arcs(s)
        speed_note = (
            f"feed from the events' speed {events.speed:g} mm/s"
            if given
            else f"speed {s.print_speed:g} mm/s from the settings"
        )
        self.program = PrintProgram(
            settings=s,
            result=PlanResult("exact", planner, {}, 0, w, [], {}, 0.0, scene),
            moves=[],
            layers=1,
            layer_height=s.resolved_layer_height(w),
            bead_width=s.resolved_bead_width(w),
            bead_area=s.bead_area(w),
            feed_area=s.feedstock.area,
            toolpath_length=0.0,
            safe_z=self.safe_z,
            top_z=self.z,
            layer_zs={0: self.z},
            note=(
                f"streamed online (beadpath online): one layer at z {self.z:g} mm, {speed_note}, "
                f"look-ahead {events.lookahead:g} mm; the settings' layers and wall_height are not used"
            ),
        )
        check_numbers((k, float(v)) for k, v in self.program.template_context().items() if k != "name")
        self._gcode = GcodeMoves(self.program)
        self._pos: tuple[float, float, float] | None = None
        #: The path length written as program lines (mm).
        self.emitted = 0.0
        #: Program lines written.
        self.lines_written = 0
        #: Stream events applied.
        self.applied = 0
        #: The bad lines skipped (their messages).
        self.skipped: list[str] = []
        self._reported = 0
        self._halt = ""  # why the stream stopped on its own (strict bad line, output closed, interrupt)
        self._halt_code = 0
        #: True once the program's output could not be written (the machine's side closed).
        self.broken = False
        self._added = 0  # obstacles the stream's events added
        self._eof = False
        #: ``completed`` or ``stopped`` once done.
        self.outcome: str | None = None
        self.reason = ""

    # ----------------------------------------------------------------- output

    def _write(self, lines: list[str]) -> None:
        if self.broken:
            return
        try:
            for ln in lines:
                self.out.write(ln + "\n")
                self.out.flush()
                self.lines_written += 1
        except OSError as exc:  # the reader of the program went away (a broken pipe)
            self.broken = True
            self._stop(f"the program's output closed ({exc.strerror or exc})", 1)

    def _stop(self, reason: str, code: int) -> None:
        if not self._halt:
            self._halt, self._halt_code = reason, code

    def _say(self, text: str) -> None:
        self.err.write(f"beadpath online: {text}\n")
        self.err.flush()

    def _move(self, kind: str, xy: tuple[float, float], z: float, leg: int, arc: Arc | None = None) -> None:
        end = (float(xy[0]), float(xy[1]), float(z))
        if self._pos is not None and math.dist(self._pos, end) <= _GAP:
            return
        self._write(self._gcode.lines(Move(kind, self._pos, end, 0, leg, arc)))  # type: ignore[arg-type]
        self._pos = end

    def _piece(self, e: Element, leg: int) -> None:
        if isinstance(e, Line):
            self._move("print", e.end, self.z, leg)
        elif self.keep_arcs:
            self._move("print", e.point(1.0), self.z, leg, e)
        else:
            for p in arc_polyline(e, self.settings.arc_tolerance)[1:]:
                self._move("print", p, self.z, leg)

    # ----------------------------------------------------------------- the loop

    def start(self) -> None:
        """Plan the first path (what is known at the start): an unknown planner or a bad
        planner option raises here, before any line is written."""
        self.sim.start()

    def run(self, source: LineSource) -> int:
        """Print to the end, the stop or a strict bad line, taking event lines from
        ``source``; the exit code (:meth:`exit_code`). An interrupt (Ctrl-C) ends the
        program after the lines already sent (exit 130)."""
        try:
            return self._run(source)
        except KeyboardInterrupt:
            self._stop("interrupted", 130)
            self._emit()
            return self._close()

    def _run(self, source: LineSource) -> int:
        sim = self.sim
        self.start()
        if sim.done:  # no clear first plan: nothing moves
            self._report()
            return self._close()
        self._write(header_lines(self.program, f"online, {sim.n_legs} legs"))
        v0 = sim.vertices[0]
        self._write(self._gcode.lines(Move("travel", None, (math.nan, math.nan, self.safe_z), 0, -1)))
        self._pos = (math.nan, math.nan, self.safe_z)
        self._move("travel", v0, self.safe_z, -1)
        self._move("travel", v0, self.z, -1)
        rate = sim.events.speed * self.time_scale
        step = sim.events.lookahead / 2
        t0 = self.clock()
        s0 = sim.s
        settle = getattr(source, "settle", None)
        while not self._over():
            if rate > 0:
                self._advance(s0 + rate * (self.clock() - t0))
            elif settle is not None:
                settle()  # as fast as possible: the lines already arrived, all of them
            self._take(source)
            if self._over():
                break
            if rate == 0:
                self._advance(sim.s + step)
            self._emit()
            if rate > 0 and not sim.done:
                source.wait(self._timeout(rate))
        if self._halt and not sim.done:
            self._advance(self.emitted)  # the machine prints the lines it was sent
        self._emit()
        return self._close()

    def _over(self) -> bool:
        return self.sim.done or bool(self._halt)

    def _take(self, source: LineSource) -> None:
        """Apply the lines that arrived, in order, until the print ends."""
        for item in source.ready():
            if self._over():
                return
            self.feed(item)

    def _advance(self, target: float) -> None:
        """Move the nozzle to ``target`` mm printed (or the end, the stop), reporting."""
        sim = self.sim
        idle = 0
        while not sim.done and sim.s < target - _EPS and idle < 3:
            before = sim.s
            sim.step(until=target)
            idle = idle + 1 if sim.s <= before + _EPS else 0
            self._report()

    def _timeout(self, rate: float) -> float:
        """How long the nozzle takes until the next lines are due (s), within a tick."""
        chunk = self.sim.events.lookahead / 2
        due = self.emitted - self.sim.events.lookahead + chunk - self.sim.s
        return min(_TICK, max(1e-3, due / rate))

    def feed(self, item: Incoming) -> Change | None:
        """Take one input item: apply its event where the nozzle is (a blank line is
        nothing); a bad one is skipped (counted, reported) or, when strict, stops the
        stream. The change, if any."""
        if item.eof:
            self._eof = True
            return None
        where = f"stdin line {item.n}"
        try:
            if item.error:
                raise InvalidInputError.of(where, "the line", item.error)
            if not item.text.strip():
                return None
            event = parse_event(item.text, where)
            self._check(event, where)
            k, first = len(self.sim.changes), len(self.sim.world.obstacles)
            change = self.sim.push(event, where)
        except InvalidInputError as exc:
            self._bad(str(exc))
            return None
        self.applied += 1
        self._added += 0 if event.add is None else event.add.count()
        new = range(first, len(self.sim.world.obstacles))
        hidden = [i for i in new if self.sim.world.obstacles[i].hidden and i not in change.added]
        ids = ", ".join(map(str, hidden))
        quiet = f"hidden {ids} (known once the sensor sees it)" if hidden else "nothing"
        self._report(k, where, quiet)
        return change

    def _check(self, e: Event, where: str) -> None:
        """What :class:`Event` allows but a stream's event may not be."""
        for key in ("at_length", "at_time"):
            if getattr(e, key) is not None:
                raise InvalidInputError.of(
                    f"{where}.{key}",
                    f"{getattr(e, key):g}",
                    "a stream's event happens now: leave the trigger out",
                )
        if e.add is not None and e.hidden and self.sim.events.sensor is None:
            raise InvalidInputError.of(
                f"{where}.hidden", "true", "a hidden obstacle needs a sensor (--events with sensor:)"
            )
        if self.applied >= MAX_EVENTS:
            raise InvalidInputError.of(where, "one event more", f"a stream applies at most {MAX_EVENTS:,}")
        if e.add is not None and self._added + e.add.count() > MAX_ADDED:
            raise InvalidInputError.of(
                f"{where}.add", f"{e.add.count()} obstacles", f"a stream adds at most {MAX_ADDED:,} in all"
            )

    def _bad(self, message: str) -> None:
        self.skipped.append(message)
        if self.strict:
            self._stop(f"bad input: {message}", 2)
            self._say(f"error: {message}; stopping (--strict) after the lines already sent")
        else:
            self._say(f"warning: {message}; line skipped ({len(self.skipped)} so far)")

    def _report(self, stdin: int | None = None, where: str = "", quiet: str = "") -> None:
        """Tell the error stream about the re-plans and stops since the last report (and
        every reaction to a stream's event: change ``stdin`` on, from ``where``; ``quiet``
        says what it did when the change names nothing)."""
        for k, c in enumerate(self.sim.changes[self._reported :], start=self._reported):
            ours = stdin is not None and k >= stdin
            if c.action == "kept" and not ours:
                continue
            what = (f"{where}: " if ours else "") + (c.what() or (quiet if ours else "") or "a change")
            if c.action == "replanned":
                x, y = c.from_point
                did = f"re-planned from ({x:.1f}, {y:.1f}) in {c.latency_s * 1e3:.2f} ms"
            elif c.action == "stopped":
                did = f"stop: {c.reason}"
            elif c.action == "planned":
                did = "known at the start, in the first plan"
            else:
                did = "the path stays clear"
            self._say(f"{c.at_length:.1f} mm ({c.at_time:.2f} s): {what}: {did}")
        self._reported = len(self.sim.changes)

    # ----------------------------------------------------------------- lines out

    def _path_from(self, a: float) -> list[Piece]:
        """The path from ``a`` mm printed on: the printed pieces' tail when ``a`` is
        behind the nozzle, then the path ahead."""
        sim = self.sim
        behind = sim.s - a
        if behind <= _EPS:
            return cut(sim.rest, -behind)[1] if behind < -_EPS else list(sim.rest)
        tail: list[Piece] = []
        acc = 0.0
        for e, leg in reversed(sim.printed):
            tail.append((e, leg))
            acc += e.length
            if acc >= behind - _EPS:
                break
        tail.reverse()
        return cut(tail, max(0.0, acc - behind))[1] + list(sim.rest)

    def _emit(self) -> None:
        """Write the lines of the committed look-ahead not written yet (a piece cut at
        the look-ahead's end only once half a look-ahead of it is due, or at the end)."""
        sim = self.sim
        final = sim.done or bool(self._halt)
        limit = sim.s + (0.0 if final else min(sim.events.lookahead, length_of(sim.rest)))
        room = limit - self.emitted
        if room <= _EPS:
            return
        chunk = 0.0 if final else sim.events.lookahead / 2
        for e, leg in self._path_from(self.emitted):
            n = e.length
            if n <= room + _EPS:
                self._piece(e, leg)
                self.emitted += n
                room -= n
                continue
            if room >= chunk and room > _EPS:
                first, _ = split(e, room)
                if first is not None:
                    self._piece(first, leg)
                    self.emitted += first.length
            break

    def _close(self) -> int:
        """The end of the program: a quick stop when lines past the nozzle were sent and
        the machine must stop where it is, else the lift and the end template; then the
        status line. The exit code."""
        sim = self.sim
        if self._halt:
            self.outcome, self.reason = "stopped", self._halt
        else:
            self.outcome, self.reason = sim.outcome or "stopped", sim.reason
        moved = self._pos is not None
        if moved and self.emitted > sim.s + _GAP and sim.outcome == "stopped":
            x, y = sim.nozzle
            self._write([f"M410 ; quick stop at X{x:.3f} Y{y:.3f}: drop the moves sent past it"])
        elif moved:
            assert self._pos is not None
            self._move("travel", self._pos[:2], self.safe_z, -1)  # type: ignore[arg-type]
            self._write(footer_lines(self.program))
        figures = (
            f"{sim.s:.3f} mm printed in {sim.time:.2f} s, {sim.replans} re-plans, "
            f"{self.applied} stdin events applied, {len(self.skipped)} bad stdin lines skipped"
        )
        if self.outcome == "completed":
            line = f"{STATUS_PREFIX}completed: {figures}"
        else:
            line = f"{STATUS_PREFIX}stopped: {comment(self.reason, 2000)} ({figures})"
        self._write([line])
        self.err.write(line[2:] + "\n")
        self.err.flush()
        return self.exit_code()

    def exit_code(self) -> int:
        """0 completed, 1 stopped (or the output closed), 2 a bad line was skipped (or
        stopped on, strict), 130 interrupted."""
        if self._halt:
            return self._halt_code
        if self.outcome != "completed":
            return 1
        return 2 if self.skipped else 0

    # ----------------------------------------------------------------- result

    def result(self) -> Any:
        """The simulator's :class:`~beadpath.online.result.SimulationResult` (no offline
        plan): the executed toolpath, the changes and the world with every obstacle."""
        return self.sim.result(offline=False)
