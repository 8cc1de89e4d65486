"""Scene kinds of a shear building on a friction base (docs/building.md):
``building_record_response`` (one record: the isolated building against the same building
on a fixed base, with its time histories) and ``building_spectrum`` (peak drift and
isolator displacement over isolation period x friction x records, chunked as
``isolator_spectrum``).

Physical units (SI).  The building's settings are those of :class:`stickslip.Building`
(``masses``, ``stiffnesses``, ``damping``, ``base_mass``, ``base_period``, ``mu``,
``mu_static``, ``base_zeta``, ``dampers``); the config check builds one and reports its
refusal as one line naming the setting.
"""

from __future__ import annotations

import re

from ..scene_kind import ConfigError, FigureSpec, SceneKind, _draw, _n, _need, _pair, register
from .records import _RECORD, _axes, _locate, _spectrum_check, _spectrum_grid, _spectrum_records

_COMMENT = ("Physical units (SI, as each variable's units attribute says): times in s, "
            "displacements and drifts in m, accelerations in m s-2, forces in N, energies "
            "in J.")

#: the 3-storey building of benchmarks/REPORT-building-opensees.md: floor masses (kg),
#: storey stiffnesses (N/m), and the fixed-base modal damping of storey dashpots
#: c_i = beta k_i with beta = 2 zeta_1 / omega_1, zeta_1 = 0.02 (the ratios beta omega_r / 2)
BENCH_MASSES = [2.0e5, 2.0e5, 2.0e5]
BENCH_STIFFNESSES = [2.6e8, 2.2e8, 1.6e8]

#: the friction coefficient that stands for a base that never slides (the fixed-base
#: building): the base's static bound is then ~1e6 times the building's weight
FIXED_BASE_MU = 1.0e6

_POS = {"type": "number", "exclusiveMinimum": 0}
_MASSES = {"type": "array", "minItems": 1, "maxItems": 10, "items": _POS,
           "default": BENCH_MASSES,
           "description": "floor masses (kg), storey 0 (the first above the base) first; "
                          "1 to 10 storeys"}
_STIFFNESSES = {"type": "array", "minItems": 1, "maxItems": 10, "items": _POS,
                "default": BENCH_STIFFNESSES,
                "description": "storey stiffnesses (N/m), one per storey"}
_DAMPING = {"type": ["number", "array"], "items": {"type": "number"}, "default": 0.02,
            "description": "modal damping ratio of the fixed-base building in [0, 1): one "
                           "number, or one per mode (ascending frequency)"}
_BASE_MASS = {"type": ["number", "null"], "exclusiveMinimum": 0, "default": None,
              "description": "mass of the base slab (kg; null: as heavy as the first floor)"}
_DAMPERS = {"type": "array", "default": [],
            "items": {"type": "object", "additionalProperties": False,
                      "required": ["storey", "slip_force"],
                      "properties": {
                          "storey": {"type": "integer", "minimum": 0,
                                     "description": "the storey (0: the first above the "
                                                    "base)"},
                          "slip_force": {"type": "number", "minimum": 0,
                                         "description": "kinetic slip force (N)"},
                          "static_slip_force": {"type": "number", "minimum": 0,
                                                "description": "static slip force (N, >= "
                                                               "slip_force; default "
                                                               "slip_force)"}}},
            "description": "friction dampers between storeys, at most one per storey"}
_BASE_ZETA = {"type": "number", "minimum": 0, "default": 0.0,
              "description": "ratio of the base dashpot c_b = 2 base_zeta M_tot omega_b "
                             "(needs base_period)"}
_MU_STATIC = {**_POS, "description": "static friction coefficient of the base slider (>= "
                                     "mu; default mu: classical Coulomb)"}

#: the settings of the superstructure, shared by both kinds
_SUPERSTRUCTURE = {"masses": _MASSES, "stiffnesses": _STIFFNESSES, "damping": _DAMPING,
                   "base_mass": _BASE_MASS, "dampers": _DAMPERS}

_PARAM = re.compile(r"^([a-z_]+)(?:\[(\d+)\])?")


def _building_kwargs(s, **over):
    """The :class:`stickslip.Building` arguments of a scene's settings (``over`` replaces)."""
    kw = {"masses": s["masses"], "stiffnesses": s["stiffnesses"], "damping": s["damping"],
          "base_mass": s["base_mass"], "base_period": s.get("base_period"),
          "mu": s.get("mu"), "mu_static": s.get("mu_static"),
          "base_zeta": s.get("base_zeta", 0.0),
          "dampers": [(d["storey"], d["slip_force"], d.get("static_slip_force"))
                      for d in s["dampers"]]}
    kw.update(over)
    return kw


def _building(key, s, **over):
    """The scene's :class:`stickslip.Building`; its refusal as one ConfigError naming the
    setting (``masses[2] must be ...`` -> ``config key <key>.masses.2: ...``)."""
    from stickslip.model.building import Building
    from stickslip.model.params import ParameterError

    try:
        return Building(**_building_kwargs(s, **over))
    except ParameterError as exc:
        msg = str(exc)
        m = _PARAM.match(msg)
        name = m.group(1) if m and m.group(1) in {*_SUPERSTRUCTURE, "base_period", "mu",
                                                  "mu_static", "base_zeta"} else None
        where = key if name is None else ".".join(x for x in (key, name, m.group(2)) if x)
        raise ConfigError(f"config key {where}: {msg}") from None


def _check_building(key, s, **over):
    """The scene's building is valid (one ConfigError line otherwise)."""
    _building(key, s, **over)


# --- building_record_response ------------------------------------------------------

def _response_inputs(s):
    src, _ = _locate("record", s["record"])
    return [src]


def _response_check(key, s):
    _, rec = _locate(f"{key}.record", s["record"])
    _check_building(key, s)
    n = rec.duration / s["dt"]
    _need(n <= 5e6, f"{key}.dt", f"asks for at least {n:.3g} samples; the limit is 5e6")


#: variables of the fixed-base run kept in the scene's dataset (as ``fixed_base_<name>``)
FIXED_BASE_VARIABLES = ("peak_drift", "peak_floor_acceleration", "peak_base_shear", "drift",
                        "floor_acceleration", "base_shear")


def building_scene_response(s):
    """``(dataset, summary)``: :func:`stickslip.building_response` of the scene's building
    on its record, beside the same building on a fixed base (``fixed_base_*`` variables,
    on their own ``fixed_base_time``); the attributes name the record's file and SHA-256.

    The fixed-base building is the same call with friction that never breaks
    (:data:`FIXED_BASE_MU`, static = kinetic): the base slab then moves with the ground.
    """
    from stickslip import building_response

    src, rec = _locate("record", s["record"])
    ds = building_response(rec, _building("record", s), dt=s["dt"])
    fixed = building_response(rec, _building("record", s, mu=FIXED_BASE_MU, mu_static=None,
                                             base_period=None, base_zeta=0.0),
                              dt=s["dt"])
    fixed = fixed.rename({"time": "fixed_base_time"}) if "time" in fixed.dims else fixed
    for name in FIXED_BASE_VARIABLES:
        if name in fixed:
            var = fixed[name].copy()
            var.attrs = {**var.attrs, "long_name": "fixed-base building: "
                         + var.attrs.get("long_name", name)}
            ds[f"fixed_base_{name}"] = var
    if "fixed_base_time" in ds.coords:
        ds["fixed_base_time"].attrs.update(fixed["fixed_base_time"].attrs)
    if "floor_mass" not in ds:
        b = _building("record", s)
        ds["floor_mass"] = ("floor", [b.base_mass, *b.masses],
                            {"long_name": "mass of the floor (the base slab first)",
                             "units": "kg"})
    ds.attrs.update({"record_path": src.origin or src.path, "record_sha256": src.sha256,
                     "record_description": src.description, "fixed_base_mu": FIXED_BASE_MU})
    pd = ds["peak_drift"].values
    fd = ds["fixed_base_peak_drift"].values
    summary = (f"{rec.name}: peak base displacement {float(ds.peak_base_displacement):.6g} "
               f"m, worst drift {pd.max():.6g} m (fixed base {fd.max():.6g} m), "
               f"{int(ds.n_stick_starts)} stick starts of the base")
    return ds, summary


def _response_compute(scene, s, part, log):
    ds, summary = building_scene_response(s)
    log(summary)
    return ds


register(SceneKind(
    name="building_record_response",
    kernels=lambda s: frozenset({"pwl"}),
    description="exact response of a shear building on a friction base (sliding isolators, "
                "optional friction dampers between storeys) to one ground-motion record, "
                "against the same building on a fixed base, with its time histories",
    settings={"record": _RECORD, **_SUPERSTRUCTURE,
              "base_period": {"type": ["number", "null"], "exclusiveMinimum": 0,
                              "default": None,
                              "description": "period of the base's restoring spring with the "
                                             "total mass (s; null: a flat slider)"},
              "mu": {**_POS, "default": 0.06,
                     "description": "kinetic friction coefficient of the base slider"},
              "mu_static": _MU_STATIC, "base_zeta": _BASE_ZETA,
              "dt": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
                     "description": "step of the time histories (s)"}},
    required=("record",), optional=("mu_static",), group="records",
    caption="A shear building on a friction base against the same building on a fixed base, "
            "on a recorded ground motion (ground acceleration linear between samples; every "
            "stick start, stick end and reversal of every contact located exactly; both "
            "models with the same fixed-base modal damping). Left: the ground acceleration; "
            "the base (isolator) displacement relative to the ground with the base's "
            "sticking intervals shaded, its peak and residual; the drift of the worst "
            "storey, isolated and fixed-base. Right: the base's force-displacement "
            "hysteresis (the isolator's force on the building, -sum m_j a_j over the "
            "floors' absolute accelerations, per building weight, against the base "
            "displacement; dotted: +-mu); the peak drift of each storey and the peak absolute "
            "acceleration of each floor (-1: the base slab), isolated and fixed-base.",
    required_variables=frozenset({"peak_base_displacement", "residual_base_displacement",
                                  "peak_drift", "peak_floor_acceleration", "peak_base_shear",
                                  "n_stick_starts", "fixed_base_peak_drift",
                                  "fixed_base_peak_floor_acceleration", "time",
                                  "base_displacement", "drift"}),
    compute=_response_compute, check=_response_check, inputs=_response_inputs,
    figures=(FigureSpec(plot=_draw("stickslip.paper.building_figures",
                                   "building_response_figure")),),
    extra={"comment": _COMMENT}))


# --- building_spectrum -----------------------------------------------------------------

#: the scalars of one spectrum point, besides the per-storey ``peak_drift``
SPECTRUM_SCALARS = ("peak_base_displacement", "residual_base_displacement",
                    "max_peak_drift", "max_peak_floor_acceleration", "peak_base_shear",
                    "n_stick_starts")


def _spectrum_building_check(key, s):
    _spectrum_check(key, s)
    # the building at both corners of the grid (the rest differ only in period and mu)
    for T, mu in zip(s["period"], s["mu"]):
        _check_building(key, s, base_period=T, mu=mu, mu_static=mu / s["eta"])


_SPECTRUM_ATTRS = {
    "peak_base_displacement": ("peak isolator (base) displacement relative to the ground",
                               "m"),
    "residual_base_displacement": ("base displacement at rest for ever after the record "
                                   "(signed)", "m"),
    "max_peak_drift": ("peak drift of the worst storey", "m"),
    "max_peak_floor_acceleration": ("peak absolute acceleration of the worst floor (the base "
                                    "included)", "m s-2"),
    "peak_base_shear": ("peak base shear (the floors above the base)", "N"),
    "n_stick_starts": ("stick starts of the base slider", "1"),
    "peak_drift": ("peak drift of each storey", "m"),
    "status": ("0: the run came to rest; 1: it failed (values NaN)", "1"),
}


def _attrs(name):
    long_name, units = _SPECTRUM_ATTRS[name]
    return {"long_name": long_name, "units": units}


def _point_values(rec, building):
    """The spectrum values of one run (``status`` 1 and NaN where the run fails)."""
    import numpy as np

    from stickslip import building_response
    from stickslip.records.response import RecordSimulationError

    n = building.n_storeys
    try:
        r = building_response(rec, building)
    except RecordSimulationError:
        return {**{k: np.nan for k in SPECTRUM_SCALARS}, "status": 1,
                "peak_drift": np.full(n, np.nan)}
    drift = np.asarray(r["peak_drift"].values, dtype=np.float64)
    return {"peak_base_displacement": float(r["peak_base_displacement"]),
            "residual_base_displacement": float(r["residual_base_displacement"]),
            "max_peak_drift": float(drift.max()),
            "max_peak_floor_acceleration": float(r["peak_floor_acceleration"].max()),
            "peak_base_shear": float(r["peak_base_shear"]),
            "n_stick_starts": float(r["n_stick_starts"]),
            "status": 0, "peak_drift": drift}


def building_spectrum_points(records, rec, period, mu, building_kwargs, *, eta=1.0):
    """The exact building response at the points ``(records[rec[i]], period[i], mu[i])``.

    Each point is one :func:`stickslip.building_response` run of the building
    ``building_kwargs`` with the base's restoring spring of period ``period[i]`` and
    kinetic friction ``mu[i]`` (static ``mu[i] / eta``); points are independent, so the
    values do not depend on how the grid is chunked.

    Parameters
    ----------
    records : list of stickslip.records.Record
    rec, period, mu : array_like
        One entry per point: the record's index, the isolation period (s), the kinetic
        friction coefficient.
    building_kwargs : dict
        The other :class:`stickslip.Building` arguments (``base_period``, ``mu``,
        ``mu_static`` are replaced).
    eta : float
        ``mu / mu_static`` in (0, 1].

    Returns
    -------
    xarray.Dataset
        Along ``point`` (and ``storey`` for ``peak_drift``): :data:`SPECTRUM_SCALARS`,
        ``peak_drift`` and ``status``.

    Raises
    ------
    stickslip.model.params.ParameterError
        The building is not valid at a point.
    """
    import numpy as np
    import xarray as xr

    from stickslip.model.building import Building

    rec, period, mu = (np.asarray(x) for x in (rec, period, mu))
    rows = [_point_values(records[int(r)],
                          Building(**{**building_kwargs, "base_period": float(T),
                                      "mu": float(m), "mu_static": float(m) / eta}))
            for r, T, m in zip(rec, period, mu)]
    n = len(building_kwargs["masses"])
    data = {k: ("point", np.array([row[k] for row in rows], dtype=np.float64), _attrs(k))
            for k in SPECTRUM_SCALARS}
    data["status"] = ("point", np.array([row["status"] for row in rows], dtype=np.int8),
                      _attrs("status"))
    data["peak_drift"] = (("point", "storey"),
                          np.array([row["peak_drift"] for row in rows],
                                   dtype=np.float64).reshape(len(rows), n),
                          _attrs("peak_drift"))
    return xr.Dataset(data, coords={"storey": ("storey", np.arange(n),
                                               {"long_name": "storey (0: the first above "
                                                             "the base)", "units": "1"})})


def assemble_building_spectrum(ds, records, period, mu, building_kwargs, *, eta=1.0,
                               sources=None):
    """The spectrum along ``(record, period, mu)`` from the points of the flattened grid
    (record outermost), with the fixed-base building's peak drifts per record.

    Parameters
    ----------
    ds : xarray.Dataset
        :func:`building_spectrum_points` of every grid point, in grid order.
    records : list of stickslip.records.Record
    period, mu : numpy.ndarray
        The grid's axes.
    building_kwargs : dict
        As :func:`building_spectrum_points`.
    eta : float
        ``mu / mu_static``.
    sources : list of stickslip.records.spectrum.RecordSource, optional
        The records' files (their SHA-256 become ``record_sha256``).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    stickslip.records.response.RecordSimulationError
        The fixed-base run of a record fails.
    """
    import numpy as np
    import xarray as xr

    from stickslip import building_response
    from stickslip.model.building import Building

    shape = (len(records), period.size, mu.size)
    out = xr.Dataset(coords={
        "record": ("record", np.array([r.name for r in records], dtype=object),
                   {"long_name": "ground-motion record", "units": "1"}),
        "period": ("period", period, {"long_name": "isolation period 2 pi sqrt(M_tot / k_b)",
                                      "units": "s"}),
        "mu": ("mu", mu, {"long_name": "kinetic friction coefficient of the base slider",
                          "units": "1"}),
        "storey": ds["storey"]})
    for k in (*SPECTRUM_SCALARS, "status"):
        out[k] = (("record", "period", "mu"), ds[k].values.reshape(shape), ds[k].attrs)
    out["peak_drift"] = (("record", "period", "mu", "storey"),
                         ds["peak_drift"].values.reshape(*shape, -1), ds["peak_drift"].attrs)
    fixed = Building(**{**building_kwargs, "mu": FIXED_BASE_MU, "mu_static": None,
                        "base_period": None, "base_zeta": 0.0})
    fd = np.array([building_response(r, fixed)["peak_drift"].values for r in records],
                  dtype=np.float64)
    out["fixed_base_peak_drift"] = (("record", "storey"), fd,
                                    {"long_name": "peak drift of each storey, the same "
                                                  "building on a fixed base", "units": "m"})
    out["fixed_base_max_peak_drift"] = ("record", fd.max(axis=1),
                                        {"long_name": "peak drift of the worst storey, the "
                                                      "same building on a fixed base",
                                         "units": "m"})
    sha = [s.sha256 for s in sources] if sources else [""] * len(records)
    out["record_sha256"] = ("record", np.array(sha, dtype=object),
                            {"long_name": "SHA-256 of the record's file", "units": "1"})
    out.attrs.update({"eta": float(eta), "fixed_base_mu": FIXED_BASE_MU,
                      "masses": list(building_kwargs["masses"]),
                      "stiffnesses": list(building_kwargs["stiffnesses"]),
                      "comment": _COMMENT})
    return out


def _spectrum_points(scene, s, part, points, threads):
    recs = [r for _, r in _spectrum_records(s)]
    return building_spectrum_points(recs, points["record"], points["period"], points["mu"],
                                    _building_kwargs(s), eta=s["eta"])


def _spectrum_reduce(scene, s, part, ds):
    ds = ds.load()
    located = _spectrum_records(s)
    T, mu = _axes(s)
    return assemble_building_spectrum(ds, [r for _, r in located], T, mu,
                                      _building_kwargs(s), eta=s["eta"],
                                      sources=[src for src, _ in located])


def _spectrum_inputs(s):
    return [src for src, _ in _spectrum_records(s)]


def _records_default():
    from stickslip.records.io import NAMED_RECORDS

    return list(NAMED_RECORDS)


register(SceneKind(
    name="building_spectrum",
    kernels=lambda s: frozenset({"pwl"}),
    description="peak storey drift and isolator displacement of a shear building on a "
                "friction base over isolation period x friction coefficient for several "
                "records (chunked)",
    settings={"records": {"type": "array", "minItems": 1, "items": _RECORD,
                          "default": _records_default(),
                          "description": "the ground motions, one row of maps each "
                                         "(default: every named record, the [records] "
                                         "extra)"},
              **_SUPERSTRUCTURE,
              "period": _pair("isolation period range 2 pi sqrt(M_tot / k_b) (s)",
                              [1.5, 4.0], item=_POS),
              "n_period": _n(11, desc="isolation periods (linear grid)"),
              "mu": _pair("kinetic friction coefficient range of the base slider",
                          [0.02, 0.12], item=_POS),
              "n_mu": _n(11, desc="friction coefficients (linear grid)"),
              "eta": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 1.0,
                      "description": "mu / mu_static in (0, 1] (1: classical Coulomb)"},
              "base_zeta": _BASE_ZETA},
    required=(), group="records",
    caption="Spectra of an isolated shear building: the exact response (ground acceleration "
            "linear between samples, every event of every contact located) over the "
            "isolation period T (the base's restoring spring with the total mass) and the "
            "slider's kinetic friction coefficient mu, one row per record: the peak drift of "
            "the worst storey over that of the same building on a fixed base, and the peak "
            "isolator (base) displacement relative to the ground.",
    required_variables=frozenset({"peak_base_displacement", "max_peak_drift", "peak_drift",
                                  "fixed_base_max_peak_drift", "status", "record_sha256"}),
    grid=_spectrum_grid, compute_points=_spectrum_points, reduce=_spectrum_reduce,
    check=_spectrum_building_check, inputs=_spectrum_inputs,
    figures=(FigureSpec(plot=_draw("stickslip.paper.building_figures",
                                   "building_spectrum_maps")),),
    extra={"comment": _COMMENT}))


