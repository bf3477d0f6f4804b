"""The planners the paper's planner is compared with, written through the planner API
(planner.api): `frenetix` (TUM's Werling-style sampling planner, the optional `frenetix`
package) and `idm-mobil` (IDM + MOBIL, nuPlan's and interPlan's rule-based baseline). Both plan
on the graph planner's scene (planner.prediction) and fall back like it (planner.fallback).

`make_peer(name, params)` builds one with PlannerParams (planner.variants.make_planner calls it);
`planner.peers.frenetix_peer:make` and `planner.peers.idm_mobil:make` are the same as factories for
`--planner` / a suite's [[planners]] (their params: the peer's own parameter dataclass's fields).
"""

from __future__ import annotations

from typing import Any

from planner.params import PlannerParams

__all__ = ["make_peer"]


def make_peer(name: str, params: PlannerParams | None = None) -> Any:
    """The peer `name` (planner.names.PEERS); ImportError naming the missing package if frenetix
    is not installed (pip install gbmp[peers])."""
    if name == "idm-mobil":
        from planner.peers.idm_mobil import IdmMobilPlanner

        return IdmMobilPlanner(params)
    if name == "frenetix":
        from planner.peers.frenetix_peer import FrenetixPlanner

        return FrenetixPlanner(params)
    raise ValueError(f"unknown peer {name!r}; valid: frenetix, idm-mobil")
