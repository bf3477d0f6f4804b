"""planner.serialize: exact round trip of observations and problem files, clear errors."""

from __future__ import annotations

import dataclasses
import gzip
import json
import math

import numpy as np
import pytest

from planner.serialize import (
    Problem,
    dump_problems,
    load_problems,
    observation_from_dict,
    observation_to_dict,
)
from planner.types import (
    Agent,
    EgoState,
    JunctionInfo,
    LaneBand,
    Observation,
    Polyline,
    StopLine,
    Trajectory,
)
from sumo_scenarios.errors import InputError


def _arc(x0: float, y0: float, r: float, n: int, phase: float) -> Polyline:
    th = phase + np.arange(n) / r  # 1 m spacing along the arc
    return Polyline(x=x0 + r * np.cos(th), y=y0 + r * np.sin(th))


def rich_observation(seed: int = 3, with_previous: bool = True) -> Observation:
    rng = np.random.default_rng(seed)
    ref = _arc(11.0, -7.0, 57.3, 300, -0.3)
    agents = tuple(
        Agent(
            id=f"veh.{i}",
            x_m=float(rng.uniform(-100, 100)),
            y_m=float(rng.uniform(-100, 100)),
            heading_rad=float(rng.uniform(-math.pi, math.pi)),
            v_mps=float(rng.uniform(0, 30)),
            a_mps2=float(rng.uniform(-1, 1)),
            length_m=4.5 + i,
            width_m=1.8 + 0.1 * i,
            path=_arc(float(rng.normal()), float(rng.normal()), float(rng.uniform(10, 80)), 150 + i, 0.1 * i),
            ego_must_yield=bool(i % 2),
            lane_id=f"e{i}_0" if i else "",
        )
        for i in range(4)
    )
    lanes = (
        LaneBand(0, 0.0, 180.25, 0.0, 3.2, continues_route=False, lane_id="ramp_0"),
        LaneBand(1, 12.5, 299.0, 3.2, 3.2, lane_id="main_0"),
        LaneBand(-1, 0.0, 1e9, -3.2000000000000006, 3.1),
    )
    prev = None
    if with_previous:
        t = np.linspace(0.0, 10.0, 101)
        prev = Trajectory(
            t_s=t,
            x_m=rng.normal(size=t.size) * 1e3,
            y_m=rng.normal(size=t.size) / 3.0,
            heading_rad=rng.uniform(-3, 3, size=t.size),
            v_mps=rng.uniform(0, 30, size=t.size),
            a_mps2=rng.uniform(-3, 3, size=t.size),
            kappa_1pm=rng.normal(size=t.size) * 1e-3,
            s_m=np.cumsum(rng.uniform(0, 3, size=t.size)),
            d_m=rng.normal(size=t.size) * 1e-17,
            lane_offset=rng.integers(-1, 2, size=t.size),
        )
    return Observation(
        time_s=12.3 + 1e-12,
        ego=EgoState(
            x_m=0.1 + 0.2,
            y_m=-1.0 / 3.0,
            heading_rad=math.pi / 7,
            v_mps=13.89,
            a_mps2=-0.5,
            length_m=4.8,
            width_m=1.9,
        ),
        reference_path=ref,
        lanes=lanes,
        agents=agents,
        desired_speed_mps=13.9,
        speed_limit_mps=13.89,
        goal_s_m=250.125,
        stop_lines=(StopLine(80.0, "r"), StopLine(95.5, "s", kind="stop_sign")),
        junctions=(JunctionInfo(81.0, 96.0, False, "traffic_light"), JunctionInfo(200.0, 230.0, True)),
        previous=prev,
    )


def assert_same(a: object, b: object, where: str = "obs") -> None:
    """Field-by-field equality: arrays by value and dtype kind, floats bit-exact."""
    if isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray), where
        assert a.dtype.kind == b.dtype.kind, f"{where}: dtype {a.dtype} vs {b.dtype}"
        assert a.shape == b.shape, where
        assert np.array_equal(a, b), where
        return
    if dataclasses.is_dataclass(a):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            assert_same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
        return
    if isinstance(a, tuple):
        assert isinstance(b, tuple) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
        return
    if isinstance(a, float):
        assert isinstance(b, float) and (a == b or (math.isnan(a) and math.isnan(b))), (
            f"{where}: {a!r} vs {b!r}"
        )
        return
    assert type(a) is type(b) and a == b, f"{where}: {a!r} vs {b!r}"


def test_observation_round_trip_via_json_is_exact() -> None:
    obs = rich_observation()
    text = json.dumps(observation_to_dict(obs))
    back = observation_from_dict(json.loads(text))
    assert_same(obs, back)
    assert len(back.agents) == 4 and back.agents[1].ego_must_yield and not back.agents[0].ego_must_yield
    assert back.lanes[0].continues_route is False
    assert back.stop_lines[1].kind == "stop_sign" and back.stop_lines[0].must_stop
    assert back.previous is not None and back.previous.lane_offset.dtype.kind == "i"
    zones = dataclasses.replace(obs, no_lane_change=((12.5, 30.25), (80.0, 95.5)))
    assert_same(zones, observation_from_dict(json.loads(json.dumps(observation_to_dict(zones)))))


def test_a_bad_no_lane_change_interval_names_its_key() -> None:
    d = observation_to_dict(rich_observation(with_previous=False))
    d["no_lane_change"] = [[30.0, 12.0]]
    with pytest.raises(InputError, match=r"no_lane_change\[0\].*start <= end"):
        observation_from_dict(d)


def test_optional_fields_round_trip() -> None:
    obs = dataclasses.replace(
        rich_observation(with_previous=False), goal_s_m=None, stop_lines=(), junctions=()
    )
    back = observation_from_dict(json.loads(json.dumps(observation_to_dict(obs))))
    assert back.goal_s_m is None and back.previous is None
    assert back.stop_lines == () and back.junctions == ()
    assert_same(obs, back)


def test_numpy_scalars_are_written_as_plain_numbers() -> None:
    obs = rich_observation(with_previous=False)
    ego = dataclasses.replace(obs.ego, v_mps=np.float64(7.25), x_m=np.float32(1.5))
    d = observation_to_dict(dataclasses.replace(obs, ego=ego))
    assert type(d["ego"]["v_mps"]) is float and d["ego"]["v_mps"] == 7.25 and d["ego"]["x_m"] == 1.5
    json.dumps(d)  # no numpy types left


@pytest.mark.parametrize("name", ["p.json.gz", "p.jsonl.gz", "p.json", "p.jsonl"])
def test_problem_file_round_trip(tmp_path, name) -> None:
    problems = [
        Problem(
            id=f"p{i}",
            category=("merge", "roundabout")[i % 2],
            description=f"problem {i}",
            observation=rich_observation(seed=i, with_previous=bool(i % 2)),
        )
        for i in range(3)
    ]
    path = tmp_path / name
    dump_problems(path, problems)
    back = load_problems(path)
    assert [p.id for p in back] == ["p0", "p1", "p2"]
    for a, b in zip(problems, back, strict=True):
        assert (a.category, a.description) == (b.category, b.description)
        assert_same(a.observation, b.observation, a.id)


def test_gzip_output_is_deterministic(tmp_path) -> None:
    problems = [Problem("a", "free_road", "", rich_observation())]
    dump_problems(tmp_path / "1.jsonl.gz", problems)
    dump_problems(tmp_path / "2.jsonl.gz", problems)
    assert (tmp_path / "1.jsonl.gz").read_bytes() == (tmp_path / "2.jsonl.gz").read_bytes()


def _write_lines(path, docs) -> None:
    with gzip.open(path, "wt") as f:
        for d in docs:
            f.write(json.dumps(d) + "\n")


def test_malformed_files_name_file_key_and_expectation(tmp_path) -> None:
    good = {
        "id": "x",
        "category": "c",
        "description": "",
        "observation": observation_to_dict(rich_observation()),
    }
    header = {"format": "gbmp-problems", "version": 1, "count": 1}

    bad = json.loads(json.dumps(good))
    bad["observation"]["agents"][2]["path"]["x"][5] = "oops"
    p = tmp_path / "bad.jsonl.gz"
    _write_lines(p, [header, bad])
    with pytest.raises(InputError) as e:
        load_problems(p)
    assert e.value.file == str(p)
    assert e.value.key == "problems[0].observation.agents[2].path.x[5]"
    assert "number" in e.value.expected

    missing = json.loads(json.dumps(good))
    del missing["observation"]["ego"]["v_mps"]
    _write_lines(p, [header, missing])
    with pytest.raises(InputError) as e:
        load_problems(p)
    assert e.value.key == "problems[0].observation.ego.v_mps" and "missing" in e.value.expected

    _write_lines(p, [{"format": "something-else", "version": 1}, good])
    with pytest.raises(InputError) as e:
        load_problems(p)
    assert e.value.key == "format"

    _write_lines(p, [header, good, good | {"id": "y"}])
    with pytest.raises(InputError) as e:
        load_problems(p)
    assert e.value.key == "count"

    _write_lines(p, [header | {"count": 2}, good, good])
    with pytest.raises(InputError) as e:
        load_problems(p)
    assert "unique" in e.value.expected

    q = tmp_path / "broken.json"
    q.write_text('{"format": "gbmp-problems", "version": 1, "problems": [')
    with pytest.raises(InputError) as e:
        load_problems(q)
    assert e.value.file == str(q) and "JSON" in e.value.expected

    with pytest.raises(InputError) as e:
        load_problems(tmp_path / "nope.json.gz")
    assert "cannot read" in e.value.expected
