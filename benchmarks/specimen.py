"""Specimen generation benchmark (issue 3 item 2).

Builds a bonded square specimen of about N discs (radii uniform in 0.25-0.415 mm, ratio 1.66 as
in Potyondy & Cundall 2004, porosity 0.16, locked-in isotropic stress 0.1 MPa, the P&C granite
micro-parameters of MaterialConfig's defaults) and prints one JSON line per size: particles,
seconds, porosity, floating_fraction, isotropic_stress_pa, bonds, genesis_steps, threads,
cpu_seconds.

    python benchmarks/specimen.py --particles 10000 50000 --threads 2
    python benchmarks/specimen.py --particles 50000 --threads 2 --stiff   # seat + learned
    python benchmarks/specimen.py --particles 10000 --threads 2 --grow    # growth only

The default genesis grows floaters and seats the ones growth leaves (``floater_elimination =
"grow_then_seat"``). ``--stiff`` turns on the opt-in genesis for stiff rock at a small locked-in
stress (``floater_elimination = "seat"``, ``stress_steering = "learned"``); ``--grow`` growth
only (``floater_elimination = "grow"``, the default before the fallback); docs/specimen.md.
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
    how = ap.add_mutually_exclusive_group()
    how.add_argument("--stiff", action="store_true", help="seat floaters, learned stress steps")
    how.add_argument("--grow", action="store_true", help="grow floaters only, no seating")
    a = ap.parse_args()
    if a.stiff:
        opts = dict(floater_elimination="seat", stress_steering="learned")
    else:
        opts = dict(floater_elimination="grow") if a.grow else {}
    for n in a.particles:
        side = side_for(n)
        cfg = PackingConfig(
            width=side,
            height=side,
            r_min=R_MIN,
            r_max=R_MAX,
            porosity=POROSITY,
            isotropic_stress=1e5,
            seed=a.seed,
            **opts,
        )
        cpu = time.process_time()
        s = build_specimen(cfg, MaterialConfig(), threads=a.threads)
        cpu = time.process_time() - cpu
        out = {
            k: s.summary()[k]
            for k in ("particles", "seconds", "porosity", "floating_fraction", "bonds")
        }
        out |= dict(
            isotropic_stress_pa=s.isotropic_stress_pa,
            genesis_steps=s.genesis_steps,
            threads=a.threads,
            floater_elimination=s.packing.floater_elimination,
            stiff=a.stiff,
            # All threads' CPU time: unlike the wall clock it does not count time stopped.
            cpu_seconds=round(cpu, 1),
        )
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
