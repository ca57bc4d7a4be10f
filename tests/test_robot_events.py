"""The pump around layer waits and primes, as both robot writers (KRL, RAPID) walk a
program's events: one shared order, each controller's own statements."""

from __future__ import annotations

from beadpath.export.events import Event
from beadpath.export.robot_events import RobotEventWriter, walk_events


class Record(RobotEventWriter):
    def __init__(self) -> None:
        self.calls: list[tuple] = []

    def stop_before_wait(self) -> None:
        self.calls.append(("stop",))

    def wait(self, seconds: float) -> None:
        self.calls.append(("wait", seconds))

    def restart_after_wait(self) -> None:
        self.calls.append(("restart",))

    def prime(self, seconds: float) -> None:
        self.calls.append(("prime", seconds))

    def turn(self, heading: float) -> None:
        self.calls.append(("turn", heading))


def _walk(events, pumping, next_prints):
    w = Record()
    return walk_events(events, w, pumping, next_prints), w.calls


def test_a_wait_inside_a_bead_stops_the_pump_first_and_restarts_it_after():
    assert _walk([Event("wait", seconds=2.0)], True, True) == (True, [("stop",), ("wait", 2.0), ("restart",)])


def test_a_wait_before_a_travel_stops_the_pump_and_leaves_it_off():
    assert _walk([Event("wait", seconds=1.0)], True, False) == (False, [("stop",), ("wait", 1.0)])


def test_a_wait_with_the_pump_off_only_waits():
    assert _walk([Event("wait", seconds=1.0)], False, True) == (False, [("wait", 1.0)])


def test_prime_and_turn_in_their_order():
    events = [Event("turn", heading=90.0), Event("prime", seconds=1.5)]
    assert _walk(events, False, True) == (True, [("turn", 90.0), ("prime", 1.5)])
    # other kinds (G-code's pump events, retraction) are not the robots' to write
    assert _walk([Event("retract", amount=1.0)], False, True) == (False, [])
