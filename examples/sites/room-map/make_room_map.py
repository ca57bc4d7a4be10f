"""Write the room-map example: a ROS map_server map (room.yaml + room.pgm) of an 8 m x 6 m
room at 0.05 m per cell, as a SLAM run leaves it, and the wall to print (wall.geojson).

The map is drawn with numpy and saved with Pillow (map_saver's values: 0 occupied, 254
free, 205 unknown); ROOM holds every number, in metres in the map frame. The GeoJSON is
written from shapely geometries, in millimetres.

    python examples/sites/room-map/make_room_map.py
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import shapely
from PIL import Image

HERE = Path(__file__).resolve().parent

ROOM = {
    "resolution": 0.05,  # m per cell
    "origin": (-2.0, -1.5, 0.0),  # the lower-left pixel's pose (m, m, rad)
    "size": (10.0, 8.0),  # the whole image (m): the room and unknown space round it
    "room": (1.0, 1.0, 9.0, 7.0),  # the room's outer wall faces (m, map frame): 8 m x 6 m
    "wall": 0.15,  # wall thickness (m)
    "door": (4.0, 5.0),  # a door in the bottom wall: x from, to (m)
    "furniture": [  # boxes (x0, y0, x1, y1), m
        (1.3, 5.6, 3.3, 6.6),  # a bench along the top wall
        (4.0, 3.0, 5.2, 3.8),  # a table in the middle
        (7.6, 1.3, 8.6, 2.1),  # a cabinet in the corner
        (6.5, 5.0, 7.1, 5.6),  # a crate
    ],
    "unseen": (6.6, 4.2, 7.6, 4.6),  # an unknown patch inside the room (a shadow behind the crate)
}

# the wall to print (m, map frame, like ROOM): across the room, its first leg through the table
WALL = [(2.0, 2.5), (6.2, 3.4), (7.0, 1.6)]
# ... and in the file's (world) frame, mm: the origin added, as the importer places the map
WALL_MM = [
    (round((x + ROOM["origin"][0]) * 1000, 6), round((y + ROOM["origin"][1]) * 1000, 6)) for x, y in WALL
]

FREE, OCCUPIED, UNKNOWN = 254, 0, 205


def draw() -> np.ndarray:
    """The image (rows top first) of ROOM."""
    res = ROOM["resolution"]
    w, h = (round(v / res) for v in ROOM["size"])
    grid = np.full((h, w), UNKNOWN, dtype=np.uint8)  # row 0 = the map's bottom row, flipped below

    def cells(x0: float, y0: float, x1: float, y1: float) -> tuple[slice, slice]:
        return slice(round(y0 / res), round(y1 / res)), slice(round(x0 / res), round(x1 / res))

    rx0, ry0, rx1, ry1 = ROOM["room"]
    t = ROOM["wall"]
    grid[cells(rx0, ry0, rx1, ry1)] = OCCUPIED
    grid[cells(rx0 + t, ry0 + t, rx1 - t, ry1 - t)] = FREE
    d0, d1 = ROOM["door"]
    grid[cells(d0, ry0, d1, ry0 + t)] = FREE
    for box in ROOM["furniture"]:
        grid[cells(*box)] = OCCUPIED
    grid[cells(*ROOM["unseen"])] = UNKNOWN
    return grid[::-1]


def main() -> None:
    Image.fromarray(draw()).save(HERE / "room.pgm")
    ox, oy, yaw = ROOM["origin"]
    (HERE / "room.yaml").write_text(
        "image: room.pgm\n"
        f"resolution: {ROOM['resolution']}\n"
        f"origin: [{ox}, {oy}, {yaw}]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
    )
    wall = shapely.LineString(WALL_MM)
    feature = {
        "type": "Feature",
        "properties": {"role": "structure"},
        "geometry": shapely.geometry.mapping(wall),
    }
    text = json.dumps({"type": "FeatureCollection", "features": [feature]}, indent=1)
    (HERE / "wall.geojson").write_text(text + "\n")


if __name__ == "__main__":
    main()
