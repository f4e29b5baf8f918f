"""Every task of ALFRED's validation-seen list is staged, but the records whose parameters are malformed (listed, with
the reason, in the suite's header): the receptacles egoagent.sim.furnish places give the others their floor plan."""

from __future__ import annotations

from pathlib import Path

import pytest

from egoagent.catalogue import TaskParams
from egoagent.evaluation.episodes import read_jsonl
from egoagent.evaluation.suites import MALFORMED, SUITE_DIR, generate_suite, malformed

# ALFRED valid_seen's malformed records: the object is the movable receptacle itself, or there is none
MALFORMED_RECORDS = {
    "trial_T20190908_233333_221307",  # Cup in a Cup on a SinkBasin (its expert put a butter knife in the cup)
    "trial_T20190909_031836_927615",  # Bowl in a Bowl on a Shelf (a watch in the bowl)
    "trial_T20190909_141915_002879",  # Plate in a Plate on a DiningTable (a tissue box on the plate)
    "trial_T20190907_054459_336922",  # movable receptacle SinkBasin, parent SinkBasin (a cup put in the sink)
}
# tasks that could not be staged before the receptacles were placed: CoffeeMachine, StoveBurner, ToiletPaperHanger;
# and two whose classes only a floor plan outside ALFRED's training list holds (a Glassbottle with a Shelf; a Vase
# with a Desk)
ONCE_UNSTAGEABLE = {
    "trial_T20190908_184242_348366": "CoffeeMachine",
    "trial_T20190907_233056_022802": "CoffeeMachine",
    "trial_T20190907_222640_487432": "CoffeeMachine",
    "trial_T20190906_181023_216915": "StoveBurner",
    "trial_T20190906_215856_374127": "StoveBurner",
    "trial_T20190908_122858_883968": "ToiletPaperHanger",
    "trial_T20190908_050518_595510": "ToiletPaperHanger",
    "trial_T20190907_122204_941737": "Shelf",
    "trial_T20190906_181531_703961": "Desk",
}


def test_malformed_movable_receptacle_records_are_named() -> None:
    t = "pick_and_place_with_movable_recep"
    cup_in_cup = TaskParams(object_target="Cup", parent_target="Cup", mrecep_target="SinkBasin")
    assert (malformed(t, cup_in_cup) or "").startswith(MALFORMED)
    no_mrecep = TaskParams(object_target="Cup", parent_target="SinkBasin", mrecep_target="SinkBasin")
    assert "not a movable class" in (malformed(t, no_mrecep) or "")
    fine = TaskParams(object_target="Fork", parent_target="DiningTable", mrecep_target="Cup")
    swapped = TaskParams(object_target="Fork", parent_target="Cup", mrecep_target="DiningTable")
    assert malformed(t, fine) is None and malformed(t, swapped) is None
    assert (
        malformed("pick_and_place_simple", TaskParams(object_target="Mug", parent_target="CoffeeMachine"))
        is None
    )


def test_the_committed_suite_skips_only_the_malformed_records() -> None:
    header, eps = read_jsonl(SUITE_DIR / "valid_seen.jsonl")
    skipped = header["skipped_tasks"]
    assert {s["task_id"] for s in skipped} == MALFORMED_RECORDS
    assert all(s["reason"].startswith(MALFORMED) for s in skipped)
    assert len({e.task_id for e in eps}) == 251 - len(MALFORMED_RECORDS)
    staged = {e.task_id: e for e in eps}
    for tid, cls in ONCE_UNSTAGEABLE.items():
        assert staged[tid].params.parent_target == cls


@pytest.mark.slow
def test_every_valid_seen_task_stages_but_the_malformed(shared_dir: Path) -> None:
    header, eps = generate_suite("valid_seen", shared_dir / "data" / "alfred_language" / "valid_seen.jsonl")
    committed_header, committed = read_jsonl(SUITE_DIR / "valid_seen.jsonl")
    assert {s["task_id"] for s in header["skipped_tasks"]} == MALFORMED_RECORDS
    assert header == committed_header and eps == committed  # the committed file is what the generator makes
