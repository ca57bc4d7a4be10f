"""IFC import: models written with ifcopenshell's own API, footprints checked with shapely
against the numbers the model was written with (not the imported parts)."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest
from beadpath.errors import InvalidInputError, SiteFileError
from beadpath.io import IMPORTERS, import_file, importer_for
from beadpath.io.ifc import footprint, load_ifc, sniff_ifc

pytest.importorskip("ifcopenshell")
import ifcopenshell
import ifcopenshell.api.aggregate
import ifcopenshell.api.context
import ifcopenshell.api.feature
import ifcopenshell.api.geometry
import ifcopenshell.api.project
import ifcopenshell.api.root
import ifcopenshell.api.spatial
import ifcopenshell.api.unit
from shapely import affinity
from shapely.geometry import Point, Polygon, box

api = ifcopenshell.api


class Model:
    """A model in millimetres (``metres=True``: in metres) with one storey at ``base`` mm."""

    def __init__(self, metres: bool = False, base: float = 0.0) -> None:
        self.f = f = api.project.create_file(version="IFC4")
        self.u = 0.001 if metres else 1.0  # file units per mm
        proj = api.root.create_entity(f, ifc_class="IfcProject", name="room")
        if metres:
            api.unit.assign_unit(f, length={"is_metric": True, "raw": "METERS"})
        else:
            api.unit.assign_unit(f, length={"is_metric": True, "raw": "MILLIMETERS"})
        model = api.context.add_context(f, context_type="Model")
        self.body = api.context.add_context(
            f, context_type="Model", context_identifier="Body", target_view="MODEL_VIEW", parent=model
        )
        site = api.root.create_entity(f, ifc_class="IfcSite", name="site")
        building = api.root.create_entity(f, ifc_class="IfcBuilding", name="building")
        self.storey = api.root.create_entity(f, ifc_class="IfcBuildingStorey", name="L0")
        api.aggregate.assign_object(f, relating_object=proj, products=[site])
        api.aggregate.assign_object(f, relating_object=site, products=[building])
        api.aggregate.assign_object(f, relating_object=building, products=[self.storey])
        self.base = base
        self.place(self.storey, 0, 0, 0, contain=False)

    def place(self, e, x, y, z, yaw=0.0, rot=None, contain=True):
        m = np.eye(4)
        c, s = math.cos(yaw), math.sin(yaw)
        m[:2, :2] = [[c, -s], [s, c]]
        if rot is not None:
            m[:3, :3] = rot
        m[:3, 3] = np.array([x, y, z + self.base]) * self.u
        api.geometry.edit_object_placement(self.f, product=e, matrix=m, is_si=False)
        if contain:
            api.spatial.assign_container(self.f, relating_structure=self.storey, products=[e])
        return e

    def rect(self, xdim, ydim):
        u = self.u
        return self.f.create_entity(
            "IfcRectangleProfileDef", ProfileType="AREA", XDim=xdim * u, YDim=ydim * u
        )

    def extruded(self, cls, name, profile, depth_mm, x, y, z=0.0, yaw=0.0, rot=None):
        e = api.root.create_entity(self.f, ifc_class=cls, name=name)
        rep = api.geometry.add_profile_representation(
            self.f, context=self.body, profile=profile, depth=depth_mm / 1000
        )
        api.geometry.assign_representation(self.f, product=e, representation=rep)
        return self.place(e, x, y, z, yaw, rot)

    def wall(self, name, length, height, thickness, x, y, cls="IfcWall"):
        e = api.root.create_entity(self.f, ifc_class=cls, name=name)
        rep = api.geometry.add_wall_representation(
            self.f, context=self.body, length=length / 1000, height=height / 1000, thickness=thickness / 1000
        )
        api.geometry.assign_representation(self.f, product=e, representation=rep)
        return self.place(e, x, y, 0)

    def slab(self, name, w, d, depth, x, y, z):
        e = api.root.create_entity(self.f, ifc_class="IfcSlab", name=name)
        outline = [(0, 0), (w / 1000, 0), (w / 1000, d / 1000), (0, d / 1000)]
        rep = api.geometry.add_slab_representation(
            self.f, context=self.body, depth=depth / 1000, polyline=outline
        )
        api.geometry.assign_representation(self.f, product=e, representation=rep)
        return self.place(e, x, y, z)

    def opening(self, element, w, d, cx, cy, z0, depth):
        o = self.extruded("IfcOpeningElement", "hole", self.rect(w, d), depth, cx, cy, z0)
        api.feature.add_feature(self.f, feature=o, element=element)
        return o

    def write(self, path):
        self.f.write(str(path))
        return path


#: What the room is written with (mm): name -> the footprint in the band (0, 3000).
WALL = box(0, 0, 5000, 200)
C1 = box(1850, 800, 2150, 1200)
C2 = affinity.rotate(box(3850, 800, 4150, 1200), 30, origin=(4000, 1000))
C3 = Point(3000, 3000).buffer(150, quad_segs=1024)  # the true circle, to a 0.0003 mm chord error
S1 = box(500, 2000, 2500, 3500).difference(box(1300, 2600, 1700, 2900))


def room(metres=False, base=0.0):
    m = Model(metres, base)
    m.wall("W1", 5000, 3000, 200, 0, 0)
    m.extruded("IfcColumn", "C1", m.rect(300, 400), 3500, 2000, 1000)
    m.extruded("IfcColumn", "C2", m.rect(300, 400), 3500, 4000, 1000, yaw=math.radians(30))
    circle = m.f.create_entity("IfcCircleProfileDef", ProfileType="AREA", Radius=150 * m.u)
    m.extruded("IfcColumn", "C3", circle, 3500, 3000, 3000)
    slab = m.slab("S1", 2000, 1500, 200, 500, 2000, 1000)
    m.opening(slab, 400, 300, 1500, 2750, 500, 1000)
    # the floor slab the print stands on (top at z = 0: touches the band) and a beam above it
    m.slab("floor", 6000, 4000, 200, -500, -500, -200)
    along_x = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # the profile's extrusion (local z) along world x
    m.extruded("IfcBeam", "B1", m.rect(300, 400), 4000, 0, 1000, 3500, rot=along_x)  # z 3350..3650
    return m


@pytest.fixture(scope="module")
def room_file(tmp_path_factory):
    return room().write(tmp_path_factory.mktemp("ifc") / "room.ifc")


def _shapes(parts):
    out = {}
    for o in parts.obstacles:
        g = Polygon(o.polygon, o.holes)
        assert g.is_valid, o.provenance
        out[o.provenance.item] = (g, o)
    return out


def _same(got, want):
    assert got.area == pytest.approx(want.area, rel=1e-9)
    assert got.hausdorff_distance(want) < 1e-6


def test_room_footprints_match_the_written_numbers(room_file):
    parts = load_ifc(room_file)
    got = _shapes(parts)
    assert sorted(got) == [
        "IfcColumn 'C1'", "IfcColumn 'C2'", "IfcColumn 'C3'", "IfcSlab 'S1'", "IfcWall 'W1'"
    ]  # fmt: skip
    _same(got["IfcWall 'W1'"][0], WALL)
    _same(got["IfcColumn 'C1'"][0], C1)
    _same(got["IfcColumn 'C2'"][0], C2)  # placed with a rotation
    slab, s1 = got["IfcSlab 'S1'"]
    _same(slab, S1)
    assert s1.kind == "region" and len(s1.holes) == 1  # the opening is a hole
    assert got["IfcColumn 'C1'"][1].kind == "polygon" and len(got["IfcColumn 'C1'"][1].polygon) == 4
    # the circular column: its chords are grown outside the true circle, by at most the tolerance
    circle, c3 = got["IfcColumn 'C3'"]
    assert circle.contains(C3) and circle.hausdorff_distance(C3) <= 0.5
    assert "grown by 0.25 mm" in c3.provenance.note
    assert parts.warnings == [] and parts.workspace is None and parts.structures == []


def test_provenance_and_heights(room_file):
    parts = load_ifc(room_file)
    guids = {e.Name: e.GlobalId for e in ifcopenshell.open(str(room_file)).by_type("IfcElement")}
    got = _shapes(parts)
    for item, (_, o) in got.items():
        name = item.split("'")[1]
        assert o.provenance.id == guids[name] and o.provenance.layer == item.split()[0]
        assert o.provenance.format == "ifc" and o.provenance.source == str(room_file)
    assert got["IfcSlab 'S1'"][1].z == (1000, 1200)
    assert got["IfcColumn 'C1'"][1].z == (0, 3000)  # the column's 3500 mm clipped to the band


def test_band_above_sees_the_beam_and_not_the_floor(room_file):
    parts = load_ifc(room_file, height=(3200, 4000))
    got = _shapes(parts)
    assert sorted(got) == ["IfcBeam 'B1'", "IfcColumn 'C1'", "IfcColumn 'C2'", "IfcColumn 'C3'"]
    _same(got["IfcBeam 'B1'"][0], box(0, 800, 4000, 1200))
    assert got["IfcBeam 'B1'"][1].z == (3350, 3650) and got["IfcColumn 'C1'"][1].z == (3200, 3500)
    # a band that cuts the floor slab sees it (the band is open at its ends: touching is not meeting)
    floor = _shapes(load_ifc(room_file, height=(-100, 0)))
    assert sorted(floor) == ["IfcSlab 'floor'"]
    _same(floor["IfcSlab 'floor'"][0], box(-500, -500, 5500, 3500))


def test_metre_model_and_storey_elevation(tmp_path):
    """The same room in metres on a storey at 4 m: the default band starts at the storey."""
    path = room(metres=True, base=4000).write(tmp_path / "room_m.ifc")
    got = _shapes(load_ifc(path))
    assert len(got) == 5
    _same(got["IfcColumn 'C2'"][0], C2)
    _same(got["IfcSlab 'S1'"][0], S1)
    assert got["IfcSlab 'S1'"][1].z == pytest.approx((5000, 5200))
    # units overrides the file's unit: the file's numbers read as millimetres
    small = _shapes(load_ifc(path, units="mm", height=(0, 100)))
    _same(small["IfcWall 'W1'"][0], affinity.scale(WALL, 0.001, 0.001, origin=(0, 0)))


def test_layers_give_roles_by_class(room_file):
    parts = load_ifc(room_file, layers=["ignore=IfcColumn", "structure=IfcWall", "workspace=IfcSlab"])
    assert parts.obstacles == []
    assert [s.kind for s in parts.structures] == ["closed"]
    _same(Polygon(parts.structures[0].vertices), WALL)
    assert parts.workspace == pytest.approx((500, 2000, 2500, 3500))
    with pytest.raises(InvalidInputError, match=r"layers\[0\]"):
        load_ifc(room_file, layers=["wall=IfcWall"])


def test_registry_and_sniff(room_file, tmp_path):
    assert importer_for(room_file).name == "ifc" and IMPORTERS["ifc"].extra == "ifc"
    step = tmp_path / "room.step"  # no IFC suffix: chosen by content
    step.write_bytes(room_file.read_bytes())
    assert importer_for(step).name == "ifc" and len(import_file(step).obstacles) == 5
    assert sniff_ifc(room_file.read_bytes()[:4096])
    assert not sniff_ifc(b"ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('AP214'));")
    with pytest.raises(InvalidInputError, match="does not take it"):
        import_file(room_file, line_width=3)


def test_footprint_of_a_tilted_prism_and_either_orientation():
    """A square bar rotated 45 degrees about x (a diamond section of half-diagonal h):
    the bands' ends cut its sloping faces; the projections are known exactly."""
    h, length = 100.0, 500.0
    ring = [(0, -h, 0), (0, 0, -h), (0, h, 0), (0, 0, h)]  # (x, y, z) of the section at x = 0
    verts = np.array([p for x in (0, length) for p in [(x, q[1], q[2]) for q in ring]], dtype=float)
    quads = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    faces = [(a, b, c) for a, b, c, d in quads for (a, b, c) in ((a, b, c), (a, c, d))]
    faces += [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7)]
    faces = np.array(faces)
    for f in (faces, faces[:, ::-1]):  # outward or inward normals: the same footprint
        g, z = footprint(verts, f, 0.0, h / 2)
        _same(g, box(0, -h, length, h))
        assert z == (0, h / 2)
        g, z = footprint(verts, f, h / 2, 3 * h)
        _same(g, box(0, -h / 2, length, h / 2))
        assert z == (h / 2, h)
        g, z = footprint(verts, f, -h / 4, h / 4)  # a band inside: both ends cut it
        _same(g, box(0, -h, length, h))
    assert footprint(verts, faces, h, 2 * h)[0] is None  # touches the top edge only


def _bad(path, text):
    path.write_text(text)
    return path


def test_bad_files(room_file, tmp_path):
    text = room_file.read_text()
    with pytest.raises(SiteFileError, match="not an IFC file"):
        load_ifc(_bad(tmp_path / "a.ifc", "hello"))
    with pytest.raises(SiteFileError, match=r"a\.ifc: end of file: .*truncated"):
        load_ifc(_bad(tmp_path / "a.ifc", text[: len(text) // 2]))
    with pytest.raises(SiteFileError, match=r"DATA: invalid entity = corrupt: .*parse error"):
        load_ifc(_bad(tmp_path / "b.ifc", text.replace("IFCCOLUMN(", "IFCCOLUMN(((", 1)))
    with pytest.raises(SiteFileError, match=r"header: invalid IFC = unreadable"):
        load_ifc(_bad(tmp_path / "c.ifc", text.replace("FILE_SCHEMA(('IFC4'))", "FILE_SCHEMA(('IFC9'))")))
    with pytest.raises(SiteFileError) as exc:
        load_ifc(room_file, height=(10_000, 12_000))
    assert "invalid height = (10000, 12000): no element meets this band" in str(exc.value)
    assert "spans z -200..3650 mm" in str(exc.value)
    for bad in [(3000, 0), (1, 2, 3), ("a", 3), (0, math.inf)]:
        with pytest.raises(InvalidInputError, match="height"):
            load_ifc(room_file, height=bad)
    with pytest.raises(InvalidInputError, match="units"):
        load_ifc(room_file, units="furlong")
    with pytest.raises(InvalidInputError, match="tolerance"):
        load_ifc(room_file, tolerance=0)


def test_an_element_without_geometry_is_a_warning(tmp_path):
    m = room()
    f = m.f
    pts = [f.createIfcCartesianPoint((0.0, 0.0)), f.createIfcCartesianPoint((0.0, 0.0))]
    line = f.create_entity("IfcPolyline", Points=pts)
    flat = f.create_entity("IfcArbitraryClosedProfileDef", ProfileType="AREA", OuterCurve=line)
    bad = m.extruded("IfcColumn", "BAD", flat, 3000, 100, 100)
    parts = load_ifc(m.write(tmp_path / "bad.ifc"))
    assert len(parts.obstacles) == 5
    assert len(parts.warnings) == 1 and f"IfcColumn 'BAD' #{bad.GlobalId}: no geometry" in parts.warnings[0]


def test_an_empty_model(tmp_path):
    path = Model().write(tmp_path / "empty.ifc")
    with pytest.raises(SiteFileError, match="no element with a representation"):
        load_ifc(path)


def test_missing_extra(room_file, monkeypatch):
    monkeypatch.setitem(sys.modules, "ifcopenshell", None)
    with pytest.raises(InvalidInputError, match=r"pip install 'beadpath\[ifc\]'"):
        load_ifc(room_file)


def test_plan_on_the_imported_room_keeps_the_clearance_of_the_written_model(tmp_path):
    import beadpath as bp
    from shapely_clearance import least_clearance

    m = room()
    # the border to print (its outline is the structure): its bottom edge would cut C1 and C2
    m.extruded("IfcBuildingElementProxy", "border", m.rect(3600, 800), 400, 2800, 1400)
    path = m.write(tmp_path / "room_print.ifc")
    parts = load_ifc(path, layers=["structure=IfcBuildingElementProxy"])
    _same(Polygon(parts.structures[0].vertices), box(1000, 1000, 4600, 1800))
    scene = parts.to_scene(bead_width=30, clearance=25)
    originals = [(WALL, 0), (C1, 0), (C2, 0), (Point(3000, 3000), 150), (S1, 0)]
    for planner in ("tangent", "astar"):
        res = bp.plan(scene, planner=planner)
        assert res.status == "exact", (planner, [leg.reason for leg in res.legs])
        assert least_clearance(res, scene, originals) >= 25 - 1e-6, planner
    # the straight edge would have cut the columns: the path went round them
    assert res.metrics["length"] > 2 * (3600 + 800) + 1


def test_the_shipped_example_room_imports_and_plans():
    from pathlib import Path

    import beadpath as bp

    path = Path(__file__).resolve().parents[1] / "examples" / "sites" / "ifc-room" / "room.ifc"
    parts = load_ifc(path, layers=["structure=IfcBuildingElementProxy"])
    assert len(parts.obstacles) == 9 and len(parts.structures) == 1 and parts.warnings == []
    assert sum(o.kind == "region" for o in parts.obstacles) == 1  # the bench with its cut-out
    res = bp.plan(parts.to_scene(bead_width=30, clearance=25), planner="tangent")
    assert res.status == "exact" and res.metrics["min_clearance"] >= 25 - 1e-6


def test_classes_match_their_supertypes(tmp_path):
    m = Model()  # IfcWallStandardCase (IFC2X3's walls, still in IFC4) is an IfcWall
    m.wall("W1", 5000, 3000, 200, 0, 0, cls="IfcWallStandardCase")
    m.extruded("IfcColumn", "C1", m.rect(300, 400), 3500, 2000, 1000)
    path = m.write(tmp_path / "old.ifc")
    got = _shapes(load_ifc(path))
    _same(got["IfcWallStandardCase 'W1'"][0], WALL)
    parts = load_ifc(path, layers=["ignore=IfcWall", "structure=IfcBuildingElement"])
    assert [o.provenance.item for o in parts.obstacles] == []  # the wall ignored (its supertype)
    _same(Polygon(parts.structures[0].vertices), C1)  # the column by its supertype
