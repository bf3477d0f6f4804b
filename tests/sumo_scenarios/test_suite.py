"""Suite files: loading, expansion counts and order, errors naming the suite file and key."""

from __future__ import annotations

from pathlib import Path

import pytest

from sumo_scenarios.errors import InputError
from sumo_scenarios.manifest import load_manifest
from sumo_scenarios.suite import (
    VARIANTS,
    check_suite,
    default_suite_path,
    expand,
    find_scenario,
    load_run,
    load_suite,
    parse_variants,
    run_name,
    scenario_with,
    validate_suite,
)
from tests.sumo_scenarios.conftest import CORPUS


@pytest.fixture
def two_scenarios(write_scenario) -> Path:
    write_scenario("s_lc", name="tiny_lc", category="lane_change")
    return write_scenario("s_int", name="tiny_int", category="intersection", traffic=False).parent


def write_suite(folder: Path, text: str, name: str = "t.toml") -> Path:
    d = folder / "suites"
    d.mkdir(exist_ok=True)
    (d / name).write_text(text)
    return d / name


SUITE = """\
format = 1
name = "small"
variants = ["proposed", "baseline"]

[[scenarios]]
path = "../s_lc"
seeds = [1, 2, 3]
traffic_scales = [1.0, 1.5]

[[scenarios]]
path = "../s_int/scenario.toml"
"""


def test_load_and_expand_counts_and_order(two_scenarios: Path) -> None:
    suite = load_suite(write_suite(two_scenarios, SUITE))
    assert suite.name == "small" and suite.variants == ("proposed", "baseline")
    # 3 seeds x 2 scales + 1 (manifest seed, scale 1)
    assert len(suite.runs) == 7
    names = [(r.run_name, r.seed) for r in suite.runs]
    assert names == [("tiny_lc", 1), ("tiny_lc", 2), ("tiny_lc", 3),
                     ("tiny_lc@x1.5", 1), ("tiny_lc@x1.5", 2), ("tiny_lc@x1.5", 3), ("tiny_int", 1)]
    assert suite.runs[-1].category == "intersection"
    assert suite.runs[0].scenario_path == (two_scenarios / "s_lc" / "scenario.toml").resolve()
    pairs = expand(suite)
    assert len(pairs) == 14
    assert [v for _, v in pairs[:4]] == ["proposed", "baseline", "proposed", "baseline"]
    assert len(expand(suite, list(VARIANTS))) == 35
    assert expand(suite) == expand(suite)  # deterministic
    keys = {(r.run_name, r.seed, v) for r, v in expand(suite, VARIANTS)}
    assert len(keys) == 35  # the runs.csv key is unique per run


def test_suite_level_defaults(two_scenarios: Path) -> None:
    text = 'format = 1\nseeds = [4, 5]\ntraffic_scales = [0.5, 1]\n[[scenarios]]\npath = "../s_lc"\n'
    suite = load_suite(write_suite(two_scenarios, text, "defaults.toml"))
    assert suite.name == "defaults" and suite.variants == VARIANTS
    assert [(r.run_name, r.seed, r.traffic_scale) for r in suite.runs] == [
        ("tiny_lc@x0.5", 4, 0.5), ("tiny_lc@x0.5", 5, 0.5), ("tiny_lc", 4, 1.0), ("tiny_lc", 5, 1.0)]


def test_load_run_applies_seed_and_scale(two_scenarios: Path) -> None:
    suite = load_suite(write_suite(two_scenarios, SUITE))
    run = suite.runs[4]
    s = load_run(run)
    assert (s.seed, s.traffic_scale) == (2, 1.5)
    assert s.traffic is not None and s.traffic.vehicles_per_hour == pytest.approx(900.0)
    base = load_manifest(run.scenario_path)
    assert base.traffic is not None and base.traffic.vehicles_per_hour == 600.0  # not mutated
    assert scenario_with(base, 7).seed == 7 and scenario_with(base, 7).traffic == base.traffic
    with pytest.raises(InputError):
        scenario_with(base, 1, 0.0)


@pytest.mark.parametrize(
    ("text", "key", "fragment"),
    [
        (SUITE + "colour = 1\n", "scenarios[1].colour", "unknown key"),
        ("shuffle = true\n" + SUITE, "shuffle", "unknown key"),
        (SUITE.replace("format = 1", "format = 3"), "format", "unsupported format 3"),
        (SUITE.replace('"baseline"]', '"fast"]'), "variants", "unknown variant 'fast'"),
        (SUITE.replace("../s_int/scenario.toml", "../missing"), "scenarios[1].path",
         "scenario folder not found"),
        (SUITE.replace("[1, 2, 3]", "[1, 2, 2]"), "scenarios[0].seeds", "distinct seeds"),
        (SUITE.replace("[1, 2, 3]", '[1, "2"]'), "scenarios[0].seeds[1]", "expected an integer seed"),
        (SUITE.replace("[1.0, 1.5]", "[1.0, -1]"), "scenarios[0].traffic_scales[1]", "expected a factor > 0"),
        (SUITE.replace("[1.0, 1.5]", "[1.0, 40.0]"), "scenarios[0].traffic_scales[1]", "<= 10 (ten times"),
        (SUITE + 'traffic_scales = [2.0]\n', "scenarios[1].traffic_scales", "need background traffic"),
        (SUITE + '[[scenarios]]\npath = "../s_lc"\nseeds = [3]\n', "scenarios[2]", "already listed"),
        (SUITE + "[[scenarios]]\nseeds = [3]\n", "scenarios[2].path", "missing required key"),
        ("format = 1\n", "scenarios", "missing required key"),
    ],
)
def test_bad_suites_name_file_and_key(two_scenarios: Path, text: str, key: str, fragment: str) -> None:
    f = write_suite(two_scenarios, text)
    with pytest.raises(InputError) as err:
        load_suite(f)
    assert err.value.file == str(f)
    assert err.value.key == key
    assert fragment in err.value.expected


def test_invalid_manifest_is_reported_by_the_suite_and_in_full(two_scenarios: Path) -> None:
    bad = CORPUS / "disconnected_route"
    text = f'format = 1\n[[scenarios]]\npath = "{bad.as_posix()}"\n[[scenarios]]\npath = "../s_lc"\n'
    f = write_suite(two_scenarios, text)
    report = check_suite(f)
    assert report.suite is None
    assert len(report.manifests) == 2
    assert [(p.file == str(f), p.key) for p in report.problems] == [
        (True, "scenarios[0].path"), (False, "ego.route[1]")]
    with pytest.raises(InputError) as err:
        load_suite(f)
    assert err.value.key == "scenarios[0].path" and "no passenger connection" in err.value.expected
    assert validate_suite(f) == list(report.problems)


def test_duplicate_names_in_different_folders(write_scenario, two_scenarios: Path) -> None:
    write_scenario("copy", name="tiny_lc")
    text = 'format = 1\n[[scenarios]]\npath = "../s_lc"\n[[scenarios]]\npath = "../copy"\n'
    with pytest.raises(InputError) as err:
        load_suite(write_suite(two_scenarios, text))
    assert err.value.key == "scenarios[1].path" and "names must be unique" in err.value.expected


def test_variants_parsing_and_expand_override(two_scenarios: Path) -> None:
    assert parse_variants(None) is None
    assert parse_variants("sumo, proposed") == ("sumo", "proposed")
    with pytest.raises(InputError, match="unknown variant 'x'"):
        parse_variants("proposed,x")
    suite = load_suite(write_suite(two_scenarios, SUITE))
    assert {v for _, v in expand(suite, ["sumo"])} == {"sumo"}
    with pytest.raises(InputError, match="listed twice"):
        expand(suite, ["sumo", "sumo"])


def test_run_name() -> None:
    assert run_name("a", 1.0) == "a"
    assert run_name("a", 1.5) == "a@x1.5"
    assert run_name("a", 0.25) == "a@x0.25"


def test_find_scenario_by_path_and_name(two_scenarios: Path) -> None:
    want = (two_scenarios / "s_int" / "scenario.toml").resolve()
    assert find_scenario(two_scenarios / "s_int") == want
    assert find_scenario(want) == want
    assert find_scenario("tiny_int", roots=[two_scenarios]) == want
    with pytest.raises(InputError) as err:
        find_scenario("nope", roots=[two_scenarios])
    assert err.value.key == "scenario" and "tiny_lc" in err.value.expected
    with pytest.raises(InputError, match="several manifests"):
        find_scenario("tiny_straight", roots=[CORPUS])  # several corpus cases share the name


def test_default_suite_path() -> None:
    p = default_suite_path()
    assert p.name == "default.toml" and p.parent.name == "suites"
    assert p.parent.parent.name == "sumo_scenarios"
