"""The lab tests, one package per kind of test: :mod:`~jointlab.lab.shear` (direct shear of a
jointed specimen), :mod:`~jointlab.lab.platen` (the rock's calibration tests between platens or
grips) and :mod:`~jointlab.lab.closure` (normal loading of a joint between platens)."""
