"""The one breadth-first search: order, ties, limits, several sources."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from egoagent import graphs

# A diamond with a tail: a -> b, c; b -> d; c -> d; d -> e. Two shortest paths to d; b is listed first.
EDGES = {"a": [("ab", "b"), ("ac", "c")], "b": [("bd", "d")], "c": [("cd", "d")], "d": [("de", "e")], "e": []}


def moves(n: str) -> list[tuple[str, str]]:
    return EDGES[n]


def test_walk_is_breadth_first_with_the_first_parent() -> None:
    got = list(graphs.walk("a", moves))
    assert got == [
        ("a", 0, None, None),
        ("b", 1, "a", "ab"),
        ("c", 1, "a", "ac"),
        ("d", 2, "b", "bd"),
        ("e", 3, "d", "de"),
    ]


def test_a_limit_stops_expanding_at_that_depth() -> None:
    assert [n for n, *_ in graphs.walk("a", moves, limit=1)] == ["a", "b", "c"]
    assert [n for n, *_ in graphs.walk("a", moves, limit=0)] == ["a"]


def test_path_takes_the_neighbour_order_as_the_tie_break() -> None:
    assert graphs.path("a", moves, lambda n: n == "e") == ["ab", "bd", "de"]
    assert graphs.path_and_end("a", moves, lambda n: n in ("c", "d")) == (["ac"], "c")
    assert graphs.path("a", moves, lambda n: n == "a") == []
    assert graphs.path("b", moves, lambda n: n == "c") is None


def test_distances_from_several_sources_are_to_the_nearest() -> None:
    line = {i: [i - 1, i + 1] for i in range(10)}
    d = graphs.distances([0, 9], lambda i: [j for j in line[i] if 0 <= j < 10])
    assert d == {i: min(i, 9 - i) for i in range(10)}
    assert list(d)[:2] == [0, 9]  # the sources first, in the order given


@settings(max_examples=60, deadline=None)
@given(st.sets(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=40))
def test_grid_distances_are_the_shortest_paths(walls: set[tuple[int, int]]) -> None:
    """On a grid with walls, the path to each cell is as long as its distance, and each step moves to a neighbour."""
    free = ({(x, y) for x in range(8) for y in range(8)} - walls) | {(0, 0)}  # the start is never a wall

    def near(c: tuple[int, int]) -> list[tuple[int, int]]:
        return [
            n for n in ((c[0] + 1, c[1]), (c[0] - 1, c[1]), (c[0], c[1] + 1), (c[0], c[1] - 1)) if n in free
        ]

    def labelled(c: tuple[int, int]) -> list[tuple[tuple[int, int], tuple[int, int]]]:
        return [(n, n) for n in near(c)]

    dist = graphs.distances([(0, 0)], near)
    for target, d in dist.items():
        p = graphs.path((0, 0), labelled, lambda c, t=target: c == t)
        assert p is not None and len(p) == d
        here = (0, 0)
        for step in p:
            assert step in near(here)
            here = step
        assert here == target
    unreachable = next((c for c in free if c not in dist), None)
    if unreachable is not None:
        assert graphs.path((0, 0), labelled, lambda c: c == unreachable) is None
