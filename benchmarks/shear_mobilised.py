"""Measure the smooth joint's mobilised start (docs/shear.md, "Known limits"): the improved shear
box genesis study's planar mortar joint (the set-up of tests/lab/test_shear_joint.py) sheared by ten
diameters, or the 20 deg saw-tooth of tests/lab/test_shear_sawtooth.py, with ``sj_shear_start``
unloaded or mobilised.

    PYTHONPATH=python python benchmarks/shear_mobilised.py planar --stress 7e6 --start mobilised
    PYTHONPATH=python python benchmarks/shear_mobilised.py sawtooth --start mobilised

Prints one JSON line of figures (tau / (mu sigma_n) past 1 mm of slip, cracks, contacts)."""

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "lab"))
from shear_configs import config, mortar_config  # noqa: E402

from jointlab.lab.shear.run import run_shear  # noqa: E402


def planar(stress: float, start: str, ks: str, closure: str):
    law = {"sj_ks": ks, "sj_closure": closure, "sj_shear_start": start}
    return mortar_config(law, stress=stress), 0.7


def sawtooth(start: str, closure: str):
    """The cut 200 GPa/m joint of the saw-tooth test's CNL runs, or (geometric) its shear box
    genesis 20 GPa/m joint."""
    law = {"sj_ks": "8 GPa/m", "sj_fric": 0.5, "sj_shear_start": start}
    if closure == "geometric":
        law |= {"sj_kn": "20 GPa/m", "sj_closure": "geometric"}
    else:
        law |= {"sj_kn": "200 GPa/m"}
    return config(
        joint={
            "method": "shear_box" if closure == "geometric" else "cut",
            "law": law,
            "profile": {"kind": "sawtooth", "angle": 20.0, "base": "10 mm"},
        },
        material={"pb_ten": "20 MPa", "pb_coh": "20 MPa"},
        normal={"stress": 0.2e6},
        shearing={"displacement": "1.0 mm", "velocity": "0.01 m/s", "circles": 0},
    ), 0.5


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["planar", "sawtooth"])
    ap.add_argument("--stress", type=float, default=7e6)
    ap.add_argument("--start", default="mobilised")
    ap.add_argument("--ks", default="4.5 GPa/m")
    ap.add_argument("--closure", default="geometric")
    ap.add_argument("--history", type=Path, help="also write the run's history.csv here")
    a = ap.parse_args()
    if a.case == "planar":
        cfg, mu = planar(a.stress, a.start, a.ks, a.closure)
        sigma = a.stress
    else:
        cfg, mu = sawtooth(a.start, a.closure)
        sigma = 0.2e6
    with tempfile.TemporaryDirectory() as tmp:
        s = run_shear(cfg, Path(tmp) / "run", progress=False)
        h = pd.read_csv(Path(tmp) / "run" / "history.csv")
    if a.history:
        h.to_csv(a.history, index=False)
    out = {"case": a.case, "start": a.start, "closure": a.closure, "stress": sigma}
    if a.case == "planar":
        out["ks"] = a.ks
    u = h.shear_displacement_m
    ratio = h.shear_stress_pa / (mu * sigma)
    if a.case == "planar":
        x = ratio[u > 1e-3]
        out |= {
            "min": x.min(),
            "max": x.max(),
            "mean": x.mean(),
            "std": x.std(),
            "peak": s["peak_shear_stress_pa"] / (mu * sigma),
            "peak_displacement_m": float(u[h.shear_stress_pa.idxmax()]),
            # The pre-peak rise: tau / (mu sigma_n) where the slip first passes 0.1 and 0.3 mm.
            "at_0.1mm": float(ratio[u >= 0.1e-3].iloc[0]),
            "at_0.3mm": float(ratio[u >= 0.3e-3].iloc[0]),
            "residual_last_3mm": ratio[u > u.max() - 3e-3].mean(),
        }
    else:
        x = h[u > 0.3e-3]
        slope = np.polyfit(x.shear_displacement_m, x.normal_displacement_m, 1)[0]
        patton = sigma * math.tan(math.atan(mu) + math.radians(20.0))
        out |= {
            "peak_over_patton": s["peak_shear_stress_pa"] / patton,
            "dilation_rate_past_0.3mm": slope,
            "tan_i": math.tan(math.radians(20.0)),
        }
    out |= {
        "cracks": int(s["cracks_tension"] + s["cracks_shear"]),
        "joint_contacts_other_max": int(h.joint_contacts_other.max()),
        "joint_contacts_mean": float(h.joint_contacts.mean()),
        "normal_displacement_min_m": float(h.normal_displacement_m.min()),
        "normal_displacement_end_m": float(h.normal_displacement_m.iloc[-1]),
        "wall_s": s.get("wall_seconds"),
    }
    print(json.dumps({k: (round(v, 5) if isinstance(v, float) else v) for k, v in out.items()}))


if __name__ == "__main__":
    main()
