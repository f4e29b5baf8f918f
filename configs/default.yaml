env:
  name: alfred
sim:
  max_steps: 1000
  max_failures: 10
  visibility_distance: 1.5
  faults:
    enabled: false
    rate: 0.05
    modes:
    - interaction_failed
    - move_blocked
    - object_moved
    - contents_changed
    - detection_missed
    seed: 0
  render: false
  render_noise: 0.0
planner:
  name: fast-downward
  timeout_s: 30.0
  validate_plans: true
  prune: true
  save_pddl_dir: null
agent:
  init_observation_steps: 0
  object_preference: true
  fault_recovery: true
  irreversible_after_goal_plan: true
  symbolic_planning: true
  anchor_types: null
  exploration_actions: null
  irreversible_actions: null
  look_around_at_start: true
  scan_horizons:
  - 30
  - 0
  frames_scan_horizons:
  - 45
  - 0
  frontier_spacing_m: 1.0
  max_anchors: 3
  max_iterations: 200
  episode_timeout_s: 300.0
  perception: oracle
  perception_gt: []
language:
  min_confidence: 0.5
  top_k: 3
  hypotheses: 8
  threads: 1
  rerank: false
  unknown_names: true
  revise_goal: true
  revise_after_steps: 200
eval:
  workers: 1
  out_dir: results
  gt_goal: false
  timeout_grace_s: 30.0
  backend: pool
  address: null
  ray_actors: 0
