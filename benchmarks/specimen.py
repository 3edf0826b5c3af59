"""Specimen generation benchmark.

Builds a bonded square specimen of about N discs (radii uniform in 0.25-0.415 mm, ratio 1.66 as
in Potyondy & Cundall 2004, porosity 0.16, locked-in isotropic stress 0.1 MPa, the P&C granite
micro-parameters of MaterialConfig's defaults; ``--emod`` and ``--stress`` for other rock, e.g.
``--emod "1 GPa" --stress "0.05 MPa"`` for the soft gypsum joint study's gypsum) and prints one JSON
line per size: particles, seconds, porosity, floating_fraction, isotropic_stress_pa, bonds,
genesis_steps, threads, cpu_seconds.

    python benchmarks/specimen.py --particles 10000 50000 --threads 2
    python benchmarks/specimen.py --particles 10000 --threads 2 --floaters grow_then_seat
    python benchmarks/specimen.py --particles 10000 --threads 2 --floaters grow

The default genesis (``floater_elimination = "auto"``) seats floaters from the first round with
learned stress steps in this stiff rock (sigma0 / E = 1.6e-6), falling back to growth where that
misses the porosity; ``--floaters`` and ``--steering`` name a method instead
(``grow_then_seat``: growth, then seating where growth leaves floaters, the default before
"auto"; ``grow``: growth only); docs/specimen.md.
"""

from __future__ import annotations

import argparse
import json
import math
import time

from jointlab.specimen import MaterialConfig, PackingConfig, build_specimen

R_MIN, R_MAX, POROSITY = 0.25e-3, 0.415e-3, 0.16


def side_for(n: int) -> float:
    mean_area = math.pi * (R_MIN**2 + R_MIN * R_MAX + R_MAX**2) / 3
    return math.sqrt(n * mean_area / (1 - POROSITY))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, nargs="+", default=[10000])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--floaters", choices=["auto", "grow_then_seat", "grow", "seat"], default="auto"
    )
    ap.add_argument("--steering", choices=["auto", "affine", "learned"], default="auto")
    ap.add_argument("--emod", default="62 GPa", help="rock modulus (emod and pb_emod)")
    ap.add_argument("--stress", default="0.1 MPa", help="locked-in isotropic stress")
    a = ap.parse_args()
    opts = dict(floater_elimination=a.floaters, stress_steering=a.steering)
    for n in a.particles:
        side = side_for(n)
        cfg = PackingConfig(
            width=side,
            height=side,
            r_min=R_MIN,
            r_max=R_MAX,
            porosity=POROSITY,
            isotropic_stress=a.stress,
            seed=a.seed,
            **opts,
        )
        cpu = time.process_time()
        material = MaterialConfig(emod=a.emod, pb_emod=a.emod)
        s = build_specimen(cfg, material, threads=a.threads)
        cpu = time.process_time() - cpu
        out = {
            k: s.summary()[k]
            for k in ("particles", "seconds", "porosity", "floating_fraction", "bonds")
        }
        out |= dict(
            isotropic_stress_pa=s.isotropic_stress_pa,
            genesis_steps=s.genesis_steps,
            threads=a.threads,
            emod_pa=material.emod,
            floater_method=s.floater_method,
            # All threads' CPU time: unlike the wall clock it does not count time stopped.
            cpu_seconds=round(cpu, 1),
        )
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
