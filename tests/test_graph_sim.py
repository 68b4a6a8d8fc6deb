"""Graph simulator, time models and target sampling."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.graph import TimeModel, run_episode, synthetic_office
from mjsearch.sim.targets import sample_targets, true_distribution

DPE = StrategyConfig()


def square_points(cx, cy, half=1.0, step=0.25):
    xs = np.arange(cx - half, cx + half + 1e-9, step)
    gx, gy = np.meshgrid(xs, xs - cx + cy)
    return np.column_stack([gx.ravel(), gy.ravel()])


# ----------------------------------------------------------------- targets
def test_true_distribution():
    prior = np.array([0.5, 0.3, 0.2, 0.0])
    rng_a, rng_b = np.random.default_rng(1), np.random.default_rng(1)
    np.testing.assert_allclose(true_distribution(prior, 0.0, rng_a), prior)
    q = true_distribution(prior, 0.5, rng_b)
    assert rng_a.bit_generator.state == rng_b.bit_generator.state  # J draws either way
    assert q[3] == 0.0 and q.sum() == pytest.approx(1.0)
    ratio = (q[:3] / prior[:3]) / (q[:3] / prior[:3]).min()
    assert ratio.max() <= 1.5 / 0.5 + 1e-12
    with pytest.raises(ValueError, match="variation"):
        true_distribution(prior, 1.0, rng_a)


def test_sample_targets_regions_follow_q():
    prior = [0.6, 0.3, 0.1]
    pts = [square_points(0, 0), square_points(5, 0), square_points(10, 0)]
    rng = np.random.default_rng(2)
    counts = np.zeros(3)
    n = 3000
    for _ in range(n):
        (t,) = sample_targets(prior, pts, 1, ["red"], rng)
        counts[t.region] += 1
    sd = np.sqrt(n * np.array(prior) * (1 - np.array(prior)))
    assert np.all(np.abs(counts - n * np.array(prior)) < 5 * sd)


def test_sample_targets_positions_colors_clearance():
    prior = [1.0, 0.0]
    pts = [square_points(0, 0, half=0.5, step=0.1), np.zeros((0, 2))]
    rng = np.random.default_rng(3)
    for _ in range(50):
        ts = sample_targets(prior, pts, 3, ["red", "green", "blue", "spare"], rng)
        assert [t.color for t in ts] == ["red", "green", "blue"]
        assert [t.index for t in ts] == [0, 1, 2]
        xy = np.array([t.xy for t in ts])
        assert all(any(np.allclose(p, q) for q in pts[0]) for p in xy)
        d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
        assert d[np.triu_indices(3, 1)].min() >= 0.4 - 1e-12
    a = sample_targets(prior, pts, 3, "rgb", np.random.default_rng(9))
    b = sample_targets(prior, pts, 3, "rgb", np.random.default_rng(9))
    assert a == b


def test_sample_targets_errors():
    pts = [square_points(0, 0), square_points(5, 0)]
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="palette has 1 colours for 2"):
        sample_targets([0.5, 0.5], pts, 2, ["red"], rng)
    with pytest.raises(ValueError, match="floor_points has 1 entries for 2"):
        sample_targets([0.5, 0.5], pts[:1], 1, ["red"], rng)
    with pytest.raises(ValueError, match="region 1 has prior"):
        sample_targets([0.5, 0.5], [pts[0], []], 1, ["red"], rng)
    with pytest.raises(ValueError, match="n_targets"):
        sample_targets([0.5, 0.5], pts, -1, ["red"], rng)
    with pytest.raises(ValueError, match="could not place target 1"):
        sample_targets([1.0], [[(0.0, 0.0)]], 2, ["a", "b"], rng)


# ------------------------------------------------------------- time models
def test_time_model_from_points_and_validation():
    m = TimeModel.from_points(
        spawns=[(0, 0)], entries=[(3, 4), (0, 1)], exits=[(3, 4), (0, 2)], cover=[5, 6], speed=0.5
    )
    np.testing.assert_allclose(m.spawn_travel, [[10.0, 2.0]])
    np.testing.assert_allclose(
        m.inter, [[0.0, math.hypot(3, 3) / 0.5], [math.hypot(3, 2) / 0.5, 2.0]]
    )
    assert (m.n_robots, m.n_regions) == (1, 2) and not m.inter.flags.writeable
    mm = TimeModel.from_points(
        spawns=[(0, 0)], entries=[(3, 4)], exits=[(3, 4)], cover=[1], metric="manhattan"
    )
    assert mm.spawn_travel[0, 0] == pytest.approx(14.0)
    with pytest.raises(ValueError, match="inter must have shape"):
        TimeModel(spawn_travel=[[1.0, 2.0]], inter=[[0.0]], cover=[1.0, 1.0])
    with pytest.raises(ValueError, match="cover must be finite"):
        TimeModel(spawn_travel=[[1.0]], inter=[[0.0]], cover=[math.inf])
    with pytest.raises(ValueError, match="spawn_travel must hold"):
        TimeModel(spawn_travel=[[-1.0]], inter=[[0.0]], cover=[1.0])
    with pytest.raises(ValueError, match=r"detection_samples\[0\] times"):
        TimeModel(
            spawn_travel=[[1.0]], inter=[[0.0]], cover=[1.0], detection_samples=([(2.0, 0, 0)],)
        )


def test_detection_time_from_coverage_path():
    path = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 0.0], [2.0, 2.0, 0.0]])
    m = TimeModel(spawn_travel=[[1.0]], inter=[[0.0]], cover=[2.0], detection_samples=(path,))
    assert m.detection_time(0, (1.2, 0.5)) == 1.0
    assert (
        TimeModel(spawn_travel=[[1.0]], inter=[[0.0]], cover=[2.0]).detection_time(0, (0, 0))
        is None
    )


# ----------------------------------------------------------------- episodes
TWO = TimeModel(spawn_travel=[[10.0, 30.0]], inter=[[0.0, 15.0], [15.0, 0.0]], cover=[20.0, 20.0])
TWO_PTS = [square_points(0, 0), square_points(5, 0)]


@pytest.mark.parametrize("seed", range(6))
def test_hand_episode_one_robot_two_regions(seed):
    # DPE, p = [0.5, 0.5]: U(0) = 0.5/(10+20) + 0.5/(15+20) > U(1) = 0.5/(30+20) + 0.5/35,
    # so region 0 first: enter at 10, cover until 30, enter 1 at 45, cover until 65.
    # A target is found at (10 or 45) + its detection moment; the search ends at the last one.
    r = run_episode(TWO, [0.5, 0.5], TWO_PTS, strategy=DPE, seed=seed, n_targets=2)
    starts = {0: 10.0, 1: 45.0}
    expect = max(starts[t.region] + d for t, d in zip(r.targets, r.detection_times, strict=True))
    assert r.outcome == "found_all"
    assert r.search_time == pytest.approx(expect)
    assert all(0 <= d < 20.0 for d in r.detection_times)
    cov = [(c["region"], c["start"]) for c in r.record["coverage"]]
    assert cov[0] == (0, 10.0)


def test_same_seed_same_result_and_same_targets_across_strategies():
    office = synthetic_office(15, seed=4)
    kw = dict(seed=7, n_targets=3, variation=0.3)
    runs = {}
    for name in ("RS", "PB", "DPE"):
        cfg = StrategyConfig(name=name)
        a = run_episode(office.model, office.prior, office.floor_points, strategy=cfg, **kw)
        b = run_episode(office.model, office.prior, office.floor_points, strategy=cfg, **kw)
        assert json.dumps(a.to_dict()) == json.dumps(b.to_dict())
        runs[name] = a
    assert runs["RS"].targets == runs["PB"].targets == runs["DPE"].targets
    # the targets are what sample_targets draws first from the seed's fresh generator
    direct = sample_targets(
        office.prior,
        office.floor_points,
        3,
        [f"target{k}" for k in range(3)],
        np.random.default_rng(7),
        variation=0.3,
    )
    assert list(runs["DPE"].targets) == direct
    other = run_episode(office.model, office.prior, office.floor_points, strategy=DPE, seed=8)
    assert other.targets != runs["DPE"].targets


def test_record_contents():
    office = synthetic_office(10)
    r = run_episode(office.model, office.prior, office.floor_points, strategy=DPE, seed=1)
    d = r.to_dict()
    json.dumps(d)
    assert d["strategy"] == {
        "name": "DPE",
        "k1": 1.0,
        "k2": 1.0,
        "k3": 0.5,
        "coordination": "paper",
        "horizon": 1,
    }
    assert [(x["robot"], x["time"]) for x in d["decisions"][:2]] == [(0, 0.0), (1, 0.0)]
    assert all(len(x["scores"]) == 10 for x in d["decisions"])
    assert d["search_time"] == max(f["time"] for f in d["found"])
    for f in d["found"]:  # each target found by the robot covering its region, during coverage
        c = next(
            c for c in d["coverage"] if c["region"] == f["region"] and c["robot"] == f["robot"]
        )
        assert c["start"] <= f["time"] <= (c["end"] if c["end"] is not None else math.inf)


def test_time_limit_and_failures():
    office = synthetic_office(10)
    args = (office.model, office.prior, office.floor_points)
    r = run_episode(*args, strategy=DPE, seed=2, time_limit=30.0)
    assert r.outcome == "timed_out" and r.search_time is None and r.record["end_time"] == 30.0
    r = run_episode(*args, strategy=DPE, seed=2, failures={0: 0.1})
    assert r.outcome == "found_all"
    assert all(c["robot"] == 1 for c in r.record["coverage"])
    r = run_episode(*args, strategy=DPE, seed=2, failures={0: 0.1, 1: 2.0})
    assert r.outcome == "all_failed"


def test_unreachable_target_region_stalls():
    inf = math.inf
    model = TimeModel(
        spawn_travel=[[10.0, inf]], inter=[[0.0, inf], [inf, 0.0]], cover=[20.0, 20.0]
    )
    outcomes = set()
    for seed in range(10):
        r = run_episode(model, [0.5, 0.5], TWO_PTS, strategy=DPE, seed=seed, n_targets=1)
        outcomes.add(r.outcome)
        assert r.outcome == ("stalled" if r.targets[0].region == 1 else "found_all")
    assert outcomes == {"stalled", "found_all"}


def test_synthetic_office_shape():
    o = synthetic_office(25)
    assert o.model.n_regions == 25 and o.model.n_robots == 2
    assert o.kinds.count("corridor") == 5
    assert o.prior.sum() == pytest.approx(1.0) and o.prior.std() > 0
    for pts, (x0, y0, x1, y1) in zip(o.floor_points, o.boxes, strict=True):
        assert pts.shape[0] > 0
        assert np.all((pts[:, 0] >= x0 + 0.4 - 1e-9) & (pts[:, 0] <= x1 - 0.4 + 1e-9))
        assert np.all((pts[:, 1] >= y0 + 0.4 - 1e-9) & (pts[:, 1] <= y1 - 0.4 + 1e-9))
    r = run_episode(o.model, o.prior, o.floor_points, strategy=DPE, seed=0)
    for t, dt in zip(r.targets, r.detection_times, strict=True):
        assert dt == o.model.detection_time(t.region, t.xy)


def _mean_search_times(o, coordination: str) -> dict[str, float]:
    """Mean search time per strategy over seeds 0-34 (the Fig. 5.2 setting at J = 25)."""
    means = {}
    for name in ("RS", "PB", "DPE"):
        strategy = StrategyConfig(name=name, coordination=coordination)
        times = [
            run_episode(o.model, o.prior, o.floor_points, strategy=strategy, seed=s).search_time
            for s in range(35)
        ]
        means[name] = float(np.mean(times))
    return means


def test_literal_reading_lets_two_pb_robots_chase_one_region():
    # 25 regions, 2 robots, 3 targets. Under "none" (RS and PB choose from E), both
    # PB robots head for the same region and the one that loses it turns on the way,
    # which costs PB against choosing from E_i. (Through the spawn only, without
    # entry_travel, that turn cost so much that PB fell behind RS: 1012 s against 722.)
    office = synthetic_office(25)
    none, paper = _mean_search_times(office, "none"), _mean_search_times(office, "paper")
    assert none["DPE"] < none["PB"] and paper["PB"] < none["PB"]


@pytest.mark.parametrize("coordination", ["paper", "exclusive"])
def test_paper_ranking_when_rs_and_pb_choose_from_e_i(coordination):
    # SEARCH_SPEC's default: RS and PB leave regions others have chosen.
    means = _mean_search_times(synthetic_office(25), coordination)
    assert means["DPE"] < means["PB"] < means["RS"]


@st.composite
def random_world(draw):
    j = draw(st.integers(2, 8))
    n = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    centres = rng.random((j, 2)) * 30
    model = TimeModel.from_points(
        spawns=rng.random((n, 2)) * 5,
        entries=centres,
        exits=centres + rng.random((j, 2)),
        cover=rng.random(j) * 30 + 1,
    )
    prior = rng.random(j) + 0.05
    return model, prior / prior.sum(), [square_points(x, y) for x, y in centres]


@settings(max_examples=60, deadline=None)
@given(
    random_world(),
    st.sampled_from(["RS", "PB", "DPE"]),
    st.sampled_from(["paper", "none", "closer", "exclusive"]),
    st.integers(1, 2),
    st.integers(0, 1000),
)
def test_property_graph_episode_never_doubles_coverage(world, name, coordination, horizon, seed):
    model, prior, pts = world
    cfg = StrategyConfig(name=name, coordination=coordination, horizon=horizon)
    r = run_episode(model, prior, pts, strategy=cfg, seed=seed, n_targets=2, min_separation=0.0)
    assert r.outcome == "found_all"
    spans: dict[int, list[tuple[float, float]]] = {}
    for c in r.record["coverage"]:
        spans.setdefault(c["region"], []).append(
            (c["start"], c["end"] if c["end"] is not None else math.inf)
        )
    for s in spans.values():
        s.sort()
        assert all(a[1] <= b[0] for a, b in zip(s, s[1:], strict=False))
