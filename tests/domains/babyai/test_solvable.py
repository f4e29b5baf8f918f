"""The solvability check behind the GoToImpUnlock figure: on minigrid 3.2.0 four of its seeds 0-99 cannot be won."""

from egoagent.bench.babyai_solvable import unsolvable_seeds


def test_gotoimpunlock_has_four_unsolvable_seeds_in_the_first_hundred():
    # In each, the only key of the locked door's colour lies in the room that door closes off.
    assert unsolvable_seeds("GoToImpUnlock", list(range(100))) == [6, 14, 35, 63]


def test_an_open_mission_needs_the_doors_key_not_just_the_door():
    # Unlock seed 63: the door is in reach, its key is not.
    assert unsolvable_seeds("Unlock", [62, 63, 64]) == [63]


def test_levels_without_locks_are_all_solvable():
    assert unsolvable_seeds("GoToLocal", list(range(20))) == []
    assert unsolvable_seeds("BossLevel", list(range(10))) == []


def test_an_eval_runs_table_gives_success_over_all_seeds_and_over_the_solvable_ones(tmp_path):
    import json

    from egoagent.bench.babyai_solvable import run_table

    (tmp_path / "records").mkdir()
    for seed, ok in [(62, True), (63, False), (64, False)]:  # Unlock 63 cannot be won
        rec = {"env": "babyai", "task_type": "Unlock", "seed": seed, "success": ok}
        (tmp_path / "records" / f"babyai__Unlock__{seed}.json").write_text(json.dumps(rec))
    assert run_table(tmp_path).splitlines()[-1] == "| Unlock | 3 | 33.3 | 63 | 50.0 |"
