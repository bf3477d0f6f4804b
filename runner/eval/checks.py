"""nuPlan-style closed-loop checks, pure functions of a recorded ego trace (steps CSV).

Comfort bounds are nuPlan's `ego_is_comfortable` limits (longitudinal acceleration in
[-4.05, 2.40] m/s^2, |lateral acceleration| <= 4.89 m/s^2, |longitudinal jerk| <= 4.13 m/s^3,
|yaw rate| <= 0.95 rad/s) and its TTC bound (>= 0.95 s).

Filtering. nuPlan evaluates comfort on Savitzky-Golay-smoothed signals (poly order 2, window of
a few samples at 0.1 s). We do the same, not bit-exact: each signal is resampled onto a uniform
grid at the trace's median step, then `scipy.signal.savgol_filter(window, polyorder=2)` with an
odd window covering `ComfortBounds.filter_window_s` (0.7 s = 7 samples at 0.1 s). Jerk is the
filter's first derivative of `a` (so a single-step acceleration jump of A m/s^2 reads as about
2.1 A m/s^3 at 0.1 s, not 10 A). Lateral acceleration is the recorded `a_lat`, else v * yaw
rate (as `runner.eval.metrics.lateral_acceleration`, signed); yaw rate is the recorded `yaw_rate`, else the
derivative of the unwrapped heading. Traces shorter than the window are checked unfiltered.
TTC is not filtered: every finite, non-negative `ttc_s` sample counts.

A check passes when no sample violates its bound (nuPlan's boolean per scenario); the fraction
of violating samples is reported beside it.

At-fault classification: see `classify_collision`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.signal import savgol_filter

NAN = float("nan")


@dataclass(frozen=True)
class ComfortBounds:
    accel_lon_min_mps2: float = -4.05
    accel_lon_max_mps2: float = 2.40
    accel_lat_abs_max_mps2: float = 4.89
    jerk_lon_abs_max_mps3: float = 4.13
    yaw_rate_abs_max_radps: float = 0.95
    ttc_min_s: float = 0.95
    filter_window_s: float = 0.7  # Savitzky-Golay window [s]; 0 disables filtering
    filter_polyorder: int = 2


@dataclass(frozen=True)
class CheckResult:
    name: str
    bound: str  # human-readable bound, e.g. "|jerk| <= 4.13 m/s^3"
    worst: float  # the most extreme value of the checked (filtered) signal; NaN if none
    n_samples: int
    n_violations: int

    @property
    def fraction_violating(self) -> float:
        return self.n_violations / self.n_samples if self.n_samples else NAN

    @property
    def passed(self) -> bool:
        return self.n_violations == 0


@dataclass(frozen=True)
class TraceChecks:
    accel_lon: CheckResult
    accel_lat: CheckResult
    jerk_lon: CheckResult
    yaw_rate: CheckResult
    ttc: CheckResult

    @property
    def comfort_passed(self) -> bool:
        return all(c.passed for c in (self.accel_lon, self.accel_lat, self.jerk_lon, self.yaw_rate))

    def as_tuple(self) -> tuple[CheckResult, ...]:
        return (self.accel_lon, self.accel_lat, self.jerk_lon, self.yaw_rate, self.ttc)


CHECK_NAMES: tuple[str, ...] = ("accel_lon", "accel_lat", "jerk_lon", "yaw_rate", "ttc")


def _col(steps: pd.DataFrame, name: str) -> np.ndarray:
    if name not in steps.columns:
        return np.full(len(steps), np.nan)
    return pd.to_numeric(steps[name], errors="coerce").to_numpy(dtype=float)


def _uniform(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """(t_grid, x on the grid, dt): finite samples linearly resampled at the median step."""
    ok = np.isfinite(t) & np.isfinite(x)
    t, x = t[ok], x[ok]
    if t.size < 2:
        return t, x, NAN
    order = np.argsort(t, kind="stable")
    t, x = t[order], x[order]
    dt = float(np.median(np.diff(t)))
    if not dt > 0:
        return t, x, NAN
    n = int(round((t[-1] - t[0]) / dt)) + 1
    grid = t[0] + dt * np.arange(n)
    return grid, np.interp(grid, t, x), dt


def _window(dt: float, bounds: ComfortBounds, n: int) -> int:
    """Odd sample count covering filter_window_s; 0 if the signal is too short to filter."""
    if not (bounds.filter_window_s > 0 and math.isfinite(dt) and dt > 0):
        return 0
    w = max(int(round(bounds.filter_window_s / dt)), bounds.filter_polyorder + 2)
    w += 1 - w % 2
    return w if w <= n else 0


def filtered(t: np.ndarray, x: np.ndarray, bounds: ComfortBounds, deriv: int = 0) -> np.ndarray:
    """Savitzky-Golay smoothed signal (or its `deriv`-th derivative) on a uniform grid."""
    _, xs, dt = _uniform(t, x)
    if xs.size < 2:
        return xs if deriv == 0 else np.zeros(0)
    w = _window(dt, bounds, xs.size)
    if w:
        return savgol_filter(xs, w, bounds.filter_polyorder, deriv=deriv, delta=dt)
    if deriv == 0:
        return xs
    return np.diff(xs) / dt  # too short to filter: plain differences


def yaw_rate_signal(steps: pd.DataFrame) -> np.ndarray:
    """Recorded `yaw_rate` where finite, else the backward difference of the unwrapped heading."""
    t = _col(steps, "t")
    yaw = _col(steps, "yaw_rate")
    h = _col(steps, "heading")
    if len(steps) >= 2 and np.isfinite(h).any():
        hu = np.unwrap(np.nan_to_num(h))
        with np.errstate(divide="ignore", invalid="ignore"):
            fd = np.concatenate(([np.nan], np.where(np.diff(t) > 0, np.diff(hu) / np.diff(t), np.nan)))
        if fd.size > 1:
            fd[0] = fd[1]
    else:
        fd = np.full(len(steps), np.nan)
    return np.where(np.isfinite(yaw), yaw, fd)


def lateral_acceleration_signal(steps: pd.DataFrame) -> np.ndarray:
    """Signed a_lat: the recorded `a_lat` where finite, else v * yaw rate (`yaw_rate_signal`).

    Same rule as runner.eval.metrics.lateral_acceleration, but signed (the filter should not see |.|)
    and without a zero yaw rate at the first sample.
    """
    a_lat = _col(steps, "a_lat")
    return np.where(np.isfinite(a_lat), a_lat, _col(steps, "v") * yaw_rate_signal(steps))


def _result(name: str, bound: str, x: np.ndarray, lo: float, hi: float) -> CheckResult:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return CheckResult(name, bound, NAN, 0, 0)
    # the sample closest to (or furthest beyond) either bound
    worst = float(x[np.argmax(np.maximum(lo - x, x - hi))])
    return CheckResult(name, bound, worst, int(x.size), int(((x < lo) | (x > hi)).sum()))


def check_trace(steps: pd.DataFrame, bounds: ComfortBounds = ComfortBounds()) -> TraceChecks:
    """The five checks of one trace (columns as in runner.eval.metrics.STEP_COLUMNS)."""
    t = _col(steps, "t")
    a = filtered(t, _col(steps, "a"), bounds)
    jerk = filtered(t, _col(steps, "a"), bounds, deriv=1)
    a_lat = filtered(t, lateral_acceleration_signal(steps), bounds)
    yaw = filtered(t, yaw_rate_signal(steps), bounds)
    ttc = _col(steps, "ttc_s")
    ttc = ttc[np.isfinite(ttc) & (ttc >= 0)]
    b = bounds
    return TraceChecks(
        accel_lon=_result(
            "accel_lon",
            f"{b.accel_lon_min_mps2} <= a <= {b.accel_lon_max_mps2} m/s^2",
            a,
            b.accel_lon_min_mps2,
            b.accel_lon_max_mps2,
        ),
        accel_lat=_result(
            "accel_lat",
            f"|a_lat| <= {b.accel_lat_abs_max_mps2} m/s^2",
            a_lat,
            -b.accel_lat_abs_max_mps2,
            b.accel_lat_abs_max_mps2,
        ),
        jerk_lon=_result(
            "jerk_lon",
            f"|jerk| <= {b.jerk_lon_abs_max_mps3} m/s^3",
            jerk,
            -b.jerk_lon_abs_max_mps3,
            b.jerk_lon_abs_max_mps3,
        ),
        yaw_rate=_result(
            "yaw_rate",
            f"|yaw rate| <= {b.yaw_rate_abs_max_radps} rad/s",
            yaw,
            -b.yaw_rate_abs_max_radps,
            b.yaw_rate_abs_max_radps,
        ),
        ttc=_result("ttc", f"TTC >= {b.ttc_min_s} s", ttc, b.ttc_min_s, math.inf),
    )


# ---------------------------------------------------------------- at-fault classification

AT_FAULT_CLASSES: tuple[str, ...] = ("ego_rear_ends", "ego_cuts_in", "ego_hit_while_stopped", "other")

# Prefixes under which a trace may carry the state of the vehicle the ego collided with (or of
# its leader): <prefix>x, <prefix>y, <prefix>heading [rad], <prefix>v, <prefix>length,
# <prefix>width, <prefix>lane, <prefix>id. The first prefix with finite x and y is used.
OTHER_PREFIXES: tuple[str, ...] = ("collider_", "other_", "coll_")


@dataclass(frozen=True)
class AgentState:
    """A vehicle at one instant; (x, y) is the FRONT BUMPER centre (planner/types.py)."""

    x_m: float
    y_m: float
    heading_rad: float
    v_mps: float
    length_m: float = 5.0
    width_m: float = 1.8


@dataclass(frozen=True)
class FaultRules:
    stopped_speed_mps: float = 0.1  # ego slower than this is "stopped"
    lateral_speed_mps: float = 0.2  # |d d/dt| above this is lateral motion (lane change)
    lateral_window_s: float = 1.0  # looked back over this long before the collision
    closing_speed_mps: float = 0.0  # ego faster than other along ego heading by more than this
    same_direction_rad: float = math.pi / 4  # rear-end needs headings within this


@dataclass(frozen=True)
class CollisionEvent:
    t_s: float
    step: int
    source: str  # "sumo", "geometric" or "both": which count rose at this step
    at_fault: str  # one of AT_FAULT_CLASSES
    basis: str  # "other_state" (other vehicle's state in the trace) or "ego_trace_only"
    why: str
    other_id: str = ""


def _relative(ego: AgentState, other: AgentState) -> tuple[float, float]:
    """Other's box centre relative to ego's box centre, in ego's frame (lon ahead +, lat left +)."""
    ce = (
        ego.x_m - 0.5 * ego.length_m * math.cos(ego.heading_rad),
        ego.y_m - 0.5 * ego.length_m * math.sin(ego.heading_rad),
    )
    co = (
        other.x_m - 0.5 * other.length_m * math.cos(other.heading_rad),
        other.y_m - 0.5 * other.length_m * math.sin(other.heading_rad),
    )
    dx, dy = co[0] - ce[0], co[1] - ce[1]
    c, s = math.cos(ego.heading_rad), math.sin(ego.heading_rad)
    return dx * c + dy * s, -dx * s + dy * c


def classify_collision(
    ego: AgentState,
    other: AgentState | None,
    ego_lateral_speed_mps: float,
    ttc_before_s: float = NAN,
    rules: FaultRules = FaultRules(),
) -> tuple[str, str]:
    """(at_fault class, why). Rules, first match wins:

    1. ego_hit_while_stopped: ego speed < rules.stopped_speed_mps.
    With the other's state (centres compared in ego's frame: lon ahead, lat left):
    2. ego_rear_ends: the other is ahead (lon > 0 and lon > |lat|), headings within
       same_direction_rad, and ego is faster along its heading than the other
       (v_ego - v_other cos(dheading) > closing_speed_mps).
    3. ego_cuts_in: ego moves laterally (|ego_lateral_speed| >= lateral_speed_mps) towards the
       other's side (sign(lat_speed) == sign(lat)) or the other is not ahead (lon <= 0).
    Without it (ego trace only):
    2'. ego_cuts_in: ego moves laterally (as in 3).
    3'. ego_rear_ends: the trace had a finite TTC to a closing leader just before the collision.
    4. other: none of the above (e.g. hit from behind or from the side by a vehicle in its lane).
    """
    if ego.v_mps < rules.stopped_speed_mps:
        return "ego_hit_while_stopped", f"ego speed {ego.v_mps:.2f} m/s < {rules.stopped_speed_mps}"
    lateral = abs(ego_lateral_speed_mps) >= rules.lateral_speed_mps
    if other is not None:
        lon, lat = _relative(ego, other)
        dh = math.atan2(
            math.sin(other.heading_rad - ego.heading_rad), math.cos(other.heading_rad - ego.heading_rad)
        )
        closing = ego.v_mps - other.v_mps * math.cos(dh)
        ahead = lon > 0 and lon > abs(lat)
        if ahead and abs(dh) <= rules.same_direction_rad and closing > rules.closing_speed_mps:
            return "ego_rear_ends", f"other {lon:.1f} m ahead, ego closing at {closing:.2f} m/s"
        towards = lat * ego_lateral_speed_mps > 0
        if lateral and (towards or lon <= 0):
            return "ego_cuts_in", (
                f"ego lateral speed {ego_lateral_speed_mps:.2f} m/s, "
                f"other at lon {lon:.1f} m, lat {lat:.1f} m"
            )
        return "other", f"other at lon {lon:.1f} m, lat {lat:.1f} m, closing {closing:.2f} m/s"
    if lateral:
        return "ego_cuts_in", f"ego lateral speed {ego_lateral_speed_mps:.2f} m/s (no other state)"
    if math.isfinite(ttc_before_s) and ttc_before_s >= 0:
        return "ego_rear_ends", f"closing on its leader, TTC {ttc_before_s:.2f} s before (no other state)"
    return "other", "no lateral motion, no closing leader (no other state)"


def _other_at(steps: pd.DataFrame, i: int) -> tuple[AgentState | None, str]:
    for p in OTHER_PREFIXES:
        x, y = f"{p}x", f"{p}y"
        if x not in steps.columns or y not in steps.columns:
            continue
        row = steps.iloc[i]
        vals = {
            k: pd.to_numeric(row.get(f"{p}{k}", NAN), errors="coerce")
            for k in ("x", "y", "heading", "v", "length", "width")
        }
        if not (np.isfinite(vals["x"]) and np.isfinite(vals["y"])):
            continue
        other = AgentState(
            float(vals["x"]),
            float(vals["y"]),
            float(vals["heading"]) if np.isfinite(vals["heading"]) else NAN,
            float(vals["v"]) if np.isfinite(vals["v"]) else 0.0,
            float(vals["length"]) if np.isfinite(vals["length"]) else 5.0,
            float(vals["width"]) if np.isfinite(vals["width"]) else 1.8,
        )
        oid = row.get(f"{p}id", "")
        return other, "" if pd.isna(oid) else str(oid)
    return None, ""


def _lateral_speed(t: np.ndarray, d: np.ndarray, i: int, window_s: float) -> float:
    """Median of d d/dt over the window before step i (median: robust to a reference-lane reset)."""
    lo = i
    while lo > 0 and t[i] - t[lo - 1] <= window_s + 1e-9:
        lo -= 1
    tt, dd = t[lo : i + 1], d[lo : i + 1]
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.diff(dd) / np.diff(tt)
    r = r[np.isfinite(r)]
    return float(np.median(r)) if r.size else 0.0


def collision_events(steps: pd.DataFrame, rules: FaultRules = FaultRules()) -> tuple[CollisionEvent, ...]:
    """One event per step where the SUMO or the geometric collision count rises; each classified."""
    n = len(steps)
    if n == 0:
        return ()
    t = _col(steps, "t")
    counts = {k: np.nan_to_num(_col(steps, k), nan=0.0) for k in ("collisions", "collisions_geometric")}
    rises = {k: np.diff(np.concatenate(([0.0], c))) > 0 for k, c in counts.items()}
    x, y, h, v = (_col(steps, k) for k in ("x", "y", "heading", "v"))
    d, ttc = _col(steps, "d"), _col(steps, "ttc_s")
    length = _col(steps, "length")
    width = _col(steps, "width")
    events = []
    for i in np.flatnonzero(rises["collisions"] | rises["collisions_geometric"]):
        sumo, geo = bool(rises["collisions"][i]), bool(rises["collisions_geometric"][i])
        source = "both" if sumo and geo else ("sumo" if sumo else "geometric")
        ego = AgentState(
            float(x[i]),
            float(y[i]),
            float(np.nan_to_num(h[i])),
            float(np.nan_to_num(v[i])),
            float(length[i]) if np.isfinite(length[i]) else 5.0,
            float(width[i]) if np.isfinite(width[i]) else 1.8,
        )
        other, oid = _other_at(steps, int(i))
        if other is not None and not math.isfinite(other.heading_rad):
            other = AgentState(
                other.x_m, other.y_m, ego.heading_rad, other.v_mps, other.length_m, other.width_m
            )
        lat_v = _lateral_speed(t, d, int(i), rules.lateral_window_s) if np.isfinite(d).any() else 0.0
        before = ttc[max(0, int(i) - 5) : int(i) + 1]
        before = before[np.isfinite(before) & (before >= 0)]
        cls, why = classify_collision(ego, other, lat_v, float(before.min()) if before.size else NAN, rules)
        events.append(
            CollisionEvent(
                float(t[i]),
                int(i),
                source,
                cls,
                "other_state" if other is not None else "ego_trace_only",
                why,
                oid,
            )
        )
    return tuple(events)


# ---------------------------------------------------------------- progress vs the sumo variant


@dataclass(frozen=True)
class ProgressRatio:
    scenario: str
    seed: int
    variant: str
    progress_m: float
    sumo_progress_m: float

    @property
    def ratio(self) -> float:
        if (
            not (math.isfinite(self.progress_m) and math.isfinite(self.sumo_progress_m))
            or self.sumo_progress_m <= 0
        ):
            return NAN
        return self.progress_m / self.sumo_progress_m


# nuPlan's ego_is_making_progress: progress along the expert route over the expert's >= 0.2.
MIN_PROGRESS_RATIO = 0.2


def progress_ratios(runs: pd.DataFrame, reference: str = "sumo") -> tuple[ProgressRatio, ...]:
    """progress_m of each non-reference run over the `reference` variant's on the same (scenario, seed)."""
    need = {"scenario", "seed", "variant", "progress_m"}
    if runs.empty or not need <= set(runs.columns):
        return ()
    prog = pd.to_numeric(runs["progress_m"], errors="coerce")
    ref = {
        (str(s), int(sd)): float(p)
        for s, sd, var, p in zip(runs["scenario"], runs["seed"], runs["variant"], prog, strict=True)
        if var == reference
    }
    out = []
    for s, sd, var, p in zip(runs["scenario"], runs["seed"], runs["variant"], prog, strict=True):
        if var == reference:
            continue
        out.append(ProgressRatio(str(s), int(sd), str(var), float(p), ref.get((str(s), int(sd)), NAN)))
    return tuple(out)


def summarize_checks(results: Sequence[TraceChecks]) -> dict[str, float]:
    """Pass rates over traces: pass_<check> and pass_comfort (all four comfort checks); NaN if none."""
    n = len(results)
    out: dict[str, float] = {}
    for name in CHECK_NAMES:
        rs = [getattr(r, name) for r in results if getattr(r, name).n_samples > 0]
        out[f"pass_{name}"] = sum(r.passed for r in rs) / len(rs) if rs else NAN
    out["pass_comfort"] = sum(r.comfort_passed for r in results) / n if n else NAN
    return out
