"""Scene kind ``claims_ledger``: every claim of the paper checked, with its evidence."""

from __future__ import annotations

from ..scene_kind import (_A, _A_POS, _ETA, _OMEGA, _PERIODS, ConfigError, FigureSpec,  # noqa: F401
                          SceneKind, _check_pair, _n, _need, _num, _one, _pair, register)

# --- claims_ledger -------------------------------------------------------------

def _claims_compute(scene, s, part, log):
    from stickslip.paper import claims

    return claims.compute_ledger(s["level"], seed=s["seed"], log=log)


def _claims_tables(scene, s, datasets, out_dir, log):
    from stickslip.paper import claims_tables

    for path in claims_tables.write_ledger_tables(datasets["main"], out_dir):
        log(f"wrote {path}")


def _plot_claims(datasets, s):
    from stickslip.paper import claims_figure

    return claims_figure.plot_ledger(_one(datasets))


register(SceneKind(
    name="claims_ledger",
    description="every claim of the paper's Sec. 3-5 with its computed evidence and verdict",
    settings={"level": {"enum": ["quick", "full"], "default": "full",
                        "description": "claims.LEDGER_SETTINGS: quick (tests) or full (paper)"},
              "seed": {"type": "integer", "minimum": 0, "default": 20240503,
                       "description": "seed of the random sample points"}},
    group="studies",
    caption="Claims ledger (docs/claims.md): (a) largest Floquet multiplier modulus of the "
            "symmetric sliding cycle over the region of (17), with the simulated check "
            "points; (b) classified response and largest Lyapunov exponent along Omega at "
            "a = 10 with the (11), (12), (17) boundaries; (c) the same along a at "
            "Omega = 1/3, to large a.",
    tables_caption="Every claim of Sec. 3-5 with its verdict (confirmed / refined / not "
                   "reproduced) derived from the computed evidence (claims.csv, claims.md), "
                   "and the analytic boundaries at a = 10 next to the simulated changes of "
                   "response (claims_boundaries.csv).",
    required_variables=frozenset({"verdict", "evidence_value", "floquet_max",
                                  "omega_sweep_response", "a_sweep_lyapunov"}),
    compute=_claims_compute, tables=_claims_tables,
    figures=(FigureSpec(plot=_plot_claims),)))
