"""What a direct shear test samples besides the walls: the contacts across the joint and the
measurement circles along it (docs/engine.md, "Measurements"). The sums run in the engine."""

from __future__ import annotations

import numpy as np

from jointlab.specimen.jointed import JointedSpecimen


def circle_centres(js: JointedSpecimen, count: int, radius: float) -> np.ndarray:
    """``count`` centres on the joint, evenly spaced in x between one radius from either end (the
    soft gypsum joint study placed six along its profile), each at the profile's elevation there."""
    if count == 0:
        return np.zeros((0, 2))
    x0, x1 = js.polyline[0, 0] + radius, js.polyline[-1, 0] - radius
    x = np.linspace(x0, x1, count) if count > 1 else np.array([0.5 * (x0 + x1)])
    y = np.interp(x, js.polyline[:, 0], js.polyline[:, 1])
    return np.column_stack([x, y])


class ShearGauge:
    """The samples of the joint: the cross-joint contact sum and the circles' stresses."""

    def __init__(self, joint: int, length: float, centres, radius: float, sign: float):
        self.joint = int(joint)
        self.length = float(length)
        self.centres = np.asarray(centres, dtype=float)
        self.radius = float(radius)
        # +1 when the lower half moves (it drags the upper block along +x), -1 when the upper
        # half moves (the lower block holds it back): the shear stress is then positive.
        self.sign = float(sign)

    def sample(self, world) -> dict[str, float]:
        s = world.joint_contact_sum(self.joint)
        # force_y is what the lower block pushes the upper one up with: the compression.
        row = {
            "shear_stress_contacts_pa": self.sign * s["force_x"] / self.length,
            "normal_stress_contacts_pa": s["force_y"] / self.length,
            "joint_contacts": s["contacts"],
            "joint_contacts_other": s["other"],
            "joint_contacts_bonded": s["bonded"],
        }
        if len(self.centres):
            m = world.measure_stress(self.centres, self.radius)
            for k in range(len(self.centres)):
                # Compression positive: sxy of the circle is the shear stress it carries.
                row[f"circle{k + 1}_shear_stress_pa"] = self.sign * float(m["sxy"][k])
                row[f"circle{k + 1}_normal_stress_pa"] = float(m["syy"][k])
        return row
