"""The rock's calibration tests (docs/lab.md): ``ucs``, ``brazilian``, ``tension`` and
``biaxial``, on what they share: ``platens`` (the loading loop), ``analysis`` (peak, moduli,
stopping rules) and ``common`` (config blocks, the run of a single-specimen test, figures)."""
