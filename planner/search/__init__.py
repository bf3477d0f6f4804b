"""The behavior planner's search: A* over the graph of multi-model branching, written once in a
numba-compilable style (planner.jit: plain Python where numba is missing or disabled).

    a_star.py      A* (incumbent pruning, duplicate merging, tie-breaks (f, g, counter))
    checks.py      the occupancy queries and checks of an expansion (overlap, leader, terminal, MOBIL)
    edges.py       the expansion of one node: every edge model, the action selection
    heuristics.py  h_all (the paper's sum of per-term minimal costs) and why each bound holds
    pack.py        a Scene as arrays, the parameter and work records
    nodes.py       Node, ActionSelection (PROPOSED, PASSIVE, BASELINE), make_root
    oracle.py      the exhaustive cost-to-go over the same expansion (the tests' reference)
"""

from planner.search.a_star import Heuristic, SearchResult, astar, expand, h_all, h_zero, is_goal, path_of
from planner.search.nodes import BASELINE, PASSIVE, PROPOSED, ActionSelection, Node, make_root
from planner.search.oracle import Exhaustive, exhaustive, exhaustive_cost_to_go
from planner.search.pack import pack, terminal_check

__all__ = [
    "BASELINE",
    "PASSIVE",
    "PROPOSED",
    "ActionSelection",
    "Exhaustive",
    "Heuristic",
    "Node",
    "SearchResult",
    "astar",
    "exhaustive",
    "exhaustive_cost_to_go",
    "expand",
    "h_all",
    "h_zero",
    "is_goal",
    "make_root",
    "pack",
    "path_of",
    "terminal_check",
]
