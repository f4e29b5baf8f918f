# Ablation: without object preference in exploration
extends: ../default.yaml
agent:
  episode_timeout_s: 15.0   # per-episode wall-clock cut-off (the paper: 10 min); keeps `make ablations` near 1 h on 2 cores
  init_observation_steps: 500
  object_preference: false
planner:
  timeout_s: 5.0            # per planning call, so a call started near the cut-off ends soon after it
eval:
  timeout_grace_s: 10.0
