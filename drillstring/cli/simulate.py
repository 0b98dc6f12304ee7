"""``drillrsm simulate``: run one drill-string simulation and write its signals.

Examples
--------
>>> import argparse
>>> sub = argparse.ArgumentParser(prog="drillrsm").add_subparsers()
>>> register(sub).prog
'drillrsm simulate'
>>> parse_fluid("tau=5,kappa=1,rho=1000,v=0.75")
{'tau': 5.0, 'kappa': 1.0, 'rho': 1000.0, 'v': 0.75}
>>> [(s.unit.name, s.count) for s in parse_string("5in-19.50-NC50:18,DC-6.5x2.25-NC46:4")]
[('5in-19.50-NC50', 18), ('DC-6.5x2.25-NC46', 4)]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from rsm.cli.options import add_progress, show_progress

PRESETS = ("reference-2022", "corrected")
EXAMPLE = {"tau": 5, "kappa": 1, "rho": 1000, "v": 0.75}


def parse_fluid(text: str) -> dict[str, float]:
    """``tau=5,kappa=1,rho=1000,v=0.75`` → constant fluid inputs (SI units)."""
    from drillstring.layout import FLUID_UNITS

    out = {}
    for part in text.split(","):
        name, sep, value = (x.strip() for x in part.partition("="))
        if not sep or name not in FLUID_UNITS:
            raise argparse.ArgumentTypeError(
                f"{part!r}: write NAME=VALUE with NAME one of {list(FLUID_UNITS)}, "
                "e.g. tau=5,kappa=1,rho=1000,v=0.75")
        try:
            out[name] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{part!r}: {value!r} is not a number; give {name} in {FLUID_UNITS[name]}, "
                f"e.g. {name}={EXAMPLE[name]}") from None
    return out


def parse_string(text: str) -> tuple:
    """``UNIT:COUNT[@HOLE],...`` → the string's sections, top to bottom.

    UNIT a catalogue unit (:data:`drillstring.geometry.CATALOGUE`: drill pipe, heavy-weight
    pipe, collars), COUNT its elements, HOLE (optional) a bit size in inches of
    :data:`drillstring.geometry.HOLES` for that section's wellbore (else the string's).
    """
    from drillstring.geometry import CATALOGUE, HOLES, StringSection

    sections = []
    for part in text.split(","):
        spec, _, hole = (x.strip() for x in part.partition("@"))
        name, sep, count = (x.strip() for x in spec.partition(":"))
        if not sep or not count.isdigit() or int(count) < 1:
            raise argparse.ArgumentTypeError(
                f"{part!r}: write UNIT:COUNT[@HOLE] (COUNT elements, at least 1), e.g. "
                "5in-19.50-NC50:18,DC-6.5x2.25-NC46:4@8.5")
        if name not in CATALOGUE:
            raise argparse.ArgumentTypeError(
                f"{part!r}: unit {name!r} is not in the catalogue; known: {sorted(CATALOGUE)}")
        if hole and hole not in HOLES:
            raise argparse.ArgumentTypeError(
                f"{part!r}: hole {hole!r} is not a catalogue bit size; known (in): "
                f"{sorted(HOLES, key=float)}")
        sections.append(StringSection(CATALOGUE[name], int(count),
                                      HOLES[hole] if hole else None))
    return tuple(sections)


def parse_hole(text: str):
    """A catalogue bit size in inches (:data:`drillstring.geometry.HOLES`) → its wellbore."""
    from drillstring.geometry import HOLES

    if text not in HOLES:
        raise argparse.ArgumentTypeError(
            f"hole {text!r} is not a catalogue bit size; known (in): {sorted(HOLES, key=float)}")
    return HOLES[text]


def model_source(text: str) -> object:
    """``fixed:R``, ``zeta:PERCENT``, ``eq6``/``eq7``, ``none``, MODEL.json or ``py:MODULE.py``.

    Model files are loaded when the run is set up (:func:`drillstring.fluid.resolve_model`);
    only the explicit ``py:`` prefix imports (runs) a generated module, here and once.
    """
    from drillstring.fluid import PY_PREFIX, load_module, resolve_model

    if text == "none":
        return None
    if text in ("fixed", "zeta", "eq6", "eq7") or text.startswith(("fixed:", "zeta:")):
        return text
    if text.startswith(PY_PREFIX):
        return resolve_model(load_module(text[len(PY_PREFIX):]))
    return Path(text)


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add the ``simulate`` parser to the ``drillrsm`` subcommands."""
    p = subparsers.add_parser(
        "simulate",
        help="simulate a drill string (reference 20-sim model: 22 elements) to Parquet/CSV",
        description="Run the 3D lumped-segment drill-string model (22 rigid elements, or "
        "the units of --string, "
        "body-frame joints, penalty wellbore contact, PID top drive, pulse and unbalance) "
        "from rest and write every signal (t in s, forces in N, moments in N*m, lengths in "
        "m, speeds in rad/s) to a Parquet or CSV file by extension.",
        epilog="examples:\n"
        "  drillrsm simulate --preset reference-2022 --damping fixed:10000 --drag none \\\n"
        "      --no-buoyancy --t-end 30 -o fd.parquet --plot figs/\n"
        "  drillrsm simulate --damping eq6 --drag eq7 --fluid tau=5,kappa=1,rho=1000,v=0.75 "
        "-o dm.csv\n"
        "  drillrsm simulate --preset corrected --damping zeta_model.json --rpm 50 -o run.parquet\n"
        "  drillrsm simulate --preset corrected --added-mass potential --damping zeta:5 \\\n"
        "      --zeta-convention unit -o wet.parquet\n"
        "  drillrsm simulate --preset corrected --added-mass c_m.json \\\n"
        "      --damping coefficient:c_v.json -o cfd.parquet\n"
        "  drillrsm simulate --preset corrected --hole 8.5 --added-mass potential \\\n"
        "      --string 5in-19.50-NC50:14,5in-HWDP-NC50:4,DC-6.5x2.25-NC46:4 -o bha.parquet\n"
        "  drillrsm simulate --preset corrected --coefficients cfd-models/models -o cfd.parquet",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--preset", choices=PRESETS, default="reference-2022",
                   help="reference-2022 reproduces the published file with its quirks; "
                   "corrected fixes them (see drillstring.presets). Default: reference-2022")
    p.add_argument("--damping", default="eq6", metavar="SPEC",
                   help="lateral damping: fixed:R (N*s/m), zeta:PERCENT, eq6 (published "
                   "model), MODEL.json (of zeta in %% or 1, or R in N*s/m), coefficient:MODEL"
                   ".json (of C_v, unit 1, or c' in N*s/m^2 per length), or py:MODULE.py to "
                   "import and run a generated module (Python code: only files you trust). "
                   "Default: eq6")
    p.add_argument("--zeta-convention", choices=("critical-shear", "unit"), default=None,
                   help="how a zeta becomes a damper: critical-shear, the file's C_c = "
                   "2*sqrt(k_s*m) (the presets' default), or unit, c' = 2*zeta*omega_wet*(m' + "
                   "m_a') of the pipe unit (drillstring.zeta_convention)")
    p.add_argument("--added-mass", default="none", metavar="SPEC",
                   help="lateral added mass of each element: none (the file), potential (the "
                   "bore's fluid and the potential-flow C_m of the concentric annulus), "
                   "MODEL.json (of C_m, unit 1, or m_a' in kg/m) or py:MODULE.py. "
                   "Default: none")
    p.add_argument("--string", type=parse_string, metavar="UNIT:COUNT[@HOLE],...",
                   help="a string of catalogue units, top to bottom (drill pipe, heavy-weight "
                   "pipe, collars; drillstring.geometry.CATALOGUE), each COUNT elements, in "
                   "hole HOLE (bit size in inches, drillstring.geometry.HOLES) or --hole's. "
                   "Default: the preset's 22 units of the reference file")
    p.add_argument("--hole", type=parse_hole, metavar="IN",
                   help="the string's wellbore as a catalogue bit size in inches (6 ... 12.25)."
                   " Default: the preset's r_w = 0.1 m")
    p.add_argument("--coefficients", type=Path, metavar="DIR",
                   help="the CFD's coefficient models (a model folder of drillrsm cfd "
                   "coefficients: newtonian_table.csv, ratio_c_m.json, ratio_c_v.json) as each "
                   "element's added mass C_m and damping C_v, instead of --added-mass and "
                   "--damping (drillstring.cfd.coefficient_laws)")
    p.add_argument("--drag", default="eq7", metavar="SPEC",
                   help="axial drag: none, eq7 (published model), MODEL.json or py:MODULE.py. "
                   "Default: eq7")
    p.add_argument("--buoyancy", action=argparse.BooleanOptionalAction, default=True,
                   help="buoyancy U = V*rho*g per element (default: on)")
    p.add_argument("--rpm", type=float, metavar="RPM",
                   help="top-drive set-point in rev/min (default: the file's 10 rad/s = 95.49)")
    p.add_argument("--fluid", type=parse_fluid, metavar="tau=..,kappa=..,rho=..,v=..",
                   help="constant fluid inputs (Pa, Pa*s^n, kg/m^3, m/s); names not given keep "
                   "the defaults 5, 1, 1000, 0.75. Without --fluid the reference's random "
                   "inputs are used")
    p.add_argument("--t-end", type=float, default=None, metavar="S",
                   help="simulated time, s (default: the preset's 100 s)")
    p.add_argument("--output-rate", type=float, default=None, metavar="HZ",
                   help="samples per second in the output (default: 100)")
    p.add_argument("--method", default="auto",
                   choices=("auto", "rosw", "rosw-fixed", "bdf", "bdf-dense"),
                   help="integrator: auto/rosw = error-controlled Rosenbrock-W (reference), "
                   "rosw-fixed = fixed 4 ms step (fast; for runs with few wall contacts, "
                   "warns otherwise), bdf = scipy BDF with band Jacobian, "
                   "bdf-dense = scipy BDF with dense differences. Default: auto")
    p.add_argument("--rtol", type=float, default=1e-5,
                   help="relative (and absolute) tolerance, as in 20-sim. Default: 1e-5")
    p.add_argument("-o", "--output", type=Path, required=True, metavar="FILE",
                   help="result file, .parquet or .csv (checked before the run starts). If "
                   "the run blows up, the result up to that time is written to "
                   "FILE-STEM.partial.EXT and the exit status is 1")
    p.add_argument("--plot", type=Path, metavar="DIR",
                   help="also write PNG plots of the file's signals (joint-13 bending moment, "
                   "hook load, element-11 contact, d_min and R of element 13, top speed)")
    p.add_argument("--force", action="store_true",
                   help="overwrite an existing output file (and its plot PNG)")
    add_progress(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Simulate, save and plot; 0 on success, 1 when the run blew up (partial result saved)."""
    from drillstring import SimulationError, presets, simulate
    from drillstring.config import apply_overrides
    from drillstring.result import check_result_path, partial_path

    # every file the run will write is checked before any simulated second is spent
    check_result_path(args.output, force=args.force)
    png = None if args.plot is None else args.plot / f"{args.output.stem}.png"
    if png is not None and png.exists() and not args.force:
        raise SimulationError(f"{png} exists; pass --force to overwrite it, or another --plot DIR")
    make = presets.reference_2022 if args.preset == "reference-2022" else presets.corrected
    fluid = "noise" if args.fluid is None else "constant"
    if args.coefficients is not None and (args.added_mass != "none" or args.damping != "eq6"):
        raise SimulationError("--coefficients gives both the added mass and the damping; drop "
                              "--added-mass and --damping")
    coefficient = args.damping.startswith("coefficient:")
    cfg = make(damping="fixed:0" if coefficient or args.coefficients is not None
               else model_source(args.damping),
               drag=model_source(args.drag), buoyancy=args.buoyancy, fluid=fluid)
    if args.string is not None or args.hole is not None:
        sections = () if args.string is None else args.string
        hole = args.hole or cfg.geometry.wellbore
        for section in sections:
            well = section.wellbore or hole
            if not section.unit.outer_radius_m < well.radius_m:
                raise SimulationError(
                    f"--string: {section.unit.name} (outer radius "
                    f"{section.unit.outer_radius_m * 1000:.1f} mm) does not fit in a hole of "
                    f"radius {well.radius_m * 1000:.1f} mm; give a larger --hole or "
                    f"{section.unit.name}:{section.count}@HOLE")
        total = sum(section.count for section in sections) or cfg.geometry.n_elements
        cfg = dataclasses.replace(cfg, geometry=dataclasses.replace(
            cfg.geometry, n_elements=total, sections=sections,
            wellbore=args.hole or cfg.geometry.wellbore))
    overrides = dict(args.fluid or {})
    if coefficient:
        overrides["models.damping"] = "coefficient"
        overrides["models.damping_model"] = model_source(args.damping[len("coefficient:"):])
    if args.added_mass != "none":
        overrides["models.added_mass"] = "potential" if args.added_mass == "potential" \
            else model_source(args.added_mass)
    if args.coefficients is not None:
        from drillstring.cfd.coefficient_laws import coefficient_laws

        laws = coefficient_laws(args.coefficients)
        overrides.update({"models.added_mass": laws["c_m"], "models.damping": "coefficient",
                          "models.damping_model": laws["c_v"]})
    if args.zeta_convention is not None:
        overrides["models.zeta_convention"] = args.zeta_convention
    # t_end and the output rate go through the config so its range checks apply
    for name in ("rpm", "t_end", "output_rate"):
        if getattr(args, name) is not None:
            overrides[name] = getattr(args, name)
    cfg = apply_overrides(cfg, overrides)
    try:
        result = simulate(cfg, method=args.method, rtol=args.rtol,
                          progress=show_progress(args))
    except SimulationError as exc:
        if exc.partial is None:
            raise
        print(f"drillrsm simulate: error: {exc}", file=sys.stderr)
        target = partial_path(args.output)
        try:
            exc.partial.save(target, force=args.force)
        except SimulationError as save_error:
            print(f"drillrsm simulate: the partial result was not saved: {save_error}",
                  file=sys.stderr)
        else:
            print(f"drillrsm simulate: partial result (t = 0 to {exc.partial.t[-1]:g} s, "
                  f"{exc.partial.t.size} samples) saved to {target}", file=sys.stderr)
        return 1
    result.save(args.output, force=args.force)
    if png is not None:
        result.plot(path=png, force=args.force)
    s = result.stats
    print(f"simulated {result.t[-1]:g} s in {s['wall_time']:.1f} s wall "
          f"({result.t[-1] / s['wall_time']:.1f}x real time, {s.get('steps', '?')} steps) "
          f"-> {args.output}")
    return 0
