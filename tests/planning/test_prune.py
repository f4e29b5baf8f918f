"""Relevance pruning: what it drops, including objects named like predicates."""

from __future__ import annotations

from egoagent.planning.api import ProblemSpec
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.pddl import load_domain
from egoagent.planning.prune import prune


def test_a_dropped_object_named_like_a_predicate_drops_only_the_atoms_about_it() -> None:
    """An atom is dropped for the objects among its arguments, never for its predicate's name."""
    objs = {"loc_0": "location", "apple_1": "obj", "pickupable": "obj", "AppleType": "itemtype"}
    init = {
        ("atLocation", "loc_0"),
        ("objectType", "apple_1", "AppleType"),
        ("objectAtLocation", "apple_1", "loc_0"),
        ("pickupable", "apple_1"),
        ("pickupable", "pickupable"),
        ("objectAtLocation", "pickupable", "loc_0"),
    }
    spec = ProblemSpec("p", objs, init, "(exists (?o - obj) (and (objectType ?o AppleType) (holds ?o)))")
    small = prune(load_domain(DEFAULT_DOMAIN), spec)
    assert "pickupable" not in small.objects and "apple_1" in small.objects
    assert small.init == init - {("pickupable", "pickupable"), ("objectAtLocation", "pickupable", "loc_0")}


def test_pruned_exploration_problem_shares_the_exploration_domain_of_the_whole() -> None:
    """dispatch validates against the unpruned problem over the pruned problem's exploration domain."""
    from egoagent.bench.planning import suite
    from egoagent.planning.dispatch import DEFAULT_DOMAIN
    from egoagent.planning.explore import explore_problem, explore_task
    from egoagent.planning.pddl import load_domain
    from egoagent.planning.prune import prune

    dom = load_domain(DEFAULT_DOMAIN)
    for spec in [s for s in suite() if s.explore is not None]:
        pruned_dom = explore_problem(dom, prune(dom, spec))[0]
        whole_dom, whole, _ = explore_problem(dom, spec)
        assert pruned_dom.actions.keys() == whole_dom.actions.keys()
        assert pruned_dom.constants == whole_dom.constants
        assert explore_task(pruned_dom, spec) == whole


def test_every_pose_variant_adds_only_empty_locations_and_pruning_drops_them() -> None:
    """The benchmark's no-abstract-navigation problems: a location per pose of the grid, nothing else changed."""
    from egoagent.bench.planning import HEADINGS, SCENES, build_problem, with_every_pose
    from egoagent.planning.dispatch import DEFAULT_DOMAIN
    from egoagent.planning.pddl import load_domain
    from egoagent.planning.prune import prune
    from egoagent.sim.scenes import load_scene

    dom = load_domain(DEFAULT_DOMAIN)
    name = SCENES[0]
    spec = build_problem(name, 0.5)[0]
    poses = with_every_pose(spec, name)
    locations = [o for o, t in poses.objects.items() if t == "location"]
    assert len(locations) == len(load_scene(name).reachable) * HEADINGS
    assert poses.init == spec.init and poses.goal == spec.goal
    assert spec.objects.items() <= poses.objects.items()
    assert prune(dom, poses).objects == prune(dom, spec).objects
