# Ablation on learned perception: without symbolic planning: blind breadth-first search without relevance pruning, under the paper's per-episode cut-off of 10 minutes
extends: ../default.yaml
agent:
  perception: learned       # the U-Net's class map and depth from RGB (egoagent/data/perception/unet.pt)
  episode_timeout_s: 600.0  # the paper's per-episode cut-off, 10 min
  init_observation_steps: 500
  symbolic_planning: false
planner:
  timeout_s: 600.0          # one blind search may run until the episode is cut off
  prune: false
eval:
  timeout_grace_s: 30.0
