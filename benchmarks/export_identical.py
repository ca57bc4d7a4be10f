"""Export every case in every format with every shipped settings profile, into a folder:
one file per program file, plus the timing summary and notes (what ``beadpath export``
prints), or the error a combination gives. Run it with two trees' ``PYTHONPATH`` and
compare the folders (``--compare``) to show two builds write byte-identical programs.

``PYTHONPATH=/work/main/python python -m benchmarks.export_identical OUT_OLD TP1 TP2 ...``
``PYTHONPATH=python python -m benchmarks.export_identical OUT_NEW TP1 TP2 ...``
``python -m benchmarks.export_identical --compare OUT_OLD OUT_NEW``
"""

from __future__ import annotations

import argparse
import filecmp
import sys
from pathlib import Path

#: Settings beyond the shipped profiles, so every path of the writers is taken: absolute
#: E with retraction, a rotary axis following the tangent, matched flow with and
#: without a pump rate command, a gantry's per-axis limits; the robots' other writers
#: (RAPID's SetDO with SetAO, TriggL with TriggSpeed, KRL's LIN with a fixed orientation).
VARIANTS: dict[str, dict] = {
    "marlin-absolute-retract": {
        "base": "generic-marlin",
        "gcode": {"e_mode": "absolute"},
        "process": {"retract": {"length": 0.8, "speed": 35, "min_travel": 2}},
    },
    "pump-rotary-matched": {
        "base": "concrete-pump",
        "process": {"orientation": {"mode": "tangent", "rotary_axis": "A"}, "pump": {"flow": "matched"}},
    },
    "pump-flow-command": {
        "base": "concrete-pump",
        "process": {"pump": {"flow": "matched", "flow_command": "M710 S{rate}"}},
    },
    "gantry-axes": {
        "base": "gantry-pump",
        "motion": {"axis_speed": [60, 40], "axis_acceleration": [400, 250], "junction_deviation": 1.0},
    },
    "abb-do-matched-fixed": {
        "base": "abb-robot",
        "rapid": {"extrusion": "do", "arcs": "polyline", "flow_signal": "aoFlow"},
        "process": {"orientation": {"mode": "fixed"}, "pump": {"flow": "matched"}},
    },
    "abb-triggl-matched": {
        "base": "abb-robot",
        "rapid": {"flow_signal": "aoFlow"},
        "process": {"pump": {"flow": "matched", "lead": 0}},
    },
    "kuka-lin-matched-fixed": {
        "base": "kuka-robot",
        "krl": {"arcs": "polyline", "decimals": 2},
        "process": {"orientation": {"mode": "fixed"}, "pump": {"flow": "matched"}},
    },
}


def export_all(out: Path, toolpaths: list[str]) -> int:
    """Write every case x format x settings (profiles and :data:`VARIANTS`) into
    ``out``; return how many files were written."""
    from beadpath.errors import BeadpathError
    from beadpath.export import (
        FORMATS,
        load_settings,
        load_toolpath,
        profile_names,
        render,
        settings_from_dict,
    )

    out.mkdir(parents=True, exist_ok=True)
    count = 0
    every = [(p, load_settings(p)) for p in profile_names()]
    for name, data in VARIANTS.items():
        try:
            every.append((name, settings_from_dict(data, source=name)))
        except BeadpathError as exc:
            print(f"variant {name}: {exc}", file=sys.stderr)
    for tp in toolpaths:
        case = Path(tp).parent.name
        for profile, settings in every:
            for fmt in FORMATS:
                result = load_toolpath(tp)  # fresh: rendering must not depend on an earlier one
                timing: list = []
                tag = f"{case}__{profile}__{fmt}"
                try:
                    texts = render(result, fmt, settings, stem="prog", timing=timing)
                except BeadpathError as exc:
                    texts = {"error.txt": f"{type(exc).__name__}: {exc}\n"}
                lines = [t.summary() for t in timing] + [n for t in timing for n in t.notes]
                texts = {**texts, "summary.txt": "\n".join(lines) + "\n"}
                for name, text in texts.items():
                    (out / f"{tag}__{name}").write_text(text, encoding="utf-8")
                    count += 1
    return count


def compare(a: Path, b: Path) -> int:
    """Byte-compare the folders ``a`` and ``b``; print the differing and missing files."""
    na = sorted(p.name for p in a.iterdir())
    nb = sorted(p.name for p in b.iterdir())
    bad = 0
    for name in sorted(set(na) ^ set(nb)):
        print(f"only in one: {name}")
        bad += 1
    for name in sorted(set(na) & set(nb)):
        if not filecmp.cmp(a / name, b / name, shallow=False):
            print(f"differs: {name}")
            bad += 1
    print(f"{len(set(na) & set(nb))} files compared, {bad} differ or are missing")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--compare", action="store_true", help="compare two folders written before")
    ap.add_argument("out", type=Path)
    ap.add_argument("rest", nargs="+", help="toolpath.json files (or, with --compare, the second folder)")
    args = ap.parse_args(argv)
    if args.compare:
        return compare(args.out, Path(args.rest[0]))
    n = export_all(args.out, args.rest)
    print(f"wrote {n} files to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
