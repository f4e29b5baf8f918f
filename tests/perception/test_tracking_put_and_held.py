"""Association around a put-down and a pick-up, with several things of one class: the held thing is the one in the
hand, not another of its class beside the agent; a thing put down and then missing is no longer where it was put;
a thing put in a receptacle is not a thing of its class seen above it, in another. Synthetic detections with known
boxes, so each rule is checked on its own (they were the universal suite's gt-frames loops, issue 28)."""

from __future__ import annotations

import numpy as np

from egoagent.perception.api import Detection, Percept
from egoagent.perception.tracking import Track, Tracker
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, project

POSE = Pose(0.0, 0.0, 0, 45)  # facing +z, looking down
FAR = 10.0  # metres: depth that hides nothing


def det(
    cls: str,
    lo: tuple[float, float, float],
    hi: tuple[float, float, float],
    rows: slice = slice(100, 140),
    cols: slice = slice(0, 40),
) -> Detection:
    mask = np.zeros((300, 300), bool)
    mask[rows, cols] = True
    pos = tuple((a + b) / 2 for a, b in zip(lo, hi, strict=True))
    return Detection(
        cls,
        mask,
        1.0,
        pos,
        lo,
        hi,
        distance=float(np.hypot(pos[0] - POSE.x, pos[2] - POSE.z)),
        pixels=int(mask.sum()),
    )  # type: ignore[arg-type]


def frame(tr: Tracker, *dets: Detection, depth: bool = False) -> None:
    tr.update(Percept(POSE, list(dets), depth=np.full((300, 300), FAR) if depth else None))


def only(tr: Tracker, cls: str) -> Track:
    (t,) = tr.of_class(cls)
    return t


TABLE = ((-0.4, 0.0, 0.3), (0.4, 0.6, 0.8))
CARD_ON_TABLE = ((-0.05, 0.6, 0.45), (0.05, 0.62, 0.5))
CARD_IN_HAND = ((-0.03, 1.05, 0.15), (0.03, 1.07, 0.2))  # low and central in the frame, 0.18 m ahead
HAND = (slice(230, 280), slice(130, 170))


def test_the_held_thing_is_the_one_in_the_hand_not_one_of_its_class_beside_the_agent() -> None:
    tr = Tracker()
    frame(tr, det("SideTable", *TABLE), det("CreditCard", *CARD_ON_TABLE))
    on_table = only(tr, "CreditCard")
    picked = tr.hold_new("CreditCard")  # a second card, picked up from elsewhere
    # the card on the table is nearer the frame's top-left and listed first; the held one shows in the hand
    frame(
        tr,
        det("SideTable", *TABLE),
        det("CreditCard", *CARD_ON_TABLE),
        det("CreditCard", *CARD_IN_HAND, rows=HAND[0], cols=HAND[1]),
    )
    assert len(tr.of_class("CreditCard")) == 2  # no new track for what shows in the hand
    assert on_table.mask is not None and on_table.last_seen == tr.step  # the table's card is seen where it is
    assert picked.mask is not None and picked.mask[HAND].all()  # the held track's mask is the hand's
    assert on_table.parent == only(tr, "SideTable").track_id


def test_a_thing_put_down_then_missing_gets_its_container_from_where_it_is_seen_again() -> None:
    tr = Tracker()
    card_at = (0.0, 0.61, 0.9)
    q = project(POSE, card_at, CAMERA)
    assert q is not None and 2 <= q[0] < 298 and 2 <= q[1] < 298  # in the frame, in range: expected in view
    table = ((-0.4, 0.0, 0.7), (0.4, 0.6, 1.1))
    card = ((-0.05, 0.6, 0.88), (0.05, 0.62, 0.92))
    frame(tr, det("SideTable", *table, cols=slice(0, 100)))
    t = tr.hold_new("CreditCard")
    tr.set_put(t.track_id, only(tr, "SideTable").track_id)
    frame(tr, det("SideTable", *table, cols=slice(0, 100)), det("CreditCard", *card, cols=slice(120, 130)))
    assert t.position is not None and t.put_by_agent  # found where it was put
    # then not seen where depth shows nothing in front of its place: it moved (someone took it)
    frame(tr, det("SideTable", *table, cols=slice(0, 100)), depth=True)
    assert t.position is None and t.parent is None
    # and seen again on a shelf: that is its container now
    shelf = ((1.0, 0.8, 0.2), (1.6, 1.0, 0.6))
    frame(
        tr,
        det("Shelf", *shelf, cols=slice(200, 260)),
        det("CreditCard", (1.25, 1.0, 0.35), (1.35, 1.02, 0.45)),
    )
    assert t.position is not None and t.parent == only(tr, "Shelf").track_id


def test_a_thing_put_in_a_receptacle_is_not_one_of_its_class_seen_above_it_in_another() -> None:
    tr = Tracker()
    sink = ((-0.3, 0.7, 0.8), (0.3, 0.9, 1.2))
    microwave = ((-0.25, 1.3, 0.8), (0.25, 1.6, 1.2))  # on a shelf above the sink, open
    frame(tr, det("SinkBasin", *sink, cols=slice(0, 100)), det("Microwave", *microwave, cols=slice(100, 200)))
    egg = tr.hold_new("Egg")
    sink_id = only(tr, "SinkBasin").track_id
    tr.set_put(egg.track_id, sink_id)
    # the egg in the sink does not show (deep in the basin); an egg in the microwave above it does
    frame(
        tr,
        det("SinkBasin", *sink, cols=slice(0, 100)),
        det("Microwave", *microwave, cols=slice(100, 200)),
        det("Egg", (-0.03, 1.35, 0.97), (0.03, 1.41, 1.03), cols=slice(210, 220)),
    )
    assert len(tr.of_class("Egg")) == 2
    assert egg.position is None and egg.parent == sink_id and egg.put_by_agent  # still believed in the sink
    other = next(t for t in tr.of_class("Egg") if t is not egg)
    assert other.parent == only(tr, "Microwave").track_id


def test_a_thing_put_on_a_counter_is_not_one_of_its_class_seen_in_the_open_cabinet_beside_it() -> None:
    """A candle put on a counter and not seen since is not the candle seen in the open cabinet next to the counter
    (within the reach a put thing is looked for at, but inside another openable's box): that one is another candle,
    in the cabinet, still to be fetched (universal/33)."""
    tr = Tracker()
    counter = ((-0.4, 0.05, 0.6), (0.4, 0.7, 1.2))
    cabinet = ((0.45, 0.1, 0.6), (0.9, 0.6, 1.1))  # beside the counter, open
    frame(tr, det("CounterTop", *counter, cols=slice(0, 100)), det("Cabinet", *cabinet, cols=slice(100, 200)))
    cab = only(tr, "Cabinet")
    tr.set_open(cab.track_id, True)
    candle = tr.hold_new("Candle")
    counter_id = only(tr, "CounterTop").track_id
    tr.set_put(candle.track_id, counter_id)
    frame(
        tr,
        det("CounterTop", *counter, cols=slice(0, 100)),
        det("Cabinet", *cabinet, cols=slice(100, 200)),
        det("Candle", (0.6, 0.15, 0.8), (0.66, 0.3, 0.86), cols=slice(210, 220)),
    )
    assert len(tr.of_class("Candle")) == 2
    assert candle.position is None and candle.parent == counter_id and candle.put_by_agent
    other = next(t for t in tr.of_class("Candle") if t is not candle)
    assert other.parent == cab.track_id
    # one seen on the counter's top is the one put there
    frame(
        tr,
        det("CounterTop", *counter, cols=slice(0, 100)),
        det("Cabinet", *cabinet, cols=slice(100, 200)),
        det("Candle", (0.6, 0.15, 0.8), (0.66, 0.3, 0.86), cols=slice(210, 220)),
        det("Candle", (0.1, 0.7, 0.9), (0.16, 0.85, 0.96), cols=slice(230, 240)),
    )
    assert len(tr.of_class("Candle")) == 2 and candle.position is not None and candle.parent == counter_id


def test_a_card_put_on_a_side_table_is_found_again_on_its_top_though_its_open_drawer_reaches_up_to_it() -> (
    None
):
    """A side table (universal/6): its open top drawer's box reaches up to the table's top, and the card
    put on the top is seen resting on the drawer's top surface. It rests on it, it is not in it: the card is the one
    put there (taken for a card in the drawer, it was fetched and put on the table again and again, 200 planning
    iterations). Measured boxes of the episode."""
    tr = Tracker()
    table = ((0.01, 0.06, -1.28), (0.87, 0.84, -0.76))
    drawer = ((0.09, 0.54, -1.28), (0.59, 0.71, -0.76))
    frame(tr, det("SideTable", *table, cols=slice(0, 100)), det("Drawer", *drawer, cols=slice(100, 200)))
    tr.set_open(only(tr, "Drawer").track_id, True)
    card = tr.hold_new("CreditCard")
    table_id = only(tr, "SideTable").track_id
    tr.set_put(card.track_id, table_id)
    frame(
        tr,
        det("SideTable", *table, cols=slice(0, 100)),
        det("Drawer", *drawer, cols=slice(100, 200)),
        det("CreditCard", (0.44, 0.715, -0.95), (0.52, 0.725, -0.89), cols=slice(210, 220)),
    )
    assert len(tr.of_class("CreditCard")) == 1
    assert card.position is not None and card.parent == table_id


FRIDGE = ((-0.4, 0.0, 0.8), (0.4, 1.6, 1.4))  # open, seen from the front
EGG_A = ((-0.2, 0.9, 1.0), (-0.14, 0.96, 1.06))
EGG_B = ((0.14, 0.9, 1.0), (0.2, 0.96, 1.06))


def _fridge_with_two_eggs(tr: Tracker) -> None:
    """One frame of the open fridge with both eggs in it."""
    frame(
        tr,
        det("Fridge", *FRIDGE, cols=slice(0, 200)),
        det("Egg", *EGG_A, cols=slice(210, 220)),
        det("Egg", *EGG_B, cols=slice(230, 240)),
    )


def test_a_put_thing_found_again_beside_an_unexplained_one_of_its_class_is_ambiguous() -> None:
    """An egg put in a fridge not seen inside first, two eggs seen there later: either may be the one put, and the
    tracker says so (universal/86: the egg washed was believed the dirty one beside it)."""
    tr = Tracker()
    frame(tr, det("Fridge", *FRIDGE, cols=slice(0, 200)))
    fridge = only(tr, "Fridge")
    fridge.is_open = True
    egg = tr.hold_new("Egg")
    tr.set_put(egg.track_id, fridge.track_id)
    _fridge_with_two_eggs(tr)
    (other,) = [t for t in tr.of_class("Egg") if t is not egg]
    assert egg.position is not None and other.position is not None
    assert tr.ambiguous == [(egg.track_id, other.track_id)]
    # seen again, each view joins its own track by place: nothing is ambiguous any more
    _fridge_with_two_eggs(tr)
    assert tr.ambiguous == [] and len(tr.of_class("Egg")) == 2


def test_a_put_thing_found_again_alone_or_beside_a_known_one_is_not_ambiguous() -> None:
    tr = Tracker()
    frame(tr, det("Fridge", *FRIDGE, cols=slice(0, 200)), det("Egg", *EGG_B, cols=slice(230, 240)))
    fridge = only(tr, "Fridge")
    fridge.is_open = True
    egg = tr.hold_new("Egg")
    tr.set_put(egg.track_id, fridge.track_id)
    _fridge_with_two_eggs(tr)
    assert egg.position is not None and len(tr.of_class("Egg")) == 2
    assert tr.ambiguous == []  # the other egg was seen there before: its view is its own track's


def test_a_pot_is_never_in_a_pot() -> None:
    """Two pots side by side on a counter, the second's centre within the first's box: it stands on the counter, not
    in the pot (a pot holds what ALFRED lets it hold; a pot believed in a pot was picked 'from' it, universal/88)."""
    tr = Tracker()
    counter = ((-0.6, 0.0, 0.6), (0.6, 0.9, 1.4))
    pot_a = ((-0.15, 0.9, 0.85), (0.15, 1.05, 1.15))
    pot_b = ((0.0, 0.9, 0.9), (0.3, 1.02, 1.2))
    frame(tr, det("CounterTop", *counter, cols=slice(0, 100)), det("Pot", *pot_a, cols=slice(100, 140)))
    frame(
        tr,
        det("CounterTop", *counter, cols=slice(0, 100)),
        det("Pot", *pot_a, cols=slice(100, 140)),
        det("Pot", *pot_b, cols=slice(140, 180)),
    )
    counter_id = only(tr, "CounterTop").track_id
    assert len(tr.of_class("Pot")) == 2
    assert all(p.parent == counter_id for p in tr.of_class("Pot"))


def test_the_swung_door_of_an_opened_cabinet_is_its_view_not_its_closed_neighbours() -> None:
    """Two cabinets side by side under a counter, one opened: its door swings out in front of the other, and that
    view's centre is nearer the closed one's. The view is the opened cabinet's; the closed one is taken only by a
    view on its own box (universal/64: the closed one took the open one's view, was told "already open", and the
    bowl in it was never seen)."""
    tr = Tracker()
    left = ((-1.09, 0.22, -1.92), (-0.83, 0.72, -1.42))
    right = ((-0.83, 0.22, -1.94), (-0.57, 0.72, -1.44))
    frame(tr, det("Cabinet", *left, cols=slice(0, 100)), det("Cabinet", *right, cols=slice(100, 200)))
    a, b = sorted(tr.of_class("Cabinet"), key=lambda t: t.track_id)
    assert a.position is not None and a.position[0] < -0.83  # the left one
    tr.set_open(b.track_id, True)
    door = ((-1.0, 0.22, -1.40), (-0.7, 0.72, -1.30))
    elsewhere = Pose(0.25, 0.0, 0, 45)  # seen from another pose: no mask of the last frame to go by
    tr.update(Percept(elsewhere, [det("Cabinet", *door, cols=slice(50, 150))]))
    assert b.last_seen == tr.step and a.last_seen < tr.step
    assert len(tr.of_class("Cabinet")) == 2 and a.is_open is not True
    # the closed one's own front, seen again, is still its view
    tr.update(Percept(POSE, [det("Cabinet", *left, cols=slice(0, 100))]))
    assert a.last_seen == tr.step
