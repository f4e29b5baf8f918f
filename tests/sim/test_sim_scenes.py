"""Vocabulary facts from ALFRED's constants and the converted floor plans."""

from __future__ import annotations

import pytest

from egoagent.errors import UserError
from egoagent.sim import vocab
from egoagent.sim.geometry import geometry
from egoagent.sim.scenes import list_scenes, load_scene


def test_vocabulary_facts() -> None:
    assert vocab.accepts("Microwave", "Potato") and not vocab.accepts("Cabinet", "Apple")
    assert {"Fridge", "Cabinet", "Microwave", "Drawer", "Safe"} <= vocab.OPENABLE
    assert vocab.MOVABLE_RECEPTACLES == {"Bowl", "Box", "Cup", "Mug", "Plate", "Pan", "Pot"}
    assert "Apple" in vocab.SLICEABLE and "Mug" in vocab.HEATABLE and "WineBottle" in vocab.COOLABLE
    assert {"DeskLamp", "FloorLamp", "Faucet", "Microwave"} <= vocab.TOGGLEABLE
    assert vocab.GOALS_VALID["pick_heat_then_place_in_recep"] == {"Kitchen"}
    assert vocab.GOALS_VALID["look_at_obj_in_light"] == {"LivingRoom", "Bedroom"}
    assert "pickupable" in vocab.properties("Apple") and "receptacle" in vocab.properties("Fridge")
    assert "MIT" in vocab.PROVENANCE


def test_room_of() -> None:
    assert [vocab.room_of(n) for n in ("FloorPlan1", "FloorPlan230", 301, "FloorPlan430")] == [
        "Kitchen",
        "LivingRoom",
        "Bedroom",
        "Bathroom",
    ]
    with pytest.raises(UserError, match="FloorPlan1-30"):
        vocab.room_of("FloorPlan99")


def test_unknown_scene_names_the_valid_ones() -> None:
    with pytest.raises(UserError, match="FloorPlan201-230"):
        load_scene("FloorPlan31")


def test_scene_fields() -> None:
    s = load_scene("FloorPlan1")
    assert s.room == "Kitchen" and len(s.reachable) == 129
    cab = s.receptacle("Cabinet|+00.68|+00.50|-02.20")
    assert cab.cls == "Cabinet" and cab.openable and cab.position == (0.68, 0.5, -2.2)
    assert (cab.pose.x, cab.pose.z, cab.pose.rotation, cab.pose.horizon) == (0.0, -1.25, 180, 30)
    assert s.receptacle("Sink|-01.90|+00.97|-01.50|SinkBasin").cls == "SinkBasin"
    assert "Apple" in s.object_classes


def test_all_scenes_load_and_see_their_receptacles() -> None:
    names = list_scenes()
    assert len(names) == 120
    for name in names:
        s = load_scene(name)
        cells = {(round(x * 4), round(z * 4)) for x, z in s.reachable}
        geo = geometry(name)
        for r in s.receptacles:
            assert (round(r.pose.x * 4), round(r.pose.z * 4)) in cells
            assert r.id in {rid for rid, _, _ in geo.seen(r.pose)}, (name, r.id)
