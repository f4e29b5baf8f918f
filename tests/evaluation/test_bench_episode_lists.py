"""make bench-episodes' task lists: the frame columns' headline runs on the unseen floor plans alone."""

from __future__ import annotations

from collections import Counter

from egoagent.bench.episodes import PER_TYPE, bench_tasks, unseen_tasks
from egoagent.catalogue import ALFRED_TASK_TYPES
from egoagent.sim import vocab
from egoagent.splits import UNSEEN_FLOOR_PLANS


def test_the_unseen_list_is_ten_tasks_a_type_on_the_four_unseen_floor_plans() -> None:
    tasks = unseen_tasks()
    assert Counter(t.task_type for t in tasks) == dict.fromkeys(ALFRED_TASK_TYPES, PER_TYPE)
    assert {t.floor_plan for t in tasks} == set(UNSEEN_FLOOR_PLANS)  # each of them, and nothing else
    assert len({t.task_id for t in tasks}) == len(tasks)
    assert all(vocab.room_of(t.floor_plan) in vocab.GOALS_VALID[t.task_type] for t in tasks)


def test_the_development_list_is_the_one_the_agent_was_developed_on() -> None:
    tasks = bench_tasks()
    assert len(tasks) == 70
    assert sum(t.floor_plan in UNSEEN_FLOOR_PLANS for t in tasks) == 2  # as its docstring says
    assert not {t.task_id for t in tasks} & {t.task_id for t in unseen_tasks()}
