"""The direct shear test (docs/shear.md): ``config`` (ShearConfig), ``box`` (the shear box and its
normal servo), ``measure`` (contacts across the joint, measurement circles), ``run`` (run_shear,
resume_shear), ``results`` (summary, figures, report), ``envelope`` (several runs and their
strength envelope)."""
