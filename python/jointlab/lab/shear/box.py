"""The direct shear box around a jointed specimen: two halves of walls and the normal servo.

Layout (the specimen spans [0, W] x [0, H], the joint crosses it from x = 0 to x = W):

- lower half: the bottom wall and two lateral walls from y = 0 up to the joint's end
  elevations y_j(0) and y_j(W), less half the gap;
- upper half: the top wall (the loading platen) and two lateral walls from the joint's end
  elevations plus half the gap up to H plus a margin, so that the upper block dilating never
  finds an opening;
- the gap between the halves (default one largest particle diameter, as a lab box leaves one)
  keeps the walls of one half off the particles of the other: discs that reach across the
  joint line (a cut specimen has them all along it) would otherwise catch on the end of the
  other half's lateral wall and add a wall force to the shear reaction;
- each gap is closed by a cover, a wall segment across it on the box's side: on the left (the
  trailing side, which the moving half leaves) the cover belongs to the fixed half, on the right
  (the leading side) to the moving half, so each cover moves away from the discs of the other
  half rather than into them and adds nothing to the reaction while it does. Without them a
  disc whose bonds break at the gap leaves the box through it (a gap of one largest diameter
  passes every disc);
- an outer boundary, half a smallest radius outside the box on every side (left and the floor
  and the lid at the lateral walls' top fixed, right with the moving half), catches what still
  finds a way out: the moving half leaves openings beside its lateral walls (on the left, above
  the joint, where it moved away). No disc of the specimen touches it, so it changes nothing
  unless a disc leaves;
- the moving half gets the shear velocity along +x on every wall; the other half is fixed. On
  the moving upper half the top wall's servo keeps the horizontal velocity (the servo only sets
  the component along its own direction).
- The top wall carries the normal servo: CNL, or CNS with sigma_n = sigma_n0 + k_cns delta_n
  (docs/engine.md, "Walls and servos"; eq. 16 of the CNS roughness study). With ``upper_rotation``
  the top wall is two halves, each servo-controlled on its own, so the upper block may tilt (the
  improved shear box genesis study saw joint rotation from asperity degradation); one rigid top wall
  keeps it level.

All walls are frictionless ("platen" law: the specimen's platen parameters), as the papers'
shear boxes are: the box only pushes, the joint alone resists.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from jointlab.errors import JointlabError
from jointlab.specimen.jointed import JointedSpecimen

# The upper lateral walls reach this fraction of the specimen height above its top: far more
# than any joint dilates (a few mm on a 70 mm box).
LATERAL_MARGIN = 0.5


@dataclass
class ShearBox:
    """Wall indices of the box and its servos; ``moving`` is "upper" or "lower"."""

    upper: list[int]
    lower: list[int]
    tops: list[int]
    servos: list[int]
    moving: str
    width: float
    # The normal servo's settings, for the servos that take over when shearing starts.
    normal_stress: float
    k_cns: float | None
    gain: float
    vmax: float
    area: float
    # The shearing servos' integral gain (NormalConfig.servo_integral_gain).
    integral_gain: float = 0.0
    # x displacement of the moving half's first wall when shearing started.
    x0: float = 0.0
    # The outer boundary (m): the lateral walls' top, and how far outside the box's lines the
    # outer walls stand; with x in [-margin, width + shear displacement + margin] and y in
    # [-margin, top_y], the region a disc in the box stays in.
    top_y: float = float("inf")
    margin: float = 0.0
    # The outer boundary's walls (also in ``upper`` or ``lower``): left, floor, lid, right.
    outer: list[int] = field(default_factory=list)

    @property
    def moving_walls(self) -> list[int]:
        return self.upper if self.moving == "upper" else self.lower

    def start_shearing(self, world, velocity: float) -> None:
        """Set the moving half going at `velocity` (m/s, +x). The consolidation servos (always
        CNL: a CNS target would drift with the consolidation's own closure) hand over to the
        shearing servos, CNL or CNS, whose delta_n counts from here, as does the shear
        displacement."""
        self.x0 = float(world.wall_displacements[self.moving_walls[0], 0])
        for w in self.moving_walls:
            vy = float(world.wall_velocities[w, 1])
            world.set_wall_velocity(w, (float(velocity), vy))
        for s in self.servos:
            world.set_servo_enabled(s, False)
        self.servos = [self._servo(world, t, self.k_cns, self.integral_gain) for t in self.tops]

    def _servo(self, world, top: int, k_cns: float | None, integral: float = 0.0) -> int:
        s = world.add_servo(
            [top],
            (0.0, -1.0),
            self.normal_stress,
            area=self.area,
            gain=self.gain,
            vmax=self.vmax,
            k_cns=k_cns,
        )
        if integral > 0:
            world.set_servo_integral_gain(s, integral)
        return s

    def shear_displacement(self, world) -> float:
        """How far the moving half has gone along x since shearing started (m)."""
        return float(world.wall_displacements[self.moving_walls[0], 0] - self.x0)

    def reaction(self, world) -> float:
        """Force resisting the moving half along x (N per metre), positive against +x
        motion: what the joint transmits, as a lab machine's load cell reads it."""
        f = world.wall_forces
        return -float(f[self.moving_walls, 0].sum())

    def normal(self, world) -> dict[str, float]:
        """Measured and target normal stress over the whole top (Pa), and the mean normal
        displacement (m, dilation positive) of the top walls since shearing started."""
        ss = [world.servo(s) for s in self.servos]
        k = len(ss)
        return {
            "normal_stress_pa": sum(s["measured_stress"] for s in ss) / k,
            "normal_stress_target_pa": sum(s["target_stress"] for s in ss) / k,
            "normal_displacement_m": sum(s["delta_n"] for s in ss) / k,
        }

    def lost_particles(self, world) -> int:
        """How many disc centres are outside the box's outer boundary: left of it, right of
        the leading side's (width plus the shear displacement), below the floor or above the
        lid at the lateral walls' top."""
        p = world.positions
        m = self.margin
        right = self.width + max(self.shear_displacement(world), 0.0) + m
        x, y = p[:, 0], p[:, 1]
        return int(np.count_nonzero((x < -m) | (x > right) | (y < -m) | (y > self.top_y)))

    def tilt(self, world) -> float:
        """Rotation of the top (rad, counter-clockwise) from the two halves' heights; 0 when
        the top is one wall."""
        if len(self.tops) < 2:
            return 0.0
        d = world.wall_displacements
        return float(np.arctan2(d[self.tops[1], 1] - d[self.tops[0], 1], self.width / 2))


def check_gap(polyline: np.ndarray, height: float, gap: float) -> None:
    """The gap between the halves must leave both halves a lateral wall at both ends of the
    joint: half the gap below the joint's end elevations and half above. A wider gap leaves a
    block with no wall to push it, and the box shears nothing (a 20 mm gap in a 12 mm specimen
    ran to a peak of 2e-15 MPa). Raises JointlabError naming box.gap."""
    ends = (float(polyline[0, 1]), float(polyline[-1, 1]))
    room = min(min(ends), height - max(ends))
    if not 0.5 * gap < room:
        raise JointlabError(
            f"box.gap = {gap * 1e3:.4g} mm leaves a half of the box without a lateral wall: "
            f"the joint ends {room * 1e3:.4g} mm from the specimen's top or bottom, so the gap "
            f"must be below {2 * room * 1e3:.4g} mm (a few grain sizes is usual)"
        )


def build_shear_box(
    js: JointedSpecimen,
    *,
    moving: str,
    normal_stress: float,
    k_cns: float | None,
    upper_rotation: bool,
    servo_gain: float,
    servo_vmax: float,
    gap: float,
    servo_integral_gain: float = 0.0,
) -> ShearBox:
    """Replace the specimen's four genesis walls by the shear box and put the normal servo on
    the top. The servo holds its target from now on (consolidation)."""
    spec = js.specimen
    w = spec.world
    width, height = spec.width, spec.height
    poly = js.polyline
    y_left, y_right = float(poly[0, 1]), float(poly[-1, 1])
    check_gap(poly, height, gap)
    top_y = height + LATERAL_MARGIN * height
    walls = spec.walls
    # Keep the bottom; the top and the sides are re-made (indices shift on removal).
    gone = [walls["right"], walls["top"], walls["left"]]
    w.remove_walls(gone)
    bottom = walls["bottom"] - sum(g < walls["bottom"] for g in gone)
    law = "platen"
    g = 0.5 * gap
    lower_left = w.add_wall((0.0, y_left - g), (0.0, 0.0), law)
    lower_right = w.add_wall((width, 0.0), (width, y_right - g), law)
    upper_left = w.add_wall((0.0, top_y), (0.0, y_left + g), law)
    upper_right = w.add_wall((width, y_right + g), (width, top_y), law)
    covers = {"fixed": [], "moving": []}
    if g > 0:
        covers["fixed"].append(w.add_wall((0.0, y_left + g), (0.0, y_left - g), law))
        covers["moving"].append(w.add_wall((width, y_right - g), (width, y_right + g), law))
    # The outer boundary; the lid and the floor reach past any shear displacement the config
    # allows (half the width).
    m = 0.5 * float(spec.world.radii.min())
    far = 2 * width + m
    outer = [
        w.add_wall((-m, top_y), (-m, -m), law),
        w.add_wall((-m, -m), (far, -m), law),
        w.add_wall((far, top_y), (-m, top_y), law),
        w.add_wall((width + m, -m), (width + m, top_y), law),
    ]
    covers["fixed"] += outer[:3]
    covers["moving"].append(outer[3])
    upper_covers = covers["moving" if moving == "upper" else "fixed"]
    lower_covers = covers["fixed" if moving == "upper" else "moving"]
    if upper_rotation:
        half = width / 2
        tops = [
            w.add_wall((half, height), (0.0, height), law),
            w.add_wall((width, height), (half, height), law),
        ]
        area = half
    else:
        tops = [w.add_wall((width, height), (0.0, height), law)]
        area = width
    box = ShearBox(
        upper=[*tops, upper_left, upper_right, *upper_covers],
        lower=[bottom, lower_left, lower_right, *lower_covers],
        tops=tops,
        servos=[],
        moving=moving,
        width=width,
        normal_stress=normal_stress,
        k_cns=k_cns,
        gain=servo_gain,
        vmax=servo_vmax,
        area=area,
        integral_gain=servo_integral_gain,
        top_y=top_y,
        margin=m,
        outer=outer,
    )
    box.servos = [box._servo(w, t, None) for t in tops]
    return box
