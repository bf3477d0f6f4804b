"""The ego's body angle as SUMO poses its own vehicles (the box check of runner.sim.loop)."""

from __future__ import annotations

import math


class BodyTrace:
    """The ego's body angle as SUMO computes it for its own vehicles (module docstring).

    SUMO draws a vehicle from its front position to its back position along the lanes it
    drove, so on a curved lane its angle is the chord's, not the lane's tangent at the front
    (on the DRT S-jog :1677246221_4_1, whose last segment points at 0.09 rad, SUMO's own
    vehicle adjacent1_0 stood at 0.458 rad, the chord from its back to its front).
    For the ego the back position is the point one vehicle length behind the front along the
    front bumper's own trace; before the ego has driven that far, the trace starts one length
    behind the insertion point along the insertion heading (SUMO inserts on the lane).
    """

    def __init__(self, x_m: float, y_m: float, heading_rad: float, length_m: float) -> None:
        self.length_m = float(length_m)
        c, s = math.cos(heading_rad), math.sin(heading_rad)
        back = (x_m - self.length_m * c, y_m - self.length_m * s)
        self._pts: list[tuple[float, float]] = [back, (x_m, y_m)]
        # _seg[i] = |_pts[i + 1] - _pts[i]|, computed once when a point is recorded
        self._seg: list[float] = [math.hypot(x_m - back[0], y_m - back[1])]
        self._heading = float(heading_rad)

    def heading_to(self, x_m: float, y_m: float) -> float:
        """Record the front bumper at (x, y); the body angle there [rad, ENU]."""
        lx, ly = self._pts[-1]
        step = math.hypot(x_m - lx, y_m - ly)
        if step > 1e-6:
            self._pts.append((x_m, y_m))
            self._seg.append(step)
        # walk back along the trace to one vehicle length behind the front
        acc = 0.0
        back = None
        cut = 0
        segs = self._seg
        for i in range(len(segs) - 1, -1, -1):
            seg = segs[i]
            if acc + seg >= self.length_m:
                (qx, qy), (px, py) = self._pts[i], self._pts[i + 1]
                u = (self.length_m - acc) / seg if seg > 0.0 else 0.0
                back = (px + u * (qx - px), py + u * (qy - py))
                cut = i
                break
            acc += seg
        if back is None:  # cannot happen (the trace starts one length back); keep the last angle
            return self._heading
        del self._pts[:cut]  # points behind the back position are no longer needed
        del self._seg[:cut]
        fx, fy = self._pts[-1]
        if math.hypot(fx - back[0], fy - back[1]) > 1e-6:
            self._heading = math.atan2(fy - back[1], fx - back[0])
        return self._heading
