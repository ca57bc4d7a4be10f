"""Write room.ifc with ifcopenshell's own API: a 6 m x 4 m room (four walls), three
columns (one square, one rotated, one round), a bench slab with an opening, a cabinet, a
beam overhead and the floor slab, plus the planter to print as a building element proxy.

    python examples/sites/ifc-room/make_room.py   # writes room.ifc beside this script
"""

from __future__ import annotations

import math
from pathlib import Path

import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.feature
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.unit
import numpy as np

api = ifcopenshell.api
f = api.project.create_file(version="IFC4")
project = api.root.create_entity(f, ifc_class="IfcProject", name="ifc-room")
api.unit.assign_unit(f, length={"is_metric": True, "raw": "MILLIMETERS"})
model = api.context.add_context(f, context_type="Model")
body = api.context.add_context(
    f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model
)
site = api.root.create_entity(f, ifc_class="IfcSite", name="site")
building = api.root.create_entity(f, ifc_class="IfcBuilding", name="workshop")
storey = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="ground floor")
api.aggregate.assign_object(f, relating_object=project, products=[site])
api.aggregate.assign_object(f, relating_object=site, products=[building])
api.aggregate.assign_object(f, relating_object=building, products=[storey])


def place(e, x, y, z=0.0, yaw_deg=0.0, rot=None):
    """Place ``e`` at (x, y, z) mm, turned by yaw about z (or by the 3 x 3 ``rot``)."""
    m = np.eye(4)
    c, s = math.cos(math.radians(yaw_deg)), math.sin(math.radians(yaw_deg))
    m[:3, :3] = rot if rot is not None else [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    m[:3, 3] = [x, y, z]
    api.geometry.edit_object_placement(f, product=e, matrix=m, is_si=False)
    api.spatial.assign_container(f, relating_structure=storey, products=[e])
    return e


def element(cls, name, rep):
    e = api.root.create_entity(f, ifc_class=cls, name=name)
    api.geometry.assign_representation(f, product=e, representation=rep)
    return e


def rect(x, y):
    return f.create_entity("IfcRectangleProfileDef", ProfileType="AREA", XDim=float(x), YDim=float(y))


def prism(cls, name, profile, depth, x, y, z=0.0, yaw_deg=0.0, rot=None):
    rep = api.geometry.add_profile_representation(f, context=body, profile=profile, depth=depth / 1000)
    return place(element(cls, name, rep), x, y, z, yaw_deg, rot)


def slab(name, w, d, depth, x, y, z):
    outline = [(0, 0), (w / 1000, 0), (w / 1000, d / 1000), (0, d / 1000)]
    rep = api.geometry.add_slab_representation(f, context=body, depth=depth / 1000, polyline=outline)
    return place(element("IfcSlab", name, rep), x, y, z)


# the walls: 200 mm thick, 3 m high, outside the 6000 x 4000 room (interior 0..6000, 0..4000)
for name, length, x, y, yaw in [
    ("south wall", 6400, -200, -200, 0),
    ("east wall", 4400, 6200, -200, 90),
    ("north wall", 6400, 6200, 4200, 180),
    ("west wall", 4400, -200, 4200, 270),
]:
    rep = api.geometry.add_wall_representation(
        f, context=body, length=length / 1000, height=3.0, thickness=0.2
    )
    place(element("IfcWall", name, rep), x, y, 0, yaw)

prism("IfcColumn", "C1", rect(300, 300), 3000, 1200, 1200)
prism("IfcColumn", "C2", rect(300, 500), 3000, 4800, 2600, yaw_deg=30)
round_profile = f.create_entity("IfcCircleProfileDef", ProfileType="AREA", Radius=200.0)
prism("IfcColumn", "C3", round_profile, 3000, 3000, 3300)

bench = slab("bench", 1400, 700, 60, 300, 3000, 850)  # a bench top at 850..910 mm
hole = prism("IfcOpeningElement", "sink cut-out", rect(400, 300), 200, 700, 3350, 800)
api.feature.add_feature(f, feature=hole, element=bench)
prism("IfcFurnishingElement", "cabinet", rect(1000, 500), 1800, 5300, 300)
along_x = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # the extrusion (local z) along world x
prism("IfcBeam", "B1", rect(300, 400), 6000, 0, 2000, 3300, rot=along_x)  # overhead: 3150..3450 mm
slab("floor", 6400, 4400, 200, -200, -200, -200)  # the floor slab, top at 0: carries the print
# what to print: the border of a planter bed (a proxy: import it with --layers
# structure=IfcBuildingElementProxy), 800..5400 x 1200..2600: its straight edges would cut
# columns C1 and C2, so the toolpath goes round them
prism("IfcBuildingElementProxy", "planter border", rect(4600, 1400), 600, 3100, 1900)

out = Path(__file__).with_name("room.ifc")
f.write(str(out))
print(f"wrote {out} ({out.stat().st_size} bytes)")
