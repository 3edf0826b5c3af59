"""Every user mistake the command line can meet gives exit code 2, one or two lines on stderr
starting with "error:", no traceback, and no run folder left behind: a table of bad profiles,
specimen, material, joint and shear fields, units, non-finite numbers, options, output folders
and resume states. None of them gets as far as a genesis, so the table costs seconds."""

from __future__ import annotations

import copy
import errno
import json
import os
import sys
from pathlib import Path

import pytest
import tomli_w

from jointlab.commands.checks import MAX_DISCS
from jointlab.lab.shear.config import ShearConfig
from jointlab.results.fingerprint import config_record, fingerprint

# A small direct shear config (the fast tier's 20 x 12 mm box, ~220 discs) that runs as it is;
# each case changes one thing.
SHEAR = {
    "threads": 1,
    "specimen": {
        "width": "20 mm",
        "height": "12 mm",
        "r_min": "0.4 mm",
        "r_max": "0.66 mm",
        "porosity": 0.165,
        "porosity_tolerance": 0.02,
        "isotropic_stress": "0.1 MPa",
        "seed": 3,
    },
    "material": {"emod": "1 GPa", "pb_emod": "1 GPa", "pb_ten": "4 MPa", "pb_coh": "4 MPa"},
    "joint": {"method": "cut", "law": {"sj_kn": "20 GPa/m", "sj_ks": "8 GPa/m", "sj_fric": 0.5}},
    "normal": {"stress": "1 MPa"},
    "shearing": {"displacement": "0.6 mm", "circles": 3},
}
UCS = {k: SHEAR[k] for k in ("threads", "specimen", "material")} | {"loading": {}}

# A 100 mm saw-tooth profile written in millimetres: x 0..100, y 0..2.
MM_PROFILE = "\n".join(f"{x},{2 if x % 10 == 5 else 0}" for x in range(0, 101, 5)) + "\n"
# The same profile in metres.
M_PROFILE = "\n".join(f"{x / 1000},{(2 if x % 10 == 5 else 0) / 1000}" for x in range(0, 101, 5))


def edit(base: dict, path: str, value) -> dict:
    """``base`` with the dotted ``path`` set to ``value`` (``...`` deletes it)."""
    data = copy.deepcopy(base)
    *parents, last = path.split(".")
    node = data
    for key in parents:
        node = node.setdefault(key, {})
    if value is ...:
        del node[last]
    else:
        node[last] = value
    return data


def shear_with(path: str, value) -> dict:
    return {"shear.toml": tomli_w.dumps(edit(SHEAR, path, value))}


def profile_shear(profile_table: dict, text: str, name: str = "p.csv") -> dict:
    data = edit(SHEAR, "joint.profile", profile_table)
    return {"shear.toml": tomli_w.dumps(data), name: text}


SHEAR_RUN = ["shear", "{dir}/shear.toml", "--out", "{dir}/run"]
ESTIMATE = ["profile", "estimate", "{dir}/p.csv"]
GENERATE = ["profile", "generate", "--out", "{dir}/p.csv"]
OK_SHEAR = {"shear.toml": tomli_w.dumps(SHEAR)}

# id: (files to write, argv ("{dir}" is the case's folder), a fragment the message must hold)
CASES = {
    # --- jointlab profile generate -------------------------------------------------------
    "generate_base_zero": ({}, [*GENERATE, "--sawtooth", "20", "--base", "0"], "positive"),
    "generate_base_negative": ({}, [*GENERATE, "--sawtooth", "20", "--base", "-1mm"], "positive"),
    "generate_base_not_whole": ({}, [*GENERATE, "--sawtooth", "20", "--base", "3mm"], "whole"),
    "generate_angles_base_zero": ({}, [*GENERATE, "--angles", "10,20", "--base", "0mm"], "base"),
    "generate_length_zero": ({}, [*GENERATE, "--jrc", "10", "--length", "0"], "length"),
    "generate_length_infinite": ({}, [*GENERATE, "--jrc", "10", "--length", "1e999mm"], "finite"),
    "generate_spacing_zero": ({}, [*GENERATE, "--jrc", "10", "--spacing", "0"], "spacing"),
    "generate_jrc_above_20": ({}, [*GENERATE, "--jrc", "25"], "between 0 and 20"),
    "generate_jrc_not_a_number": ({}, [*GENERATE, "--jrc", "rough"], "--jrc"),
    "generate_jrc_infinite": ({}, [*GENERATE, "--jrc", "inf"], "finite"),
    "generate_tooth_90_deg": ({}, [*GENERATE, "--sawtooth", "90"], "[0, 90)"),
    "generate_seed_negative": ({}, [*GENERATE, "--jrc", "10", "--seed", "-1"], "seed"),
    "generate_two_kinds": ({}, [*GENERATE, "--sawtooth", "20", "--jrc", "5"], "exactly one"),
    "generate_no_kind": ({}, GENERATE, "exactly one"),
    "generate_bad_angle_list": ({}, [*GENERATE, "--angles", "10,abc,30"], "angle"),
    "generate_wavelength_zero": (
        {},
        [*GENERATE, "--sine-amplitude", "1mm", "--wavelength", "0"],
        "wavelength",
    ),
    "generate_bad_unit": ({}, [*GENERATE, "--jrc", "10", "--unit", "inch"], "unit"),
    "generate_length_unit_of_a_stress": ({}, [*GENERATE, "--jrc", "1", "--length", "1MPa"], "MPa"),
    # --- jointlab profile estimate: files ------------------------------------------------
    "estimate_missing_file": ({}, ESTIMATE, "does not exist"),
    "estimate_semicolon_then_comma": (
        {"p.csv": "0;0\n1,5;0,2\n3,0\n"},
        ESTIMATE,
        "separated by ','",
    ),
    "estimate_decimal_commas_between_commas": (
        {"p.csv": "0,0\n1,5,0,2\n3,0\n"},
        ESTIMATE,
        "decimal commas",
    ),
    "estimate_thousands_separator": ({"p.csv": "0;0\n1.000,5;0,2\n3000;0\n"}, ESTIMATE, "1.000,5"),
    "estimate_infinite_height": ({"p.csv": "x,y\n0,0\n1,inf\n2,0\n"}, ESTIMATE, "line 3"),
    "estimate_nan_height": ({"p.csv": "x,y\n0,0\n1,nan\n2,0\n"}, ESTIMATE, "line 3"),
    "estimate_x_backwards": ({"p.csv": "0,0\n2,1\n1,0\n"}, ESTIMATE, "line 3"),
    "estimate_header_only": ({"p.csv": "x,y\n"}, ESTIMATE, "no data rows"),
    "estimate_words": ({"p.csv": "x,y\n0,0\n1,high\n2,0\n"}, ESTIMATE, "line 3"),
    "estimate_unit_conflict": (
        {"p.csv": "x_mm,y_mm\n0,0\n1,1\n2,0\n"},
        [*ESTIMATE, "--unit", "m"],
        "says its coordinates are in mm",
    ),
    "estimate_not_text": ({"p.csv": b"\xff\xfe\x00\x01"}, ESTIMATE, "p.csv"),
    "estimate_bad_dxf": (
        {"p.dxf": "not a drawing"},
        ["profile", "estimate", "{dir}/p.dxf"],
        "not a readable DXF",
    ),
    # --- jointlab barton -----------------------------------------------------------------
    "barton_bad_stress_list": (
        {},
        ["barton", "--jrc", "10", "--jcs", "50MPa", "--normal-stress", "1,abc"],
        "stress",
    ),
    "barton_jcs_unit_of_a_length": (
        {},
        ["barton", "--jrc", "10", "--jcs", "50mm", "--normal-stress", "1MPa"],
        "mm",
    ),
    # --- shear config: material and joint law --------------------------------------------
    "material_fric_inf": (shear_with("material.fric", float("inf")), SHEAR_RUN, "material.fric"),
    "material_kratio_nan": (
        shear_with("material.kratio", float("nan")),
        SHEAR_RUN,
        "material.kratio",
    ),
    "material_emod_negative": (shear_with("material.emod", "-1 GPa"), SHEAR_RUN, "material.emod"),
    "material_emod_unit_case": (shear_with("material.emod", "1 GPA"), SHEAR_RUN, "GPA"),
    "material_emod_unknown_unit": (shear_with("material.emod", "1 furlong"), SHEAR_RUN, "furlong"),
    "material_emod_a_length": (shear_with("material.emod", "1 mm"), SHEAR_RUN, "material.emod"),
    "material_typo": (shear_with("material.frcition", 0.5), SHEAR_RUN, "material.frcition"),
    "material_bond_mcf_above_1": (shear_with("material.pb_mcf", 1.5), SHEAR_RUN, "pb_mcf"),
    "joint_law_fric_nan": (
        shear_with("joint.law.sj_fric", float("nan")),
        SHEAR_RUN,
        "joint.law.sj_fric",
    ),
    "joint_law_no_normal_stiffness": (
        shear_with("joint.law.sj_kn", ...),
        SHEAR_RUN,
        "normal stiffness",
    ),
    "joint_law_formulation_unknown": (
        shear_with("joint.law.sj_formulation", "itasca"),
        SHEAR_RUN,
        "joint.law.sj_formulation",
    ),
    "joint_law_mobilised_without_ks": (
        {
            "shear.toml": tomli_w.dumps(
                edit(
                    edit(SHEAR, "joint.law.sj_ks", "0 GPa/m"),
                    "joint.law.sj_shear_start",
                    "mobilised",
                )
            )
        },
        SHEAR_RUN,
        "sj_ks > 0",
    ),
    "joint_method_unknown": (shear_with("joint.method", "scissors"), SHEAR_RUN, "joint.method"),
    # --- shear config: specimen ----------------------------------------------------------
    "specimen_radii_swapped": (shear_with("specimen.r_min", "0.8 mm"), SHEAR_RUN, "swap"),
    "specimen_discs_too_big": (shear_with("specimen.r_max", "4 mm"), SHEAR_RUN, "too large"),
    "specimen_porosity_above_1": (shear_with("specimen.porosity", 1.5), SHEAR_RUN, "porosity"),
    "specimen_width_zero": (shear_with("specimen.width", "0 mm"), SHEAR_RUN, "specimen.width"),
    "specimen_width_inf": (
        shear_with("specimen.width", float("inf")),
        SHEAR_RUN,
        "specimen.width",
    ),
    "specimen_height_missing": (shear_with("specimen.height", ...), SHEAR_RUN, "height"),
    "specimen_disc_shape": (
        {
            "shear.toml": tomli_w.dumps(
                edit(
                    SHEAR,
                    "specimen",
                    {k: v for k, v in SHEAR["specimen"].items() if k not in ("width", "height")}
                    | {"shape": "disc", "diameter": "20 mm"},
                )
            )
        },
        SHEAR_RUN,
        "rectangular",
    ),
    "specimen_millions_of_discs": (
        {
            "shear.toml": tomli_w.dumps(
                edit(
                    edit(SHEAR, "specimen.r_min", "0.004 mm"),
                    "specimen.r_max",
                    "0.0066 mm",
                )
            )
        },
        SHEAR_RUN,
        f"above the limit of {MAX_DISCS:,}",
    ),
    "specimen_seed_negative": (shear_with("specimen.seed", -3), SHEAR_RUN, "specimen.seed"),
    "profile_seed_negative": (
        shear_with("joint.profile", {"kind": "jrc", "jrc": 10, "seed": -1}),
        SHEAR_RUN,
        "joint.profile.seed",
    ),
    "threads_zero_in_config": (shear_with("threads", 0), SHEAR_RUN, "threads"),
    # --- shear config: normal, shearing, theory, box -------------------------------------
    "normal_stress_zero": (shear_with("normal.stress", "0 MPa"), SHEAR_RUN, "normal.stress"),
    "normal_stress_missing": (shear_with("normal.stress", ...), SHEAR_RUN, "normal.stress"),
    "normal_k_cns_negative": (shear_with("normal.k_cns", "-1 GPa/m"), SHEAR_RUN, "k_cns"),
    "shear_beyond_the_box": (
        shear_with("shearing.displacement", "50 mm"),
        SHEAR_RUN,
        "more than the box allows",
    ),
    "shear_displacement_negative": (
        shear_with("shearing.displacement", "-1 mm"),
        SHEAR_RUN,
        "shearing.displacement",
    ),
    "shear_displacement_inf": (
        shear_with("shearing.displacement", float("inf")),
        SHEAR_RUN,
        "shearing.displacement",
    ),
    "shear_dynamic_velocity": (
        shear_with("shearing.velocity", "3 m/s"),
        SHEAR_RUN,
        "inertial number",
    ),
    "shear_velocity_a_stress": (
        shear_with("shearing.velocity", "3 MPa"),
        SHEAR_RUN,
        "shearing.velocity",
    ),
    "shear_sample_every_zero": (
        shear_with("shearing.sample_every", 0),
        SHEAR_RUN,
        "sample_every",
    ),
    "shear_too_many_circles": (shear_with("shearing.circles", 100), SHEAR_RUN, "circles"),
    "shear_checkpoint_inf": (
        shear_with("shearing.checkpoint_seconds", float("inf")),
        SHEAR_RUN,
        "checkpoint_seconds",
    ),
    "snapshot_beyond_the_end": (
        shear_with("shearing.snapshots_at", ["0.3 mm", "2 mm"]),
        SHEAR_RUN,
        "shearing.snapshots_at: 2 mm",
    ),
    "theory_jrc_above_20": (shear_with("theory.jrc", 25), SHEAR_RUN, "theory.jrc"),
    "box_moving_middle": (shear_with("box.moving", "middle"), SHEAR_RUN, "box.moving"),
    "box_gap_wider_than_the_blocks": (shear_with("box.gap", "20 mm"), SHEAR_RUN, "box.gap"),
    "circle_wider_than_the_specimen": (
        shear_with("shearing.circle_radius", "50 mm"),
        SHEAR_RUN,
        "shearing.circle_radius",
    ),
    # --- shear config: the joint's profile -----------------------------------------------
    "profile_tooth_90_deg": (
        shear_with("joint.profile", {"kind": "sawtooth", "angle": 90, "base": "5 mm"}),
        SHEAR_RUN,
        "[0, 90)",
    ),
    "profile_tooth_without_base": (
        shear_with("joint.profile", {"kind": "sawtooth", "angle": 20}),
        SHEAR_RUN,
        "base",
    ),
    "profile_tooth_too_high": (
        shear_with("joint.profile", {"kind": "sawtooth", "angle": 70, "base": "10 mm"}),
        SHEAR_RUN,
        "outside the specimen",
    ),
    "profile_kind_unknown": (
        shear_with("joint.profile", {"kind": "fractal"}),
        SHEAR_RUN,
        "joint.profile.kind",
    ),
    "profile_file_missing": (
        shear_with("joint.profile", {"kind": "file", "path": "nowhere.csv"}),
        SHEAR_RUN,
        "does not exist",
    ),
    "profile_file_mm_read_as_m": (
        profile_shear({"kind": "file", "path": "p.csv"}, MM_PROFILE),
        SHEAR_RUN,
        "100 m long",
    ),
    "profile_file_m_read_as_mm": (
        profile_shear({"kind": "file", "path": "p.csv", "unit": "mm"}, M_PROFILE),
        SHEAR_RUN,
        "is it in m but read as mm?; p.csv is read in mm",
    ),
    "profile_file_mixed_separators": (
        profile_shear({"kind": "file", "path": "p.csv", "unit": "mm"}, "0;0\n10,5;0,2\n30,0\n"),
        SHEAR_RUN,
        "p.csv line 3",
    ),
    "profile_file_inf": (
        profile_shear({"kind": "file", "path": "p.csv", "unit": "mm"}, "0,0\n10,inf\n30,0\n"),
        SHEAR_RUN,
        "p.csv line 2",
    ),
    # --- command line options and files --------------------------------------------------
    "config_missing": ({}, SHEAR_RUN, "not found"),
    "config_not_toml": ({"shear.toml": "[specimen\nwidth = 1"}, SHEAR_RUN, "not valid TOML"),
    "config_not_utf8": ({"shear.toml": b"threads = 1\n\xff\xfe"}, SHEAR_RUN, "not valid TOML"),
    "threads_negative": (OK_SHEAR, [*SHEAR_RUN, "--threads", "-1"], "--threads"),
    "threads_zero": (OK_SHEAR, [*SHEAR_RUN, "--threads", "0"], "--threads"),
    "threads_too_many": (OK_SHEAR, [*SHEAR_RUN, "--threads", "300"], "--threads"),
    "sweep_stress_zero": (OK_SHEAR, [*SHEAR_RUN, "--normal-stress", "1,0MPa"], "--normal-stress"),
    "sweep_stress_not_a_number": (OK_SHEAR, [*SHEAR_RUN, "--normal-stress", "1,x"], "stress"),
    "sweep_k_cns_negative": (OK_SHEAR, [*SHEAR_RUN, "--k-cns", "-1GPa/m"], "--k-cns"),
    "sweep_workers_zero": (
        OK_SHEAR,
        [*SHEAR_RUN, "--normal-stress", "1,2MPa", "--workers", "0"],
        "--workers",
    ),
    "sweep_threads_negative": (
        OK_SHEAR,
        [*SHEAR_RUN, "--normal-stress", "1,2MPa", "--threads", "-2"],
        "--threads",
    ),
    "out_below_a_file": (
        OK_SHEAR | {"afile": "x"},
        ["shear", "{dir}/shear.toml", "--out", "{dir}/afile/run"],
        "Not a directory",
    ),
    "out_not_empty": (
        OK_SHEAR | {"run/notes.txt": "mine"},
        SHEAR_RUN,
        "not empty",
    ),
    "out_foreign_with_overwrite": (
        OK_SHEAR | {"run/notes.txt": "mine"},
        [*SHEAR_RUN, "--overwrite"],
        "does not look like a jointlab run folder",
    ),
    "ucs_threads_zero": (
        {"ucs.toml": tomli_w.dumps(UCS)},
        ["ucs", "{dir}/ucs.toml", "--out", "{dir}/run", "--threads", "0"],
        "--threads",
    ),
    "ucs_strain_rate_negative": (
        {"ucs.toml": tomli_w.dumps(edit(UCS, "loading.strain_rate", "-1 1/s"))},
        ["ucs", "{dir}/ucs.toml", "--out", "{dir}/run"],
        "loading.strain_rate",
    ),
    "ucs_without_material": (
        {"ucs.toml": tomli_w.dumps(edit(UCS, "material", ...))},
        ["ucs", "{dir}/ucs.toml", "--out", "{dir}/run"],
        "material",
    ),
    "closure_without_joint": (
        {"c.toml": tomli_w.dumps(UCS)},
        ["closure", "{dir}/c.toml", "--out", "{dir}/run"],
        "joint",
    ),
    "schema_unknown_test": ({}, ["schema", "triaxial"], "unknown test"),
    # --- jointlab resume: folders that hold no run to continue ---------------------------
    "resume_missing_folder": ({}, ["resume", "{dir}/gone"], "gone"),
    "resume_empty_folder": ({"run/.keep": ""}, ["resume", "{dir}/run"], "nothing to resume"),
    "resume_not_a_run": ({"run/notes.txt": "x"}, ["resume", "{dir}/run"], "nothing to resume"),
    "resume_a_file": ({"run": "x"}, ["resume", "{dir}/run"], "run"),
    "resume_without_checkpoint": (
        {"run/config.toml": tomli_w.dumps(SHEAR), "run/provenance.json": "{}"},
        ["resume", "{dir}/run"],
        "checkpoint",
    ),
    "resume_a_finished_run": (
        {"run/config.toml": tomli_w.dumps(SHEAR), "run/summary.json": "{}"},
        ["resume", "{dir}/run"],
        "finished",
    ),
    "resume_unreadable_checkpoint_state": (
        # A run folder of this config (its provenance records it) whose checkpoint is torn.
        {
            "run/config.toml": tomli_w.dumps(SHEAR),
            "run/provenance.json": json.dumps(
                fingerprint(config_record(ShearConfig.model_validate(SHEAR)))
            ),
            "run/checkpoint/state.json": "{half",
        },
        ["resume", "{dir}/run"],
        "checkpoint",
    ),
}


def _write(folder: Path, files: dict) -> None:
    for name, content in files.items():
        path = folder / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")


def _check(code: int, err: str, fragment: str) -> None:
    lines = err.strip().splitlines()
    assert code == 2, err
    assert "Traceback" not in err, err
    assert 1 <= len(lines) <= 2, err
    assert lines[-1].startswith("error:"), err
    assert fragment in err, err


def test_the_table_is_large():
    assert len(CASES) >= 50


@pytest.mark.parametrize("case", CASES)
def test_bad_input_exits_2_with_one_line(case, cli, tmp_path):
    files, argv, fragment = CASES[case]
    _write(tmp_path, files)
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    code, out, err = cli([a.replace("{dir}", str(tmp_path)) for a in argv])
    _check(code, err, fragment)
    # A refused command leaves the folder as it found it: no run folder, no partial file.
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


def test_a_steep_tooth_is_a_warning_line_not_an_error(cli, tmp_path):
    code, out, err = cli(["profile", "generate", "--sawtooth", "85", "--out", str(tmp_path / "p")])
    assert code == 0 and (tmp_path / "p").exists()
    assert err.strip().splitlines() == [
        "warning: asperity angle 85 deg (tooth 1) is steeper than 80 deg: no rock joint has "
        "such teeth; is it a typo?"
    ]


def test_decimal_commas_with_semicolons_are_read(cli, tmp_path):
    (tmp_path / "p.csv").write_text("x (mm);y (mm)\n0;0\n1,5;0,25\n3;0\n")
    code, out, err = cli(["profile", "estimate", str(tmp_path / "p.csv"), "--json"])
    assert code == 0, err
    est = json.loads(out)
    assert est["length_m"] == pytest.approx(3e-3)
    assert est["max_angle_deg"] == pytest.approx(9.4623, abs=1e-3)  # atan(0.25 / 1.5)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/sys is Linux's")
def test_unwritable_out_names_the_path(cli, tmp_path):
    # /sys refuses new folders to every user, root included (a chmod'ed folder would not).
    (tmp_path / "shear.toml").write_text(OK_SHEAR["shear.toml"])
    code, out, err = cli(["shear", str(tmp_path / "shear.toml"), "--out", "/sys/jointlab-run"])
    _check(code, err, "cannot write /sys/jointlab-run")
    assert not Path("/sys/jointlab-run").exists()


def test_full_disk_names_the_run_folder(cli, tmp_path, monkeypatch):
    # A write that meets a full disk fails mid-file with ENOSPC and no file name.
    from jointlab.results.store import RunFolder

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(RunFolder, "write_config", full)
    (tmp_path / "shear.toml").write_text(OK_SHEAR["shear.toml"])
    out = tmp_path / "run"
    code, _, err = cli(["shear", str(tmp_path / "shear.toml"), "--out", str(out)])
    _check(code, err, f"cannot write {out}: No space left on device")
    assert "free some space" in err
    assert not out.exists()  # made by the refused command and holding no result: gone


def test_a_run_refused_after_its_folder_was_made_leaves_none(cli, tmp_path, monkeypatch):
    # A failure inside the run (here the genesis, before any checkpoint) takes the folder the
    # command made with it, so the same command, re-run, needs no --overwrite.
    from jointlab.errors import JointlabError
    from jointlab.lab.shear import run as shear_run

    def fails(*args, **kwargs):
        raise JointlabError("genesis: porosity 0.3 not reached")

    monkeypatch.setattr(shear_run, "build_jointed_specimen", fails)
    (tmp_path / "shear.toml").write_text(OK_SHEAR["shear.toml"])
    out = tmp_path / "run"
    code, _, err = cli(["shear", str(tmp_path / "shear.toml"), "--out", str(out)])
    _check(code, err, "porosity 0.3 not reached")
    assert not out.exists()
    # A folder that was there before is left as it was (here: with --overwrite, emptied and
    # holding the new config, which the same command accepts again).
    out.mkdir()
    (out / "config.toml").write_text("")
    code, _, err = cli(["shear", str(tmp_path / "shear.toml"), "--out", str(out), "--overwrite"])
    _check(code, err, "porosity 0.3 not reached")
    assert (out / "config.toml").exists()


def test_force_builds_past_the_disc_limit(cli, tmp_path, monkeypatch):
    # Past the estimate check, --force prints the estimate; the run itself is stubbed out.
    from jointlab.lab.shear import run as shear_run

    ran = []
    monkeypatch.setattr(shear_run, "run_shear", lambda *a, **k: ran.append(1) or SUMMARY)
    data = edit(edit(SHEAR, "specimen.r_min", "0.004 mm"), "specimen.r_max", "0.0066 mm")
    (tmp_path / "shear.toml").write_text(tomli_w.dumps(data))
    argv = ["shear", str(tmp_path / "shear.toml"), "--out", str(tmp_path / "run"), "--force"]
    code, out, err = cli(argv)
    assert code == 0 and ran == [1], err
    assert err.startswith("note: the specimen needs about 2,2") and "(--force)" in err


SUMMARY = {
    "peak_shear_stress_pa": 1e6,
    "shear_displacement_at_peak_m": 1e-4,
    "normal_stress_set_pa": 1e6,
    "normal_stress_at_peak_pa": 1e6,
    "boundary_condition": "CNL",
}


def test_full_disk_after_a_checkpoint_says_to_resume(cli, tmp_path, monkeypatch):
    # The disk fills in the shearing stage: the folder and its checkpoint stay, and the
    # message says how to go on.
    from jointlab.lab.shear import run as shear_run

    def fills_up(cfg, out, **kwargs):
        (Path(out) / "checkpoint").mkdir(parents=True)
        (Path(out) / "config.toml").write_text("")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(shear_run, "run_shear", fills_up)
    (tmp_path / "shear.toml").write_text(OK_SHEAR["shear.toml"])
    out = tmp_path / "run"
    code, _, err = cli(["shear", str(tmp_path / "shear.toml"), "--out", str(out)])
    _check(code, err, f"last checkpoint is kept: free some space, then jointlab resume {out}")
    assert (out / "checkpoint").is_dir()


def test_a_near_vertical_segment_in_a_profile_file_is_warned_about(tmp_path):
    # 0.1 mm of rise over 0.01 mm of run: 84 deg, a digitising slip in a profile of 1 deg.
    from jointlab.lab.shear.config import ShearConfig
    from jointlab.specimen.jointed import joint_geometry

    (tmp_path / "p.csv").write_text("x_mm,y_mm\n0,0\n10,0.1\n10.01,0.2\n30,0\n")
    cfg = ShearConfig.model_validate(
        edit(SHEAR, "joint.profile", {"kind": "file", "path": "p.csv"})
    )
    with pytest.warns(UserWarning, match=r"p.csv has a segment at 84.3 deg \(x = 10 mm\)"):
        joint_geometry(cfg.specimen, cfg.joint, tmp_path)
