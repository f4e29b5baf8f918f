"""Agent settings: the paper's options (each an ablation switch) and the exploration model (anchor types and
exploration actions; unset, each domain's own)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator


class AgentConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    init_observation_steps: int = Field(
        0, ge=0, description="random exploration steps before planning (paper: 500)"
    )
    object_preference: bool = Field(
        True, description="rank unvisited anchors by objects of interest seen near them"
    )
    fault_recovery: bool = Field(True, description="replan after a failed action instead of giving up")
    irreversible_after_goal_plan: bool = Field(
        True, description="slice/heat/cool/clean only inside a plan projected to reach the goal"
    )
    symbolic_planning: bool = Field(
        True, description="false: blind breadth-first search instead of the planner"
    )
    anchor_types: list[str] | None = Field(
        None,
        description="kinds of anchor offered to exploration (null: the domain's own; ALFRED: location, "
        "receptacle)",
    )
    exploration_actions: dict[str, str] | None = Field(
        None,
        description="exploration action -> its parameter that takes the anchor (null: the domain's own; ALFRED: "
        "move: ?to, openObject: ?r)",
    )
    irreversible_actions: list[str] | None = Field(
        None,
        description="actions kept out of exploration plans (null: the domain's own; ALFRED: sliceObject, "
        "heatObject, coolObject, cleanObject)",
    )
    look_around_at_start: bool = Field(True, description="turn full circle before the first plan")
    scan_horizons: list[int] = Field(
        default_factory=lambda: [30, 0],
        description="camera horizons of the look-around at a new frontier cell",
    )
    frames_scan_horizons: list[int] = Field(
        default_factory=lambda: [45, 0],
        description="the same when perceiving through frames (gt-frames, learned): at 45 degrees down the "
        "60-degree camera sees the floor from 0.42 m and what stands within reach below its level",
    )
    frontier_spacing_m: float = Field(
        1.0, gt=0, description="a frontier cell is this far from every visited cell"
    )
    max_anchors: int = Field(3, ge=1, description="unvisited anchors offered to one exploration problem")
    max_iterations: int = Field(200, ge=1, description="planning iterations before the agent gives up")
    episode_timeout_s: float = Field(300.0, gt=0, description="wall-clock cut-off for one episode")
    perception: str = Field(
        "oracle",
        description="how the agent perceives: oracle (the simulator's ground-truth lists, fastest), gt-frames "
        "(detections from the rendered instance and depth frames, tracked by the agent; no simulator ids) or "
        "learned (the same detections from a trained network's class map and depth, from RGB alone)",
    )

    perception_gt: list[str] = Field(
        default_factory=list,
        description="with perception=learned, the network outputs taken from the rendered ground-truth frames "
        "instead: segmentation, depth (the paper's w/ gt segmentation and w/ gt depth ablations)",
    )

    @field_validator("perception_gt")
    @classmethod
    def _known_gt_outputs(cls, v: list[str]) -> list[str]:
        # egoagent.perception.learned.perception.GT_OUTPUTS
        bad = [x for x in v if x not in ("segmentation", "depth")]
        if bad:
            raise ValueError(f"unknown ground-truth output {', '.join(bad)}; use segmentation or depth")
        return v
