"""``stickslip isolator RECORD --period T --mu MU ...``: one exact run on a record.

:func:`add_isolator_command` adds the sub-command to the main parser (``stickslip.cli``);
nothing heavy is imported until the command runs.  ``--out FILE.nc`` writes the run's
time history (CF NetCDF, SI units); ``--plot FIG.png`` draws it through the plotting
function the main CLI hands to :func:`run_isolator` (figures live above this layer).
``--spring bilinear --alpha A --u-y UY`` runs the hybrid isolator (a bilinear hysteretic
bearing beside the slider, :mod:`stickslip.records.hybrid`) and adds its results
(:data:`SPRING_SUMMARY`).
"""

from __future__ import annotations

import json
import math
import sys

#: 0-d results printed by the command, in this order
SUMMARY = ("peak_displacement", "time_of_peak_displacement", "residual_displacement",
           "rest_time", "peak_total_acceleration", "n_stick_starts", "n_stick_ends",
           "n_reversals", "input_energy", "friction_energy", "damping_energy",
           "final_energy")
#: the hybrid isolator's results printed after :data:`SUMMARY` (``--spring bilinear``)
SPRING_SUMMARY = ("hysteretic_energy", "peak_spring_force", "residual_plastic_displacement",
                  "n_yield_starts")


def add_isolator_command(subparsers):
    """Add the ``isolator`` sub-command to ``subparsers`` (an argparse action)."""
    p = subparsers.add_parser(
        "isolator", help="exact response of a friction isolator to a ground-motion record",
        description="Exact event-driven response of a mass on a spring, dashpot and "
                    "dry-friction surface to a recorded ground motion (PEER .AT2 or "
                    "two-column time/acceleration text): peak and residual displacement "
                    "relative to the ground, peak total acceleration, event counts and "
                    "energies (per unit mass). --spring bilinear: the hybrid isolator, a "
                    "bilinear hysteretic bearing beside the slider, with its hysteretic "
                    "energy, peak bearing force and residual plastic displacement.")
    p.add_argument("record", help="PEER NGA .AT2 file, or a two-column text/CSV file")
    p.add_argument("--period", type=float, required=True,
                   help="isolation period 2 pi sqrt(m/k) in s (> 0)")
    p.add_argument("--mu", type=float, required=True,
                   help="kinetic friction coefficient (> 0)")
    p.add_argument("--mu-static", type=float, default=None,
                   help="static friction coefficient (>= mu; default mu)")
    p.add_argument("--zeta", type=float, default=0.0, help="damping ratio (default 0)")
    p.add_argument("--configuration", choices=("isolator", "belt"), default="isolator",
                   help="isolator: spring, dashpot and friction on the ground (default); "
                        "belt: the friction surface moves with the ground")
    p.add_argument("--spring", choices=("linear", "bilinear"), default="linear",
                   help="linear: a linear spring (default); bilinear: the hybrid isolator, a "
                        "bilinear hysteretic bearing (lead-rubber) beside the slider, "
                        "--period its elastic period (isolator configuration only)")
    p.add_argument("--alpha", type=float, default=None,
                   help="the bearing's post-yield stiffness ratio in [0, 1] "
                        "(--spring bilinear)")
    p.add_argument("--u-y", dest="u_y", type=float, default=None,
                   help="the bearing's yield displacement in m (> 0; --spring bilinear)")
    p.add_argument("--units", default=None,
                   help="units of a two-column file's acceleration (g, m/s2, cm/s2) when "
                        "the file does not name them")
    p.add_argument("--json", action="store_true", help="print the results as one JSON object")
    p.add_argument("--out", default=None, metavar="FILE.nc",
                   help="write the time history (displacement, velocity, total and ground "
                        "acceleration, sticking; events; results) as CF NetCDF, SI units")
    p.add_argument("--plot", default=None, metavar="FIG.png",
                   help="draw ground acceleration, u(t) and the force-displacement loop "
                        "(.png or .pdf)")
    p.add_argument("--dt", type=float, default=None,
                   help="time history step in s for --out/--plot (default: the record's)")
    p.set_defaults(func=run_isolator)
    return p


def _check_history_options(args, history, plot):
    """Refuse ``--dt`` alone, a ``--plot`` that cannot be drawn, a bad suffix or step."""
    from stickslip.model.params import ParameterError

    if args.dt is not None and not history:
        raise ParameterError("--dt sets the step of the time history: give --out FILE.nc "
                             "or --plot FIG.png too")
    if args.dt is not None and not (math.isfinite(args.dt) and args.dt > 0):
        raise ParameterError(f"--dt must be a finite number of seconds > 0, got {args.dt:g}")
    if args.plot is not None:
        if plot is None:
            raise ParameterError("--plot needs matplotlib's figures (run through stickslip)")
        if not args.plot.lower().endswith((".png", ".pdf")):
            raise ParameterError(f"--plot {args.plot}: the figure must end in .png or .pdf")
    if args.out is not None and not args.out.endswith(".nc"):
        raise ParameterError(f"--out {args.out}: the time history must end in .nc")


def _check_spring_options(args):
    """Refuse ``--alpha``/``--u-y`` without ``--spring bilinear`` and the reverse, a belt
    under the bilinear bearing, and values out of range (before the record is read)."""
    from stickslip.model.params import ParameterError

    from .hybrid import _check_spring

    given = [opt for opt, v in (("--alpha", args.alpha), ("--u-y", args.u_y)) if v is not None]
    if args.spring != "bilinear":
        if given:
            verb = "describes" if len(given) == 1 else "describe"
            raise ParameterError(f"{' and '.join(given)} {verb} the bilinear bearing: give "
                                 "--spring bilinear too")
        return
    missing = [opt for opt, v in (("--alpha", args.alpha), ("--u-y", args.u_y)) if v is None]
    if missing:
        raise ParameterError(f"--spring bilinear needs {' and '.join(missing)} (post-yield "
                             "stiffness ratio in [0, 1], yield displacement in m > 0)")
    if args.configuration != "isolator":
        raise ParameterError("--spring bilinear is the hybrid isolator: --configuration must "
                             "be isolator")
    _check_spring(args.alpha, args.u_y)


def _write_history(ds, path):
    """Write the run's dataset as CF NetCDF (atomically, with the project's attributes)."""
    from stickslip.model.io import cf_attrs, write_netcdf

    ds = ds.copy()
    cf = cf_attrs(ds.attrs.get("title", "exact isolator response"),
                  history="stickslip isolator")
    for key in ("history", "references", "institution"):
        ds.attrs.setdefault(key, cf[key])
    write_netcdf(ds, path)


def _value(var):
    v = var.values.item()
    return int(v) if var.dtype.kind in "iu" else float(v)


def run_isolator(args, plot=None):
    """Handler: prints the results, writes ``--out`` and ``--plot``; returns the exit code.

    ``plot(ds, path)`` draws the time history (the main CLI passes it); without it
    ``--plot`` is refused.

    Raises
    ------
    ParameterError
        Bad input (a parameter out of range, an unreadable record, ``--dt`` without
        ``--out``/``--plot``, ``--alpha``/``--u-y`` without ``--spring bilinear`` or the
        reverse), which the main CLI reports in one line with exit code 2;
        a run that ends on a budget is reported here with exit code 1.
    """
    from .io import read_record
    from .response import RecordSimulationError, isolator_response

    history = args.out is not None or args.plot is not None
    _check_history_options(args, history, plot)
    _check_spring_options(args)
    bilinear = args.spring == "bilinear"
    record = read_record(args.record, units=args.units)
    spring = {"spring": "bilinear", "alpha": args.alpha, "u_y": args.u_y} if bilinear else {}
    try:
        ds = isolator_response(record, args.period, args.mu, mu_static=args.mu_static,
                               zeta=args.zeta, configuration=args.configuration,
                               dt=(args.dt or record.dt) if history else None, **spring)
    except RecordSimulationError as exc:
        print(f"stickslip: error: {exc}", file=sys.stderr)
        return 1
    if args.out is not None:
        _write_history(ds, args.out)
    if args.plot is not None:
        plot(ds, args.plot)
    for path, what in ((args.out, "time history"), (args.plot, "figure")):
        if path is not None:
            print(f"stickslip: {what} written to {path}", file=sys.stderr)
    names = SUMMARY + SPRING_SUMMARY if bilinear else SUMMARY
    out = {name: _value(ds[name]) for name in names}
    params = {"record": record.name, "npts": record.npts, "dt": record.dt,
              "period": args.period, "mu": args.mu,
              "mu_static": args.mu if args.mu_static is None else args.mu_static,
              "zeta": args.zeta, "configuration": args.configuration}
    if bilinear:
        params.update(spring="bilinear", alpha=args.alpha, u_y=args.u_y)
    if args.json:
        units = {name: ds[name].attrs["units"] for name in names}
        json.dump({"parameters": params, "results": out, "units": units}, sys.stdout,
                  allow_nan=False)
        sys.stdout.write("\n")
        return 0
    print(f"# {record.name}: {record.npts} samples at {record.dt:g} s; "
          f"T = {args.period:g} s, mu = {args.mu:g}, mu_static = {params['mu_static']:g}, "
          f"zeta = {args.zeta:g}, {args.configuration}"
          + (f"; bilinear bearing alpha = {args.alpha:g}, u_y = {args.u_y:g} m (T elastic)"
             if bilinear else ""))
    width = max(26, *(len(name) + 1 for name in names))
    for name in names:
        v = out[name]
        txt = str(v) if isinstance(v, int) else (f"{v:.9g}" if math.isfinite(v) else str(v))
        print(f"{name:{width}s} {txt:>16s} {ds[name].attrs['units']}")
    return 0
