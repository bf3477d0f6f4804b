"""The one adapter that talks to SUMO (libsumo, or TraCI + sumo-gui with `gui=True`).

`SumoSim` owns the process, the start options, the ego and the background rule, and sorts
SUMO's exceptions into `SumoRecoverableError` (a bad command: unknown vehicle, impossible move)
and `SumoFatalError` (the simulation is gone). Every getter returns a small frozen dataclass.
Nothing else in the project imports libsumo (see SUMO_NOTES.md for the measured recipe).

Conventions at this boundary (planner/types.py): headings are ENU radians (SUMO's navigational
degrees are converted here), positions are the FRONT BUMPER centre.
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import shutil
import sys
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import sumo as _sumo_pkg
import traci.constants as tc

from runner.sim.collisions import polyline_intersections
from sumo_scenarios.routes import EGO_ID, EGO_ROUTE_ID, EGO_TYPE_ID, SCRIPTED_ROUTE_PREFIX


def _import_libsumo() -> ModuleType:
    """libsumo without its import-time note on pyarrow's version: libsumo's own arrow lives under a
    private name, measured harmless beside pyarrow (docs/design/pyarrow-beside-libsumo.md).
    Anything else it prints is kept."""
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        import libsumo as module
    kept = [
        ln
        for ln in buf.getvalue().splitlines()
        if not (ln.startswith("Warning! pyarrow is installed with version") or "matching pyarrow" in ln)
    ]
    if kept:
        print("\n".join(kept))
    return module


libsumo = _import_libsumo()

# A vehicle SUMO could not insert within this long after its depart time is dropped: one
# blocked at its depart position was otherwise inserted there seconds later, wherever the ego
# then was (SUMO places it against the lane's vehicles only, and counts a planner-driven ego
# mid-lane-change on one lane). The ego waits as long (SumoSim.add_ego); 3 s was too short for
# it (docs/design/max-depart-delay.md) [s]
MAX_DEPART_DELAY_S = 5.0
# the upper end of DEFAULT_VEHTYPE's speed-factor distribution normc(1, 0.1, 0.2, 2): SUMO draws
# until a value falls inside, so a mean far above it never returns from vehicle.add
TYPE_MAX_SPEED_FACTOR = 2.0
EGO_LENGTH_M = 5.0
EGO_WIDTH_M = 1.8

_SUBSCRIBED_VARS = (
    tc.VAR_POSITION,
    tc.VAR_ANGLE,
    tc.VAR_SPEED,
    tc.VAR_ACCELERATION,
    tc.VAR_LANE_ID,
    tc.VAR_LANE_INDEX,
    tc.VAR_LANEPOSITION,
    tc.VAR_LANEPOSITION_LAT,
    tc.VAR_ROAD_ID,
    tc.VAR_ROUTE_INDEX,
    tc.VAR_ALLOWED_SPEED,
)


class SumoError(Exception):
    """Base of the adapter's errors."""


class SumoRecoverableError(SumoError):
    """SUMO rejected one command (TraCIException); the simulation itself is still usable."""


class SumoFatalError(SumoError):
    """The simulation cannot continue (FatalTraCIError, start failure, closed connection)."""


def nav_deg_from_enu_rad(heading_rad: float) -> float:
    """ENU heading (0 = east, CCW, rad) -> SUMO navigational angle (0 = north, CW, degrees)."""
    return (90.0 - math.degrees(heading_rad)) % 360.0


def enu_rad_from_nav_deg(angle_deg: float) -> float:
    """SUMO navigational degrees -> ENU radians in (-pi, pi]."""
    h = math.radians(90.0 - angle_deg)
    return math.atan2(math.sin(h), math.cos(h))


@dataclass(frozen=True)
class SumoConfig:
    """How to start SUMO. The collision options are fixed (see SUMO_NOTES.md "Start options")."""

    net_file: Path
    route_files: tuple[Path, ...] = ()
    seed: int = 1
    step_length_s: float = 0.1
    error_log: Path | None = None
    demand_scale: float = 1.0  # SUMO --scale on the route files
    gui: bool = False  # sumo-gui through TraCI
    traci: bool = False  # the sumo binary through TraCI (what --gui does, without a display)
    extra_args: tuple[str, ...] = ()

    @property
    def uses_traci(self) -> bool:
        return self.gui or self.traci

    def command(self) -> list[str]:
        binary = sumo_binary("sumo-gui" if self.gui else "sumo")
        cmd = [
            str(binary),
            "--net-file",
            str(self.net_file),
            "--step-length",
            f"{self.step_length_s:g}",
            "--seed",
            str(int(self.seed)),
            "--collision.action",
            "warn",
            "--collision.check-junctions",
            "true",
            "--collision.mingap-factor",
            "0",
            "--time-to-teleport",
            "-1",
            "--max-depart-delay",
            f"{MAX_DEPART_DELAY_S:g}",
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
        ]
        if self.route_files:
            cmd += ["--route-files", ",".join(str(p) for p in self.route_files)]
        if self.demand_scale != 1.0:
            cmd += ["--scale", f"{self.demand_scale:g}"]
        if self.error_log is not None:
            cmd += ["--error-log", str(self.error_log)]
        if self.gui:
            cmd += ["--start", "true", "--quit-on-end", "true"]  # runs at once, closes at the end
        return cmd + list(self.extra_args)


GUI_VIEW = "View #0"


def sumo_binary(name: str) -> Path:
    return Path(_sumo_pkg.SUMO_HOME) / "bin" / name


def gui_problem() -> str | None:
    """Why sumo-gui cannot open a window here, or None (without a display it exits at once)."""
    binary = sumo_binary("sumo-gui")
    if not (binary.is_file() or shutil.which("sumo-gui")):
        return f"sumo-gui ({binary}) installed with eclipse-sumo"
    display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    if sys.platform.startswith("linux") and not display:
        return (
            "a display for sumo-gui (DISPLAY and WAYLAND_DISPLAY are not set); run without --gui and "
            "watch the run with `gbmp replay TRACE -o run.gif`"
        )
    return None


@dataclass(frozen=True, slots=True)
class VehicleState:
    """One vehicle after the last step (front bumper, ENU heading)."""

    id: str
    x_m: float
    y_m: float
    heading_rad: float
    v_mps: float
    a_mps2: float
    length_m: float
    width_m: float
    lane_id: str
    lane_index: int
    lane_pos_m: float  # SUMO lane position (lane-length units) of the front bumper
    lateral_offset_m: float  # from the lane centre, left positive
    road_id: str
    route_index: int


@dataclass(frozen=True)
class CollisionEvent:
    time_s: float
    collider: str
    victim: str
    kind: str  # SUMO: "collision" | "junction" | ...; runner's box check: "geometric"
    lane_id: str
    pos_m: float
    source: str = "sumo"  # sumo | geometric


@dataclass(frozen=True)
class LeaderInfo:
    id: str
    gap_m: float  # bumper to bumper (SUMO's distance plus the follower's minGap)


@dataclass(frozen=True)
class TlsAhead:
    tls_id: str
    link_index: int
    distance_m: float
    state: str


@dataclass(frozen=True)
class NextLink:
    """One link ahead of a vehicle (vehicle.getNextLinks)."""

    approached_lane: str
    has_priority: bool
    is_open: bool
    has_foe: bool
    approached_internal: str
    state: str  # link state character ('G', 'g', 'm', 'r', ...)
    direction: str  # 's', 'l', 'r', 't', ...
    length_m: float


class SumoSim:
    """One SUMO simulation (context manager). Only one may be open per process (libsumo)."""

    _open_instances = 0

    def __init__(self, config: SumoConfig) -> None:
        self.config = config
        self._api: ModuleType | Any = None
        self._static: dict[str, tuple[float, float]] = {}  # id -> (length, width)
        self._max_accel: dict[str, float] = {}
        self._routes: dict[str, tuple[str, ...]] = {}
        self._sub: dict[str, dict[int, Any]] = {}
        # per-step caches of values derived from `_sub` and the clock, dropped by every step
        # (`_refresh_subscriptions`): the loop, the observer and the box check read the same
        # vehicles and the time several times per step
        self._ids: list[str] | None = None  # sorted(self._sub)
        self._xy: np.ndarray | None = None  # positions() of `_ids` (read-only)
        self._states: dict[str, VehicleState] = {}
        self._time: float | None = None
        self._tls_cache: dict[str, str] = {}
        self._edge_junctions: dict[str, frozenset[str]] = {}
        self._arrived: set[str] = set()
        self._ego_min_gap_m = 0.0
        self._ego_route: tuple[str, ...] = ()
        self._overpass_points: np.ndarray | None = None
        self._wall = 0.0  # wall clock of the last step (a watched run is paced)

    # ---- process -------------------------------------------------------------------------------
    def start(self) -> SumoSim:
        if SumoSim._open_instances:
            raise SumoFatalError("another SumoSim is open in this process (libsumo allows one)")
        if self.config.uses_traci:
            import traci  # TraCI over a socket: slow, only for watching a run

            self._api = traci
        else:
            self._api = libsumo
        try:
            self._api.start(self.config.command())
        except Exception as e:  # libsumo raises its own types or a plain RuntimeError on bad options
            raise SumoFatalError(f"SUMO did not start: {e}") from e
        SumoSim._open_instances += 1
        self._refresh_subscriptions()
        return self

    def close(self) -> None:
        if self._api is None:
            return
        with contextlib.suppress(Exception):
            self._api.close()
        self._api = None
        SumoSim._open_instances -= 1

    def __enter__(self) -> SumoSim:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    @contextlib.contextmanager
    def _sorted_errors(self, what: str) -> Iterator[None]:
        if self._api is None:
            raise SumoFatalError(f"{what}: simulation is not running")
        try:
            yield
        except self._api.FatalTraCIError as e:
            raise SumoFatalError(f"{what}: {e}") from e
        except self._api.TraCIException as e:
            raise SumoRecoverableError(f"{what}: {e}") from e

    # ---- time ------------------------------------------------------------------------------------
    @property
    def step_length_s(self) -> float:
        return self.config.step_length_s

    def time_s(self) -> float:
        """SUMO's simulation time, read once per step (it changes only in `step`)."""
        if self._time is None or self._api is None:
            with self._sorted_errors("time"):
                self._time = float(self._api.simulation.getTime())
        return self._time

    def step(self) -> None:
        """Advance one step, then refresh the subscribed state of every vehicle."""
        with self._sorted_errors("simulationStep"):
            self._api.simulationStep()
            self._tls_cache.clear()
            self._arrived = set(self._api.simulation.getArrivedIDList())
            self._refresh_subscriptions()
        if self.config.gui:  # watched: at most real time (sumo-gui's --delay does not pace TraCI)
            time.sleep(max(0.0, self._wall + self.step_length_s - time.monotonic()))
            self._wall = time.monotonic()

    def _refresh_subscriptions(self) -> None:
        v = self._api.vehicle
        for vid in self._api.simulation.getDepartedIDList():
            v.subscribe(vid, _SUBSCRIBED_VARS)
            self._static[vid] = (float(v.getLength(vid)), float(v.getWidth(vid)))
            self._max_accel[vid] = float(v.getAccel(vid))
        for vid in self._arrived:
            self._static.pop(vid, None)
            self._max_accel.pop(vid, None)
            self._routes.pop(vid, None)
        # libsumo keeps results of vehicles of an earlier simulation in this process: filter
        present = v.getIDList()
        res = v.getAllSubscriptionResults()
        self._sub = {vid: res[vid] for vid in present if vid in res and vid in self._static}
        self._ids = self._xy = self._time = None
        self._states = {}

    def _sorted_ids(self) -> list[str]:
        """sorted(self._sub), cached for the step (callers get copies)."""
        if self._ids is None:
            self._ids = sorted(self._sub)
        return self._ids

    def arrived_ids(self) -> frozenset[str]:
        """Vehicles SUMO removed in the last step (arrival at the route end)."""
        return frozenset(self._arrived)

    # ---- reading ---------------------------------------------------------------------------------
    def vehicle_ids(self) -> list[str]:
        """Ids in the network after the last step, sorted (the order random draws use)."""
        return list(self._sorted_ids())

    def has_vehicle(self, vid: str) -> bool:
        return vid in self._sub

    def vehicle(self, vid: str) -> VehicleState:
        """A vehicle's state after the last step (built once per step and vehicle: frozen)."""
        st = self._states.get(vid)
        if st is not None:
            return st
        r = self._sub.get(vid)
        if r is None:
            raise SumoRecoverableError(f"vehicle {vid!r} is not in the simulation")
        length, width = self._static[vid]
        x, y = r[tc.VAR_POSITION]
        st = self._states[vid] = VehicleState(
            vid,
            float(x),
            float(y),
            enu_rad_from_nav_deg(r[tc.VAR_ANGLE]),
            float(r[tc.VAR_SPEED]),
            float(r[tc.VAR_ACCELERATION]),
            length,
            width,
            r[tc.VAR_LANE_ID],
            int(r[tc.VAR_LANE_INDEX]),
            float(r[tc.VAR_LANEPOSITION]),
            float(r[tc.VAR_LANEPOSITION_LAT]),
            r[tc.VAR_ROAD_ID],
            int(r[tc.VAR_ROUTE_INDEX]),
        )
        return st

    def vehicles(self) -> list[VehicleState]:
        return [self.vehicle(vid) for vid in self._sorted_ids()]

    def positions(self) -> tuple[list[str], np.ndarray]:
        """All vehicle ids (sorted) and their front-bumper positions as an (n, 2) array.

        The array is built once per step and shared: it is read-only."""
        ids = self._sorted_ids()
        if self._xy is None:
            pos = tc.VAR_POSITION
            xy = np.array([self._sub[i][pos] for i in ids], dtype=float).reshape(-1, 2)
            xy.flags.writeable = False
            self._xy = xy
        return list(ids), self._xy

    def route(self, vid: str) -> tuple[str, ...]:
        """A vehicle's route edges (cached for background vehicles: they are not rerouted)."""
        if vid != EGO_ID and vid in self._routes:
            return self._routes[vid]
        with self._sorted_errors(f"getRoute({vid})"):
            r = tuple(self._api.vehicle.getRoute(vid))
        if vid != EGO_ID:
            self._routes[vid] = r
        return r

    def leader(self, vid: str, distance_m: float = 150.0) -> LeaderInfo | None:
        with self._sorted_errors(f"getLeader({vid})"):
            res = self._api.vehicle.getLeader(vid, distance_m)
            if not res or not res[0]:
                return None
            gap = float(res[1]) + float(self._api.vehicle.getMinGap(vid))
        if gap > distance_m:  # getLeader can look beyond `dist`
            return None
        return LeaderInfo(res[0], gap)

    def next_tls(self, vid: str) -> list[TlsAhead]:
        with self._sorted_errors(f"getNextTLS({vid})"):
            return [
                TlsAhead(t[0], int(t[1]), float(t[2]), str(t[3])) for t in self._api.vehicle.getNextTLS(vid)
            ]

    def next_links(self, vid: str) -> list[NextLink]:
        with self._sorted_errors(f"getNextLinks({vid})"):
            return [
                NextLink(str(a), bool(b), bool(c), bool(d), str(e), str(f), str(g), float(h))
                for a, b, c, d, e, f, g, h in self._api.vehicle.getNextLinks(vid)
            ]

    def lane_length(self, lane_id: str) -> float:
        """SUMO's length of a lane (its lane-position units) [m]."""
        with self._sorted_errors(f"lane.getLength({lane_id})"):
            return float(self._api.lane.getLength(lane_id))

    def tls_state(self, tls_id: str) -> str:
        """The red-yellow-green string of a traffic light (one char per link index), per step."""
        s = self._tls_cache.get(tls_id)
        if s is None:
            with self._sorted_errors(f"getRedYellowGreenState({tls_id})"):
                s = self._api.trafficlight.getRedYellowGreenState(tls_id)
            self._tls_cache[tls_id] = s
        return s

    def edge_junctions(self, edge_id: str) -> frozenset[str]:
        """The junctions an edge touches: {from, to} of a normal edge, {junction} of an internal
        one (":<junction>_<i>"). Network topology, cached for the simulation's lifetime."""
        got = self._edge_junctions.get(edge_id)
        if got is None:
            with self._sorted_errors(f"edge junctions({edge_id})"):
                got = frozenset(
                    (str(self._api.edge.getFromJunction(edge_id)), str(self._api.edge.getToJunction(edge_id)))
                )
            self._edge_junctions[edge_id] = got
        return got

    def collisions(self) -> list[CollisionEvent]:
        """Collisions SUMO detected in the last step."""
        with self._sorted_errors("getCollisions"):
            t = float(self._api.simulation.getTime())
            return [
                CollisionEvent(t, c.collider, c.victim, c.type, c.lane, float(c.pos))
                for c in self._api.simulation.getCollisions()
            ]

    # ---- the ego ---------------------------------------------------------------------------------
    def add_ego(
        self,
        route: Sequence[str],
        depart_lane: int,
        depart_pos_m: float,
        depart_speed_mps: float,
        *,
        controlled: bool,
        desired_speed_mps: float,
        max_wait_s: float = MAX_DEPART_DELAY_S,
    ) -> VehicleState:
        """Insert the ego ("ego", 5 m x 1.8 m) and step until SUMO has placed it.

        controlled=True: the runner moves it (speedMode 0, laneChangeMode 0, moveToXY each step).
        controlled=False (variant `sumo`): SUMO's Krauss/LC2013 drive it; maxSpeed is the desired
        speed and the speed factor lets it reach that speed on every lane of its route.
        """
        api = self._api
        self._ego_route = tuple(route)
        if controlled:
            self._overpass_points = self._grade_separated_crossings(self._ego_route)
        with self._sorted_errors("add ego"):
            api.vehicletype.copy("DEFAULT_VEHTYPE", EGO_TYPE_ID)
            api.vehicletype.setLength(EGO_TYPE_ID, EGO_LENGTH_M)
            api.vehicletype.setWidth(EGO_TYPE_ID, EGO_WIDTH_M)
            api.vehicletype.setColor(EGO_TYPE_ID, (255, 0, 0, 255))
            if not controlled:
                api.vehicletype.setImperfection(EGO_TYPE_ID, 0.0)
                # a type slower than the depart speed refuses the vehicle
                api.vehicletype.setMaxSpeed(EGO_TYPE_ID, max(desired_speed_mps, depart_speed_mps))
                limits = [api.lane.getMaxSpeed(f"{e}_0") for e in route]
                factor = max(1.0, desired_speed_mps / max(1e-3, min(limits)))
                if factor > TYPE_MAX_SPEED_FACTOR:
                    api.vehicletype.setSpeedDeviation(EGO_TYPE_ID, 0.0)  # exact: nothing to draw
                api.vehicletype.setSpeedFactor(EGO_TYPE_ID, factor)
            api.route.add(EGO_ROUTE_ID, list(route))
            api.vehicle.add(
                EGO_ID,
                EGO_ROUTE_ID,
                typeID=EGO_TYPE_ID,
                depart="now",
                departLane=str(int(depart_lane)),
                departPos=f"{depart_pos_m:.3f}",
                departSpeed=f"{max(0.0, depart_speed_mps):.3f}",
            )
            if controlled:
                api.vehicle.setSpeedMode(EGO_ID, 0)
                api.vehicle.setLaneChangeMode(EGO_ID, 0)
        waited = 0.0
        while not self.has_vehicle(EGO_ID):
            if waited >= max_wait_s:
                raise SumoRecoverableError(
                    f"SUMO could not insert the ego on {route[0]} lane {depart_lane} at {depart_pos_m} m "
                    f"within {max_wait_s} s (blocked or invalid depart values)"
                )
            self.step()
            waited += self.step_length_s
        with self._sorted_errors("ego minGap"):
            self._ego_min_gap_m = float(api.vehicle.getMinGap(EGO_ID))
        if self.config.gui:
            with self._sorted_errors("gui: track the ego"):
                api.gui.trackVehicle(GUI_VIEW, EGO_ID)
                api.gui.setZoom(GUI_VIEW, 800.0)
        return self.vehicle(EGO_ID)

    def move_ego(self, x_m: float, y_m: float, heading_rad: float, v_mps: float) -> None:
        """Command the ego's front bumper pose and speed for the NEXT step.

        moveToXY with keepRoute=2 (closest lane anywhere: exact pose, lateral offsets and lane
        changes kept). Near a grade-separated crossing of the ego's route (an edge crossing it at
        another level, sharing no junction), "closest lane anywhere" can be the road below; there
        keepRoute=1 (route edges only) is used instead, within OVERPASS_RADIUS_M of the crossing.
        """
        keep_route = 2
        if self._overpass_points is not None and len(self._overpass_points):
            d2 = ((self._overpass_points - (x_m, y_m)) ** 2).sum(axis=1)
            if float(d2.min()) <= OVERPASS_RADIUS_M**2:
                keep_route = 1
        with self._sorted_errors("moveToXY(ego)"):
            self._api.vehicle.moveToXY(
                EGO_ID, "", -1, x_m, y_m, nav_deg_from_enu_rad(heading_rad), keep_route
            )
            self._api.vehicle.setSpeed(EGO_ID, max(0.0, v_mps))

    def _grade_separated_crossings(self, route: Sequence[str]) -> np.ndarray:
        """(n, 2) points where a lane of another normal edge crosses a route edge's lane without
        the two edges sharing a junction (bridges, tunnels). Computed once per ego insertion."""
        api = self._api
        route_edges = [e for e in route if not e.startswith(":")]
        with self._sorted_errors("grade-separated crossings"):
            shapes = {}
            for eid in api.edge.getIDList():
                if eid.startswith(":"):
                    continue
                shapes[eid] = np.asarray(api.lane.getShape(f"{eid}_0"), dtype=float)
        boxes = {e: (sh.min(axis=0), sh.max(axis=0)) for e, sh in shapes.items() if len(sh) >= 2}
        # the bounding boxes as arrays: one comparison per route edge instead of one per edge pair
        names = list(boxes)
        los = np.array([lo for lo, _ in boxes.values()], dtype=float).reshape(len(names), 2)
        his = np.array([hi for _, hi in boxes.values()], dtype=float).reshape(len(names), 2)
        points: list[tuple[float, float]] = []
        for r in route_edges:
            if r not in boxes:
                continue
            rlo, rhi = boxes[r]
            rnodes = self.edge_junctions(r)
            far = (los > rhi + 5.0).any(axis=1) | (his < rlo - 5.0).any(axis=1)
            for i in np.flatnonzero(~far).tolist():
                e = names[i]
                if e == r:
                    continue
                if self.edge_junctions(e) & rnodes:
                    continue
                points.extend(polyline_intersections(shapes[r], shapes[e]))
        return np.asarray(points, dtype=float).reshape(-1, 2)

    def keep_ego_route(self) -> None:
        """Keep the ego's SUMO route equal to the planned edges (foes yield only along it).

        moveToXY with keepRoute=2 may map the ego to an edge and replace its route; when the ego
        is on a planned edge whose remaining SUMO route differs from the plan, it is reset.
        """
        st = self._sub.get(EGO_ID)
        if st is None or not self._ego_route:
            return
        road = st[tc.VAR_ROAD_ID]
        if road.startswith(":") or road not in self._ego_route:
            return
        want = self._ego_route[self._ego_route.index(road) :]
        with self._sorted_errors("getRoute(ego)"):
            have = tuple(self._api.vehicle.getRoute(EGO_ID))[int(st[tc.VAR_ROUTE_INDEX]) :]
        if have != want:
            try:
                with self._sorted_errors("setRoute(ego)"):
                    self._api.vehicle.setRoute(EGO_ID, list(want))
            except SumoRecoverableError:
                # SUMO refuses a route that does not contain the edge it has just mapped the
                # ego onto ("current edge ... not found in new route": moveToXY put an ego a
                # metre or two beside its lane onto a neighbouring edge); the route is set again
                # at the next step on a planned edge, and an ego that really leaves its route
                # ends the run in the observer (OffRouteError beyond max_off_route_m;
                # docs/design/route-reset-refused.md)
                pass

    def remove_vehicle(self, vid: str) -> None:
        with self._sorted_errors(f"remove({vid})"):
            self._api.vehicle.remove(vid)

    def add_vehicle(
        self,
        vid: str,
        route: Sequence[str],
        depart_lane: int,
        depart_pos_m: float,
        depart_speed_mps: float,
        type_id: str = "DEFAULT_VEHTYPE",
    ) -> None:
        """Insert another vehicle now (tests and scripted obstacles)."""
        with self._sorted_errors(f"add({vid})"):
            rid = f"{SCRIPTED_ROUTE_PREFIX}{vid}"
            self._api.route.add(rid, list(route))
            self._api.vehicle.add(
                vid,
                rid,
                typeID=type_id,
                depart="now",
                departLane=str(depart_lane),
                departPos=f"{depart_pos_m:.3f}",
                departSpeed=f"{depart_speed_mps:.3f}",
            )

    def set_speed(self, vid: str, v_mps: float) -> None:
        """Fix a vehicle's speed (-1 gives control back to its car-following model)."""
        with self._sorted_errors(f"setSpeed({vid})"):
            self._api.vehicle.setSpeed(vid, v_mps)

    def set_speed_mode(self, vid: str, mode: int) -> None:
        with self._sorted_errors(f"setSpeedMode({vid})"):
            self._api.vehicle.setSpeedMode(vid, mode)

    # ---- background rule -------------------------------------------------------------------------
    def apply_random_acceleration(
        self,
        rng: np.random.Generator,
        amplitude_mps2: float,
        tracking_gain_1ps: float = 0.5,
        exclude: frozenset[str] = frozenset({EGO_ID}),
    ) -> int:
        """The paper's background rule: every other vehicle draws e ~ U[-x, x] for the next step.

        Commanded as setAcceleration(id, a, step) with SUMO's default speedMode 31, so SUMO's
        safety limits (car following, right of way, lights) override commands that would crash.
        a = min(accel_max, gain * (v_allowed - v)) + e: the speed-tracking term stands in for the
        car-following model that setAcceleration switches off; with gain 0 (the literal rule)
        a vehicle that once stopped (queue, yield line) random-walks near 0 m/s for the rest of
        the run. Ids are drawn in sorted order, so the same generator state gives the same
        commands. Returns the number of vehicles commanded.
        """
        if amplitude_mps2 <= 0.0 and tracking_gain_1ps <= 0.0:
            return 0
        ids = [vid for vid in self._sorted_ids() if vid not in exclude]
        if not ids:
            return 0
        acc = rng.uniform(-amplitude_mps2, amplitude_mps2, size=len(ids))
        dt = self.step_length_s
        # the loop runs for every vehicle every step: the lookups are bound once
        sub, max_accel = self._sub, self._max_accel
        allowed, speed = tc.VAR_ALLOWED_SPEED, tc.VAR_SPEED
        with self._sorted_errors("setAcceleration"):
            set_acceleration = self._api.vehicle.setAcceleration
            for vid, a in zip(ids, acc.tolist(), strict=False):  # tolist: the same Python floats
                if tracking_gain_1ps > 0.0:
                    r = sub[vid]
                    track = tracking_gain_1ps * (float(r[allowed]) - float(r[speed]))
                    a += min(max_accel.get(vid, 2.6), track)
                set_acceleration(vid, a, dt)
        return len(ids)


OVERPASS_RADIUS_M = 20.0  # around a grade-separated crossing the ego is mapped to route edges only
