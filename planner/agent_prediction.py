"""Predictions of the other vehicles, mapped into the ego's path coordinates once per cycle:
the agents' rows of the scene's occupancy table (planner.prediction.build_scene).

Every agent drives along its own path (`Agent.path`) with one of a set of accelerations:
a = 0 (constant velocity) and a = +-accel_uncertainty (the bounds of the simulation's uniform
random acceleration), held for accel_uncertainty_duration_s and then constant speed, clamped
at v >= 0:

    u_p(t) = u_0 + v t + a_p t^2 / 2   (t <= t_a = min(duration, stop time); later constant speed)

Why a duration: a leader braking at -1 m/s^2 for the whole 10 s horizon (about 17 standard
deviations of the simulation's i.i.d. random acceleration) forces the ego down to a crawl
behind every car. Safety beyond that time comes from the terminal check of every node
(expansion._can_stop: the ego can still stop if the leader keeps braking at accel_uncertainty).

Each predicted box (length, width, heading) is mapped to the ego's Frenet frame: centre (s, d),
relative heading phi, projected half extents

    sh = L/2 |cos phi| + W/2 |sin phi|,   dh = L/2 |sin phi| + W/2 |cos phi|.

The agent occupies lane band b at fine time index j when |d - d_b| < dh + W_ego/2 + lat_margin.
One `Entry` per (band, j, agent) holds the union over its predictions: the smallest rear
(worst case for the ego behind it: rear_m, v_lo_mps) and the largest front (worst case for the
ego ahead of it: front_m, v_hi_mps).

Right of way (`Agent.ego_must_yield`):
- agent yields (False): samples that cross the ego's lanes non-aligned, and that the agent was
  not already in at t = 0, are dropped (the agent waits before the conflict); aligned samples
  (it drives in one of the ego's lanes) are kept as obstacles, except for an agent that waits
  (v < waiting_speed_mps, not in the ego's lanes at t = 0): its a = +accel_uncertainty
  prediction merging into the lane ahead of the ego made the ego wait "a few seconds" in every
  cycle for a car that itself waited for the ego (stalls inside junctions). "In the ego's lanes"
  is its box itself here, without lat_margin_m: where a waiting car stands is known. A car at
  its internal stop where its turn merges into the ego's, 0.3 m beside the ego's lane and
  waiting for the ego (whose tail SUMO had on a foe lane of that stop), was inside the margin:
  kept with all its predictions it blocked the ego, and both stood for 67 s (drt_leftturn_1
  x1.5 s2).
- an agent that should yield but, at constant speed, enters the ego's lanes (crossing them) so
  soon that staying out would take more than yield_decel_max_mps2 (`_cannot_yield`) keeps its
  crossing samples as obstacles (it will not wait), without the conflict zone of one the ego
  must yield to (the ego may still pass before it where it has the room), where the ego can
  stop before that crossing at terminal_decel_mps2 (`_ego_can_stop_before`).
- ego yields (True): in addition to the physical boxes the conflict zone [s_in, s_out] (the
  part of the ego path its boxes cover where it enters the ego's lanes) is blocked in every
  band it enters, from yield_buffer_s before its earliest predicted entry until yield_buffer_s after its
  latest predicted exit (or the horizon). Not applied if the ego's front is already past s_in.
- agent yields (False) and merges into the ego's band (lane0; it overlaps it later, not at t = 0,
  and is not rear traffic): it changes lanes only into a gap MOBIL calls safe for its new
  follower, the ego (the IDM deceleration of the ego behind it at t = 0, from the agent's rear,
  within mobil.b_safe; `_merge_unsafe`); otherwise its samples in that band are dropped (it waits
  for the ego to pass). The ego's own lane changes pass the same test. Without it a car at the
  end of an on-ramp's acceleration lane, braking to wait there, was predicted (at +1 m/s^2) to
  cut in 7 m ahead of the ego at 27 m/s: no plan, emergency braking on the main road
  (a10kw_onramp_3/4); one beside the ego, standing, blocked it for good. One that waits
  (slower than waiting_speed_mps) beside the ego changes lanes only once it moves: its
  samples in the ego's band are dropped as well.
Rear traffic: an agent in a band behind the ego at t = 0 (aligned, front behind the ego's rear;
or waiting across the ego's lanes, front behind the middle of the ego; not one the ego must
yield to), or one not in the ego's bands at t = 0 whose first samples in
them lie wholly behind the ego's rear at t = 0 (it joins behind the ego), is flagged `rear`:
it is that vehicle's duty to keep its distance, so it only counts as an obstacle once it is
ahead of the ego (see expansion), except in the target band of a lane change (the ego must not
cut in).

The per-agent geometry is compiled (planner/scene_kernel.py: agent_bands).
"""

from __future__ import annotations

import math

import numpy as np

from planner import scene_kernel as _sk
from planner.models.idm import idm_acceleration
from planner.occupancy import CONFLICT, VEHICLE

__all__ = ["add_agent", "junction_chains", "predict_along_path"]


def predict_along_path(
    u0: float, v0: float, accels: tuple[float, ...], t: np.ndarray, duration_s: float = math.inf
) -> tuple[np.ndarray, np.ndarray]:
    """Arc length u [m] and speed v [m/s] along the agent's path, shape (len(accels), len(t)):
    constant acceleration a_p for duration_s, then constant speed, clamped at standstill
    (scene_kernel.predict_along_path)."""
    return _sk.predict_along_path(
        float(u0), float(v0), np.asarray(accels, dtype=np.float64), np.ascontiguousarray(t, dtype=np.float64),
        float(duration_s),
    )


def add_agent(agent, p, t, table, s0, ego_rear0, half_ego, compiled_args, merge_ref, chains) -> None:
    """The rows of one agent: per band one VEHICLE Entry per fine index it occupies, and its
    conflict zone (module docstring; the geometry: scene_kernel.agent_bands). merge_ref:
    (index of the ego's band, ego speed, desired speed) for `_merge_unsafe`; chains: the
    junction chains ahead (`junction_chains`) for `_conflict_zone`."""
    must_yield = bool(agent.ego_must_yield)
    geometry = _agent_bands(agent, t, half_ego, compiled_args, must_yield)
    if not must_yield and not geometry[7] and _cannot_yield(agent, geometry[2], geometry[4], t, p):
        kept = _agent_bands(agent, t, half_ego, compiled_args, True)
        if _ego_can_stop_before(kept[0], kept[1], s0, merge_ref[1], p):
            must_yield = True
            geometry = kept
    M, V, any_ov, hit, aligned, rear, front, in_at_start = geometry
    # behind the ego at t = 0 (aligned): rear traffic in every band, also one it merges
    # into behind the ego (its duty to keep the distance; a lane change into that band
    # still checks it). Only in the band it drove in at t = 0 made a car approaching in
    # the next lane, predicted at constant speed through the ego waiting at a red light,
    # a "collision" at rest: no_solution from 40 m before the light.
    # Also one waiting across the ego's lanes (not aligned, slower than waiting_speed_mps) with
    # its front behind the middle of the ego: a car standing behind-right of the ego in a
    # junction's other lane, 0.65 rad off, reached along s beside the ego's rear at 4 m to its
    # side, a "collision" at t = 0 in every plan (no_solution for 110 s; the cars around waited
    # for the ego: helsinki_roundabout_6 s2). One that moves stays an obstacle: taken as rear
    # traffic, a car merging at 11 m/s from behind-left across the ego's lane was not checked
    # and the ego changed lanes into it (a10kw_roundabout_4 x1.5 s1)
    front0, along = float(front[0, 0]), bool(aligned[0, 0])
    waits_across = not along and agent.v_mps < p.waiting_speed_mps
    is_rear = (not must_yield) and (
        (along and front0 < ego_rear0) or (waits_across and front0 < 0.5 * (ego_rear0 + s0))
    )
    # one that joins the ego's lanes later, behind the ego's rear now (from a side road or a
    # junction the ego has passed), follows the ego as well: predicted at +accel_uncertainty
    # it caught up with every plan that slowed down for a junction ahead (no_solution and
    # braking fallbacks for 3 s at 11 m/s, a10kw_junction_1 x1.5 s1 at 27.7 s, 2026-12-20)
    is_rear = is_rear or (not must_yield and not in_at_start and _joins_behind(M, V, ego_rear0))
    b0 = merge_ref[0]
    # it merges: beside the ego at t = 0, in the ego's band only later
    merging = not must_yield and in_at_start and not is_rear and not M[b0, 0] and bool(M[b0].any())
    if merging and (agent.v_mps < p.waiting_speed_mps or _merge_unsafe(agent, rear, s0, merge_ref, p)):
        # it waits for the ego to pass (module docstring): into a gap MOBIL calls unsafe, or
        # waiting (slower than waiting_speed_mps), it changes lanes only once it moves. Its
        # +accel_uncertainty merge 2 m ahead of the ego at rest made every plan wait for it,
        # in every cycle, while it waited for the ego: both stood for 100 s in a two-lane ring
        # (rb2lane_roundabout_1 x1.5 s1)
        M[b0] = False
    bb, jj = np.nonzero(M)  # band-major: uids in band order, then time
    if p.follower_never_leader and is_rear and _joins_behind(M[b0 : b0 + 1], V[b0 : b0 + 1], ego_rear0):
        # a follower in the ego's band: there it cannot get ahead of the ego, which it has to
        # pass to do so; predicted at constant speed (or +accel_uncertainty) through an ego that
        # waits, it was a "leader" the ego collided with at rest (no_solution while standing at
        # a junction's entry, bs3d_junction_2 s1: 102 fallback cycles); its first sample in the
        # ego's band lies wholly behind the ego's rear at t = 0
        own = bb == b0
        table.add_rows(bb[own], jj[own], V[bb[own], :, jj[own]].T, 2, VEHICLE, agent.id)
        bb, jj = bb[~own], jj[~own]
    table.add_rows(bb, jj, V[bb, :, jj].T, int(is_rear), VEHICLE, agent.id)
    if agent.ego_must_yield and not in_at_start and any_ov.any():
        zone = _conflict_zone(agent, p, any_ov, aligned, rear, front, s0, len(t), chains)
        if zone is not None:
            z_lo, z_hi, j0, j1 = zone
            bands_hit = np.flatnonzero(hit)
            vals = (z_lo, z_hi, 0.0, 0.0, z_lo, z_hi, 0.0)
            table.add_shared(bands_hit, np.arange(j0, j1 + 1), vals, False, CONFLICT, agent.id)


def _cannot_yield(agent, any_ov, aligned, t, p) -> bool:
    """An agent that should yield to the ego crosses its lanes, at constant speed, so soon that
    staying out of them would take a deceleration beyond PlannerParams.yield_decel_max_mps2:
    v / (2 t_in), with t_in the time of its first nominal sample in the ego's bands, which must
    be a crossing one (not aligned: an aligned merge is `_merge_unsafe`'s)."""
    if not p.yield_decel_max_mps2 < math.inf or agent.v_mps <= 0.0:
        return False
    cols = np.flatnonzero(any_ov[0])
    if len(cols) == 0 or aligned[0, cols[0]]:
        return False
    t_in = float(t[cols[0]])
    return t_in > 0.0 and agent.v_mps / (2.0 * t_in) > p.yield_decel_max_mps2


def _ego_can_stop_before(M: np.ndarray, V: np.ndarray, s0: float, v_ego: float, p) -> bool:
    """The ego can stop before the agent's first sample in its bands (its worst-case rear there,
    less the front gap) at terminal_decel_mps2: only then is the agent's crossing kept as an
    obstacle (`_cannot_yield`). Where the ego cannot, the agent is left to yield: kept, a car
    entering a motorway from a ramp at 25 m/s left the ego at 28 m/s no plan (no_solution and
    braking at 4 m/s^2, a10kw_onramp_3 x1.5 s2)."""
    cols = np.flatnonzero(M.any(axis=0))
    if len(cols) == 0:
        return False
    j = int(cols[0])
    room = float(V[M[:, j], 0, j].min()) - s0 - p.gap_front_m
    return room > 0.0 and v_ego * v_ego <= 2.0 * p.terminal_decel_mps2 * room


def _joins_behind(M: np.ndarray, V: np.ndarray, ego_rear0: float) -> bool:
    """The agent's first samples in the ego's bands (the earliest fine index where it is in any)
    lie wholly behind the ego's rear at t = 0 (worst-case front): it enters the ego's path
    behind the ego, which moves only forward."""
    cols = np.flatnonzero(M.any(axis=0))
    if len(cols) == 0:
        return False
    j = int(cols[0])
    return float(V[M[:, j], 1, j].max()) < ego_rear0


def _merge_unsafe(agent, rear, s0, merge_ref, p) -> bool:
    """The merging agent's gap is one MOBIL's safety criterion rejects for the ego as its new
    follower: IDM deceleration of the ego behind the agent's rear at t = 0 (nominal prediction)
    beyond mobil.b_safe_mps2 (module docstring)."""
    _, v_ego, v_des = merge_ref
    gap = float(rear[0, 0]) - s0
    return idm_acceleration(v_ego, v_des, gap, max(agent.v_mps, 0.0), p.idm) < -p.mobil.b_safe_mps2


def _agent_bands(agent, t, half_ego, compiled_args, must_yield):
    """scene_kernel.agent_bands of one agent (its docstring has the outputs), the ego yielding
    to it or not (must_yield)."""
    x, y, u, dx, dy = _sk.path_prep(
        np.ascontiguousarray(agent.path.x, dtype=np.float64),
        np.ascontiguousarray(agent.path.y, dtype=np.float64),
    )
    if len(x) < 2:
        raise ValueError(f"agent {agent.id!r}: its path needs at least 2 distinct vertices")
    acc, duration, tables, aligned_rad, waiting_mps, red_wait, lat_margin = compiled_args  # once per scene
    return _sk.agent_bands(
        x, y, u, dx, dy, np.arctan2(dy, dx), float(agent.x_m), float(agent.y_m), float(max(agent.v_mps, 0.0)),
        float(agent.length_m), float(agent.width_m), acc, t, duration, *tables,
        float(half_ego), aligned_rad, bool(must_yield), bool(agent.v_mps < waiting_mps),
        _stop_at(agent, red_wait),
        float(lat_margin),
        float(agent.heading_rad),
    )


def _stop_at(agent, red_wait) -> float:
    """How far ahead an agent is predicted to stop: at its red light (Agent.stop_m) when it
    creeps up to it, slower than red_wait[0] within red_wait[1] of the line (a car that waits
    there would otherwise be predicted at +accel_uncertainty into the junction, and an ego with
    the right of way waited for it); inf otherwise. Moving agents keep their predictions: the
    light may turn before they get there."""
    speed, dist = red_wait
    return float(agent.stop_m) if agent.v_mps < speed and agent.stop_m < dist else math.inf


def _first_crossing(cross: np.ndarray) -> np.ndarray:
    """Per prediction (row), only the first run of fine samples where the agent crosses the
    ego's lanes: a path that crosses the ego's path twice (at a junction ahead where the ego must
    yield, then, after driving back along the oncoming lane, at the junction the ego is in) made
    one zone of both, 42 m from 1 m ahead of the ego to the far junction, and the ego stood 60 s
    inside the near junction for a car queued behind those waiting for it (bs3d_junction_4 x1.5
    seed 2). The second crossing is another conflict: its boxes stay physical obstacles."""
    out = np.zeros_like(cross)
    for k in range(cross.shape[0]):
        idx = np.flatnonzero(cross[k])
        if len(idx) == 0:
            continue
        gaps = np.flatnonzero(np.diff(idx) > 1)
        end = idx[gaps[0]] if len(gaps) else idx[-1]
        out[k, idx[0] : end + 1] = True
    return out


def junction_chains(junctions, s0: float, link_min_m: float) -> tuple[tuple[float, float, float], ...]:
    """The junctions ahead of the ego's front s0 (JunctionInfo, path coordinates) chained where
    the road between two is shorter than link_min_m (the ego cannot stand between them):
    (entry of the first, exit of the first, exit of the last) per chain of two or more."""
    ahead = sorted((j.s_entry_m, j.s_exit_m) for j in junctions if j.s_exit_m > s0)
    chains: list[list[float]] = []
    for lo, hi in ahead:
        if chains and lo - chains[-1][2] < link_min_m:
            chains[-1][2] = max(chains[-1][2], hi)
            chains[-1][3] += 1
        else:
            chains.append([lo, hi, hi, 1])
    return tuple((c[0], c[1], c[2]) for c in chains if c[3] > 1)


def _conflict_zone(agent, p, any_ov, aligned, rear, front, s0, n_fine, chains):
    """(z_lo, z_hi, j0, j1): the zone [z_lo, z_hi] the (right-of-way) agent enters, blocked from
    fine index j0 to j1 in the bands it enters (module docstring), or None. A zone in a later
    junction of a chain (`junction_chains`) the ego has not entered starts at the chain's entry:
    the ego waits before the first junction. Waiting at the zone, 3 m beyond a junction it
    turned left in, it stood across that junction's main road: the main road's traffic, which
    it yields to there, had no way past it, and the ego no plan (kotka_leftturn_2, every run)."""
    P = any_ov.shape[0]
    j_in = [int(np.argmax(any_ov[k])) if any_ov[k].any() else None for k in range(P)]
    entered = [k for k in range(P) if j_in[k] is not None]
    if not entered:
        return None
    k_fast = min(entered, key=lambda k: j_in[k])
    jf = j_in[k_fast]
    if bool(aligned[k_fast, jf]):  # merging into the ego's lane: the first car length after entry
        z_lo = min(float(rear[k, j_in[k]]) for k in entered)
        z_hi = max(float(front[k, j_in[k]]) for k in entered) + agent.length_m
    else:  # crossing: what its boxes cover while crossing non-aligned, up to one car length past entry
        m = _first_crossing(any_ov & ~aligned)
        z_lo = float(rear[m].min())
        lim = max(float(front[k, j_in[k]]) for k in entered) + agent.length_m
        z_hi = min(float(front[m].max()), lim)
    for c_in, first_out, c_out in chains:
        if first_out < z_lo <= c_out and s0 < c_in:
            z_lo = c_in
            break
    if s0 > z_lo - 0.5:
        return None  # the ego is already at / in the zone: only the physical boxes count
    # the zone starts beyond the ego's standstill gap: an ego that has stopped close to it may
    # always keep standing (a zone within gap_front_m made standing still a "collision",
    # no_solution at rest, fallbacks in every cycle at roundabout entries)
    z_lo = max(z_lo, s0 + p.gap_front_m + 0.05)
    if z_hi <= z_lo:
        return None
    j_exit = 0
    for k in entered:
        inside = any_ov[k] & (rear[k] <= z_hi) & (front[k] >= z_lo)
        idx = np.nonzero(inside)[0]
        if len(idx) == 0:
            continue
        last = int(idx.max())
        j_exit = max(j_exit, n_fine - 1 if last >= n_fine - 1 else last)
    nb = int(round(p.yield_buffer_s / p.collision_check_step_s))
    j0 = max(0, jf - nb)
    j1 = min(n_fine - 1, j_exit + nb)
    return z_lo, z_hi, j0, j1
