"""Slicing spawns <Class>Sliced pieces as objects of their own, with ALFRED's receptacle rules for pieces."""

from __future__ import annotations

from egoagent.sim import vocab
from egoagent.sim.api import Action
from egoagent.sim.camera_visibility import visible_in_frames
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import APPLE, COUNTER, KNIFE, PLATE, kitchen_task


def act(env: HouseholdEnv, name: str, target: str | None = None):  # noqa: ANN201
    return env.step(Action(name, target))


def test_alfreds_rules_for_pieces() -> None:
    assert vocab.accepts("Plate", "TomatoSliced") and vocab.accepts("Plate", "AppleSliced")
    assert vocab.accepts("CounterTop", "BreadSliced") and vocab.accepts("Toaster", "BreadSliced")
    # ALFRED's VAL_RECEPTACLE_OBJECTS has no bread (whole or sliced) on a plate
    assert not vocab.accepts("Plate", "Bread") and not vocab.accepts("Plate", "BreadSliced")
    assert "heatable" in vocab.properties("PotatoSliced") and "pickupable" in vocab.properties("AppleSliced")
    assert "cleanable" not in vocab.properties("BreadSliced")


def test_slicing_spawns_pieces_that_go_on_a_plate() -> None:
    env = HouseholdEnv(render=True)
    env.reset(kitchen_task())
    w = env.world
    assert w is not None
    assert act(env, "PickupObject", KNIFE)[2].success
    obs, _, info = act(env, "SliceObject", APPLE)
    assert info.success, info.error
    pieces = sorted(t for t in w.things if t.startswith(APPLE + "|AppleSliced_"))
    assert len(pieces) == vocab.PIECES_PER_SLICE
    assert all(w.things[p].cls == "AppleSliced" and w.things[p].parent == COUNTER for p in pieces)
    assert w.things[APPLE].is_sliced  # the whole one stays, sliced: the goals are about it
    w.check()
    seen = {v.object_id for v in obs.objects}
    assert set(pieces) <= seen
    in_frame = visible_in_frames(obs.frames)
    assert any(p in in_frame for p in pieces)  # drawn, each an instance of its own
    assert act(env, "PutObject", COUNTER)[2].success  # the knife down
    assert act(env, "PickupObject", pieces[0])[2].success
    obs, _, info = act(env, "PutObject", PLATE)
    assert info.success, info.error
    assert w.things[pieces[0]].parent == PLATE and env.truth("inReceptacleObject", (pieces[0], PLATE))
    w.check()
