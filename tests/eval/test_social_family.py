"""The ``social`` family and the ``kind: social`` scenario entry."""

from __future__ import annotations

from typing import Any

import pytest

from ltlfleet.errors import ScenarioError
from ltlfleet.eval import EpisodeSpec, episode, generate
from ltlfleet.eval.generators import feasibility_problem
from ltlfleet.geometry import Point, distance_point_shape
from ltlfleet.humans.walkers import SocialForce
from ltlfleet.runtime.setup import prepare
from ltlfleet.world import SocialForceMotion, scenario_from_dict


def test_social_scenarios_are_valid_feasible_reproducible_and_social() -> None:
    drawn = given = 0
    for seed in range(6):
        g = generate("social", seed)
        sc = g.scenario
        assert feasibility_problem(sc) is None
        assert generate("social", seed).data == g.data
        assert 2 <= len(sc.robots) <= 4 and 3 <= len(sc.people) <= 8
        assert sc.workspace.grid is not None and 6 <= sc.workspace.grid.rows <= 10
        ws = sc.workspace_model()
        shapes = list(ws.obstacles) + [ws.regions[k].shape for k in ws.blocked]
        for p in sc.people:
            assert isinstance(p.motion, SocialForceMotion)
            assert 0.2 <= p.motion.speed_mps <= 0.6
            start = Point(*p.motion.start)
            assert all(distance_point_shape(start, o) > p.radius_m for o in shapes)
            given += bool(p.motion.goals)
            drawn += not p.motion.goals
        walkers = prepare(sc).model.people
        assert all(isinstance(w.motion, SocialForce) for w in walkers)
    assert given and drawn  # both ways of choosing goals occur
    assert generate("social", 1).data != generate("social", 2).data


def test_an_episode_of_the_family_runs_and_is_deterministic() -> None:
    spec = EpisodeSpec("social", 0, 3, "local-comm", 10.0)
    rec = episode(spec)
    assert rec["error"] is None and rec["people"] >= 3
    assert rec == episode(spec)


def _scenario(motion: dict[str, Any]) -> dict[str, Any]:
    return {
        "workspace": {"grid": {"rows": 3, "cols": 4, "cell_m": 1.0}, "obstacles": ["R6"]},
        "robots": [{"name": "r", "start": {"x_m": 0.5, "y_m": 0.5}, "task": "[]<> R4"}],
        "people": [{"name": "p", "motion": {"kind": "social", "speed_mps": 0.5, **motion}}],
    }


def test_a_social_entry_reads_with_its_defaults() -> None:
    sc = scenario_from_dict(_scenario({"start": [3.5, 2.5]}))
    m = sc.people[0].motion
    assert isinstance(m, SocialForceMotion) and m.goals == [] and m.relaxation_time_s == 0.5
    walker = prepare(sc).model.people[0].motion
    assert isinstance(walker, SocialForce) and walker.cap_mps == pytest.approx(0.65)
    assert len(walker.obstacles) == 1  # the blocked cell R6 is a wall
    # the file's defaults are the model's defaults, each key to its own parameter
    ws = sc.workspace_model()
    model_default = SocialForce(Point(3.5, 2.5), ws.bounds, (), walker.obstacles, speed_mps=0.5,
                                pause_s=0.0)  # fmt: skip
    assert walker == model_default
    tuned = {"speed_max_mps": 0.9, "relaxation_time_s": 0.7, "people_strength_mps2": 1.1,
             "people_range_m": 0.31, "robot_strength_mps2": 4.1, "robot_range_m": 0.41,
             "wall_strength_mps2": 2.1, "wall_range_m": 0.11, "anisotropy": 0.5,
             "noise_mps2": 0.01, "patience_s": 30.0, "pause_s": 2.0, "start_s": 1.0}  # fmt: skip
    got = prepare(scenario_from_dict(_scenario({"start": [3.5, 2.5], **tuned}))).model
    w = got.people[0].motion
    assert isinstance(w, SocialForce)
    names = {"relaxation_time_s": "relaxation_s"}
    assert all(getattr(w, names.get(k, k)) == v for k, v in tuned.items())


@pytest.mark.parametrize(
    ("motion", "where", "why"),
    [
        ({"start": [1.5, 1.5]}, "people[0].motion.start", "obstacle or blocked region"),
        ({"start": [0.1, 2.5]}, "people[0].motion.start", "closer than radius_m"),
        ({"start": [3.5, 2.5], "goals": [[9.0, 1.0]]}, "people[0].motion.goals[0]", "outside"),
        ({"start": [3.5, 2.5], "speed_max_mps": 0.2}, "people[0].motion", "speed_max_mps"),
        ({"start": [3.5, 2.5], "anisotropy": 2}, "people[0].motion.social.anisotropy", "1"),
        ({"start": [3.5, 2.5], "desired": 1}, "people[0].motion.social.desired", "unknown key"),
    ],
)
def test_bad_social_entries_name_the_key_and_the_fix(
    motion: dict[str, Any], where: str, why: str
) -> None:
    with pytest.raises(ScenarioError) as err:
        scenario_from_dict(_scenario(motion), source="s.yaml")
    msg = str(err.value)
    assert f"s.yaml: {where}" in msg and why in msg, msg


def test_a_bad_social_file_is_one_line_and_exit_2(tmp_path: Any, capsys: Any) -> None:
    import yaml

    from ltlfleet.cli.main import main

    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(_scenario({"start": [1.5, 1.5]})))
    assert main(["plan", str(bad)]) == 2
    err = capsys.readouterr().err.strip()
    assert "people[0].motion.start" in err and "Traceback" not in err
    assert len(err.splitlines()) == 1
