"""Oracle perception: the simulator's ground-truth object lists as detections (ids included; no rendering)."""

from __future__ import annotations

from egoagent.perception.api import Detection, Percept
from egoagent.sim.api import Observation
from egoagent.sim.geometry import cell


class OraclePerception:
    """Each visible thing with its box as mask and its simulator id; the free floor the simulator reports."""

    mode = "oracle"

    def perceive(self, obs: Observation) -> Percept:
        dets = [
            Detection(
                cls=v.object_type,
                mask=v.mask(),
                score=1.0,
                position=None,
                distance=v.distance,
                pixels=int((v.bbox[2] - v.bbox[0]) * (v.bbox[3] - v.bbox[1])),
                object_id=v.object_id,
            )
            for v in obs.objects
        ]
        return Percept(obs.pose, dets, frozenset(cell(x, z) for x, z in obs.navigable))
