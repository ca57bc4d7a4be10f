"""Smoke run of the import benchmarks (tiny sizes): they run, and the obvious shapely way
they time covers the same cells as the importer (never timings)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def test_import_ros_benchmark_smoke(tmp_path, capsys):
    from beadpath.io.ros_map import load_ros_map

    from benchmarks import import_ros

    assert import_ros.main(["--size", "200", "--crop", "60", "--rounds", "1"]) == 0
    assert "ratio" in capsys.readouterr().out
    yaml = import_ros.write(tmp_path, "m", import_ros.floor_map(200)[20:80, 20:80])
    cells = load_ros_map(yaml).obstacles[0].raster.cells
    assert import_ros.shapely_import(yaml).area == cells.sum() * 50.0**2


def test_import_cloud_benchmark_smoke(tmp_path, capsys):
    from beadpath.io.cloud import load_las

    from benchmarks import import_cloud

    assert import_cloud.main(["--points", "30000", "--window", "10", "--rounds", "1"]) == 0
    assert "ratio" in capsys.readouterr().out
    xyz = import_cloud.site_points(30000)
    path = import_cloud.write(tmp_path / "s.las", xyz[(xyz[:, 0] < 10) & (xyz[:, 1] < 10)])
    cells = load_las(path, cell=20.0, height=(50.0, 3000.0), ground=0.0).obstacles[0].raster.cells
    assert np.isclose(import_cloud.shapely_import(path).area, cells.sum() * 400.0)
