"""``jointlab profile generate|estimate|plot`` and ``jointlab barton``.

Quantities accept units ("100mm", "4.42MPa", "20deg"); bare angles are degrees, other bare
numbers SI. Bad input raises :class:`jointlab.errors.JointlabError`, which ``jointlab.cli``
prints as one line with exit code 2.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from jointlab.errors import JointlabError
from jointlab.units import parse_list, parse_quantity

profile_app = typer.Typer(
    name="profile",
    help="Generate joint profiles, estimate their roughness (JRC, Z2) and plot them "
    "(docs/profiles.md).",
    no_args_is_help=True,
)

_UNIT_HELP = "Unit of the coordinates in the file: m or mm (default: from the file, else m)."


def register(app: typer.Typer) -> None:
    """Add the ``profile`` family and the top-level ``barton`` command to ``app``."""
    app.add_typer(profile_app, name="profile")
    app.command("barton")(barton)


@profile_app.command("generate")
def generate(
    out: Annotated[Path, typer.Option("--out", "-o", help="Output file: .csv/.txt or .dxf.")],
    jrc: str | None = typer.Option(None, help="PHV random profile with this JRC (Le et al. 2018)."),
    sawtooth: str | None = typer.Option(
        None, help="Regular saw-tooth of this asperity angle, e.g. 20deg."
    ),
    angles: str | None = typer.Option(
        None,
        help="Irregular saw-tooth: asperity angles in "
        "order, e.g. 10,20,30 (deg); repeated to fill --length.",
    ),
    sine_amplitude: str | None = typer.Option(
        None, help="Sinusoid of this amplitude, e.g. 1mm (with --wavelength)."
    ),
    length: str = typer.Option("100mm", help="Profile length."),
    base: str = typer.Option("10mm", help="Saw-tooth base (wave) length of one asperity."),
    wavelength: str = typer.Option("10mm", help="Sinusoid wavelength."),
    spacing: str | None = typer.Option(
        None,
        help="Point spacing (default 0.25mm for PHV and sinusoid; vertices only for saw-tooth).",
    ),
    seed: str | None = typer.Option(None, help="Random seed for --jrc (reproducible)."),
    level: bool = typer.Option(False, help="PHV: put the end point at zero elevation too."),
    unit: str = typer.Option("m", help="Unit written to the file: m or mm."),
) -> None:
    """Generate a profile (PHV random of a JRC, saw-tooth, irregular saw-tooth or sinusoid) and
    write it to --out, for a config's joint profile (kind = "file") or a plot.

    Docs: docs/profiles.md, "Generators" and "Files"."""
    from jointlab.profiles import (
        irregular_sawtooth_profile,
        phv_profile,
        sinusoid_profile,
        write_profile,
    )
    from jointlab.profiles.generate import tooth_count
    from jointlab.profiles.profile import ProfileError

    chosen = [
        n
        for n, v in (
            ("--jrc", jrc),
            ("--sawtooth", sawtooth),
            ("--angles", angles),
            ("--sine-amplitude", sine_amplitude),
        )
        if v is not None
    ]
    if len(chosen) != 1:
        raise JointlabError(
            "choose exactly one profile kind: --jrc, --sawtooth, --angles or "
            f"--sine-amplitude (got {', '.join(chosen) or 'none'})"
        )
    length_m = _positive(length, "--length")
    seed_i = _number(seed, "--seed", int) if seed is not None else None
    dx = _positive(spacing, "--spacing") if spacing is not None else None
    if jrc is not None:
        prof = phv_profile(
            _number(jrc, "--jrc", float),
            length_m,
            seed=seed_i,
            level=level,
            **({"spacing": dx} if dx is not None else {}),
        )
    elif sine_amplitude is not None:
        prof = sinusoid_profile(
            parse_quantity(sine_amplitude, "length"),
            _positive(wavelength, "--wavelength"),
            length_m,
            **({"spacing": dx} if dx is not None else {}),
        )
    else:
        base_m = _positive(base, "--base")
        if sawtooth is not None:
            tooth_angles = [math.degrees(parse_quantity(sawtooth, "angle"))]
        else:
            tooth_angles = [math.degrees(a) for a in parse_list(angles, "angle")]
        try:
            count = tooth_count(base_m, length_m)
        except ProfileError as e:
            raise JointlabError(f"--length {length}, --base {base}: {e}") from None
        seq = [tooth_angles[k % len(tooth_angles)] for k in range(count)]
        prof = irregular_sawtooth_profile(seq, base_m, spacing=dx)
    write_profile(prof, out, unit=unit)
    typer.echo(f"wrote {out}: {len(prof)} points, length {prof.length * 1e3:.6g} mm")


@profile_app.command("estimate")
def estimate(
    file: Annotated[Path, typer.Argument(help="Profile file (.csv/.txt or .dxf).")],
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object."),
    unit: str | None = typer.Option(None, help=_UNIT_HELP),
    layer: str | None = typer.Option(None, help="DXF layer holding the profile."),
) -> None:
    """Estimate a profile's roughness: Z2, JRC (Tse & Cruden, Yu & Vayssade, PHV), RMS height
    and the steepest asperity angle.

    Docs: docs/profiles.md (estimators, their sampling intervals, file formats)."""
    from jointlab.profiles import estimate_all, read_profile

    est = estimate_all(read_profile(file, unit=unit, layer=layer)).to_dict()
    if as_json:
        typer.echo(json.dumps(est, indent=2, allow_nan=False))
        return

    def f(v, fmt="{:.3f}"):
        return "undefined (flat profile)" if v is None else fmt.format(v)

    rows = [
        ("points", str(est["points"])),
        ("length", f"{est['length_m'] * 1e3:.6g} mm"),
        ("sampling interval", f"{est['sampling_interval_m'] * 1e3:.4g} mm"),
        ("Z2 (at that interval)", f(est["z2"], "{:.4f}")),
        ("JRC Tse & Cruden (1.27 mm)", f(est["jrc_tse_cruden"], "{:.2f}")),
        *((f"JRC Yu & Vayssade ({k})", f(v, "{:.2f}")) for k, v in est["jrc_yu_vayssade"].items()),
        ("JRC PHV (0.25 mm)", f(est["jrc_phv"], "{:.2f}")),
        ("RMS height", f"{est['rms_m'] * 1e3:.4g} mm"),
        ("max asperity angle", f"{est['max_angle_deg']:.2f} deg"),
    ]
    width = max(len(r[0]) for r in rows)
    for name, value in rows:
        typer.echo(f"{name:<{width}}  {value}")
    for note in est["notes"]:
        typer.echo(f"note: {note}")


@profile_app.command("plot")
def plot(
    file: Annotated[Path, typer.Argument(help="Profile file (.csv/.txt or .dxf).")],
    out: Annotated[Path, typer.Option("--out", "-o", help="Image file (.png, .pdf, .svg).")],
    unit: str | None = typer.Option(None, help=_UNIT_HELP),
    layer: str | None = typer.Option(None, help="DXF layer holding the profile."),
    equal_aspect: bool = typer.Option(False, help="True scale (default exaggerates y)."),
) -> None:
    """Plot a profile with its roughness estimates in the title (docs/profiles.md)."""
    import matplotlib

    matplotlib.use("Agg")  # files only, no display: works on clusters and in CI
    import matplotlib.pyplot as plt

    from jointlab.profiles import estimate_all, read_profile

    prof = read_profile(file, unit=unit, layer=layer)
    est = estimate_all(prof)
    fig, ax = plt.subplots(figsize=(8, 3), layout="constrained")
    ax.plot(prof.x * 1e3, prof.y * 1e3, lw=0.8, color="k")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    if equal_aspect:
        ax.set_aspect("equal")
    phv = "n/a" if not math.isfinite(est.jrc_phv) else f"{est.jrc_phv:.1f}"
    ax.set_title(
        f"{file.name}: Z2 {est.z2:.3f}, JRC(PHV) {phv}, max angle {est.max_angle_deg:.1f} deg",
        fontsize=9,
    )
    try:
        fig.savefig(out, dpi=150)
    except (OSError, ValueError) as e:
        raise JointlabError(f"cannot write plot {str(out)!r}: {e}") from None
    finally:
        plt.close(fig)
    typer.echo(f"wrote {out}")


def _positive(text: str, option: str) -> float:
    """A length option that must be > 0 (a zero base or spacing has no profile)."""
    value = parse_quantity(text, "length")
    if value <= 0:
        raise JointlabError(f"{option} must be a positive length, got {text!r}")
    return value


def _number(text: str, option: str, kind: type):
    # Parsed here rather than by typer so a bad number is a JointlabError (one line, exit 2)
    # like every other bad value, whatever the installed typer does with its own errors.
    try:
        return kind(text)
    except ValueError:
        name = "an integer" if kind is int else "a number"
        raise JointlabError(f"{option} must be {name}, got {text!r}") from None


def barton(
    jrc: str = typer.Option(..., help="Joint roughness coefficient (0-20)."),
    jcs: str = typer.Option(..., help="Joint wall compressive strength, e.g. 4.42MPa."),
    normal_stress: str = typer.Option(..., help="Normal stresses, e.g. 0.4,1,2MPa."),
    phi_b: str | None = typer.Option(None, help="Basic friction angle (deg), fresh joints."),
    phi_r: str | None = typer.Option(None, help="Residual friction angle (deg), weathered."),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON list."),
) -> None:
    """Barton's JRC-JCS peak shear strength and peak dilation angle at each normal stress
    (compression positive), the criterion the shear runs are compared with.

    Docs: docs/theory.md, "Barton"."""
    from jointlab.theory import barton_peak_shear_strength, peak_dilation_angle_deg

    jcs_pa = parse_quantity(jcs, "stress")
    sig = parse_list(normal_stress, "stress")
    deg = {}
    if phi_b is not None:
        deg["phi_b_deg"] = math.degrees(parse_quantity(phi_b, "angle"))
    if phi_r is not None:
        deg["phi_r_deg"] = math.degrees(parse_quantity(phi_r, "angle"))
    jrc_v = _number(jrc, "--jrc", float)
    tau = [barton_peak_shear_strength(s, jrc=jrc_v, jcs=jcs_pa, **deg) for s in sig]
    if as_json:
        rows = [
            {"normal_stress_pa": s, "peak_shear_stress_pa": t}
            for s, t in zip(sig, tau, strict=True)
        ]
        typer.echo(json.dumps(rows, indent=2))
        return
    typer.echo(
        f"{'sigma_n (MPa)':>14}{'tau_peak (MPa)':>16}{'tau/sigma_n':>13}{'dilation (deg)':>16}"
    )
    for s, t in zip(sig, tau, strict=True):
        dn = peak_dilation_angle_deg(s, jrc=jrc_v, jcs=jcs_pa)
        typer.echo(f"{s / 1e6:>14.4g}{t / 1e6:>16.4f}{t / s:>13.3f}{dn:>16.2f}")
