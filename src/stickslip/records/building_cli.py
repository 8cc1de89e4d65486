"""``stickslip building RECORD --storeys N --mass M --stiffness K --mu MU ...``: one exact run.

:func:`add_building_command` adds the sub-command to the main parser (``stickslip.cli``);
nothing heavy is imported until the command runs.  The building is
:class:`stickslip.Building` (SI units), the run :func:`stickslip.building_response`;
``--out FILE.nc`` writes its time histories (CF NetCDF).  Every bad input is a
:class:`stickslip.ParameterError`, which the main CLI prints on one line with exit code 2;
a run that ends on a budget is reported here with exit code 1.
"""

from __future__ import annotations

import json
import math
import sys

#: 0-d results printed by the command, in this order
SUMMARY = ("peak_base_displacement", "time_of_peak_base_displacement",
           "residual_base_displacement", "rest_time", "peak_base_shear", "n_stick_starts",
           "input_energy", "base_friction_energy", "damping_energy", "final_kinetic_energy",
           "final_strain_energy", "energy_balance_residual")
#: results along storey, floor or damper, printed after :data:`SUMMARY`
PROFILES = ("peak_drift", "peak_floor_acceleration", "n_damper_stick_starts",
            "damper_friction_energy")


def add_building_command(subparsers):
    """Add the ``building`` sub-command to ``subparsers`` (an argparse action)."""
    p = subparsers.add_parser(
        "building", help="exact response of a building on a friction base to a record",
        description="Exact event-driven response of a shear building (1 to 10 storeys, "
                    "modal damping) on a friction slider, with friction dampers between "
                    "storeys, to a recorded ground motion: peak base displacement, residual "
                    "base displacement, peak storey drifts and absolute floor accelerations "
                    "(the base slab included), peak base shear, stick starts and energies "
                    "(SI units). Give the floors either uniform (--storeys N --mass M "
                    "--stiffness K) or one by one (--masses m0,m1,... --stiffnesses "
                    "k0,k1,...), storey 0 the first above the base.")
    p.add_argument("record", help="a record name (el_centro, ...), a PEER NGA .AT2 file or "
                                  "a two-column text/CSV file")
    p.add_argument("--storeys", type=int, default=None,
                   help="number of storeys, 1 to 10 (with --mass/--stiffness)")
    p.add_argument("--mass", type=float, default=None, help="mass of every floor (kg, > 0)")
    p.add_argument("--stiffness", type=float, default=None,
                   help="stiffness of every storey (N/m, > 0)")
    p.add_argument("--masses", default=None, metavar="M0,M1,...",
                   help="floor masses, storey 0 the lowest (kg, > 0)")
    p.add_argument("--stiffnesses", default=None, metavar="K0,K1,...",
                   help="storey stiffnesses (N/m, > 0)")
    p.add_argument("--damping", default="0.02", metavar="ZETA[,ZETA...]",
                   help="modal damping ratio of the fixed-base building, one or one per mode, "
                        "in [0, 1) (default 0.02)")
    p.add_argument("--base-mass", type=float, default=None,
                   help="mass of the base slab (kg, > 0; default: the first floor's)")
    p.add_argument("--base-period", type=float, default=None,
                   help="period of the base's restoring spring with the total mass (s, > 0; "
                        "default: a flat slider without spring)")
    p.add_argument("--mu", type=float, required=True,
                   help="kinetic friction coefficient of the base slider (> 0)")
    p.add_argument("--mu-static", type=float, default=None,
                   help="static friction coefficient (>= mu; default mu)")
    p.add_argument("--base-zeta", type=float, default=0.0,
                   help="damping ratio of the base dashpot, with --base-period (default 0)")
    p.add_argument("--damper", action="append", default=[], metavar="STOREY:SLIP[:STATIC]",
                   help="a friction damper in STOREY (0 the first) with kinetic slip force "
                        "SLIP and static STATIC (N; default SLIP); repeat for more")
    p.add_argument("--units", default=None,
                   help="units of a two-column file's acceleration (g, m/s2, cm/s2) when "
                        "the file does not name them")
    p.add_argument("--max-post-time", type=float, default=None,
                   help="seconds after the record for every contact to stick for good "
                        "(default 600)")
    p.add_argument("--json", action="store_true", help="print the results as one JSON object")
    p.add_argument("--out", default=None, metavar="FILE.nc",
                   help="write the time histories (base displacement, drifts, floor "
                        "accelerations, base shear and friction force) and the results as "
                        "CF NetCDF, SI units")
    p.add_argument("--dt", type=float, default=None,
                   help="time history step in s for --out (default: the record's)")
    p.set_defaults(func=run_building)
    return p


def _numbers(option, text):
    """The comma-separated numbers of an option, or a one-line error naming it."""
    from stickslip.model.params import ParameterError

    out = []
    for tok in text.split(","):
        try:
            out.append(float(tok))
        except ValueError:
            raise ParameterError(f"{option}: {tok.strip()!r} is not a number (give "
                                 f"comma-separated numbers)") from None
    return out


def _floors(args):
    """``(masses, stiffnesses)`` from --storeys/--mass/--stiffness or the lists."""
    from stickslip.model.params import ParameterError

    n = args.storeys
    if n is not None and not 1 <= n <= 10:
        raise ParameterError(f"--storeys must be 1 to 10, got {n}")
    out = []
    for one, many, what in (("--mass", "--masses", "mass"),
                            ("--stiffness", "--stiffnesses", "stiffness")):
        single = getattr(args, one[2:])
        lst = getattr(args, many[2:])
        if single is not None and lst is not None:
            raise ParameterError(f"give {one} (every storey alike) or {many} (one per "
                                 f"storey), not both")
        if lst is not None:
            values = _numbers(many, lst)
            if n is not None and len(values) != n:
                raise ParameterError(f"{many} lists {len(values)} values but --storeys is {n}")
        elif single is not None:
            if n is None:
                raise ParameterError(f"{one} needs --storeys N (or give {many} "
                                     f"one per storey)")
            values = [single] * n
        else:
            raise ParameterError(f"give the {what} of the storeys: {one} with --storeys, or "
                                 f"{many}")
        out.append(values)
    return out


def _dampers(specs):
    """``(storey, slip, static)`` per ``--damper STOREY:SLIP[:STATIC]``."""
    from stickslip.model.params import ParameterError

    out = []
    for spec in specs:
        parts = spec.split(":")
        if len(parts) not in (2, 3):
            raise ParameterError(f"--damper {spec}: give STOREY:SLIP or STOREY:SLIP:STATIC "
                                 f"(storey 0 the first, forces in N)")
        try:
            storey = int(parts[0])
        except ValueError:
            raise ParameterError(f"--damper {spec}: the storey {parts[0]!r} is not an "
                                 f"integer") from None
        forces = _numbers(f"--damper {spec}", ",".join(parts[1:]))
        out.append((storey, *forces))
    return out


def building_from_arguments(args):
    """The :class:`stickslip.Building` the command's options describe.

    Raises
    ------
    ParameterError
        An option missing, contradicting another, or out of range (the building's own
        checks name the item: ``masses[1]``, ``dampers[0]: slip_force``, ...).
    """
    import re

    from stickslip.model.building import Building
    from stickslip.model.params import ParameterError

    masses, stiffnesses = _floors(args)
    damping = _numbers("--damping", args.damping)
    try:
        return Building(masses, stiffnesses, damping[0] if len(damping) == 1 else damping,
                        base_mass=args.base_mass, base_period=args.base_period, mu=args.mu,
                        mu_static=args.mu_static, base_zeta=args.base_zeta,
                        dampers=_dampers(args.damper))
    except ParameterError as exc:  # name the option, not the API's argument
        text = str(exc)
        m = re.match(r"dampers\[(\d+)\]", text)
        if m:
            text = f"--damper {args.damper[int(m.group(1))]}" + text[m.end():]
        else:
            m = re.match(r"(masses|stiffnesses|damping|base_mass|base_period|mu_static|mu|"
                         r"base_zeta)\b", text)
            if m:
                text = "--" + m.group(1).replace("_", "-") + text[m.end():]
        raise ParameterError(text) from None


def _check_out(args):
    """Refuse ``--dt`` without ``--out``, a bad step or suffix, an unwritable folder."""
    import errno
    import os
    from pathlib import Path

    from stickslip.model.params import ParameterError

    if args.dt is not None and args.out is None:
        raise ParameterError("--dt sets the step of the time histories: give --out FILE.nc "
                             "too")
    if args.dt is not None and not (math.isfinite(args.dt) and args.dt > 0):
        raise ParameterError(f"--dt must be a finite number of seconds > 0, got {args.dt:g}")
    if args.out is None:
        return
    if not args.out.endswith(".nc"):
        raise ParameterError(f"--out {args.out}: the time histories must end in .nc")
    path = Path(args.out)
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a folder, not a file", str(path))
    if not path.parent.is_dir():
        raise FileNotFoundError(errno.ENOENT, "no such folder", str(path.parent))
    if not os.access(path.parent, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, "folder not writable", str(path.parent))


def _plain(var):
    v = var.values
    if v.ndim == 0:
        v = v.item()
        return int(v) if var.dtype.kind in "iu" else float(v)
    return [int(x) if var.dtype.kind in "iu" else float(x) for x in v.tolist()]


def run_building(args):
    """Handler: prints the results (``--json``: one object), writes ``--out``.

    Returns
    -------
    int
        0, or 1 when the run ended on a budget (reported on one line).

    Raises
    ------
    ParameterError
        Bad input (an option missing or out of range, an unreadable record, ``--dt``
        without ``--out``), which the main CLI reports on one line with exit code 2.
    """
    from stickslip.model.io import cf_attrs, write_netcdf

    from .building_response import building_response
    from .io import read_record
    from .response import RecordSimulationError

    _check_out(args)
    building = building_from_arguments(args)
    record = read_record(args.record, units=args.units)
    try:
        ds = building_response(record, building,
                               dt=(args.dt or record.dt) if args.out else None,
                               max_post_time=args.max_post_time)
    except RecordSimulationError as exc:
        print(f"stickslip: error: {exc}", file=sys.stderr)
        return 1
    if args.out is not None:
        ds = ds.copy()
        cf = cf_attrs(ds.attrs["title"], history="stickslip building")
        for key in ("history", "references", "institution"):
            ds.attrs.setdefault(key, cf[key])
        write_netcdf(ds, args.out)
        print(f"stickslip: time histories written to {args.out}", file=sys.stderr)
    names = SUMMARY + PROFILES
    results = {name: _plain(ds[name]) for name in names}
    params = {"record": record.name, "npts": record.npts, "dt": record.dt,
              **building.parameters()}
    if args.json:
        units = {name: ds[name].attrs["units"] for name in names}
        json.dump({"parameters": params, "results": results, "units": units}, sys.stdout,
                  allow_nan=False)
        sys.stdout.write("\n")
        return 0
    print(f"# {record.name}: {record.npts} samples at {record.dt:g} s; {building!r}")
    width = max(len(name) for name in names) + 1
    for name in names:
        v = results[name]
        vals = v if isinstance(v, list) else [v]
        txt = " ".join(str(x) if isinstance(x, int) else f"{x:.9g}" for x in vals)
        print(f"{name:{width}s} {txt:>16s} {ds[name].attrs['units']}")
    print("# storey 0 is the first above the base; floors from the base slab up")
    return 0
