"""The upper bounds of every number a user gives (manifests, suites, routes, CLI flags), each with
what makes a larger value meaningless. A leaf module: `gbmp --help` imports it."""

from __future__ import annotations

MAX_SEED = 2**31 - 1  # SUMO's --seed is a signed 32-bit integer
MAX_DURATION_S = 3600.0  # one hour: the longest run a scenario may ask for
MAX_VEHICLES_PER_HOUR = 10_000.0  # about five motorway lanes at capacity
MAX_RANDOM_ACCEL_MPS2 = 9.81  # 1 g: more than tyres transmit
MAX_TRAFFIC_SCALE = 10.0  # ten times a scenario's demand
# SUMO's DEFAULT_VEHTYPE (passenger): maxSpeed 200 km/h; the ego is a copy of it
DEFAULT_MAX_SPEED_MPS = 200.0 / 3.6
# SUMO draws speed factors from normc(1, 0.1, 0.2, 2): no driver goes faster than twice the limit
MAX_SPEED_FACTOR = 2.0
