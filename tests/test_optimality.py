"""The exact optimum and strategy values against brute-force enumeration (J ≤ 4).

The brute force shares nothing with the recursion but the model's rules: it walks
every order of choices, builds each order's schedule (when each region's coverage
starts) and integrates the search-time distribution numerically (``scipy``).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import integrate

from mjsearch.planning import optimality as opt


def _model(seed: int, j: int, g: int) -> opt.GapModel:
    rng = np.random.default_rng(seed)
    pts = rng.random((j, 2)) * 20
    exits = pts + rng.normal(0, 1.0, (j, 2))
    spawns = rng.random((2, 2)) * 20
    prior = rng.random(j) + 0.2
    return opt.model_from_arrays(
        prior / prior.sum(),
        np.linalg.norm(spawns[:, None] - pts[None], axis=2) / 0.5,
        np.linalg.norm(exits[:, None] - pts[None], axis=2) / 0.5,
        rng.random(j) * 40 + 10,
        g,
    )


def _paths(model: opt.GapModel, pick=None):
    """Every run of decisions ``(probability, starts)`` (region → coverage start, s) when
    each free robot takes any allowed region (``pick``: a strategy's distribution)."""

    def walk(covered, robots, now, starts, prob):
        free = [k for k, s in enumerate(robots) if s[0] == "free"]
        if free:
            r = free[0]
            allowed = opt.options(model, covered, robots, r)
            choices = pick(model, covered, robots, r) if pick else [(1.0, n) for n in allowed]
            if not choices:
                yield from walk(covered, opt._replace(robots, r, ("idle",)), now, starts, prob)
            for p, n in choices:
                t0 = float(model.travel_from(robots[r][1], r)[n])
                busy = ("busy", n, t0, t0 + float(model.cover[n]))
                yield from walk(
                    covered, opt._replace(robots, r, busy), now, {**starts, n: now + t0}, prob * p
                )
            return
        busy = [s for s in robots if s[0] == "busy"]
        if not busy:
            yield prob, starts
            return
        t = min(s[3] for s in busy)
        covered, robots = opt._after(covered, robots, t)
        yield from walk(covered, robots, now + t, starts, prob)

    start = tuple(("free", None) for _ in range(model.n_robots))
    yield from walk(frozenset(), start, 0.0, {}, 1.0)


def _quadrature(model: opt.GapModel, starts: dict) -> float:
    """E[max of G detection times] = ∫ 1 − F(s)^G ds for one schedule, numerically."""
    if set(starts) != {n for n in range(model.n_regions) if model.prior[n] > 0}:
        return math.inf

    def cdf(s: float) -> float:
        return sum(
            model.prior[n] * min(max((s - s0) / model.cover[n], 0.0), 1.0)
            for n, s0 in starts.items()
        )

    end = max(s0 + model.cover[n] for n, s0 in starts.items())
    knots = sorted({x for n, s0 in starts.items() for x in (s0, s0 + model.cover[n])})
    value, _ = integrate.quad(
        lambda s: 1.0 - cdf(s) ** model.n_targets, 0.0, end, points=knots, limit=400
    )
    return value


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("j", [2, 3, 4])
def test_with_one_target_the_optimum_is_the_best_order(seed, j):
    # One target: nothing is learnt before the end, so the best policy is the best order.
    model = _model(seed, j, 1)
    brute = min(_quadrature(model, starts) for _, starts in _paths(model))
    assert opt.expected_search_time(model) == pytest.approx(brute, rel=1e-7)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("g", [2, 3])
def test_each_order_is_valued_exactly_and_the_optimum_is_no_worse(seed, g):
    model = _model(seed, 4, g)
    values = [_quadrature(model, starts) for _, starts in _paths(model)]
    best = opt.expected_search_time(model)
    assert best <= min(values) * (1 + 1e-9)
    # A policy that ignores what it finds is one of those orders; the recursion
    # values PB's (a fixed order here) exactly.
    (pb,) = list(_paths(model, opt.highest_probability))
    assert opt.expected_search_time(model, opt.highest_probability) == pytest.approx(
        _quadrature(model, pb[1]), rel=1e-7
    )


@pytest.mark.parametrize("seed", range(3))
def test_random_selection_averages_every_order_it_can_draw(seed):
    model = _model(seed, 4, 3)
    paths = list(_paths(model, opt.random_selection))
    assert sum(p for p, _ in paths) == pytest.approx(1.0)
    brute = sum(p * _quadrature(model, starts) for p, starts in paths)
    assert opt.expected_search_time(model, opt.random_selection) == pytest.approx(brute, rel=1e-7)


@pytest.mark.parametrize("horizon", [1, 4])
def test_dpe_is_valued_on_its_own_order(horizon):
    model = _model(7, 4, 2)
    chooser = opt.dpe(horizon)
    paths = list(_paths(model, chooser))
    brute = sum(p * _quadrature(model, starts) for p, starts in paths)
    assert opt.expected_search_time(model, chooser) == pytest.approx(brute, rel=1e-7)


def _adaptive_value(model, first, second_by_found, grid: int = 300) -> float:
    """E[search time] of a policy whose t = 0 choices are ``first`` (robot 0, robot 1) and
    whose next free robot takes ``second_by_found[k]`` with ``k`` targets found by then
    (J = 4, G = 2), by enumerating target regions and a midpoint grid of moments."""
    a, b = first
    t_a = model.spawn_travel[0, a]
    t_b = model.spawn_travel[1, b]
    end_a, end_b = t_a + model.cover[a], t_b + model.cover[b]
    r, t1 = (0, end_a) if end_a <= end_b else (1, end_b)
    place = a if r == 0 else b
    other_end = end_b if r == 0 else end_a
    rest = [n for n in range(4) if n not in (a, b)]
    u = (np.arange(grid) + 0.5) / grid
    u1, u2 = np.meshgrid(u, u, indexing="ij")
    total = 0.0
    for n1, n2 in itertools.product(range(4), repeat=2):
        w = model.prior[n1] * model.prior[n2]
        starts0 = {a: t_a, b: t_b}
        found = sum(
            (n in starts0) * (starts0.get(n, 0) + uu * model.cover[n] <= t1)
            for n, uu in ((n1, u1), (n2, u2))
        )
        value = np.zeros_like(u1)
        for k in (0, 1, 2):
            third = second_by_found[k]
            fourth = next(n for n in rest if n != third)
            s3 = t1 + model.inter[place, third]
            e3 = s3 + model.cover[third]
            # The other robot frees at other_end; the next free one takes the last region.
            if e3 <= other_end:
                s4 = e3 + model.inter[third, fourth]
            else:
                s4 = other_end + model.inter[b if r == 0 else a, fourth]
            starts = {**starts0, third: s3, fourth: s4}
            times = np.maximum(starts[n1] + u1 * model.cover[n1], starts[n2] + u2 * model.cover[n2])
            value = np.where(found == k, times, value)
        total += w * value.mean()
    return total


def test_the_optimum_uses_what_was_found_and_matches_brute_force():
    model = _model(3, 4, 2)
    best = math.inf
    for a, b in itertools.permutations(range(4), 2):
        rest = [n for n in range(4) if n not in (a, b)]
        for k0, k1 in itertools.product(rest, repeat=2):
            value = _adaptive_value(model, (a, b), {0: k0, 1: k1, 2: k0})
            best = min(best, value)
    assert opt.expected_search_time(model) == pytest.approx(best, rel=2e-3)


def test_bad_models_are_refused():
    with pytest.raises(ValueError, match="1 … 8 regions"):
        _model(0, 9, 1)
    with pytest.raises(ValueError, match="cover"):
        opt.model_from_arrays([0.5, 0.5], np.ones((2, 2)), np.ones((2, 2)), [1.0, 0.0], 1)
    with pytest.raises(ValueError, match="n_targets"):
        opt.model_from_arrays([0.5, 0.5], np.ones((2, 2)), np.ones((2, 2)), [1.0, 1.0], 0)


def test_the_gap_table_orders_the_optimum_first():
    table = opt.gap_table(_model(1, 5, 3))
    assert set(table) == {"optimum", "RS", "PB", "DPE H=1", "DPE H=J"}
    assert all(table["optimum"] <= v * (1 + 1e-9) for v in table.values())


def test_the_gap_experiment_writes_its_table_and_report(tmp_path):
    from mjsearch.experiments.gap import load_gap_experiment, parse_gap_experiment, run_gap

    bundled = load_gap_experiment("optimality_gap")
    assert bundled.worlds[0] == "small_04" and bundled.robots == 2
    experiment = parse_gap_experiment('name = "t"\nworlds = ["small_04"]\ntargets = 2\n', "t")
    (row,) = run_gap(experiment, tmp_path)
    assert row["regions"] == 4 and row["optimum_s"] <= min(row[s] for s in opt.STRATEGIES)
    report = (tmp_path / "report.md").read_text()
    assert "| small_04 | 4 |" in report and "DPE H=J" in report
    assert (tmp_path / "gap.csv").read_text().startswith("world,regions,targets,optimum_s,RS")


@pytest.mark.parametrize(
    "text, says",
    [
        ('worlds = []', "worlds must be"),
        ('worlds = ["small_04"]\ntargets = 0', "targets must be"),
        ('worlds = ["small_04"]\nrobots = 3', "robots must be 2"),
        ('worlds = ["small_04"]\nseeds = 3', "unknown key 'seeds'"),
    ],
)
def test_a_bad_gap_file_is_one_line_naming_the_key(text, says):
    from mjsearch.experiments.gap import parse_gap_experiment
    from mjsearch.experiments.spec import ExperimentError

    with pytest.raises(ExperimentError, match=says) as exc:
        parse_gap_experiment(text, "bad.toml")
    assert "\n" not in str(exc.value)


def test_a_world_too_large_for_the_exact_optimum_is_refused():
    from mjsearch.experiments.gap import world_model
    from mjsearch.experiments.spec import ExperimentError

    with pytest.raises(ExperimentError, match="≤ 8"):
        world_model("office_10", 3)
