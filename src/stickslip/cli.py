"""Command-line interface: ``stickslip --help``."""

from __future__ import annotations

import argparse
import csv
import sys

from stickslip import __version__


def _cmd_simulate(args):
    _check_model_arguments(args)
    if (args.dense is None) != (args.out is None):
        raise _usage_error("--dense DT and --out FILE.nc go together (the dense time "
                           "history is written to FILE.nc)")
    from stickslip.solve.trajectory import simulate

    for path in (args.events, args.out):
        if path not in (None, "-"):
            _check_writable(path)  # before the (possibly long) run, not after it
    traj = simulate(args.a, args.Omega, args.eta, args.t_end, x0=args.x0, v0=args.v0,
                    transient=args.transient, root_tol=args.root_tol,
                    max_events=args.max_events, zeta=args.zeta, a_A=args.a_A,
                    Omega_A=args.Omega_A, phi_A=args.phi_A, alpha=args.alpha, u_y=args.u_y,
                    z0=args.z0, dt=args.dense)
    if args.out is not None:
        _write_dense(traj, args)

    # a yielding spring's events carry its plastic part z too
    fields = [f for f in ("t", "x", "v", "z") if f in traj.events.dtype.names]

    def write(out):
        w = csv.writer(out, lineterminator="\n")  # csv's default is CRLF
        w.writerow([*fields, "kind"])
        for e in traj.events:
            w.writerow([*(repr(float(e[f])) for f in fields), e["kind"]])

    if args.events == "-":
        write(sys.stdout)
    else:
        from stickslip.model.io import atomic_write_path

        with atomic_write_path(args.events) as tmp, open(tmp, "w", newline="") as out:
            write(out)
    fs = traj.final_state
    where = "standard output" if args.events == "-" else args.events
    dense = "" if args.out is None else f", {traj.dense.sizes['t']} samples to {args.out}"
    print(f"{len(traj.events)} events written to {where}{dense}; final state at "
          f"t={fs['t']:.6g}: x={fs['x']:.6g}, v={fs['v']:.6g} ({fs['phase']}"
          f"{', sticks forever' if traj.stuck_forever else ''})", file=sys.stderr)
    return 0


def _write_dense(traj, args):
    """Write the run's dense time history (CF NetCDF, units and long names) to ``args.out``."""
    from stickslip.model.io import cf_attrs, write_netcdf

    ds = traj.dense.copy()
    ds.attrs.update(cf_attrs("stickslip dense time history", history=(
        f"stickslip simulate --a {args.a!r} --Omega {args.Omega!r} --eta {args.eta!r} "
        f"--t-end {args.t_end!r} --dense {args.dense!r}"
        + "".join(f" --{flag} {getattr(args, name)!r}" for flag, name, default in (
            ("zeta", "zeta", 0.0), ("a-A", "a_A", 0.0), ("alpha", "alpha", 1.0),
            ("u-y", "u_y", float("inf")), ("z0", "z0", 0.0))
            if getattr(args, name) != default))))
    ds.attrs.update(t_end=float(traj.t_end), transient=float(traj.transient),
                    x0=float(args.x0), v0=float(args.v0))
    write_netcdf(ds, args.out)


def _usage_error(message):
    """A ParameterError for a bad combination of options (one line, exit 2)."""
    from stickslip.model.params import ParameterError

    return ParameterError(message)


def _check_model_arguments(args):
    """Refuse spring-support options without the support's amplitude ``--a-A``.

    Raises
    ------
    ParameterError
        ``--Omega-A`` or ``--phi-A`` given while ``--a-A`` is 0 (the support is then
        fixed and they would be ignored).
    """
    given = [opt for opt, on in (("--Omega-A", args.Omega_A is not None),
                                 ("--phi-A", args.phi_A != 0.0)) if on]
    if given and args.a_A == 0.0:
        raise _usage_error(f"{' and '.join(given)} set the moving spring support's motion: "
                           f"give its amplitude --a-A > 0 too (with --a-A 0 the support is "
                           f"fixed)")


def _add_point_arguments(p):
    """The point (a, Omega, eta) and the initial state (x0, v0), shared by the commands."""
    p.add_argument("--a", type=float, required=True, help="base amplitude a = A/x_s (>= 0)")
    p.add_argument("--Omega", type=float, required=True,
                   help="frequency ratio Omega = omega_b/omega (> 0)")
    p.add_argument("--eta", type=float, required=True,
                   help="friction ratio eta = F_k/F_s (0 <= eta <= 1)")
    p.add_argument("--x0", type=float, default=0.0, help="initial position (default 0)")
    p.add_argument("--v0", type=float, default=0.0, help="initial velocity (default 0)")


def _add_model_arguments(p):
    """The extended model's options (one place for every subcommand that takes them)."""
    p.add_argument("--zeta", type=float, default=0.0,
                   help="dashpot damping ratio c/(2 sqrt(k m)) (>= 0, default 0)")
    p.add_argument("--a-A", dest="a_A", type=float, default=0.0,
                   help="amplitude of the spring support A, A_A/x_s (>= 0, default 0)")
    p.add_argument("--Omega-A", dest="Omega_A", type=float, default=None,
                   help="frequency ratio of the spring support (> 0, default Omega)")
    p.add_argument("--phi-A", dest="phi_A", type=float, default=0.0,
                   help="phase of the spring support at t=0 in [0, 2 pi) (default 0)")


def _add_spring_arguments(p):
    """The bilinear hysteretic spring's options (the commands that run it)."""
    p.add_argument("--alpha", type=float, default=1.0,
                   help="post-yield stiffness ratio of a bilinear hysteretic spring in [0, 1] "
                        "(default 1: the linear spring)")
    p.add_argument("--u-y", dest="u_y", type=float, default=float("inf"),
                   help="its yield displacement u_y/x_s (> 0, default inf: never yields)")
    p.add_argument("--z0", type=float, default=0.0,
                   help="its plastic part at t=0, |z0| <= u_y (default 0)")


def _cmd_classify(args):
    import json
    import math

    from stickslip.model.params import validate_model

    # the scalar check first: its message quotes the value as given (``got 1.5``)
    validate_model(args.a, args.Omega, args.eta)
    _check_model_arguments(args)
    from stickslip.analysis.classification import classify
    from stickslip.model.system import System

    system = System(args.a, args.Omega, args.eta, zeta=args.zeta, a_A=args.a_A,
                    Omega_A=args.Omega_A, phi_A=args.phi_A, alpha=args.alpha, u_y=args.u_y,
                    z0=args.z0)
    kw = {k: getattr(args, k) for k in CLASSIFY_DEFAULTS}
    c = classify(system, x0=args.x0, v0=args.v0, **kw)
    model = {} if system.is_paper_model else {"zeta": system.zeta, "a_A": system.a_A,
                                              "Omega_A": system.omega_a,
                                              "phi_A": system.phi_A,
                                              "forcing_period": c.forcing_period}
    if system.is_hysteretic:
        model.update(alpha=system.alpha, u_y=system.u_y, z0=system.z0)
    out = {"a": c.a, "Omega": c.Omega, "eta": c.eta, **model, "response": c.response,
           "period": c.period, "lyapunov": c.lyapunov, "converged": c.converged,
           "settled_by": c.settled_by, "periods_simulated": c.periods_simulated,
           "n_stick_per_period": c.n_stick_per_period,
           "n_reversals_per_period": c.n_reversals_per_period,
           "max_multiplier": float(max(abs(m) for m in c.multipliers))
           if c.period > 0 and all(math.isfinite(abs(m)) for m in c.multipliers) else None}
    if args.json:
        print(json.dumps(out))
    else:
        per = f"period {c.period}" if c.period else "not periodic"
        print(f"{c.response} ({per}), largest Lyapunov exponent {c.lyapunov:.4g} per forcing "
              f"period{'' if c.converged else ', still settling'}")
    return 0


def _cmd_sweep(args):
    from stickslip.workflow.pipeline import run_scene
    from stickslip.workflow.registry import load_config_file

    config = load_config_file(args.config)
    paths = run_scene(config, args.scene, args.out, threads=args.threads, progress=None)
    print(f"wrote {', '.join(str(p) for p in paths)}", file=sys.stderr)
    return 0


def _cmd_continue(args):
    """Continue a periodic orbit in one parameter (and, asked, a boundary in a second)."""
    _check_model_arguments(args)
    if (args.boundary_in is None) != (args.boundary_stop is None):
        raise _usage_error("--boundary-in PARAMETER2 and --boundary-stop VALUE go together")
    if (args.x0 is None) != (args.v0 is None):
        raise _usage_error("--x0 and --v0 go together (the orbit's state at forcing phase 0)")
    _check_writable(args.out)
    from stickslip.continuation import continue_boundary, continue_orbit
    from stickslip.model.io import cf_attrs, write_netcdf

    model = {"zeta": args.zeta, "a_A": args.a_A, "phi_A": args.phi_A}
    if args.Omega_A is not None:
        model["Omega_A"] = args.Omega_A
    if args.alpha != 1.0 or args.u_y != float("inf") or args.parameter in ("alpha", "u_y") \
            or args.boundary_in in ("alpha", "u_y"):
        # a yielding spring: support A stays fixed (its options only where given, to be
        # refused by name)
        model = {k: v for k, v in model.items() if k == "zeta" or v}
        model.update(alpha=args.alpha, u_y=args.u_y, z0=args.z0)
    start = dict(parameter=args.parameter, x0=args.x0, v0=args.v0, period=args.period,
                 step=args.step, **model)
    if args.boundary_in is None:
        ds = continue_orbit(args.a, args.Omega, args.eta, stop=args.stop, **start)
        flags = ds["bifurcation"].attrs["flag_meanings"].split()
        found = [f"{flags[int(f)]} at {args.parameter}={float(p):.6g}"
                 for f, p in zip(ds["bifurcation"].values, ds[args.parameter].values)
                 if 0 < int(f) and flags[int(f)] != "end"]
        what = f"{ds.sizes['step']} orbits" + (f"; {', '.join(found)}" if found else "")
    else:
        ds = continue_boundary(args.a, args.Omega, args.eta, toward=args.stop,
                               parameter2=args.boundary_in, stop=args.boundary_stop,
                               **start)
        what = f"{ds.sizes['point']} boundary points"
    title = ds.attrs.get("title") or (f"{args.boundary_in} boundary curve of the orbit "
                                      f"continued in {args.parameter}")
    for key, value in cf_attrs(title, history="stickslip continue").items():
        ds.attrs.setdefault(key, value)
    write_netcdf(ds, args.out)
    print(f"{what} written to {args.out}; {ds.attrs['end_reason']}", file=sys.stderr)
    return 0


def _cmd_check_config(args):
    """Validate a config file; print its scenes and where its results and archive go."""
    from pathlib import Path

    from stickslip.workflow.archive import archive_name
    from stickslip.workflow.registry import load_config_file, resolve_config

    config = resolve_config(load_config_file(args.config))
    archive = Path(config["results"]) / "archive" / f"{archive_name(config)}.tar.gz"
    if args.archive:
        print(f"stickslip: the archive of {args.config} is {archive}")
    else:
        print(f"OK: {args.config}: {len(config['scenes'])} scene(s) "
              f"({', '.join(config['scenes'])}); results in {config['results']}, "
              f"archive {archive}")
    return 0


def _cmd_warmup(args):
    from stickslip.kernels.cache import configure
    from stickslip.kernel_warmup import warm_kernels
    from stickslip.warmup import warm_bytecode

    warm_bytecode()  # a cluster image's later processes import from bytecode
    cache = configure()
    seconds = warm_kernels(extended=not args.paper_only, baselines=not args.paper_only,
                           records=not args.paper_only, pwl=not args.paper_only)
    print(f"stickslip: kernels ready in {seconds:.1f} s (numba cache {cache})",
          file=sys.stderr)
    return 0


def _check_readable(path):
    """Fail with FileNotFoundError (naming the path once) unless ``path`` is a file."""
    import errno
    from pathlib import Path

    if not Path(path).is_file():
        raise FileNotFoundError(errno.ENOENT, "no such file", str(path))


def _check_writable(path):
    """Fail with OSError (naming the path) unless a file can be created at ``path``."""
    import errno
    import os
    from pathlib import Path

    path = Path(path)
    folder = path.parent
    if path.is_dir():
        raise IsADirectoryError(errno.EISDIR, "is a folder, not a file", str(path))
    if not folder.is_dir():
        raise FileNotFoundError(errno.ENOENT, "no such folder", str(folder))
    if not os.access(folder, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, "folder not writable", str(folder))


#: The classifier's defaults that ``stickslip classify`` exposes, shown by ``--help``
#: without importing the solver; tests/test_cli.py checks them against
#: :data:`stickslip.analysis.classification.DEFAULTS`.
CLASSIFY_DEFAULTS = {"n_transient": 500, "n_record": 200, "tol": 1e-7, "lyap_tol": 0.02}


class _Parser(argparse.ArgumentParser):
    """argparse with usage errors on one line (and exit code 2)."""

    def error(self, message):
        self.exit(2, f"stickslip: error: {message} (see '{self.prog} --help')\n")


#: each subcommand's one-line help (the command list) and its description (its --help)
_COMMAND_TEXTS = {
    "simulate": ("simulate one trajectory and write its events as CSV",
                 "Simulate from t=0 to --t-end and write every event (stick_start, stick_end, "
                 "reversal) as CSV with the header t,x,v,kind; with --dense DT --out "
                 "FILE.nc also the dense time history as CF NetCDF."),
    "classify": ("classify the long-term response of one point",
                 "Run one point past its transient and print its long-term response (stick, "
                 "slide, stick-slip, quasi-periodic, chaotic), period and largest Lyapunov "
                 "exponent."),
    "warmup": ("compile every kernel ahead of time (cluster images)",
               "Compile (or load from numba's cache) every kernel the solver, the classifier "
               "and the pipeline run, so that no later call or job compiles.  The cache is "
               "the one the package uses (NUMBA_CACHE_DIR when set)."),
    "sweep": ("run one sweep scene of a config in-process",
              "Run one chunked scene (kind sweep, bifurcation or map_comparison) of a config "
              "through the workflow's code, without Snakemake, and write its dataset."),
    "continue": ("continue a periodic orbit (or a boundary) in a parameter",
                 "Pseudo-arclength continuation of a periodic orbit of the stroboscopic map "
                 "from the point --a/--Omega/--eta in --parameter up to --stop, with folds, "
                 "period doublings and event-structure boundaries located on the way; with "
                 "--boundary-in P2 --boundary-stop S2, the first event-structure boundary "
                 "found towards --stop is followed in P2 up to S2 instead.  Writes CF NetCDF "
                 "(stickslip.continuation; docs/continuation.md)."),
    "check-config": ("validate a config file (as make study does first)",
                     "Read a YAML config (a syntax error is reported with its line and "
                     "column), validate every scene's settings, and print where its "
                     "results and its archive go."),
    "verify": ("check an archive's checksums and datasets",
               "Check the SHA-256 sums and the NetCDF schema of an archive made by "
               "'make archive'."),
    "figures-from-archive": ("redraw every figure from an archive, without solving",
                             "Verify an archive, then redraw each scene's figure from its "
                             "archived NetCDF dataset only."),
}


def _subcommand(sub, name):
    """The parser of subcommand ``name``, with its texts from :data:`_COMMAND_TEXTS`."""
    help_, description = _COMMAND_TEXTS[name]
    return sub.add_parser(name, help=help_, description=description)


def build_parser():
    """The ``stickslip`` command line's parser, one subcommand per task.

    Returns
    -------
    argparse.ArgumentParser
        Its subcommands set ``func``, the function that runs them, on the parsed
        arguments.
    """
    p = _Parser(
        prog="stickslip",
        description=(
            "Exact event-driven solver for a block on a spring dragged by dry friction over a "
            "harmonically moving support (Barsotti, Bennati, Migliaccio, CivilEng 2024). "
            "Everything is dimensionless: tau = omega t, lengths in x_s = F_s/k, velocities "
            "in omega x_s; a = A/x_s, Omega = omega_b/omega, eta = F_k/F_s."),
        epilog="Run 'stickslip COMMAND --help' for the options of a command.")
    p.add_argument("--version", action="version", version=f"stickslip {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    for add in (_add_simulate, _add_classify, _add_continue, _add_warmup, _add_sweep,
                _add_check_config, _add_verify, _add_figures_from_archive):
        add(sub)
    from stickslip.records.cli import add_isolator_command  # stickslip isolator
    add_isolator_command(sub).set_defaults(func=_cmd_isolator)
    from stickslip.records.building_cli import add_building_command  # stickslip building
    add_building_command(sub)
    return p


def _cmd_isolator(args):
    """``stickslip isolator``: the records layer's handler, with the figure drawn here."""
    from stickslip.records.cli import run_isolator

    for path in (args.out, args.plot):
        if path is not None:
            _check_writable(path)  # before the run
    return run_isolator(args, plot=_plot_record_response)


def _plot_record_response(ds, path):
    """Draw one record's response at ``path`` (.png or .pdf).

    The figure of :func:`stickslip.paper.record_figures.record_response_figure`.

    Raises
    ------
    ImportError
        matplotlib (the ``[plot]`` extra) is not installed.
    """
    from pathlib import Path

    from stickslip.model.extras import require

    require("plot", "matplotlib", what="stickslip isolator --plot")

    from stickslip.paper.figure_files import save
    from stickslip.paper.record_figures import record_response_figure

    path = Path(path)
    fig = record_response_figure(ds)
    save(fig, path.with_suffix(""), formats=(path.suffix.lower().lstrip("."),))


def _add_simulate(sub):
    """The ``simulate`` subcommand."""
    s = _subcommand(sub, "simulate")
    _add_point_arguments(s)
    s.add_argument("--t-end", type=float, required=True, help="horizon in tau = omega t (> 0)")
    s.add_argument("--transient", type=float, default=0.0,
                   help="write only events at t >= TRANSIENT (default 0)")
    s.add_argument("--root-tol", type=float, default=1e-13,
                   help="tolerance of sliding end times (default 1e-13)")
    s.add_argument("--max-events", type=int, default=50_000_000,
                   help="event budget; the run fails clearly past it (default 5e7)")
    _add_model_arguments(s)
    _add_spring_arguments(s)
    s.add_argument("--events", required=True, metavar="FILE.csv",
                   help="output CSV ('-' for standard output)")
    s.add_argument("--dense", type=float, default=None, metavar="DT",
                   help="also sample x(t), v(t), sticking(t) and the friction force f(t) "
                        "every DT (tau units) from --transient to --t-end; needs --out")
    s.add_argument("--out", default=None, metavar="FILE.nc",
                   help="write the --dense time history as CF NetCDF (units, long names)")
    s.set_defaults(func=_cmd_simulate)


def _add_classify(sub):
    """The ``classify`` subcommand."""
    c = _subcommand(sub, "classify")
    _add_point_arguments(c)
    _add_model_arguments(c)
    _add_spring_arguments(c)
    c.add_argument("--n-transient", type=int, default=CLASSIFY_DEFAULTS["n_transient"],
                   help="forcing periods discarded at least (default %(default)s)")
    c.add_argument("--n-record", type=int, default=CLASSIFY_DEFAULTS["n_record"],
                   help="forcing periods recorded per block (default %(default)s)")
    c.add_argument("--tol", type=float, default=CLASSIFY_DEFAULTS["tol"],
                   help="period detection tolerance, relative to 1 + max|P| "
                        "(default %(default)s)")
    c.add_argument("--lyap-tol", type=float, default=CLASSIFY_DEFAULTS["lyap_tol"],
                   help="|exponent| per forcing period below this counts as 0 "
                        "(default %(default)s)")
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.set_defaults(func=_cmd_classify)


def _add_warmup(sub):
    """The ``warmup`` subcommand."""
    u = _subcommand(sub, "warmup")
    u.add_argument("--paper-only", action="store_true",
                   help="skip the extended model's kernels (dashpot, spring support) "
                        "and the trade study's baseline")
    u.set_defaults(func=_cmd_warmup)


def _add_sweep(sub):
    """The ``sweep`` subcommand."""
    w = _subcommand(sub, "sweep")
    w.add_argument("config", help="the YAML config (as for make study)")
    w.add_argument("--scene", required=True, help="the scene's name in the config")
    w.add_argument("--out", required=True, metavar="FILE.nc", help="output NetCDF file")
    w.add_argument("--threads", type=int, default=None,
                   help="numba threads (default: the config's threads)")
    w.set_defaults(func=_cmd_sweep)


def _add_continue(sub):
    """The ``continue`` subcommand."""
    c = _subcommand(sub, "continue")
    for name, help_ in (("a", "base amplitude a = A/x_s (>= 0)"),
                        ("Omega", "frequency ratio Omega = omega_b/omega (> 0)"),
                        ("eta", "friction ratio eta = F_k/F_s (0 <= eta <= 1)")):
        c.add_argument(f"--{name}", type=float, required=True, help=f"start point: {help_}")
    c.add_argument("--parameter", required=True,
                   choices=("a", "Omega", "eta", "zeta", "a_A", "alpha", "u_y"),
                   help="the continuation parameter (alpha, u_y: of a yielding spring)")
    c.add_argument("--stop", type=float, required=True,
                   help="its end value (with --boundary-in: the direction in which the "
                        "boundary is looked for)")
    c.add_argument("--period", type=int, default=None,
                   help="the orbit's period in forcing periods (default: the classifier's)")
    c.add_argument("--x0", type=float, default=None, help="guess of the orbit's x at phase 0")
    c.add_argument("--v0", type=float, default=None, help="guess of the orbit's v at phase 0")
    c.add_argument("--step", type=float, default=0.01,
                   help="initial step (default %(default)s)")
    c.add_argument("--boundary-in", default=None, metavar="PARAMETER2",
                   choices=("a", "Omega", "eta", "zeta", "a_A", "Omega_A", "alpha", "u_y"),
                   help="follow the first boundary found in this second parameter (alpha, "
                        "u_y: of a yielding spring)")
    c.add_argument("--boundary-stop", type=float, default=None, metavar="VALUE",
                   help="end value of PARAMETER2")
    _add_model_arguments(c)
    _add_spring_arguments(c)
    c.add_argument("--out", required=True, metavar="FILE.nc", help="output NetCDF file")
    c.set_defaults(func=_cmd_continue)


def _add_check_config(sub):
    """The ``check-config`` subcommand."""
    c = _subcommand(sub, "check-config")
    c.add_argument("config", help="the YAML config (as for make study)")
    c.add_argument("--archive", action="store_true",
                   help="print only where 'make archive' puts the config's archive")
    c.set_defaults(func=_cmd_check_config)


def _add_verify(sub):
    """The ``verify`` subcommand."""
    v = _subcommand(sub, "verify")
    v.add_argument("archive", help="path to the .tar.gz archive")
    v.set_defaults(func=_cmd_verify)


def _add_figures_from_archive(sub):
    """The ``figures-from-archive`` subcommand."""
    f = _subcommand(sub, "figures-from-archive")
    f.add_argument("archive", help="path to the .tar.gz archive")
    f.add_argument("--out", default="results/figures-from-archive",
                   help="output folder (default results/figures-from-archive)")
    f.set_defaults(func=_cmd_figures_from_archive)


def _cmd_figures_from_archive(args):
    from stickslip.workflow.archive import figures_from_archive

    _check_readable(args.archive)
    made = figures_from_archive(args.archive, args.out)
    print(f"{len(made)} figures written to {args.out}", file=sys.stderr)
    return 0


def _cmd_verify(args):
    from stickslip.model.io import CorruptDatasetError
    from stickslip.workflow.archive import verify_archive

    _check_readable(args.archive)
    problems = verify_archive(args.archive)
    if problems:
        raise CorruptDatasetError(f"{args.archive} failed verification: " + "; ".join(problems))
    print(f"OK: {args.archive} verified", file=sys.stderr)
    return 0


#: Exceptions of the package that are expected failures (bad input, budgets, corrupt
#: files), matched by name so that catching them never imports the solver; with
#: OSError (missing or unwritable paths) they end the CLI with one line on stderr.
_EXPECTED = {"ParameterError": 2, "ConfigError": 2, "SimulationError": 1,
             "CorruptDatasetError": 1, "ContinuationError": 1}


def _exit_code(exc):
    """Exit code of an expected failure, or None for a bug (which keeps its traceback)."""
    for cls in type(exc).__mro__:
        if cls.__name__ in _EXPECTED and cls.__module__.startswith("stickslip"):
            return _EXPECTED[cls.__name__]
    if isinstance(exc, OSError):
        return 1
    if isinstance(exc, ImportError) and "pip install 'stickslip[" in str(exc):
        return 1  # an extra is not installed (stickslip.model.extras.require)
    return None


def _one_line(exc):
    if isinstance(exc, OSError) and exc.filename is not None and exc.strerror:
        return f"{exc.filename}: {exc.strerror}"
    lines = [" ".join(line.split()) for line in str(exc).splitlines()]
    text = "; ".join(line for line in lines if line).replace(":; ", ": ")
    return text or type(exc).__name__


def main(argv=None):
    """Run the command line; returns the exit code (0 on success).

    Every expected failure (invalid parameters or config, an exhausted event or
    step budget, a missing or unwritable path, a corrupt dataset or archive) is
    reported as one line ``stickslip: error: ...`` on stderr with a non-zero exit
    code (2 for invalid input, 1 otherwise), without a traceback.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("stickslip: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        code = _exit_code(exc)
        if code is None:
            raise
        print(f"stickslip: error: {_one_line(exc)}", file=sys.stderr)
        return code


if __name__ == "__main__":
    sys.exit(main())
