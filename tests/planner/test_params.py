"""PlannerParams / CostWeights: the paper's defaults, validation, immutability."""

import dataclasses

import pytest

from planner.params import CostWeights, PlannerParams


def test_defaults_are_the_papers_values():
    p = PlannerParams()
    assert p.dt_s == 1.0 and p.horizon_s == 10.0
    assert p.accel_targets_mps2 == (-2.0, -1.0, 0.0, 1.0, 2.0)
    assert p.max_accel_change_mps2 == 1.9 and p.idm_exclusion_mps2 == 0.5
    assert p.collision_check_step_s <= 0.2
    assert p.deadline_ms == 100.0
    assert p.n_steps == 10 and p.n_sub == 5


def test_weights_nonnegative():
    w = CostWeights()
    assert all(getattr(w, f.name) >= 0 for f in dataclasses.fields(w))


@pytest.mark.parametrize(
    "kw",
    [
        dict(collision_check_step_s=0.25),
        dict(collision_check_step_s=0.0),
        dict(dt_s=1.0, horizon_s=0.5),
        dict(collision_check_step_s=0.15),
        dict(horizon_s=10.5),
    ],
)
def test_invalid_values_raise_with_the_field_name(kw):
    with pytest.raises(ValueError) as e:
        PlannerParams(**kw)
    assert any(k in str(e.value) for k in kw)


def test_frozen():
    p = PlannerParams()
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.dt_s = 2.0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.weights.w_v = 1.0  # type: ignore[misc]
