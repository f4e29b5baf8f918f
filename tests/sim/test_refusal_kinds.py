"""Every refusal the simulator and the fault injector can write has a kind in ``egoagent.sim.refusals``' table, and
what the agent is told of it (``told``) holds no id and no class."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from egoagent.sim import env, faults, world
from egoagent.sim.refusals import Refusal, kind_of, told

SAMPLE_ID = "Cabinet|+00.20|+02.02|-02.00"


def _messages() -> list[str]:
    """The messages the simulator's sources return or set, placeholders filled in."""
    out = []
    for mod in (world, env):
        src = Path(mod.__file__).read_text()
        for m in re.finditer(r'(?:return|err =) (f?)"([^"]+)"', src):
            text = re.sub(r"\{[^}]*\}", SAMPLE_ID, m.group(2))
            if " " in m.group(2):  # a sentence (not an id, a limit's name or "" for success)
                out.append(text)
    out += [t.format(id=SAMPLE_ID) for t in faults._INTERACTION_ERRORS.values()]
    out.append(faults.BLOCKED_ERROR)
    return out


MESSAGES = _messages()


def test_the_sources_have_messages_to_check() -> None:
    assert len(MESSAGES) >= 25  # world.py's rules, the mask rule, the fault injector's


@pytest.mark.parametrize("message", MESSAGES)
def test_every_refusal_has_a_kind(message: str) -> None:
    kind = kind_of(message)
    assert kind is not Refusal.REFUSED, message
    assert told(message) == kind.value and "|" not in kind.value and not re.search(r"[A-Z]", kind.value)


def test_kinds_read_as_the_simulator_means_them() -> None:
    assert kind_of(f"{SAMPLE_ID} is already open") is Refusal.ALREADY_OPEN
    assert kind_of(f"Apple cannot be placed in Cabinet ({SAMPLE_ID})") is Refusal.CANNOT_PLACE_THERE
    assert kind_of(f"{SAMPLE_ID} is closed: open it before putting an object in it") is Refusal.CLOSED
    assert kind_of("PutObject failed: Bad interact mask") is Refusal.BAD_INTERACT_MASK
    assert kind_of(f"{SAMPLE_ID} is beyond reach (2.10 m, reach 1.5 m)") is Refusal.OUT_OF_REACH
    assert kind_of("Agent must be holding a knife to slice") is Refusal.NEEDS_KNIFE
    assert kind_of("something new") is Refusal.REFUSED and told("") == ""
