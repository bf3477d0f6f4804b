"""SUMO's ssm device on the ego: start options and the parse of its output file.

The device (SUMO docs, "SSM Device") watches the vehicles within `SSM_RANGE_M` of the ego every
step and logs a *conflict* with a foe while one of its measures crosses a threshold; per conflict
it writes the extremes minTTC, maxDRAC and PET. A run's columns are the extremes over all the
ego's conflicts: `ssm_min_ttc_s`, `ssm_max_drac_mps2`, `ssm_min_pet_s`; NaN where no conflict
had a value (no conflict at all, or e.g. no crossing path for PET).

Thresholds are wider than SUMO's defaults (TTC 3 s, DRAC 3 m/s^2, PET 2 s) so that the columns
can be read beside our own `min_ttc_s` (every closing leader counts there): a conflict is any
encounter with TTC < 10 s, DRAC > 0.5 m/s^2 or PET < 5 s.

What the device does not see: it derives TTC and DRAC from the lanes' geometry (leader and
follower on the same or a merging/crossing lane, the foe matrix of junctions), not from the
vehicles' boxes. A planner-driven ego moves laterally between lanes (moveToXY), so a side-swipe
or a cut-in with a vehicle on a neighbouring lane is no conflict for it until SUMO has mapped
the ego onto that vehicle's lane; lateral conflicts stay with our oriented-box check
(`collisions_geometric`) and our TTC. PET needs junction foe information: unregulated junctions
give none.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path

SSM_COLUMNS: tuple[str, ...] = ("ssm_min_ttc_s", "ssm_max_drac_mps2", "ssm_min_pet_s")
SSM_MEASURES = "TTC DRAC PET"
SSM_THRESHOLDS = "10 0.5 5"  # TTC [s] below, DRAC [m/s^2] above, PET [s] below: a conflict
SSM_RANGE_M = 50.0  # SUMO's default detection range

NAN = float("nan")


def ssm_options(vehicle_id: str, out_file: Path) -> tuple[str, ...]:
    """SUMO start options that give `vehicle_id` an ssm device writing to `out_file`."""
    return (
        "--device.ssm.explicit",
        vehicle_id,
        "--device.ssm.file",
        str(out_file),
        "--device.ssm.measures",
        SSM_MEASURES,
        "--device.ssm.thresholds",
        SSM_THRESHOLDS,
        "--device.ssm.range",
        f"{SSM_RANGE_M:g}",
        "--device.ssm.trajectories",
        "false",
    )


def _value(el: ET.Element | None) -> float:
    if el is None:
        return NAN
    try:
        v = float(el.get("value", "NA"))
    except ValueError:  # "NA"
        return NAN
    return v if math.isfinite(v) else NAN


def read_ssm(path: Path, vehicle_id: str) -> dict[str, float]:
    """The SSM columns of `vehicle_id` from a device output file (all NaN if it has none).

    A missing or truncated file (a run that ended with SUMO gone) gives NaN as well: the
    columns are a cross-check and never fail a run.
    """
    ttc, drac, pet = [], [], []
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError):
        root = None
    for c in root.iter("conflict") if root is not None else ():
        if c.get("ego") != vehicle_id:
            continue
        ttc.append(_value(c.find("minTTC")))
        drac.append(_value(c.find("maxDRAC")))
        pet.append(_value(c.find("PET")))

    return dict(zip(SSM_COLUMNS, (_extreme(ttc, min), _extreme(drac, max), _extreme(pet, min)), strict=True))


def _extreme(values: list[float], pick: Callable[[list[float]], float]) -> float:
    known = [v for v in values if not math.isnan(v)]
    return float(pick(known)) if known else NAN
