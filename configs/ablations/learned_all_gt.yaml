# Ablation on learned perception: w/ all gt: segmentation and depth from the rendered frames (the network is not run) and the ground-truth goal
extends: ../default.yaml
agent:
  perception: learned       # the U-Net's class map and depth from RGB (egoagent/data/perception/unet.pt)
  episode_timeout_s: 120.0  # per-episode wall-clock cut-off (the paper: 10 min); perception costs ~40-80 ms a frame
  init_observation_steps: 500
  perception_gt: [segmentation, depth]   # only this preset is shown these ground-truth frames (egoagent.perception.views)
planner:
  timeout_s: 5.0            # per planning call, so a call started near the cut-off ends soon after it
eval:
  timeout_grace_s: 30.0
  gt_goal: true
