"""The adaptive protocol arg: the current in the circuit, the held-load reading, the bench (its
positive control and sensing error), the branch from RG's run, and RG against ARG paired."""

import math

import numpy as np
import pybullet as pb
import pytest
from trace_factory import study_trace

from rsn.grasp.analysis.comparison import paired_comparison
from rsn.grasp.analysis.outcomes import trial_outcomes
from rsn.grasp.control.adaptive import AdaptiveParams, held_load
from rsn.grasp.control.forces import Calibration
from rsn.grasp.control.motions import Logger, hold, travel
from rsn.grasp.control.protocols import Pick, controller, pick
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL
from rsn.grasp.sim.instruments import SHAPES
from rsn.grasp.sim.magnet import GRAVITY
from rsn.grasp.sim.piles import Layout, Placement, build_world, on_pad
from rsn.grasp.sim.world import RigParams, new_world
from rsn.grasp.studies.adaptive_known_loads import CASES, BenchCase, adaptive_bench, bench_trial
from rsn.grasp.studies.paired_scene import SceneSpec, run_scene
from rsn.grasp.studies.positive_control import bench_world, top_down_approach
from rsn.seeding import rng
from rsn.stats import mean_interval


def test_held_load_weighs_a_known_load_and_cancels_its_moment(rig_grasp):
    params = RigParams.from_config(rig_grasp["rig"])
    gains = np.array([1.08, 0.93, 1.02, 0.95])
    disc, weight = params.disc_mass * GRAVITY, 0.05 * GRAVITY
    empty = gains * (params.sensor_preload - disc / 4)
    calibration = Calibration(empty, empty + 1.0)
    # 50 g hanging off-centre: the moment splits across the up/down pair.
    moment = 0.02 * weight
    loads = -(disc + weight) / 4 + np.array([1, -1, 0, 0]) * moment / (2 * params.sensor_radius)
    sensed, sensed_moment = held_load(gains * (params.sensor_preload + loads), calibration, params)
    assert sensed == pytest.approx(weight, rel=1e-9)
    assert sensed_moment == pytest.approx(moment, rel=1e-9)
    assert held_load(empty, calibration, params)[0] == pytest.approx(0.0, abs=1e-12)


def test_a_held_part_lets_go_where_the_square_of_the_current_meets_its_weight(
    rig_grasp, rig_calibration
):
    # A scalpel seated on the whole face, held still face down: it holds while
    # (I / I_max)^2 * pull > weight and drops in the first step below.
    gains, calibration = rig_calibration
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    try:
        shape_z = 0.0015 / 2 + 0.0002
        layout = Layout([Placement("scalpel", (0.0, 0.0, shape_z), (0, 0, 0, 1), 0)], 0, 0, False)
        (body,), _ = build_world(client, layout)
        face = np.array([-0.02, 0.0, 0.0015 + 0.0001])
        effector = EndEffector(
            client, params, {body: 0.0015}, gains, rng(0, "test"), face, VERTICAL
        )
        log = Logger(effector, calibration, {})
        effector.magnet_on = True
        hold(effector, log, "grasp", 0.1)
        effector.position = effector.position + np.array([0.0, 0.0, 0.02])
        hold(effector, log, "lift", 0.2)
        (pull,) = [seated for _, seated in effector.magnet.held.values()]
        release = math.sqrt(effector.magnet.mass(body) * GRAVITY / pull)
        currents = np.arange(1.0, 0.0, -0.01)
        for current in currents:
            effector.magnet.current = current
            hold(effector, log, "shed", 0.03)
            if body not in effector.magnet.held:
                break
        assert release - 0.02 <= current <= release + 0.005
    finally:
        pb.disconnect(client)
    with pytest.raises(ValueError, match="current share"):
        effector.magnet.current = 1.5


def test_flux_propagation_pulls_a_touching_part_with_its_rated_force_and_no_more(
    rig_grasp, rig_calibration
):
    # Two scalpels stacked on the tray, the face seated on the top one. The one beneath is
    # pulled towards it with propagation_force x flux share in all, over however many contact
    # points the solver gives the touch (10 here), not that force at each point: at ten times
    # its rating it was drawn up through the held scalpel onto the face and held there.
    # Lifted, the magnet holds the top one alone, and the sensors weigh one scalpel.
    gains, calibration = rig_calibration
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    try:
        thick = 0.0015
        layout = Layout(
            [
                Placement("scalpel", (0.0, 0.0, thick / 2 + 0.0001), (0, 0, 0, 1), 0),
                Placement("scalpel", (0.0, 0.0, 1.5 * thick + 0.0002), (0, 0, 0, 1), 0),
            ],
            1,
            0,
            False,
        )
        (lower, upper), _ = build_world(client, layout)
        for _ in range(40):
            pb.stepSimulation(physicsClientId=client)
        top = pb.getBasePositionAndOrientation(upper, physicsClientId=client)[0][2] + thick / 2
        effector = EndEffector(
            client,
            params,
            {lower: thick, upper: thick},
            gains,
            rng(0, "test"),
            np.array([-0.02, 0.0, top + 0.0001]),
            VERTICAL,
        )
        log = Logger(effector, calibration, {})
        effector.magnet_on = True
        hold(effector, log, "grasp", 0.1)
        magnet = effector.magnet
        assert list(magnet.held) == [upper]
        pulls = [force for part, _, force in magnet.attractions if part == lower]
        assert len(pulls) > 1
        rated = params.magnet.propagation_force * magnet.flux[upper]
        assert sum(np.linalg.norm(force) for force in pulls) == pytest.approx(rated, rel=1e-9)
        travel(effector, log, "lift", effector.position + np.array([0.0, 0.0, 0.02]), VERTICAL, 0.6)
        hold(effector, log, "lift", 0.3)
        assert list(magnet.held) == [upper]
        raw = effector.read(hold(effector, log, "sense", 0.05))
        sensed_g = 1000 * held_load(raw, calibration, params)[0] / GRAVITY
        assert sensed_g == pytest.approx(1000 * magnet.mass(upper), abs=3.0)
    finally:
        pb.disconnect(client)


def test_positive_control_rg_lifts_two_scalpels_and_arg_sheds_one(rig_grasp, rig_calibration):
    gains, calibration = rig_calibration
    case = BenchCase("scalpel", "scalpel", 6.0)
    rg = bench_trial(case, "rg", rig_grasp, calibration, gains)
    arg = bench_trial(case, "arg", rig_grasp, calibration, gains)
    assert rg["n_picked"] == 2 and rg["sensed_g"] is None
    assert arg["true_held_count"] == 2 and arg["n_picked"] == 1 and arg["n_sheds"] >= 1
    assert abs(arg["sensed_g"] - arg["true_held_g"]) < 3.0
    assert arg["one_g"] == 15.0 and arg["current"] < 1.0


def test_arg_goes_back_once_for_a_target_its_shedding_let_go(rig_grasp, rig_calibration):
    # A lone scalpel the controller is told weighs 5 g: its 15 g reads as more than one, so
    # ARG sheds until it lets go (nothing is left), goes back down once under RG's approach
    # and lifts it again, sheds it again, and stops there (regrasps = 1).
    gains, calibration = rig_calibration
    adaptive = rig_grasp["adaptive"]
    grasp = {
        **rig_grasp,
        "adaptive": {**adaptive, "min_current": 0.05, "masses_g": {"scalpel": 5.0}},
    }
    shape = SHAPES["scalpel"]
    layout = Layout(
        [Placement("scalpel", (0.0, 0.0, shape.thickness / 2 + 0.0002), (0, 0, 0, 1), 0)],
        0,
        0,
        False,
    )
    x, y, _, _ = max(shape.boxes, key=lambda box: box[2])
    approach = top_down_approach(np.array([x, y, shape.thickness]))
    with bench_world(layout, grasp, gains, rng(0, "test", "regrasp")) as (client, bodies, effector):
        log = Logger(effector, calibration, {"protocol": "arg", "instrument": "scalpel"})
        state = Pick(effector, calibration, grasp, approach, client, bodies[0], log)
        outcome = pick(state, controller("arg"))
        picked = on_pad(client, bodies)
    assert adaptive["regrasps"] == 1 and outcome["regrasps"] == 1
    phases = [row["phase"] for row in log.rows]
    starts = zip(["", *phases[:-1]], phases, strict=True)
    grasps = sum(1 for before, now in starts if now == "grasp" and before != "grasp")
    assert grasps == 2 and outcome["n_sheds"] >= 2
    assert outcome["sensed_g"] == pytest.approx(1000 * shape.mass, abs=3.0)
    assert outcome["held_g"] < adaptive["margin_g"] and picked == []


@pytest.mark.slow
def test_bench_arg_ends_with_one_and_weighs_every_load_within_3_g(rig_grasp, rig_calibration):
    gains, calibration = rig_calibration
    table = adaptive_bench(rig_grasp, calibration, gains, CASES)
    arg = table[table["protocol"] == "arg"]
    assert (arg["n_picked"] == 1).all()
    weighed = arg["error_g"].dropna()
    assert len(weighed) >= len(arg) - 2 and weighed.abs().max() < 3.0
    # The control is not empty: RG lifts both instruments of at least half the pairs.
    pairs = table[(table["protocol"] == "rg") & table["case"].str.contains("+", regex=False)]
    assert (pairs["n_picked"] >= 2).sum() >= len(pairs) // 2


def test_arg_branches_from_rgs_run_which_it_leaves_unchanged(rig_grasp, rig_calibration):
    gains, calibration = rig_calibration
    spec = SceneSpec("powered", "scalpel", 0, 0)
    (rg, _), (arg, summary) = run_scene(
        spec, ["rg", "arg"], rig_grasp, 1, calibration, gains, 0.0075
    )
    ((alone, _),) = run_scene(spec, ["rg"], rig_grasp, 1, calibration, gains, 0.0075)
    assert rg.equals(alone)
    # ARG's run before it first sheds, transfers or releases (a regrasp moves again later).
    shared = arg["phase"].isin(["shed", "transfer", "release"]).cumsum() == 0
    lifted = rg.loc[~rg["phase"].isin(["transfer", "release"])]
    columns = ["time_s", "phase", "raw_up", "f_up", "theta_deg"]
    # Up to the top of the lift arg is RG's run (only the last, partial sample may differ).
    assert arg.loc[shared, columns].iloc[:-1].equals(lifted[columns].iloc[: shared.sum() - 1])
    assert (arg["trial"] == "powered_arg_scalpel_000").all() and summary["protocol"] == "arg"
    assert summary["sensed_g"] is not None and summary["one_g"] == 15.0


def test_adaptive_settings_are_checked_and_an_unknown_type_takes_the_nearest_mass(rig_grasp):
    settings = AdaptiveParams.from_config(rig_grasp["adaptive"])
    assert settings.one_instrument("hemostat", 0.0) == 41
    assert settings.one_instrument(None, 33.0) == 37  # nearest: babcock
    with pytest.raises(ValueError, match="has no 'clamp'"):
        settings.one_instrument("clamp", 0.0)
    with pytest.raises(ValueError, match="min_current"):
        AdaptiveParams.from_config({**rig_grasp["adaptive"], "min_current": 0.0})


def test_rg_against_arg_counts_double_picks_with_mcnemar():
    # 20 scenes: both succeed everywhere; RG lifts two in scenes 0-3, ARG in scene 0 only.
    frames = [
        study_trace("powered", protocol, "scalpel", scene, 2 if scene < limit else 1)
        for protocol, limit in (("rg", 4), ("arg", 1))
        for scene in range(20)
    ]
    outcomes = trial_outcomes([f for _, f in frames], [f"{stem}.csv" for stem, _ in frames])
    headline, _ = paired_comparison(outcomes, protocols=("rg", "arg"))
    alarms = headline["false_alarms"]
    assert alarms["rg"]["count"] == 4 and alarms["arg"]["count"] == 1
    assert alarms["rg_minus_arg"] == pytest.approx(3 / 20)
    assert alarms["mcnemar_p"] == pytest.approx(0.5**3)  # 3 discordant, all against RG
    assert headline["mcnemar_p"] == 1.0  # success: no discordant pair


def test_mean_interval_is_the_t_interval():
    interval = mean_interval([1.0, 2.0, 3.0])
    half = 4.302652729911275 * 1.0 / math.sqrt(3)
    assert interval["mean"] == 2.0 and interval["n"] == 3
    assert interval["low"] == pytest.approx(2.0 - half) and interval["high"] == pytest.approx(
        2 + half
    )
    assert mean_interval([5.0]) == {"mean": 5.0, "low": 5.0, "high": 5.0, "n": 1}
    assert mean_interval([]) is None
