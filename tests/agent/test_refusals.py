"""A skill's refusal through the generic loop (the corridor world of ``corridor.py``): the loop explores for what
the refusal names before it makes the same plan again, and with nothing left to try ends as ``skill_refused`` with
the skill's reason, not as ``other``."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest

from egoagent.agent.domain import (
    NOT_IN_VIEW,
    REFUSAL_KINDS,
    Anchor,
    RefusalAnswer,
    SkillRefusal,
)
from egoagent.agent.episode import build_trace, make_planner
from egoagent.agent.ier import EgocentricAgent
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from tests.agent.corridor import Act, Built, CorridorDomain, CorridorEnv, CorridorMS, CorridorTask, cname


class PanelDomain(CorridorDomain):
    """A lamp's switch panel is one cell right of the lamp: the switch skill refuses (not in view) until the agent
    has stood there. ``answer``: whether the domain offers that cell for the refusal."""

    def __init__(self, answer: bool = True) -> None:
        super().__init__()
        self.answer = answer
        self.asked: list[SkillRefusal] = []

    def expand(self, step: Any, bp: Built, ms: CorridorMS) -> Iterator[Act]:
        if step[0].lower() == "switchon" and ms.lamps[step[2]] + 1 not in ms.visited:
            raise SkillRefusal(NOT_IN_VIEW, f"the switch panel of {step[2]} is not in view", step[2])
        yield from super().expand(step, bp, ms)

    def on_refusal(
        self, ms: CorridorMS, stage: str, refusal: SkillRefusal, bp: Built, given_up: frozenset[str]
    ) -> RefusalAnswer:
        self.asked.append(refusal)
        panel = ms.lamps[refusal.about or ""] + 1
        if not self.answer or cname(panel) in given_up or panel not in ms.cells:
            return RefusalAnswer()
        return RefusalAnswer(anchors=(Anchor(cname(panel), "location", cname(panel), panel),))


def run(domain: CorridorDomain, task: CorridorTask) -> dict:
    cfg = load_config(None, ["planner.name=pyperplan"])
    env = CorridorEnv()
    agent = EgocentricAgent(env, domain, make_planner(cfg, domain), cfg)  # type: ignore[arg-type]
    out = agent.run(task)
    doc = build_trace(task, cfg, None, out, env, 0.0)  # type: ignore[arg-type]
    assert validation_errors(doc) == []
    return doc


def test_the_agent_explores_for_what_a_refusal_names_and_succeeds() -> None:
    domain = PanelDomain()
    doc = run(domain, CorridorTask(lamps={"a": 3, "b": 6}, order=("a",), start=2))
    r = doc["result"]
    assert r["success"], r["reason"]
    assert [x.kind for x in domain.asked] == [NOT_IN_VIEW]
    assert r["refusals"][0]["anchors"] == ["c4"] and r["refusals"][0]["about"] == "a"
    refused = [s for s in doc["steps"] if s.get("refusal")]
    assert refused and refused[0]["refusal"] == {"kind": NOT_IN_VIEW, "about": "a"}


def test_with_nothing_left_to_try_the_episode_ends_as_skill_refused_with_the_skills_reason() -> None:
    domain = PanelDomain(answer=False)
    doc = run(domain, CorridorTask(lamps={"a": 3, "b": 6}, order=("a",), start=2))
    r = doc["result"]
    assert not r["success"]
    assert r["failure_mode"] == "skill_refused"
    assert r["reason"].startswith("the switch panel of a is not in view (not_in_view)")


def test_a_domain_without_on_refusal_ends_as_skill_refused_too() -> None:
    class Plain(PanelDomain):
        on_refusal = None  # type: ignore[assignment]

    doc = run(Plain(), CorridorTask(lamps={"a": 3, "b": 6}, order=("a",), start=2))
    assert doc["result"]["failure_mode"] == "skill_refused"


def test_a_refusal_kind_must_be_one_the_loop_knows() -> None:
    assert set(REFUSAL_KINDS) == {"needs_free_cell_near", "no_known_path", "not_in_view", "blocked_approach"}
    with pytest.raises(ValueError, match="unknown refusal kind"):
        SkillRefusal("tired", "the skill is tired")
