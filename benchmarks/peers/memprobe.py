"""Peak-RSS probe: ``python -m benchmarks.peers.memprobe GROUP TASK TOOL [--smoke]``.

Builds the named task, imports the tool and warms the interpreter, reads the peak resident
set, runs the tool once and prints ``RSS_DELTA <bytes>``: the growth of the process's peak
resident set over that run (native allocations included). The peak is ``VmHWM`` from
``/proc/self/status``, which starts afresh at exec; ``ru_maxrss`` is the fallback, but on
Linux it keeps the high-water mark of the forking parent across exec, so a probe spawned by
a large benchmark process would read 0.
"""

from __future__ import annotations

import argparse
import resource

from .registry import all_tools
from .tasks import all_tasks


def peak_rss() -> int:
    """Peak resident set of this process in bytes (VmHWM; ru_maxrss where unavailable)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main() -> None:
    """Parse the arguments, run the probe, print the delta."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("group")
    ap.add_argument("task")
    ap.add_argument("tool")
    ap.add_argument("--smoke", action="store_true")
    ap.add_argument("--full", action="store_true")
    a = ap.parse_args()
    task = next(t for t in all_tasks(a.smoke, (a.group,)) if t.name == a.task)
    tool = next(t for t in all_tools()[0] if t.name == a.tool)
    before = peak_rss()
    tool.run(task)
    print(f"RSS_DELTA {peak_rss() - before}")


if __name__ == "__main__":
    main()
