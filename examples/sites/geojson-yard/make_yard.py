"""Write yard.geojson with shapely: a 20 m x 12 m yard in ETRS89 / UTM zone 32N metres
(EPSG:25832, named by the legacy ``crs`` member): a shed with a courtyard, trees, a fence,
the garden wall to print and the site boundary.

    python examples/sites/geojson-yard/make_yard.py   # writes yard.geojson beside this script
"""

from __future__ import annotations

import json
from pathlib import Path

from shapely.geometry import LineString, MultiPoint, Polygon, box, mapping

E0, N0 = 691_000.0, 5_335_000.0  # the yard's south-west corner (easting, northing, m)


def at(x, y):
    return (E0 + x, N0 + y)


def feature(geom, **props):
    return {"type": "Feature", "properties": props, "geometry": mapping(geom)}


shed = Polygon(
    [at(12, 5), at(18, 5), at(18, 10), at(12, 10)],
    holes=[[at(14, 6.5), at(16, 6.5), at(16, 8.5), at(14, 8.5)]],  # the courtyard (open to the sky)
)
trees = MultiPoint([at(4.5, 4.0), at(8, 6.5), at(3, 9)])
fence = LineString([at(0.5, 0.5), at(19.5, 0.5), at(19.5, 3)])
# the garden wall to print: its straight legs would cut two trees and the shed's corner
wall = LineString([at(1.5, 2.5), at(10, 7.5), at(13, 11)])

collection = {
    "type": "FeatureCollection",
    "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::25832"}},
    "features": [
        feature(box(*at(0, 0), *at(20, 12)), layer="site-boundary"),
        feature(shed, layer="buildings", name="shed", z_min=0, z_max=2.6),
        {**feature(trees, layer="trees", radius=0.45), "id": "trees"},
        feature(fence, layer="fence", width=0.06, height=1.2),
        feature(wall, role="structure", name="garden wall"),
    ],
}
out = Path(__file__).with_name("yard.geojson")
out.write_text(json.dumps(collection, indent=1) + "\n")
print(f"wrote {out} ({out.stat().st_size} bytes)")
