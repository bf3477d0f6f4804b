"""Search nodes as Python objects, the variants' action selections and the root of a scene.

The compiled search keeps its nodes in arrays (planner.search.a_star); a result's path, the
oracle's nodes and `expand` come back as `Node` objects.
"""

from __future__ import annotations

from dataclasses import dataclass

from planner.prediction import Scene, lateral_manoeuvre_running
from planner.search.checks import snap
from planner.search.edges import ACTION_KINDS
from planner.search.pack import Sel

__all__ = ["ActionSelection", "BASELINE", "PASSIVE", "PROPOSED", "Node", "action_label", "make_root"]


@dataclass(frozen=True)
class ActionSelection:
    """Which actions a variant expands where (planner.search.edges's module docstring)."""

    name: str
    use_idm: bool
    idm_exclusion: bool
    velocity_targets: bool
    mobil_gating: bool
    lane_changes: bool = True

    def record(self) -> Sel:
        """The selection as compiled code reads it."""
        return Sel(
            int(self.use_idm),
            int(self.idm_exclusion),
            int(self.velocity_targets),
            int(self.mobil_gating),
            int(self.lane_changes),
        )


PROPOSED = ActionSelection(
    "proposed", use_idm=True, idm_exclusion=True, velocity_targets=True, mobil_gating=True
)
PASSIVE = ActionSelection(
    "passive", use_idm=True, idm_exclusion=False, velocity_targets=True, mobil_gating=False
)
BASELINE = ActionSelection(
    "baseline", use_idm=False, idm_exclusion=False, velocity_targets=False, mobil_gating=False
)


class Node:
    """x_k = [s, d, theta, kappa, v, a] at step k, plus lane bookkeeping and search data.

    theta: heading relative to the path [rad]; lane: band (offset) the manoeuvre started in;
    target: band aimed at; lc: a lateral manoeuvre (Pure Pursuit) is running; g: cost from the
    root; terms: the weighted terms of the edge into it (CostTerms order). States are snapped
    to 1e-9 (checks.snap) so that identical states compare equal exactly."""

    __slots__ = (
        "k",
        "s",
        "d",
        "theta",
        "kappa",
        "v",
        "a",
        "lane",
        "target",
        "lc",
        "parent",
        "action",
        "g",
        "terms",
    )

    def __init__(self, k, s, d, theta, kappa, v, a, lane, target, lc, parent, action, g, terms):
        self.k = k
        self.s = snap(s)
        self.d = snap(d)
        self.theta = snap(theta)
        self.kappa = snap(kappa)
        self.v = snap(v)
        self.a = snap(a)
        self.lane = lane
        self.target = target
        self.lc = lc
        self.parent = parent
        self.action = action
        self.g = g
        self.terms = terms

    def key(self) -> tuple:
        """Identity of the state for duplicate detection (identical states only)."""
        if self.lc:
            return (self.k, self.lane, self.target, self.s, self.v, self.a, self.d, self.theta, self.kappa)
        return (self.k, self.lane, self.s, self.v, self.a)

    def __repr__(self) -> str:
        return (
            f"Node(k={self.k} s={self.s:.2f} d={self.d:.2f} v={self.v:.2f} a={self.a:.2f} lane={self.lane}"
            f"{'->' + str(self.target) if self.lc else ''} {self.action} g={self.g:.3f})"
        )


_ZERO = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def action_label(code: int, targets) -> str:
    """The label of an action code (expand: kind * 16 + target index): "a=+1", "idm", "v_d",
    "v_0", "lc_left a=+0", "lc a=-1", "root"."""
    kind, i = divmod(int(code), 16)
    name = ACTION_KINDS[kind]
    if name in ("idm", "v_d", "v_0", "root"):
        return name
    a = f"a={targets[i]:+g}"
    return a if name == "accel" else f"{name} {a}"


def make_root(sc: Scene) -> Node:
    """Root node from the scene's ego state; off-centre by more than lane_center_snap_m (or
    heading off the path) means a running lateral manoeuvre towards the centre of the band the
    ego is in."""
    seg = sc.band_at(sc.lane0, sc.s0_m)
    dc = seg[2] if seg is not None else 0.0
    lc = lateral_manoeuvre_running(sc.d0_m, dc, sc.theta0_rad, sc.params)
    # The root keeps the ego's acceleration even beyond the range where the acceleration targets
    # pass the 1.9 rule (after the fallback's emergency braking at -8 m/s^2): its children are
    # selected as from the nearest acceleration inside it (edges.expand_node), but every edge
    # starts from the true value. Clamping the root instead (the plan starting with a jump into
    # the range) gave jerk spikes of 25-29 m/s^3 when a plan took over from emergency braking.
    # It is clamped to what the ego can physically do: from the fallback's emergency braking
    # (-max_decel) to the largest acceleration the 1.9 rule can reach. A root beyond it is a
    # glitch of the measured state (an acceleration of 216 m/s^2 after a reference-lane switch,
    # drt_onramp_5 x1.5 seed 2), and keeping it made the plan's trajectory explode.
    p = sc.params
    a_lo = -p.fallback.max_decel_mps2
    a_hi = max(p.accel_targets_mps2) + p.max_accel_change_mps2
    a0 = sc.a0_mps2
    a0 = a_lo if a0 < a_lo else (a_hi if a0 > a_hi else a0)
    if sc.v0_mps <= 0.0 and a0 < 0.0:  # at rest braking ends
        a0 = 0.0
    return Node(
        0,
        sc.s0_m,
        sc.d0_m,
        sc.theta0_rad,
        sc.kappa0_1pm,
        sc.v0_mps,
        a0,
        sc.lane0,
        sc.lane0,
        lc,
        None,
        "root",
        0.0,
        _ZERO,
    )
