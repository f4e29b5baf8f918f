"""Planner calls: both planners accept the domain and solve each skill; statuses for unsolvable and timeout."""

from __future__ import annotations

import pytest

from egoagent.cli import main
from egoagent.planning.api import ExploreSpec, ProblemSpec
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import DEFAULT_DOMAIN, plan

from .conftest import DATA, SKILLS, skill_problem

PLANNERS = ("fast-downward", "pyperplan")


@pytest.mark.parametrize("planner", PLANNERS)
def test_both_planners_accept_the_domain(planner: str, tmp_path) -> None:
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name=planner, save_pddl_dir=str(tmp_path)))
    assert call.status == "solved", call.reason
    assert call.plan == expected and call.validated
    assert set(call.times) >= {"build", "write", "translate", "search", "total"}
    assert call.pddl_dir and (tmp_path / call.pddl_dir.split("/")[-1] / "problem.pddl").exists()


@pytest.mark.slow
@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("skill", SKILLS)
def test_each_skill_is_planned(planner: str, skill: str) -> None:
    spec, expected = skill_problem(skill)
    call = plan(spec, PlannerConfig(name=planner))
    assert call.status == "solved", call.reason
    assert call.plan == expected and call.validated


@pytest.mark.parametrize("planner", PLANNERS)
def test_exploration_on_a_gripper_domain(planner: str) -> None:
    objs = {"room_a": "room", "room_b": "room", "room_c": "room", "ball_1": "ball"}
    init = {("at-robby", "room_a"), ("connected", "room_a", "room_b"), ("at", "ball_1", "room_a")}
    spec = ProblemSpec("rooms", objs, init, "(and)", ExploreSpec(("room_b", "room_c"), {"move": "?to"}))
    call = plan(spec, PlannerConfig(name=planner), domain=DATA / "gripper_rooms.pddl")
    assert call.status == "solved" and call.mode == "explore", call.reason
    assert call.plan == [("move", "room_a", "room_b")] and call.validated


def test_unsolvable_goal() -> None:
    spec, _ = skill_problem("openObject")
    spec.init.discard(("openable", "fridge_1"))
    call = plan(spec, PlannerConfig(name="fast-downward"))
    assert call.status == "unsolvable" and call.plan == [] and call.reason


@pytest.mark.slow
def test_unsolvable_goal_pyperplan() -> None:
    spec, _ = skill_problem("openObject")
    spec.init.discard(("openable", "fridge_1"))
    assert plan(spec, PlannerConfig(name="pyperplan")).status == "unsolvable"


@pytest.mark.parametrize("planner", PLANNERS)
def test_tiny_timeout_is_a_status(planner: str) -> None:
    spec, _ = skill_problem("move")
    call = plan(spec, PlannerConfig(name=planner, timeout_s=0.001))
    assert call.status == "timeout" and "time limit" in call.reason


def test_cli_unknown_planner_exits_2(tmp_path, capsys) -> None:
    spec, _ = skill_problem("move")
    problem = tmp_path / "p.pddl"
    problem.write_text(
        "(define (problem p) (:domain alfred) (:objects loc_0 loc_1 - location)"
        " (:init (atLocation loc_0)) (:goal (atLocation loc_1)))"
    )
    assert main(["plan", str(DEFAULT_DOMAIN), str(problem), "--planner", "nope"]) == 2
    err = capsys.readouterr().err
    assert "unknown planner" in err and "pyperplan" in err
    assert main(["plan", str(DEFAULT_DOMAIN), str(problem), "--planner", "fast-downward"]) == 0
    assert "(move loc_0 loc_1)" in capsys.readouterr().out


@pytest.mark.slow
def test_other_up_engines_go_through_ups_own_path() -> None:
    spec, expected = skill_problem("putObject")
    for name in ("fast-downward-opt", "up:fast-downward"):
        call = plan(spec, PlannerConfig(name=name))
        assert call.status == "solved", call.reason
        assert call.plan == expected and call.validated


def test_ups_own_path_is_cut_off_at_the_timeout() -> None:
    """UP's pyperplan ignores its timeout and UP's compilers take none; the call still ends at its timeout.

    Unbounded, this problem takes UP's path over a minute (its compilation alone about 60 s on this machine).
    """
    from egoagent.bench.planning import suite

    spec = suite()[6]
    call = plan(spec, PlannerConfig(name="up:pyperplan", timeout_s=1.0), prune=False)
    assert call.status == "timeout" and "time limit" in call.reason
    assert call.times["total"] < 15.0


def test_ups_own_path_reports_unsolvable_and_engine_errors() -> None:
    """Statuses come back from the server: an unsolvable task, and an engine's own failure with its message."""
    spec, _ = skill_problem("openObject")
    spec.init.discard(("openable", "fridge_1"))
    call = plan(spec, PlannerConfig(name="up:fast-downward", timeout_s=60))
    assert call.status == "unsolvable", call.reason
    call = plan(spec, PlannerConfig(name="up:pyperplan", timeout_s=60))  # UP's pyperplan fails on this goal
    assert call.status == "error" and "INTERNAL_ERROR" in call.reason and "is not an AND" in call.reason
