"""What a robot program does at a program's events, whatever the controller: the pump
around layer waits and primes, and turns in place.

A robot controller switches its pump by an output (KRL ``$OUT``, RAPID ``SetDO`` or a
trigger), not by G-code's pump events, so the KRL and RAPID writers read the same events
(:mod:`beadpath.export.events`) the same way: :func:`walk_events` keeps whether the pump
runs and calls the writer's :class:`RobotEventWriter` hooks in order, and each writer
puts the statements in its own syntax.

At a ``wait`` while the pump runs, the pump first stops its lag ahead of the end of the
bead's last motion (:meth:`~RobotEventWriter.stop_before_wait`); then the wait; if the
bead goes on after it, the pump restarts and its lead is waited for
(:meth:`~RobotEventWriter.restart_after_wait`). A ``prime`` runs the pump first and
waits; a ``turn`` turns the nozzle in place.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

__all__ = ["RobotEventWriter", "walk_events"]


class RobotEventWriter:
    """The statements one controller writes at events (override every hook)."""

    def stop_before_wait(self) -> None:
        """Stop the pump its lag ahead of the end of the bead's last motion (before a wait)."""
        raise NotImplementedError

    def wait(self, seconds: float) -> None:
        """Wait ``seconds`` (a layer's ``layer_time.min``)."""
        raise NotImplementedError

    def restart_after_wait(self) -> None:
        """Start the pump again after a wait and wait for its lead (the bead goes on)."""
        raise NotImplementedError

    def prime(self, seconds: float) -> None:
        """Run the pump for ``seconds`` before the first bead."""
        raise NotImplementedError

    def turn(self, heading: float) -> None:
        """Turn the nozzle in place to ``heading`` (deg about z)."""
        raise NotImplementedError


def walk_events(events: Iterable[Any], writer: RobotEventWriter, pumping: bool, next_prints: bool) -> bool:
    """Write ``events`` (those before one move) through ``writer``; ``pumping``: whether the
    pump runs when they start; ``next_prints``: whether the move after them prints.
    Returns whether the pump runs after them."""
    for e in events:
        if e.kind == "wait":
            restart = pumping and next_prints  # the bead goes on after the wait
            if pumping:
                writer.stop_before_wait()
                pumping = False
            writer.wait(e.seconds)
            if restart:
                writer.restart_after_wait()
                pumping = True
        elif e.kind == "prime":
            writer.prime(e.seconds)
            pumping = True
        elif e.kind == "turn":
            writer.turn(e.heading)
    return pumping
