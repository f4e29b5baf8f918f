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
