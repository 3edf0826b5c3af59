"""The joint closure test (docs/lab.md): ``run`` (run_closure), ``joint_gauge`` (the closure
read from the discs on both sides of the joint) and ``theory`` (what the test should measure)."""
