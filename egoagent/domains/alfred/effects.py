"""ALFRED's effect checks: after a state-changing skill, is its main effect seen in what the agent now perceives?

An appliance that ran without effect (a sink whose faucet does not wet it, say) is distrusted from then on (its
``heater``/``cooler``/``cleaner`` fact is left out of later problems), so the next plan uses another one.
"""

from __future__ import annotations

from egoagent.agent.domain import MissedEffect
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import BuiltProblem
from egoagent.planning.api import Atom

# Plan step -> (the object-state flag it sets, the appliance fact to distrust when it does not).
EFFECTS: dict[str, tuple[str, str | None]] = {
    "heatobject": ("is_hot", "heater"),
    "coolobject": ("is_cool", "cooler"),
    "cleanobject": ("is_clean", "cleaner"),
    "sliceobject": ("is_sliced", None),
    "toggleon": ("is_toggled", None),
}


PICKUPS = frozenset({"pickupobject", "pickupobjectfrom", "pickupobjectfromobject"})


def check_effect(step: Atom, bp: BuiltProblem, ms: MentalState) -> MissedEffect | None:
    if step[0].lower() in PICKUPS:
        # seen through frames, what shows in the hand may say the thing picked up is not the one planned with (a
        # blob of the wrong class was taken for it): the rest of the plan would carry the wrong thing
        picked = bp.objects.get(step[2])
        if picked is not None and ms.held is not None and ms.held != picked.object_id:
            return MissedEffect(f"{' '.join(step)} ran but the agent holds {ms.held}", frozenset())
        return None
    flag = EFFECTS.get(step[0].lower())
    if flag is None:
        return None
    obj = bp.objects.get(step[2])
    belief = ms.objects.get(obj.object_id) if obj else None
    if belief is None or getattr(belief.state, flag[0]):
        return None
    distrust: frozenset[Atom] = frozenset()
    if flag[1] is not None and len(step) > 3:
        distrust = frozenset({(flag[1], step[3])})
    return MissedEffect(f"{' '.join(step)} ran but {step[2]} is not {flag[0].removeprefix('is_')}", distrust)
