import dataclasses
import json

import numpy as np
import pytest
from specimens import copy

from jointlab.lab.shear import run as shear


@pytest.fixture(scope="session", autouse=True)
def shared_jointed_specimens():
    """Shear runs in this process whose specimen, material and joint are the same share one
    genesis: the same configs give the same jointed specimen bit for bit whatever the thread
    count (tests/specimen checks it), so every run after the first starts from a copy of it.
    Runs in other processes (a Dask worker) build their own."""
    built = {}
    real = shear.build_jointed_specimen

    def build(packing, material, joint, *, threads=1, progress=None, base_dir=None):
        key = json.dumps(
            [c.model_dump(mode="json") for c in (packing, material, joint)] + [str(base_dir)]
        )
        if key not in built:
            built[key] = real(
                packing, material, joint, threads=threads, progress=progress, base_dir=base_dir
            )
        js = built[key]
        spec = copy(js.specimen)
        spec.world.threads = threads
        return dataclasses.replace(
            js, specimen=spec, polyline=np.copy(js.polyline), upper=np.copy(js.upper)
        )

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(shear, "build_jointed_specimen", build)
        yield
