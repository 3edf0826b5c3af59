"""The results layer every lab test uses: the run folder and what goes in it.

- :mod:`~jointlab.results.store`: :class:`RunFolder` (config.toml, provenance.json, histories as
  CSV + Parquet, tables such as cracks.csv, summary.json)
- :mod:`~jointlab.results.files`: what they all write with (:class:`ResultsError`, atomic
  writes, plain values, display units)
- :mod:`~jointlab.results.vtk`: VTK .vtp snapshots and .pvd series for ParaView
- :mod:`~jointlab.results.plots`: PNG plots (curves, force chains, crack maps, profiles)
- :mod:`~jointlab.results.report`: report.html showing all of it, standalone (figures embedded)
- :mod:`~jointlab.results.display`: how it shows numbers (summary groups and display units, a
  config in config units)
- :mod:`~jointlab.results.progress`: a progress line for long loops
- :mod:`~jointlab.results.checkpoint`: atomic checkpoints (checksummed, the last two kept) and
  resume
- :mod:`~jointlab.results.fingerprint`: what a resume checks is still the run that started

The layout of a run folder is described in docs/results.md. Plots (matplotlib) and the engine
are imported only by the modules that need them.
"""

from jointlab.results.checkpoint import Checkpointer
from jointlab.results.files import ResultsError
from jointlab.results.progress import Progress
from jointlab.results.store import History, RunFolder
from jointlab.results.vtk import Series, Snapshots, read_vtp

__all__ = [
    "Checkpointer",
    "History",
    "Progress",
    "ResultsError",
    "RunFolder",
    "Series",
    "Snapshots",
    "read_vtp",
]
