"""Engine throughput benchmark.

Builds a dense polydisperse packing (radii uniform in 0.25-0.415 mm, density 2650 kg/m^3,
kn = 1e8 N/m, ks = kn / 2, friction 0.5, local damping 0.7) in a box whose top wall compresses
it slowly, runs S steps and prints one JSON line: particles, steps, threads,
contacts_per_particle, particle_steps_per_s, peak_rss_bytes, bytes_per_particle,
state_checksum (identical for any thread count), and a few more.

    python benchmarks/engine.py --particles 50000 --steps 2000 --threads 2 --json

The packing is a triangular lattice of pitch 1.02 * 2 r_mean with random radii, so a good
share of the neighbour pairs start overlapping (by at most a third of a radius) and the box
holds it jammed; the untimed warm-up lets it relax into a contact network like a compacted
specimen's (about 1.9 contacts per particle), built in seconds instead of minutes.
Particles are numbered row by row, which keeps neighbours close in memory.
"""

from __future__ import annotations

import argparse
import json
import math
import resource
import sys
import time

import numpy as np

R_MIN, R_MAX = 0.25e-3, 0.415e-3


def build(n: int, seed: int, threads: int, bonded: bool = False):
    from jointlab.engine import World

    rng = np.random.default_rng(seed)
    pitch = 1.02 * (R_MIN + R_MAX)  # just over 2 r_mean
    row = pitch * math.sqrt(3) / 2
    nx = max(2, round(math.sqrt(n * row / pitch)))
    ny = math.ceil(n / nx)
    j, i = np.divmod(np.arange(nx * ny), nx)
    x = (i + 0.5 + 0.5 * (j % 2)) * pitch
    y = (j + 0.5) * row + 0.5 * pitch
    pos = np.column_stack([x, y])[:n]
    radii = rng.uniform(R_MIN, R_MAX, size=n)
    world = World(pos, radii, 2650.0, local_damping=0.7, threads=threads)
    if bonded:
        # The same linear part plus a bond about as stiff (kn_b A = pb_kn 2 R ~ 1e8 N/m).
        world.define_law(
            "rock",
            "linear_pbond",
            kn=1e8,
            ks=5e7,
            fric=0.5,
            pb_kn=1.5e11,
            pb_ks=7.5e10,
            pb_ten=1e15,
            pb_coh=1e15,
        )
    else:
        world.define_law("rock", "linear", kn=1e8, ks=5e7, fric=0.5)
    world.define_law("platen", "linear", kn=1e8, ks=0.0, fric=0.0)
    world.set_default_law("rock")
    width = (nx + 0.5) * pitch
    height = y[:n].max() + 0.5 * pitch
    world.add_wall((-width, 0.0), (2 * width, 0.0), "platen")
    world.add_wall((0.0, -height), (0.0, 2 * height), "platen")
    world.add_wall((width, -height), (width, 2 * height), "platen")
    # The top wall closes by ~1e-4 of the height per 1000 steps: slow, quasi-static loading.
    world.add_wall((-width, height), (2 * width, height), "platen", velocity=(0.0, -0.02))
    return world


def rss_bytes() -> int:
    # ru_maxrss is in KiB on Linux.
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=10_000)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--warmup", type=int, default=2000, help="untimed steps before timing")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true", help="print one JSON line only")
    ap.add_argument(
        "--bonded",
        action="store_true",
        help="after the warm-up, bond every touching pair (linear parallel bond, strengths too "
        "high to break) and time the bonded specimen instead",
    )
    args = ap.parse_args(argv)

    rss0 = rss_bytes()
    t0 = time.perf_counter()
    world = build(args.particles, args.seed, args.threads, args.bonded)
    world.cycle(args.warmup)
    if args.bonded:
        world.install_bonds("rock", 0.0)
    t1 = time.perf_counter()
    rebuilds0 = world.rebuilds
    world.cycle(args.steps)
    t2 = time.perf_counter()
    peak = rss_bytes()
    wall = t2 - t1
    result = {
        "particles": len(world),
        "steps": args.steps,
        "threads": args.threads,
        "bonded": args.bonded,
        "bonds": world.bond_counts()[0],
        "contacts_per_particle": round(world.contacts_per_particle(), 3),
        "candidates_per_particle": round(sum(world.candidate_contacts) / len(world), 3),
        "particle_steps_per_s": len(world) * args.steps / wall,
        "ns_per_particle_step": 1e9 * wall / (len(world) * args.steps),
        "wall_seconds": wall,
        "setup_seconds": t1 - t0,
        "rebuilds": world.rebuilds - rebuilds0,
        "dt": world.dt,
        "peak_rss_bytes": peak,
        "bytes_per_particle": (peak - rss0) / len(world),
        "state_checksum": f"{world.state_checksum():016x}",
    }
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k:>24}: {v:.4g}" if isinstance(v, float) else f"{k:>24}: {v}")
    return result


if __name__ == "__main__":
    main(sys.argv[1:])
