"""ALFRED's skills refuse with what they lack, and the domain answers with the surroundings of the thing or place
the refusal concerns: known free cells near it to go to and look around from (staged mental states, as in
test_skills.py). The faucet of a basin never seen end to end is test_faucet_search.py's."""

from __future__ import annotations

import pytest

from egoagent.agent.domain import BLOCKED_APPROACH, NO_KNOWN_PATH, NOT_IN_VIEW, SkillRefusal
from egoagent.config import load_config
from egoagent.domains.alfred.domain import AlfredDomain
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import BuiltProblem
from egoagent.domains.alfred.skills import ScanPolicy, expand
from egoagent.domains.alfred.spatial_graph import PoseKey
from tests.domains.alfred.test_skills import kitchen, view

STAGE = None  # on_refusal does not read the stage


def refusal(step: tuple[str, ...], ms: MentalState, bp: BuiltProblem, scan: ScanPolicy) -> SkillRefusal:
    with pytest.raises(SkillRefusal) as e:
        list(expand(step, bp, ms, scan))
    return e.value


def domain() -> AlfredDomain:
    return AlfredDomain(load_config(None))


def test_a_basin_whose_faucet_was_never_seen_is_not_in_view_and_its_surroundings_are_explored() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"), view("SinkBasin|a", "SinkBasin"), held="Potato|1")
    bp.objects["sinkbasin_1"] = ms.objects["SinkBasin|a"]
    loc = next(iter(bp.poses))
    r = refusal(("cleanObject", loc, "potato_1", "sinkbasin_1"), ms, bp, ScanPolicy())
    assert (r.kind, r.about, r.message) == (NOT_IN_VIEW, "sinkbasin_1", "no faucet in view at the sink")
    answer = domain().on_refusal(ms, STAGE, r, bp, frozenset())
    assert [a.name for a in answer.anchors] == [
        "c_0_1",
        "c_0_2",
    ]  # the known free cells around it, nearest first
    assert all(a.kind == "location" for a in answer.anchors)
    # given up (explored), they are not offered again: nothing is left to try
    assert domain().on_refusal(ms, STAGE, r, bp, frozenset({"c_0_1", "c_0_2"})).anchors == ()


def test_a_thing_not_found_again_in_the_frame_is_not_in_view_and_where_it_was_is_explored() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"))
    ms.frame_boxes = {}  # seen through frames: it is not in this frame at any horizon
    loc = next(iter(bp.poses))
    r = refusal(("pickupObject", loc, "potato_1"), ms, bp, ScanPolicy(find_target=True))
    assert (r.kind, r.about) == (NOT_IN_VIEW, "potato_1")


def test_a_place_no_known_way_reaches_is_no_known_path_or_a_blocked_approach() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"))
    bp.poses["island"] = PoseKey(9, 9, 0, 0)
    r = refusal(("move", "here", "island"), ms, bp, ScanPolicy())
    assert (r.kind, r.about) == (NO_KNOWN_PATH, "island")
    # a known free cell no known way reaches (the moves into it were refused): its approach is blocked
    ms.graph.free.add((4, 4))
    bp.poses["nook"] = PoseKey(4, 4, 0, 30)
    r2 = refusal(("move", "here", "nook"), ms, bp, ScanPolicy())
    assert (r2.kind, r2.about) == (BLOCKED_APPROACH, "nook")
    answer = domain().on_refusal(ms, STAGE, r2, bp, frozenset())
    assert [a.name for a in answer.anchors] == [
        "c_0_2",
        "c_0_1",
    ]  # the known cells nearest to it, to look from
