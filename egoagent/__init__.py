"""egoagent: egocentric planning for embodied agents (Liu, Palacios, Muise; NeurIPS 2023).

Packages, one concern each; data flows one way through them:
  sim/        the household simulator (ALFRED floor plans and rules) and the Environment API
  planning/   the PDDL domain, problem writing with tarski, dispatch to planners through unified-planning
  agent/      mental state, semantic spatial graph, skills, and the Iterative Exploration Replanning loop
  language/   free-form task description -> goal
  evaluation/ suites, ALFRED's metrics, batch runs and reports
  cli/        the `egoagent` command
"""

__version__ = "0.1.0"
