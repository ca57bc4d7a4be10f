"""Peak-RSS probe: ``python -m benchmarks.peers.memprobe GROUP TASK TOOL [--smoke]``.

Builds the named task, imports the tool and warms the interpreter, reads ``ru_maxrss``,
runs the tool once and prints ``RSS_DELTA <bytes>``: the growth of the process's peak
resident set over that run (native allocations included). Linux reports ru_maxrss in KiB.
"""

from __future__ import annotations

import argparse
import resource

from .registry import all_tools
from .tasks import all_tasks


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
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tool.run(task)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(f"RSS_DELTA {(after - before) * 1024}")


if __name__ == "__main__":
    main()
