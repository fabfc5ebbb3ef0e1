import pybullet as pb
import pytest

from rsn.grasp.sim.instruments import COUNTS, SHAPES, TYPES
from rsn.grasp.sim.piles import TRAY_HALF, build_world, make_layout, near_piles, piles_overlap
from rsn.grasp.sim.world import RigParams, new_world
from rsn.seeding import rng


def test_instrument_masses_are_catalogue_like():
    grams = {name: SHAPES[name].mass * 1000 for name in TYPES}
    assert min(grams, key=grams.get) == "scalpel"
    assert max(grams, key=grams.get) == "retractor"
    assert 10 < grams["scalpel"] < 25 and 80 < grams["retractor"] < 130


@pytest.mark.parametrize("fraction, standing", [(0.0, False), (1.0, True)])
def test_layout_holds_the_mayo_set_with_the_target_in_front(fraction, standing):
    layout = make_layout("scalpel", rng(3, "t"), standing_fraction=fraction)
    names = [p.name for p in layout.placements]
    assert {t: names.count(t) for t in TYPES} == COUNTS
    assert layout.standing is standing
    target = layout.placements[layout.target]
    assert target.name == "scalpel" and target.pile == layout.target_pile
    pile = [p for p in layout.placements if p.pile == layout.target_pile]
    assert pile[-1] is target
    assert target.position[1] <= min(p.position[1] for p in pile) + 1e-9


def test_unknown_type_is_an_error():
    with pytest.raises(ValueError, match="unknown instrument type 'spoon'"):
        make_layout("spoon", rng(3, "t"), standing_fraction=0.5)


def test_every_pile_settles_on_the_tray_without_interpenetrating_neighbours(rig_grasp):
    params = RigParams.from_config(rig_grasp["rig"])
    for trial in range(3):
        layout = make_layout(TYPES[trial], rng(4, "settle", trial), standing_fraction=0.5)
        client = new_world(params)
        try:
            bodies, _ = build_world(client, layout)
            if piles_overlap(client, bodies, layout):
                continue  # the trial redraws such a layout
            for _ in range(120):
                pb.stepSimulation(physicsClientId=client)
            for body in bodies:
                (x, y, z), _ = pb.getBasePositionAndOrientation(body, physicsClientId=client)
                assert abs(x) < TRAY_HALF[0] and abs(y) < TRAY_HALF[1] and 0 < z < 0.04
            near = near_piles(client, bodies, layout, margin=0.03)
            assert layout.target_pile in near
        finally:
            pb.disconnect(client)
