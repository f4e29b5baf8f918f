"""The mental state against minigrid's ground truth (which only this test reads): dead-reckoned pose, every seen
cell, door states, the held object, box contents, and the events the progress tracker judges missions by."""

from __future__ import annotations

import random

import pytest

from egoagent.domains.babyai.api import Action, BabyAITask
from egoagent.domains.babyai.env import BabyAIEnv
from egoagent.domains.babyai.state import MentalState, render


def agree(env: BabyAIEnv, ms: MentalState, start: tuple[int, int]) -> None:
    u = env.env.unwrapped
    assert (ms.pos[0] + start[0], ms.pos[1] + start[1]) == tuple(u.agent_pos)
    assert ms.dir == u.agent_dir
    for (x, y), kind in ms.cells.items():
        gx, gy = x + start[0], y + start[1]
        if not (0 <= gx < u.grid.width and 0 <= gy < u.grid.height):
            assert kind == "wall"  # minigrid shows the outside of the grid as walls
            continue
        cell = u.grid.get(gx, gy)
        assert (cell.type if cell else "empty") == kind, ((x, y), render(ms))
        t = ms.thing_at((x, y))
        if cell is not None and cell.type != "wall":
            assert t is not None and t.color == cell.color
        if cell is not None and cell.type == "door":
            assert t.state == ("open" if cell.is_open else "locked" if cell.is_locked else "closed")
    held = ms.things[ms.held] if ms.held else None
    carrying = u.carrying
    assert (held.type, held.color) == (carrying.type, carrying.color) if carrying else held is None


@pytest.mark.parametrize("level,seed", [("BossLevel", 1), ("KeyInBox", 0), ("UnblockPickup", 2)])
def test_random_actions_keep_the_mental_state_true(level, seed):
    env = BabyAIEnv()
    obs, _ = env.reset(BabyAITask(level=level, seed=seed))
    start = tuple(env.env.unwrapped.agent_pos)
    ms = MentalState()
    ms.update(obs)
    agree(env, ms, start)
    rng = random.Random(seed)
    for _ in range(300):
        a = rng.choice([0, 1, 2, 2, 2, 3, 4, 5])
        obs, fb = env.step(Action(a))
        ms.update(obs)
        agree(env, ms, start)
        if fb.done:
            break
    assert ms.conflicts == 0
    assert len(ms.events) == ms.step


def test_an_opened_box_gives_what_it_held():
    """KeyInBox: the key comes out of the box; it is flagged as not part of the generated grid."""
    env = BabyAIEnv()
    for seed in range(50):  # the first seed whose box is in the first view
        obs, _ = env.reset(BabyAITask(level="KeyInBox", seed=seed))
        ms = MentalState()
        ms.update(obs)
        box = next((t for t in ms.things.values() if t.type == "box"), None)
        if box is not None:
            break
    assert box is not None
    u = env.env.unwrapped
    start = tuple(u.agent_pos)
    # Walk up to the box with the agent's own path search, then toggle it.
    from egoagent.domains.babyai.navigate import facing, path_to

    where = box.pos
    found = path_to(ms, facing(where))
    assert found is not None
    for a in found[0] + [5]:
        obs, _ = env.step(Action(a))
        ms.update(obs)
    agree(env, ms, start)
    key = ms.thing_at(where)
    assert key is not None and key.type == "key" and key.from_box
    assert ms.things[box.id].pos is None


def test_an_unseen_cell_continuing_a_wall_line_is_taken_as_wall():
    from egoagent.domains.babyai.navigate import view_gain, wall_guess

    # A known wall row y=-1 from x=-3 to x=1, floor below it; the row goes on unseen to the east.
    ms = MentalState()
    for x in range(-3, 2):
        ms.cells[(x, -1)] = "wall"
        for y in range(0, 3):
            ms.cells[(x, y)] = "empty"
    guess = wall_guess(ms)
    assert {(2, -1), (3, -1), (9, -1)} <= guess and (10, -1) not in guess
    assert (2, 0) not in guess and (2, -2) not in guess  # only the line's continuation
    # Facing north-east along the wall, the agent may reveal the row's unseen cells but not the rows behind it.
    ms.pos, ms.dir = (1, 0), 0
    gain = set(view_gain(ms, ((1, 0), 3)))
    assert (2, -1) in gain and not any(y < -1 for _x, y in gain)
