"""End-to-end `jointlab demo` benchmark: wall time and the share spent outside the
engine.

Runs the demo config (python/jointlab/data/demo_shear.toml) through ``run_shear`` under cProfile
and splits the wall time into the engine (every method of ``jointlab._core.World``: cycle,
cycle_until, contacts, ...; they run in Rust) and the rest (Python: genesis steering, sampling,
figures, report, VTK). Prints one JSON line.

    python benchmarks/demo.py [--out DIR] [--threads N]
"""

from __future__ import annotations

import argparse
import cProfile
import json
import pstats
import tempfile
import time
from pathlib import Path

from jointlab.commands.shear import DEMO_CONFIG
from jointlab.config import load_config
from jointlab.lab.shear.config import ShearConfig
from jointlab.lab.shear.run import run_shear


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--threads", type=int, default=None)
    a = ap.parse_args()
    cfg = load_config(DEMO_CONFIG, ShearConfig)
    if a.threads is not None:
        cfg = cfg.model_copy(update={"threads": a.threads})
    out = a.out or Path(tempfile.mkdtemp()) / "demo"
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    summary = run_shear(cfg, out, overwrite=True, progress=False)
    prof.disable()
    wall = time.perf_counter() - t0
    stats = pstats.Stats(prof).stats
    # Built-in methods of the World are keyed ("~", 0, "<method 'cycle' of '...World' objects>").
    engine = sum(
        tt for (_, _, name), (_, _, tt, _, _) in stats.items() if "jointlab._core.World" in name
    )
    print(
        json.dumps(
            {
                "wall_seconds": round(wall, 1),
                "engine_seconds": round(engine, 1),
                "outside_engine_fraction": round(1 - engine / wall, 4),
                "generation_seconds": round(summary["generation_seconds"], 1),
                "shearing_seconds": round(summary["shearing_seconds"], 1),
                "shearing_engine_fraction": round(summary["engine_fraction"], 4),
                "particles": summary["particles"],
                "steps": summary["steps"],
                "threads": cfg.threads,
                "peak_shear_stress_pa": summary["peak_shear_stress_pa"],
            }
        )
    )


if __name__ == "__main__":
    main()
