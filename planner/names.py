"""The names of the built-in planners (leaf module: suites and the CLI check names without
importing the planners themselves).

PAPER_VARIANTS are the paper's graph-search variants (planner.variants), PEERS the planners it is
compared with through the same API (planner.peers), SUMO_VARIANT the run without a planner (SUMO's
own driver models drive the ego).
"""

PAPER_VARIANTS: tuple[str, ...] = ("proposed", "proposed-h0", "passive", "baseline")
PEERS: tuple[str, ...] = ("frenetix", "idm-mobil")
BUILTIN_PLANNERS: tuple[str, ...] = (*PAPER_VARIANTS, *PEERS)
SUMO_VARIANT = "sumo"
