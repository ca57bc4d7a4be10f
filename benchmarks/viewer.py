"""Issue 18's viewer target: a 100,000-move program opens in under 2 s in headless Chromium.

Writes a G-code program of ``--moves`` moves (layers of a zigzag infill over a
2 x 2 m site, each layer reached by a travel and printed with G1 moves that extrude,
every twentieth printing move an arc G2), a scene of 64 circle obstacles beside it, runs
``beadpath view PROGRAM --scene SCENE`` and opens the page in Debian's headless
``chromium`` (driven by selenium through ``chromedriver``). Reports the HTML size, the
time to write it, and the time to open it: the wall time of the browser's ``get`` (it
returns after the page's load event, when the script has drawn the first frame) and the
script's own time from its start to its first frame drawn (``window.beadpathView.readyMs``).

``python -m benchmarks.viewer [--moves 100000] [--rounds 3]``. Wall times on a shared
machine: figures, not thresholds.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def write_program(path: Path, moves: int, side: float = 2000.0, layer_height: float = 10.0) -> int:
    """A G-code program of ``moves`` moves (see the module doc); the moves written."""
    per_layer = 2000
    lines = ["; beadpath viewer benchmark", "G21", "G90", "M82", "G0 X0 Y0 Z10"]
    written, layer, e = 0, 0, 0.5  # absolute E (M82), growing
    while written < moves:
        z = layer_height * (layer + 1)
        n = min(per_layer, moves - written)
        lines.append(f"G0 X20 Y20 Z{z:.3f}")
        written += 1
        x, y, step = 20.0, 20.0, (side - 40.0) / max(1, n // 2)
        for k in range(n - 1):
            if k % 2 == 0:
                nx, ny = (side - 20.0 if (k // 2) % 2 == 0 else 20.0), y
            else:
                nx, ny = x, y + step
            if k % 20 == 1:  # a half circle instead of a vertical step
                cx, cy = x, (y + ny) / 2
                lines.append(f"G2 X{nx:.3f} Y{ny:.3f} I{cx - x:.3f} J{cy - y:.3f} E{e:.4f}")
            else:
                lines.append(f"G1 X{nx:.3f} Y{ny:.3f} E{e:.4f}")
            x, y, e = nx, ny, e + 0.5
            written += 1
        layer += 1
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return written


def write_scene(path: Path, side: float = 2000.0) -> None:
    """A scene of 64 circles on the site (the obstacles the page draws)."""
    rng = np.random.default_rng(1)
    circles = [[float(x), float(y), 15.0] for x, y in rng.uniform(100, side - 100, (64, 2))]
    rows = ",\n".join(f"    [{x:.1f}, {y:.1f}, {r}]" for x, y, r in circles)
    path.write_text(
        "name: viewer benchmark\n"
        f"workspace: {{width: {side}, height: {side}}}\n"
        "bead_width: 20\n"
        "structure: {kind: open, vertices: [[20, 20], [1980, 1980]]}\n"
        f"obstacles:\n  circles: [\n{rows}\n  ]\n",
        encoding="utf-8",
    )


def browser() -> object:
    """A headless Debian chromium under selenium (chromedriver from the package)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"):
        options.add_argument(arg)
    options.add_argument("--window-size=1280,800")
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def main(argv: list[str] | None = None) -> None:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=100_000)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        prog, scene, page = d / "bench.gcode", d / "scene.yaml", d / "view.html"
        n = write_program(prog, args.moves)
        write_scene(scene)
        t = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "beadpath.cli", "view", str(prog), "--scene", str(scene), "-o", str(page)],
            check=True,
        )
        write_s = time.perf_counter() - t
        size = page.stat().st_size
        drv = browser()
        walls, ready = [], []
        try:
            for _ in range(args.rounds):
                drv.get("about:blank")
                t = time.perf_counter()
                drv.get(page.as_uri())
                walls.append(time.perf_counter() - t)
                ready.append(drv.execute_script("return window.beadpathView.readyMs") / 1e3)
                moves = drv.execute_script("return window.beadpathView.moves")
        finally:
            drv.quit()
    print(f"program: {n:,} moves; page {page.name}: {moves:,} moves")
    print(f"HTML size: {size / 1e6:.2f} MB")
    print(f"beadpath view (parse + write, a fresh process): {write_s:.2f} s")
    print(
        f"open in headless chromium, median of {args.rounds}: wall {statistics.median(walls):.2f} s "
        f"(min {min(walls):.2f}), the script to its first frame {statistics.median(ready):.2f} s"
    )


if __name__ == "__main__":
    main()
