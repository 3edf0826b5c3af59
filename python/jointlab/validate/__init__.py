"""``jointlab validate``: the verification and validation suite as a command.

Each case runs a lab test at a documented size with the default settings (no smooth-joint option
is set) and compares one measured number with the value theory or a study gives, within a
stated tolerance. :mod:`~jointlab.validate.runs` builds the runs, :mod:`~jointlab.validate.measures`
reads their histories, :mod:`~jointlab.validate.cases` is the table of checks (expected value,
source, tolerance) and :mod:`~jointlab.validate.suite` runs them and writes the folder
(cases.csv, summary.json, report.html). docs/validation.md says what each case checks and shows
the latest results.
"""

from jointlab.validate.suite import run_validation

__all__ = ["run_validation"]
