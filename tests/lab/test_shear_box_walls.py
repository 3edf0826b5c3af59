"""The shear box's walls: the covers across the gaps keep a loose disc in the box, and
particles_lost counts disc centres outside it. On the fast tier's 20 x 12 mm cut specimen (the
genesis shared with the other shear tests)."""

import numpy as np
import pytest
from shear_configs import SMALL, config

from jointlab.lab.shear import run as shear
from jointlab.lab.shear.box import build_shear_box


@pytest.fixture
def boxed():
    cfg = config(specimen=SMALL, box={"moving": "upper"})
    js = shear.build_jointed_specimen(cfg.specimen, cfg.material, cfg.joint)
    gap = 2 * js.specimen.r_max
    box = build_shear_box(
        js,
        moving="upper",
        normal_stress=cfg.normal.stress,
        k_cns=None,
        upper_rotation=False,
        servo_gain=0.5,
        servo_vmax=0.1,
        gap=gap,
    )
    return js, box, gap


def test_a_covered_gap_holds_a_disc_thrown_at_it(boxed):
    js, box, gap = boxed
    w = js.world
    y_gap = float(js.polyline[-1, 1])
    # The disc nearest the right end of the joint line, set loose (no bond can hold a disc
    # thrown at 5 m/s, the speed of the one the demo lost) and sent at the gap.
    p = w.positions
    i = int(np.argmin((p[:, 0] - js.specimen.width) ** 2 + (p[:, 1] - y_gap) ** 2))
    r = w.radii[i]
    assert 2 * r <= gap  # without the cover this disc passes the gap
    pos = p.copy()
    pos[i] = (js.specimen.width - 1.5 * r, y_gap)
    w.set_positions(pos)
    v = np.zeros((len(w), 2))
    v[i] = (5.0, 0.0)
    w.set_velocities(v)
    w.fix([i], x=False, y=True, rotation=False)  # along the joint line, straight at the gap
    assert box.lost_particles(w) == 0
    w.cycle(2000)
    x = w.positions[i, 0]
    # It bounced off the cover: its centre stays inside, at most a radius behind the wall line
    # less the overlap the wall's spring allows.
    assert x < js.specimen.width and box.lost_particles(w) == 0


def test_the_lid_holds_a_disc_thrown_up_over_the_top(boxed):
    js, box, _ = boxed
    w = js.world
    # A new, unbonded disc above the top platen, between the upper half's lateral walls,
    # flying up at 5 m/s.
    r = js.specimen.r_min
    i = w.add_particles(np.array([[js.specimen.width / 2, box.top_y - 3 * r]]), np.array([r]))
    v = np.zeros((len(w), 2))
    v[i] = (0.0, 5.0)
    w.set_velocities(v)
    w.cycle(2000)
    assert w.positions[i, 1] < box.top_y and box.lost_particles(w) == 0


def test_no_disc_of_the_specimen_touches_the_outer_boundary(boxed):
    js, box, _ = boxed
    w = js.world
    w.cycle(10)
    touched = set(w.contacts(walls=True)["a"].tolist())  # a: the wall of each wall contact
    assert box.margin > 0 and len(box.outer) == 4
    assert touched and not set(box.outer) & touched


def test_lost_particles_counts_centres_outside_the_box(boxed):
    js, box, _ = boxed
    w = js.world
    pos = w.positions.copy()
    width, top, m = js.specimen.width, box.top_y, box.margin
    pos[:4] = [(-m - 1e-3, 5e-3), (width + m + 1e-3, 5e-3), (5e-3, -m - 1e-3), (5e-3, top + 1e-3)]
    w.set_positions(pos)
    assert box.lost_particles(w) == 4
