"""Mutation check: does the test suite catch small deliberate changes to the code?

Each mutation is (file, exact old text, new text) plus the tests that should catch it.
The tracked (and untracked, not ignored) files of the checkout are copied once to a
temporary directory; each mutation is applied there alone, the listed tests run with
``pytest -x``, and the file is restored.  The real checkout is never modified.

Outcomes: ``caught`` (the tests fail; "slow set only" when none of the listed tests
runs in ``make test``, ``-m "not slow"``), ``SURVIVED`` (they pass: a missing test),
``STALE`` (the old text is no longer in the file: update the list), ``AMBIGUOUS`` (the old
text occurs more than once), ``NO TESTS`` (the selection collected nothing).  Exit status
0 only when every mutation is caught.

A target ``def:NAME`` is the file under ``src/`` that defines ``def NAME(`` (for code that
moves between modules, e.g. the workflow reduce).  Kernel files (numba ``@njit``) run with
an empty numba cache, so every compiled function is rebuilt from the mutated source (the
on-disk cache does not track edits to functions called from other modules).

Usage: python benchmarks/mutation_check.py [--only ID ...] [--report FILE] [--list]
"""

from __future__ import annotations

import argparse
import datetime as _dt
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
T = "tests/"
TRUTHS = T + "test_independent_truths.py::"
BASINS = T + "test_basin_grouping.py::"
STICKSLIP = T + "test_continuation_stickslip.py::"
SAMPLING = T + "test_solve_sampling.py::"
RELABEL = T + "test_relabel_rules.py::"
BUILDING_RUN = T + "test_building_api.py::test_a_small_run_agrees_with_the_slow_reference"
TRANSITIONS = T + "test_building_transitions.py"
HYST = T + "test_hysteretic_classify.py::"
HYST_FD = HYST + "test_jacobian_against_central_differences"
CLOSED = T + "test_hysteretic_closed_form.py::"
HYBRID_REF = T + "test_hybrid_records_kernel.py::test_every_event_is_the_independent_solvers"
HYBRID_ENGINE = T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"
MULTI = [T + "test_multi_contact_engine.py::" + name for name in (
    "test_several_contacts_leave_at_one_instant",
    "test_the_phase_released_from_rest_is_the_references",
    "test_event_by_event_against_the_reference")]

# (id, target, old, new, tests, what)
MUTATIONS = [
    # --- kernels -----------------------------------------------------------------------
    ("K01", "src/stickslip/kernels/engine.py",
     "return md.a * math.sin(th) + span.lam, md.a_om * math.cos(th)",
     "return md.a * math.cos(th) + span.lam, md.a_om * math.cos(th)",
     [TRUTHS + "test_strobe_samples_inside_sticking_phases"],
     "strobe sample while sticking: a sin -> a cos"),
    ("K02", "src/stickslip/kernels/engine.py",
     "return md.a * math.sin(th) + span.lam, md.a_om * math.cos(th)",
     "return md.a * math.sin(th) + span.lam, md.a_om * math.sin(th)",
     [TRUTHS + "test_strobe_samples_inside_sticking_phases"],
     "strobe velocity while sticking: cos -> sin"),
    ("K03", "src/stickslip/kernels/engine.py",
     "J[1, 1] = 1.0 if span.phase == PHASE_SLIDE else 0.0",
     "J[1, 1] = 1.0",
     [TRUTHS + "test_tangent_map_restarted_inside_sticking"],
     "tangent map restarted inside a sticking phase keeps dv"),
    ("K04", "src/stickslip/kernels/engine.py",
     "kfac = -b * (1.0 - md.eta) / rate",
     "kfac = b * (1.0 - md.eta) / rate",
     [T + "test_classification.py::test_period_jacobians_match_finite_differences"],
     "stick-end saltation: sign of the dv/dx term"),
    ("K05", "src/stickslip/kernels/engine.py",
     "zp = -md.eta * sig - f_req",
     "zp = md.eta * sig - f_req",
     [T + "test_classification.py::test_period_jacobians_match_finite_differences"],
     "reversal saltation: z''+ with the wrong friction sign"),
    ("K06", "src/stickslip/kernels/engine.py",
     "J[1, 0] = 0.0\n        J[1, 1] = 0.0\n        return",
     "return",
     [T + "test_classification.py::test_period_jacobians_match_finite_differences"],
     "stick start no longer collapses the velocity perturbation"),
    ("K07", "src/stickslip/kernels/engine.py",
     "if w == 0.0 and abs(f0) <= 1.0:",
     "if w == 0.0 and abs(f0) <= md.eta:",
     [T + "test_extremes.py::test_initial_state_between_the_kinetic_and_static_bounds"],
     "start rule uses the kinetic bound eta instead of 1"),
    ("K08", "src/stickslip/kernels/engine.py",
     "if touch or abs(f_req) <= md.eta:",
     "if touch or abs(f_req) <= 1.0:",
     [T + "test_trajectory.py::test_against_independent_reference"],
     "sticking starts with the static bound 1 instead of eta"),
    ("K09", "src/stickslip/kernels/engine.py",
     "cnt[0] += 1.0",
     "cnt[0] += 2.0",
     [T + "test_periods.py"],
     "stick starts counted twice"),
    ("K10", "src/stickslip/kernels/phases.py",
     "theta_c = math.pi - asn",
     "theta_c = math.pi + asn",
     [TRUTHS + "test_stick_end_against_root_search_on_f_req"],
     "end of sticking: wrong arcsin branch"),
    ("K11", "src/stickslip/kernels/phases.py",
     "x = -eta * sig + c1 * cos_s + v0 * sin_s",
     "x = eta * sig + c1 * cos_s + v0 * sin_s",
     [T + "test_trajectory.py::test_against_independent_reference"],
     "sliding closed form: friction offset sign"),
    # --- classification ----------------------------------------------------------------
    ("C01", "src/stickslip/kernels/recurrence.py",
     "for p in range(1, top + 1):",
     "for p in range(1, 2):",
     [T + "test_periods.py", T + "test_recurrence_kernel.py"],
     "period detector tries only p = 1"),
    ("C02", "src/stickslip/kernels/recurrence.py",
     "                period[i] = p\n",
     "                period[i] = 1\n",
     [T + "test_periods.py", T + "test_recurrence_kernel.py"],
     "every period reported as 1"),
    ("C03", "src/stickslip/analysis/classification.py",
     'resp[failed] = RESPONSE_CODES["undetermined"]',
     "resp[failed] = resp[failed]",
     [TRUTHS + "test_event_budget_run_is_undetermined",
      TRUTHS + "test_failed_status_overrides_a_periodic_looking_record"],
     "the undetermined label removed"),
    ("C04", "src/stickslip/analysis/classification.py",
     'resp[lyap > lyap_tol] = RESPONSE_CODES["chaotic"]',
     'resp[lyap < lyap_tol] = RESPONSE_CODES["chaotic"]',
     [T + "test_classification.py::test_quasi_periodic_frictionless_golden_ratio",
      T + "test_classification.py::test_chaotic_case"],
     "chaos threshold inverted"),
    ("C05", "src/stickslip/analysis/classification.py",
     "n_stick[idx] = np.rint(counts[idx, N - p:, 0].sum(axis=1))",
     "n_stick[idx] = np.rint(counts[idx, N - p:, 1].sum(axis=1))",
     [T + "test_periods.py", T + "test_classification.py::test_paper_cases"],
     "stick phases per period read from the reversal counts"),
    ("C06", "src/stickslip/kernels/lyapunov.py",
     "total += math.log(norm)",
     "total += math.log(norm) / 2",
     [T + "test_classification.py::test_lyapunov_matches_finite_differences"],
     "Lyapunov exponent halved"),
    ("C07", "src/stickslip/analysis/classification.py",
     'resp[periodic & (n_stick == 0)] = RESPONSE_CODES["slide"]',
     'resp[periodic & (n_stick == 0)] = RESPONSE_CODES["stick-slip"]',
     [T + "test_classification.py::test_paper_cases"],
     "pure sliding cycles labelled stick-slip"),
    ("C08", "src/stickslip/analysis/classification.py",
     "        for d in (d for d in range(1, int(p)) if p % d == 0):",
     "        for d in (d for d in range(1, int(p)) if p % d == 0 and False):",
     [T + "test_minimal_periods.py::test_an_orbit_located_at_twice_its_period_is_reduced"],
     "located orbits not reduced to their minimal period"),
    ("C09", "src/stickslip/analysis/classification.py",
     "        model=_model_of(system), max_periods=max_periods,",
     "        model=None, max_periods=max_periods,",
     [T + "test_extended_settling.py::test_common_period_twelve_is_the_map"],
     "classify drops the extended model (runs the paper's)"),
    ("C10", "src/stickslip/analysis/relabel.py",
     "        keep = aperiodic\n",
     "        keep = aperiodic & False\n",
     [T + "test_relabel_agrees.py"],
     "relabelling overrides stored labels where the record cannot decide"),
    # --- attractors and basins (the grouping of located orbits) -------------------------
    ("B01", "def:_group",
     "same = d.min(axis=1).max() <= match_tol * scale",
     "same = d.min(axis=1).max() <= 100 * match_tol * scale",
     [BASINS + "test_two_orbits_a_few_tolerances_apart_are_two"],
     "orbits grouped at 100 match_tol (two close attractors counted as one)"),
    ("B02", "def:_group",
     "same = d.min(axis=1).max() <= match_tol * scale",
     "same = d.min() <= match_tol * scale",
     [BASINS + "test_a_period_three_orbit_differing_at_one_point_is_another_orbit"],
     "one shared section point makes two orbits one"),
    ("B03", "def:_group",
     "same = d.min(axis=1).max() <= match_tol * scale",
     "same = np.diagonal(d).max() <= match_tol * scale",
     [BASINS + "test_the_same_orbit_from_other_starts_and_its_cyclic_shifts_is_one"],
     "section points compared in order, not as a set (a cyclic shift is another orbit)"),
    ("B04", "def:_group",
     "scale = 1.0 + max(np.abs(pts[i]).max(), np.abs(pts[j]).max())",
     "scale = 1.0",
     [BASINS + "test_the_same_orbit_from_other_starts_and_its_cyclic_shifts_is_one"],
     "match_tol absolute instead of relative to 1 + max|P|"),
    ("B05", "def:_group",
     "if len(pts[i]) != len(pts[j]):\n                    continue",
     "if False:\n                    continue",
     [BASINS + "test_a_period_two_orbit_next_to_a_fixed_point_is_another_attractor"],
     "orbits of different periods compared point by point"),
    ("B06", "def:_group",
     "        if not out[\"converged\"][i]:\n            continue",
     "        if False:\n            continue",
     [BASINS + "test_unsettled_starts_belong_to_no_attractor"],
     "unsettled starts grouped into attractors"),
    ("B07", "src/stickslip/analysis/basins.py",
     "ids, reps = _group(out, P, pts, sel, match_tol, cover, radius)",
     "ids, reps = _group(out, P, pts, sel, ATTRACTOR_DEFAULTS[\"match_tol\"], cover, radius)",
     [BASINS + "test_the_mirror_image_pair_is_two_attractors_until_the_tolerance_spans_it"],
     "the caller's match_tol ignored (the default used)"),
    # --- ground-motion records (isolator and belt) ----------------------------------------
    ("R01", "src/stickslip/records/response.py",
     "        coef[:, 1] = -da / h\n        return coef, xcoef, 0.0, 0.0, 0.0",
     "        coef[:, 1] = 0.0\n        return coef, xcoef, 0.0, 0.0, 0.0",
     [T + "test_records.py::test_isolator_matches_the_switch_model_reference_on_el_centro"],
     "isolator forcing held at each sample instead of linear between samples"),
    ("R02", "src/stickslip/records/response.py",
     "coef[:, 2] = -zeta * da / h - ak / 2.0",
     "coef[:, 2] = -ak / 2.0",
     [T + "test_records.py::test_belt_with_a_dashpot_matches_the_switch_model_reference"],
     "belt forcing between samples: the dashpot's share of the acceleration ramp lost"),
    ("R03", "src/stickslip/records/_kernel.py",
     "        coef[k, 1] = -da / h\n        coef[k, 2] = 0.0",
     "        coef[k, 1] = 0.0\n        coef[k, 2] = 0.0",
     [T + "test_records_scenes.py::test_spectrum_values_are_those_of_isolator_response"],
     "spectrum kernel: isolator forcing held at each sample"),
    ("R04", "src/stickslip/records/_kernel.py",
     "    if yp == 0.0 and abs(fr) <= 1.0:",
     "    if yp == 0.0 and abs(fr) <= prm[W_ETA]:",
     [T + "test_records_rules.py::test_a_start_between_the_kinetic_and_the_static_bound_sticks"],
     "start at rest holds only up to the kinetic bound"),
    ("R05", "src/stickslip/records/_kernel.py",
     "    prm[W_SIG] = -b_hit",
     "    prm[W_SIG] = b_hit",
     [T + "test_records_rules.py::"
      "test_a_start_above_the_static_bound_slides_against_the_ground_and_sticks_at_pi",
      T + "test_records.py::test_isolator_matches_the_switch_model_reference_on_el_centro"],
     "break-loose: slides along the required force"),
    ("R06", "src/stickslip/records/_kernel.py",
     "sticks = abs(fr) <= prm[W_ETA] or",
     "sticks = abs(fr) <= 1.0 or",
     [T + "test_records.py::test_isolator_matches_the_switch_model_reference_on_el_centro"],
     "sticking starts with the static bound (modified Coulomb law lost)"),
    ("R07", "src/stickslip/records/_kernel.py",
     "(kappa * fz * yp + f * xp)",
     "(kappa * fz * yp - f * xp)",
     [T + "test_records.py::test_energy_balance_closes"],
     "input energy: the friction force's work on the moving support with the wrong sign"),
    ("R08", "src/stickslip/records/_kernel.py",
     "(2.0 * zeta * qp * qp)",
     "(zeta * qp * qp)",
     [T + "test_records.py::test_energy_balance_closes"],
     "dashpot energy halved"),
    ("R09", "src/stickslip/records/_kernel.py",
     "prm[W_RES + R_E_FRIC] += eta * abs(yb - ya)",
     "prm[W_RES + R_E_FRIC] += eta * (yb - ya)",
     [T + "test_records.py::test_energy_balance_closes"],
     "friction work signed (slides back and forth cancel)"),
    # --- the hybrid isolator on the records kernel (a bilinear bearing) -----------------
    ("RH01", "src/stickslip/records/_kernel.py",
     "        return p[W_UY] - sig * (y - p[W_PL]), -sig * yp, -sig * ypp",
     "        return p[W_UY] - sig * y, -sig * yp, -sig * ypp",
     [HYBRID_REF],
     "yield-start search: the plastic offset p left out of z = y - p"),
    ("RH02", "src/stickslip/records/_kernel.py",
     "    if uy - sig * (yb - pl) > 0.0:",
     "    if uy - sig * (yb - pl) > -0.5:",
     [HYBRID_REF],
     "yield-start search: a crossing seen only past half a yield displacement"),
    ("RH03", "src/stickslip/records/_kernel.py",
     "        return Z_ROOT, s\n    yb",
     "        return Z_NONE, s_b\n    yb",
     [HYBRID_REF, HYBRID_ENGINE],
     "yield start: a slide leaving the yield surface outward does not yield at once"),
    ("RH04", "src/stickslip/records/_kernel.py",
     "            if sp is not None and prm[W_YIELDING] != 0.0 and \\\n",
     "            if sp is not None and prm[W_YIELDING] != 0.0 and post and \\\n",
     [HYBRID_REF],
     "yield end (a yielding slide's end) only after the record"),
    ("RH05", "src/stickslip/records/_kernel.py",
     "        prm[W_KS] = al",
     "        prm[W_KS] = 1.0",
     [HYBRID_REF],
     "yielding phase with the elastic stiffness in its spring force"),
    ("RH06", "src/stickslip/records/_kernel.py",
     "        prm[W_INVKS] = 1.0 / al",
     "        prm[W_INVKS] = 1.0",
     [HYBRID_REF],
     "yielding phase's particular solution divided by 1 instead of alpha"),
    # --- continuation (branches, bifurcations, boundary curves) ------------------------
    ("N01", "src/stickslip/continuation/branch.py",
     '"period_doubling": 1.0 + tr + det',
     '"period_doubling": 1.0 - tr + det',
     [STICKSLIP + "test_period_doubling_at_a10_and_its_curve_in_a"],
     "period-doubling test function det(M + I) with the trace's sign flipped"),
    ("N02", "src/stickslip/continuation/branch.py",
     '"fold": pt.t[2]',
     '"fold": pt.t[1]',
     [STICKSLIP + "test_lower_edge_of_the_0117_window_is_a_fold"],
     "fold test function: the tangent's v component instead of the parameter's"),
    ("N03", "src/stickslip/continuation/branch.py",
     '"branch_point": 1.0 - tr + det',
     '"branch_point": 1.0 + tr + det',
     [STICKSLIP + "test_symmetric_orbit_pitchfork_then_stick_grazing"],
     "branch-point test function det(M - I) with the trace's sign flipped"),
    ("N04", "src/stickslip/continuation/branch.py",
     "self.h = min(self.max_step, 1.5 * h)",
     "self.h = 1.5 * h",
     [T + "test_continuation_steps.py::test_branch_steps_stay_within_max_step_and_end_at_17"],
     "step control: growth not capped at max_step"),
    ("N05", "src/stickslip/continuation/branch.py",
     "if h / 2 >= self.min_step:\n                    self.h = h / 2\n                    continue",
     "if h / 2 >= self.min_step:\n                    self.h = h\n                    continue",
     [T + "test_continuation.py::test_sliding_cycle_in_omega_ends_at_17"],
     "step control: a refused step retried at the same length (not halved)"),
    ("N06", "src/stickslip/continuation/branch.py",
     "if abs(mb) <= self.margin_tol or abs(hi - lo) <= 4e-16 * max(1.0, abs(lo)):",
     "if abs(mb) <= 1e6 * self.margin_tol or abs(hi - lo) <= 4e-16 * max(1.0, abs(lo)):",
     [T + "test_continuation.py::test_sliding_cycle_in_omega_ends_at_17"],
     "boundary location: the margin's secant stops 1e6 margin_tol short"),
    ("N07", "src/stickslip/continuation/boundary.py",
     "h = min(max_step2 * unit, 1.5 * h)",
     "h = 1.5 * h",
     [T + "test_continuation_steps.py::test_boundary_curve_steps_stay_within_max_step2"],
     "boundary curve: step growth not capped at max_step2"),
    ("N08", "src/stickslip/continuation/boundary.py",
     "margin_tol=1e-12 * (1.0 + model.params[\"a\"] * model.params[\"Omega\"])",
     "margin_tol=1e-6 * (1.0 + model.params[\"a\"] * model.params[\"Omega\"])",
     [T + "test_continuation_boundary.py::test_curve_in_omega_reproduces_17"],
     "boundary curve points located to a 1e6 times looser margin"),
    # --- solve: sampling and dense output ----------------------------------------------
    ("T01", "src/stickslip/solve/trajectory.py",
     "sample_times = transient + dt * np.arange(n)",
     "sample_times = dt * np.arange(n)",
     [SAMPLING + "test_dense_grid_starts_at_the_transient_and_flags_the_sticking_phases"],
     "the dt grid of dense output starts at 0, not at the transient"),
    ("T02", "src/stickslip/solve/trajectory.py",
     '"sticking": req.dense_buf[:n_d, 2] > 0',
     '"sticking": req.dense_buf[:n_d, 2] >= 0',
     [SAMPLING + "test_dense_grid_starts_at_the_transient_and_flags_the_sticking_phases"],
     "dense output flags every sample sticking"),
    ("T03", "src/stickslip/solve/trajectory.py",
     "(2 * math.pi * n_idx + req.window.st_phase - req.phase0)\n                  / Omega,",
     "(2 * math.pi * n_idx + req.window.st_phase + req.phase0)\n                  / Omega,",
     [SAMPLING + "test_strobe_samples_are_every_section_crossing_with_the_dense_state"],
     "strobe sample times with the forcing phase's sign flipped"),
    ("T04", "src/stickslip/solve/trajectory.py",
     "st_first = k_rec if strobe_phase >= th_rec else k_rec + 1",
     "st_first = k_rec + 1",
     [SAMPLING + "test_strobe_samples_are_every_section_crossing_with_the_dense_state"],
     "the first section crossing after the transient dropped"),
    # --- relabelling stored sweeps from their Poincare samples --------------------------
    ("L01", "src/stickslip/analysis/relabel.py",
     'xr.where(lam >= 0, RESPONSE_CODES["quasi-periodic"],',
     'xr.where(lam >= -1.0, RESPONSE_CODES["quasi-periodic"],',
     [RELABEL + "test_the_stored_exponent_decides_where_the_record_shows_no_period"],
     "a contracting record (negative exponent) relabelled quasi-periodic"),
    ("L02", "src/stickslip/analysis/relabel.py",
     'label = xr.where(lam > lyap_tol, RESPONSE_CODES["chaotic"],',
     'label = xr.where(lam > 100 * lyap_tol, RESPONSE_CODES["chaotic"],',
     [RELABEL + "test_the_stored_exponent_decides_where_the_record_shows_no_period"],
     "stored exponent: chaos threshold 100 lyap_tol"),
    ("L03", "src/stickslip/analysis/relabel.py",
     "xr.where(aperiodic, xr.where(lam >= 0, 2, 3),",
     "xr.where(aperiodic, xr.where(lam >= 0, 2, 2),",
     [RELABEL + "test_the_stored_exponent_decides_where_the_record_shows_no_period"],
     "label_source: an undetermined point credited to the stored exponent"),
    ("L04", "src/stickslip/analysis/relabel.py",
     '& (res["period"] % stored_p.where(stored_p > 0, 1) == 0))',
     "& False)",
     [RELABEL + "test_the_stored_label_stands_and_a_stored_period_dividing_the_records_is_kept"],
     "a stored period dividing the record's no longer kept"),
    ("L05", "src/stickslip/analysis/relabel.py",
     'converged = (full["response"] == half["response"]) & ~aperiodic',
     "converged = ~aperiodic",
     [RELABEL + "test_from_the_record_alone"],
     "converged no longer needs the record's second half to agree"),
    ("L06", "src/stickslip/analysis/relabel.py",
     'res["response"] = xr.where(aperiodic, RESPONSE_CODES["undetermined"],',
     'res["response"] = xr.where(aperiodic, RESPONSE_CODES["quasi-periodic"],',
     [RELABEL + "test_from_the_record_alone"],
     "without a stored label or exponent, no period means quasi-periodic"),
    # --- scene kinds: settings hash and outputs -----------------------------------------
    ("S01", "src/stickslip/workflow/scene_kind.py",
     "out = {k: v for k, v in settings.items() if k not in kind.plot_keys}",
     "out = dict(settings)",
     [T + "test_registry.py::test_hash_ignores_key_order_int_float_and_plot_only_settings"],
     "settings hash covers plot-only settings (figures recompute their data)"),
    ("S02", "src/stickslip/workflow/scene_kind.py",
     "    if kind.inputs is not None:\n",
     "    if False:\n",
     [T + "test_records_scenes.py::test_a_changed_record_file_changes_the_settings_hash"],
     "settings hash ignores the input files (a changed record is not recomputed)"),
    ("S03", "src/stickslip/workflow/scene_kind.py",
     "    if got != want:\n        raise StaleDatasetError(",
     "    if False:\n        raise StaleDatasetError(",
     [T + "test_registry.py::test_stale_dataset_is_refused_naming_the_scene"],
     "a dataset of other settings is not refused as stale"),
    ("S04", "src/stickslip/workflow/scene_kind.py",
     'return scene if part == "main" else f"{scene}_{part}"',
     'return f"{scene}_{part}"',
     [T + "test_registry.py::"
      "test_a_scene_writes_its_main_dataset_under_its_own_name_and_parts_beside_it"],
     "a scene's main dataset named with its part"),
    ("S05", "src/stickslip/workflow/scene_kind.py",
     '"additionalProperties": False, "description": self.description,',
     '"additionalProperties": True, "description": self.description,',
     [T + "test_registry.py::test_bad_settings_are_refused_naming_the_key"],
     "unknown (misspelt) scene settings accepted"),
    # --- analytic maps -----------------------------------------------------------------
    ("M01", "src/stickslip/analysis/maps.py",
     "code = np.where(sp & sl, 4, np.where(sl, 3,",
     "code = np.where(sp & sl, 3, np.where(sl, 4,",
     [TRUTHS + "test_fig6_partition_against_conditions_11_12_17"],
     "Fig. 6 partition: two region codes swapped"),
    ("M02", "src/stickslip/analysis/maps.py",
     "return np.abs(alpha(a, Omega)) <= np.asarray(eta, dtype=float)",
     "return np.abs(alpha(a, Omega)) <= 2 * np.asarray(eta, dtype=float)",
     [TRUTHS + "test_fig6_partition_against_conditions_11_12_17"],
     "condition (12) with 2 eta"),
    ("M03", "src/stickslip/analysis/maps.py",
     "val = np.where(upper, -_h_near_zero(",
     "val = np.where(upper, _h_near_zero(",
     [TRUTHS + "test_h_against_printed_h_in_high_precision",
      TRUTHS + "test_M_and_g_against_printed_h_in_high_precision"],
     "h: reflection for z > 1/2 without its sign"),
    ("M04", "src/stickslip/analysis/maps.py",
     "f = -f if signed else np.abs(f)",
     "f = f if signed else np.abs(f)",
     [TRUTHS + "test_M_and_g_against_printed_h_in_high_precision"],
     "Den Hartog's supremum of h instead of -h"),
    ("M05", "src/stickslip/analysis/maps.py",
     "np.asarray(T) ** 2 / om**2)",
     "np.asarray(T) ** 2 / om**3)",
     [TRUTHS + "test_M_and_g_against_printed_h_in_high_precision"],
     "g (18): wrong power of Omega in the T term"),
    ("M06", "src/stickslip/analysis/maps.py",
     "theta_c = np.where(b * al > 0, asn, np.pi - asn)",
     "theta_c = np.where(b * al > 0, asn, np.pi + asn)",
     [TRUTHS + "test_stick_end_against_root_search_on_f_req"],
     "Fig. 5 durations: wrong arcsin branch"),
    ("M07", "src/stickslip/analysis/maps.py",
     "up = np.abs(1.0 - lm) < np.abs(al)",
     "up = np.abs(1.0 - lm) <= np.abs(al)",
     [T + "test_maps.py::test_stick_regions"],
     "Fig. 5 regions: a tangential touch ends sticking"),
    # --- the extended model's kernel (dashpot, moving spring support) ----------------
    ("E01", "src/stickslip/kernels/damped_engine.py",
     "        f += md.qb * cth",
     "        f -= md.qb * cth",
     [T + "test_damped.py::test_matches_switch_model_solve_ivp"],
     "force needed to stick: the dashpot's term with the wrong sign"),
    ("E02", "src/stickslip/kernels/damped_engine.py",
     "    cst = -eta * sig",
     "    cst = eta * sig",
     [T + "test_damped.py::test_matches_switch_model_solve_ivp"],
     "sliding: kinetic friction pushes along the relative velocity"),
    ("E03", "src/stickslip/kernels/damped_engine.py",
     "    if touch or abs(f_req) <= md.eta:",
     "    if touch or abs(f_req) <= 1.0:",
     [T + "test_damped.py::test_matches_switch_model_solve_ivp"],
     "stick start with the static bound 1 instead of eta (modified Coulomb law lost)"),
    ("E04", "src/stickslip/kernels/damped_engine.py",
     "        kfac = -b * (1.0 - md.eta) / rate",
     "        kfac = b * (1.0 - md.eta) / rate",
     [T + "test_damped.py::test_period_jacobians_match_finite_differences"],
     "stick-end saltation of the extended model: sign of the dv/dx term"),
    # --- io ----------------------------------------------------------------------------
    ("I01", "src/stickslip/model/io.py",
     "if got != want:",
     "if got != want and False:",
     [T + "test_integrity.py"],
     "value checksum never compared"),
    ("I02", "src/stickslip/model/io.py",
     "h.update(np.ascontiguousarray(vals).tobytes())",
     "h.update(np.ascontiguousarray(vals).tobytes()[:8])",
     [T + "test_integrity.py"],
     "checksum covers only the first value of each variable"),
    ("I03", "src/stickslip/model/io.py",
     'ds.to_netcdf(tmp, engine="netcdf4"',
     'ds.to_netcdf(path, engine="netcdf4"',
     [T + "test_integrity.py"],
     "write no longer atomic (straight to the final name)"),
    ("I04", "src/stickslip/model/io.py",
     "    except BaseException:\n        tmp.unlink(missing_ok=True)\n        raise",
     "    except BaseException:\n        raise",
     [T + "test_integrity.py"],
     "a failed write leaves its temporary file behind"),
    # --- workflow reduce (located by function name: the module moves) -----------------
    ("W01", "def:reduce_chunks",
     "io.verify_file(p)\n        except io.CorruptDatasetError as exc:",
     "pass\n        except io.CorruptDatasetError as exc:",
     [T + "test_reduce.py"],
     "reduce_chunks combines chunks without verifying them"),
    ("W02", "def:reduce_chunks",
     "io.quarantine_corrupt([p], log=log)",
     "pass",
     [T + "test_reduce.py"],
     "reduce_chunks leaves a corrupt chunk in place"),
    ("W03", "def:_add_analytic",
     "full(maps.sticking_stable(a, om, eta))",
     "full(maps.sticking_possible(a, om))",
     [T + "test_reduce.py"],
     "reduced grid: flag (12) filled with (11)"),
    ("W04", "def:reduce_points",
     "vals.reshape(shape + vals.shape[1:])",
     "vals.reshape(shape + vals.shape[1:], order=\"F\")",
     [T + "test_reduce.py"],
     "reduced grid: points reshaped in Fortran order"),
    # --- the yielding spring on the extended model's closed-form driver (simulate's fast path)
    ("HF01", "src/stickslip/kernels/damped_spring.py",
     "up = dp.signal_bundle(dm, 1.0, 0.0, (u_y - z) * inv, -1.0,",
     "up = dp.signal_bundle(dm, 1.0, 0.0, (u_y - z) * inv, 1.0,",
     [CLOSED + "test_events_match_the_engine"],
     "yield-start search while sliding: the elongation's increment with the wrong sign"),
    ("HF02", "src/stickslip/kernels/damped_spring.py",
     "(z - ru * s2) / u_y, ru / u_y)",
     "(z + ru * s2) / u_y, ru / u_y)",
     [CLOSED + "test_events_match_the_engine"],
     "yield-start closed form while stuck: the plastic part's offset with the wrong sign"),
    ("HF03", "src/stickslip/kernels/damped_spring.py",
     "return dp.signal_bundle(dm, 1.0, 1.0, rho * du0 * inv, rho,",
     "return dp.signal_bundle(dm, 1.0, 1.0, rho * du0 * inv, -rho,",
     [CLOSED + "test_events_match_the_engine"],
     "yield-end search while sliding: rho u' with its rate's sign flipped"),
    ("HF04", "src/stickslip/kernels/damped_spring.py",
     "return 0.5 * math.pi - math.atan2(sg * s2, sg * c2)",
     "return math.pi - math.atan2(sg * s2, sg * c2)",
     [CLOSED + "test_events_match_the_engine"],
     "yield-end closed form while stuck: a quarter turn late"),
    ("HF05", "src/stickslip/kernels/damped_engine.py",
     "    sk = math.sqrt(alpha)",
     "    sk = 1.0",
     [CLOSED + "test_events_match_the_engine"],
     "a yielding slide with the elastic stiffness (no rescaled time sqrt(alpha) tau)"),
    ("HF06", "src/stickslip/kernels/damped_engine.py",
     "md.om_A, phase0, phi_A, alpha)",
     "md.om_A, phase0, phi_A, 1.0)",
     [CLOSED + "test_events_match_the_engine"],
     "a yielding stuck phase's force needed to stick with the elastic stiffness"),
    # --- the engine that takes the system as data, the hysteretic spring, the hybrid isolator
    ("H01", "src/stickslip/kernels/pwl/elements/hysteretic_spring.py",
     "        M[L.Z, L.V] = 1.0",
     "        M[L.Z, L.V] = 0.5",
     [T + "test_pwl_engine.py::test_yielding_spring_matches_the_independent_reference"],
     "plastic flow while elastic: z' = u'/2"),
    ("H02", "src/stickslip/kernels/pwl/elements/hysteretic_spring.py",
     "    if phase == L.ELASTIC:\n        M[L.Z, L.V] = 1.0",
     "    if phase == L.ELASTIC or True:\n        M[L.Z, L.V] = 1.0",
     [T + "test_pwl_engine.py::test_plastic_part_is_frozen_on_the_yield_surface_while_yielding",
      CLOSED + "test_events_match_the_engine"],
     "the plastic part keeps flowing while yielding"),
    ("H03", "src/stickslip/kernels/pwl/elements/hysteretic_spring.py",
     "        y[L.Z] = par[L.P_UY]\n        return L.YIELDING, 1.0, L.EV_YIELD_START",
     "        y[L.Z] = 0.999 * par[L.P_UY]\n        return L.YIELDING, 1.0, L.EV_YIELD_START",
     [T + "test_pwl_engine.py::test_plastic_part_is_frozen_on_the_yield_surface_while_yielding",
      CLOSED + "test_events_match_the_engine"],
     "yield start: z not reset onto the yield surface"),
    ("H04", "src/stickslip/kernels/pwl/elements/hysteretic_spring.py",
     "    f_int[L.Z] += 1.0 - al",
     "    f_int[L.Z] += 1.0 + al",
     [T + "test_pwl_engine.py::test_yielding_spring_matches_the_independent_reference",
      CLOSED + "test_events_match_the_engine"],
     "spring force: (1 + alpha) z instead of (1 - alpha) z"),
    ("H05", "src/stickslip/kernels/pwl/elements/hysteretic_spring.py",
     "    # rest) ends it; were it a touch, z' = u' turns outward again and yields anew\n"
     "    touch[n] = True",
     "    # rest) ends it; were it a touch, z' = u' turns outward again and yields anew\n"
     "    touch[n] = False",
     [T + "test_hybrid_isolator.py::test_matches_the_independent_bilinear_event_solver",
      T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"],
     "u' = 0 (a stuck block) no longer ends yielding"),
    ("H06", "src/stickslip/kernels/pwl/elements/friction_contact.py",
     "        if abs(f) <= par[L.P_ETA] + edge:",
     "        if abs(f) <= 1.0 + edge:",
     [T + "test_pwl_engine.py::test_linear_spring_reproduces_the_closed_form_kernels"],
     "engine's slide end: the classical Coulomb law instead of the modified one"),
    ("H07", "src/stickslip/kernels/pwl/flow.py",
     "TAIL = 1e-17",
     "TAIL = 1e-9",
     [T + "test_pwl_engine.py::test_linear_spring_reproduces_the_closed_form_kernels"],
     "the flow's series truncated at 1e-9 of the state"),
    ("H08", "src/stickslip/kernels/pwl/flow.py",
     "        return 2.0 * p / (r - dp)",
     "        return 4.0 * p / (r - dp)",
     [T + "test_pwl_engine.py::test_linear_spring_reproduces_the_closed_form_kernels"],
     "root isolation: twice the proven safe step towards a zero"),
    ("H09", "src/stickslip/kernels/pwl/flow.py",
     "        if out == EXIT and (who < 0 or s < best - 4.0 * root_tol):",
     "        if out == EXIT and (who < 0 or s < best):",
     [T + "test_hybrid_isolator.py::test_matches_the_independent_bilinear_event_solver",
      T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"],
     "simultaneous exits: the rounding, not the element order, picks the first"),
    ("H10", "src/stickslip/kernels/pwl/elements/record_forcing.py",
     "        y[L.G1] = (acc[k + 1] - acc[k]) / h",
     "        y[L.G1] = 0.0",
     [T + "test_hybrid_isolator.py::test_linear_bearing_is_the_linear_isolator",
      T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"],
     "record forcing: piecewise constant instead of linear between samples"),
    ("H11", "src/stickslip/kernels/pwl/loop.py",
     "        obs[OBS_E_HYST] += (1.0 - par[L.P_ALPHA]) * par[L.P_UY] * sg[1] * du",
     "        obs[OBS_E_HYST] += par[L.P_UY] * sg[1] * du",
     [T + "test_hybrid_isolator.py::test_energy_balance_closes",
      T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"],
     "hysteretic energy without the (1 - alpha) of the plastic part"),
    ("H12", "src/stickslip/kernels/pwl/loop.py",
     "        obs[OBS_E_IN] -= acc",
     "        obs[OBS_E_IN] -= 0.5 * acc",
     [T + "test_hybrid_isolator.py::test_energy_balance_closes"],
     "input energy halved"),
    ("H13", "src/stickslip/kernels/pwl/loop.py",
     "    _peak(obs, OBS_PEAK_A, OBS_T_PEAK_A, _total_acceleration(M, y), t)",
     "    _peak(obs, OBS_PEAK_A, OBS_T_PEAK_A, _dot(M[L.V], y), t)",
     [T + "test_hybrid_isolator.py::test_linear_bearing_is_the_linear_isolator",
      T + "test_hybrid_records_kernel.py::test_every_event_peak_and_energy_is_the_engines"],
     "peak total acceleration without the ground's"),
    # --- the building: several friction contacts resolved together at one instant
    ("MC01", "src/stickslip/kernels/pwl/multi_contacts.py",
     "            static = ph[e] == 0 and not broken[e]",
     "            static = not broken[e]",
     [TRANSITIONS, *MULTI, BUILDING_RUN], "a contact arriving from a slide held to F_s, not F_k"),
    ("MC02", "src/stickslip/kernels/pwl/multi_contacts.py",
     "        if not newly:\n            break",
     "        if True:\n            break",
     [TRANSITIONS, *MULTI, BUILDING_RUN],
     "a stuck contact broken loose by another's release is not re-solved with F_k"),
    ("MC03", "src/stickslip/kernels/pwl/multi_contacts.py",
     "    _project(mass, G, R, k, y)\n    return LAW_OK",
     "    return LAW_OK",
     [TRANSITIONS, *MULTI, BUILDING_RUN],
     "the velocity of the contacts at rest not projected onto g_e . v = 0"),
    ("MC04", "src/stickslip/kernels/pwl/multi_contacts.py",
     "        new_ph[R[p]] = modes[p]",
     "        new_ph[R[p]] = -modes[p]",
     [TRANSITIONS, *MULTI, BUILDING_RUN], "a contact departing from rest with the wrong sign"),
    ("MC05", "src/stickslip/kernels/pwl/multi_contacts.py",
     "            lv[p] = broken[e]",
     "            lv[p] = False",
     [TRANSITIONS, *MULTI, BUILDING_RUN],
     "a contact just broken loose not marked leaving (F_k = F_s: it would stick again)"),
    # --- the hysteretic spring on the section of (x, v, z): tangent maps, classifier ----
    ("HC01", "src/stickslip/kernels/pwl/tangent.py",
     "(1.0 if i == j else 0.0) + (f1[i] - f0[i]) * c[j] / den",
     "(1.0 if i == j else 0.0) + (f0[i] - f1[i]) * c[j] / den", [HYST_FD],
     "saltation with f- - f+"),
    ("HC02", "src/stickslip/kernels/pwl/tangent.py",
     "sg[0] = -1.0 if f > 0.0 else 1.0  # f_req = b ends sticking into sigma = -b",
     "sg[0] = 1.0 if f > 0.0 else -1.0  # f_req = b ends sticking into sigma = -b", [HYST_FD],
     "tangent maps: a stick end into the wrong sliding direction"),
    ("HC03", "src/stickslip/kernels/pwl/tangent.py",
     "J[L.V, L.V] = 0.0  # a stuck block's v is its support's",
     "J[L.V, L.V] = 1.0  # a stuck block's v is its support's",
     [HYST + "test_jacobian_at_a_stuck_section_point_projects_dv"],
     "no dv projection at a stuck section point"),
    ("HC04", "src/stickslip/kernels/pwl/tangent.py", "work[i, j] = acc * h / n",
     "work[i, j] = acc * h / (n + 1)", [HYST_FD], "wrong Taylor coefficients of exp(A s)"),
    ("HC05", "src/stickslip/kernels/pwl/tangent.py", "c[L.Z] = 1.0  # z = +-u_y",
     "c[L.V] = 1.0  # z = +-u_y", [HYST_FD], "a yield start's saltation with the v row"),
    ("HC06", "src/stickslip/analysis/hysteretic_classification.py",
     "A[..., :, 0] += J[..., :2, 2]", "A[..., :, 0] -= J[..., :2, 2]",
     [HYST + "test_elastic_cycle_is_the_linear_cycle_translated"],
     "the map at a fixed plastic offset with dz = -dx"),
    ("HC07", "src/stickslip/analysis/hysteretic_classification.py",
     "and r.final[3] == L.STICK)", "and r.final[3] != L.STICK)",
     [HYST + "test_stuck_for_ever_while_the_spring_yields"], "endless sticking on the wrong phase"),
    ("HC08", "src/stickslip/analysis/hysteretic_classification.py",
     "        self.family = self.counts[1:, 3].sum() == 0", "        self.family = False",
     [HYST + "test_spring_that_never_yields_is_the_linear_classifier"],
     "the plastic offset's multiplier 1 counted in the exponent"),
    ("HC09", "src/stickslip/analysis/hysteretic_classification.py",
     "y[1] = self.par[L.P_OM] * (self.par[L.P_A] * math.cos(0.0))  # as the engine", "pass",
     [HYST + "test_newton_from_a_stuck_section_point"],
     "a Newton iterate not put back on the stick"),
]


def _source_files(root):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached", "--others",
                          "--exclude-standard"], capture_output=True, check=True).stdout
    return [p for p in out.decode().split("\0") if p and not p.startswith(".venv")]


def _copy_tree(root, dest):
    for rel in _source_files(root):
        src = root / rel
        if not src.exists() and not src.is_symlink():
            continue  # deleted in the work tree
        dst = dest / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
        elif src.is_file():
            shutil.copy2(src, dst)


def _resolve(root, target):
    if not target.startswith("def:"):
        return target
    name = target[4:]
    pat = re.compile(rf"^def {re.escape(name)}\(", re.M)
    hits = [str(p.relative_to(root)) for p in sorted((root / "src").rglob("*.py"))
            if pat.search(p.read_text())]
    return hits[0] if len(hits) == 1 else None


def _pytest(copy, tests, cache_dir, timeout):
    env = dict(os.environ, PYTHONPATH=str(copy / "src"), NUMBA_CACHE_DIR=str(cache_dir),
               MPLBACKEND="Agg")
    env.pop("CI", None)
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider",
           "--no-header", *tests]
    t0 = time.time()
    try:
        r = subprocess.run(cmd, cwd=copy, env=env, capture_output=True, text=True,
                           timeout=timeout)
        rc, tail = r.returncode, (r.stdout + r.stderr).strip().splitlines()[-1:]
    except subprocess.TimeoutExpired:
        rc, tail = "timeout", ["timed out"]
    return rc, (tail[0] if tail else ""), time.time() - t0


def _fast_nodes(copy, tests):
    """Node ids of ``tests`` outside the slow set (``-m "not slow"``, as ``make test``)."""
    env = dict(os.environ, PYTHONPATH=str(copy / "src"), MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q",
                        "-p", "no:cacheprovider", "-m", "not slow", *tests], cwd=copy,
                       env=env, capture_output=True, text=True)
    return [ln.strip() for ln in r.stdout.splitlines() if "::" in ln]


def _slow_only(tests, fast):
    """True when no test of the selection runs in the fast suite (only the slow set)."""
    def hit(sel, node):
        return node == sel or node.startswith(sel + ("[" if "::" in sel else "::"))
    return not any(hit(sel, node) for sel in tests for node in fast)


def _outcome(rc):
    if rc == 0:
        return "SURVIVED"
    if rc == 5:
        return "NO TESTS"
    if rc == 1:
        return "caught"
    return f"caught (rc={rc})"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--only", nargs="*", default=None, help="mutation ids to run")
    p.add_argument("--report", default=None, help="write a Markdown report here")
    p.add_argument("--list", action="store_true", help="check the list only (STALE etc.)")
    p.add_argument("--timeout", type=float, default=1200.0, help="seconds per mutation")
    a = p.parse_args(argv)
    muts = [m for m in MUTATIONS if a.only is None or m[0] in a.only]
    ids = [m[0] for m in MUTATIONS]
    assert len(set(ids)) == len(ids), "duplicate mutation ids"

    # the list against the real checkout (read only)
    plan = []
    for mid, target, old, new, tests, what in muts:
        rel = _resolve(ROOT, target)
        if rel is None or not (ROOT / rel).exists():
            plan.append((mid, target, None, old, new, tests, what, "STALE"))
            continue
        n = (ROOT / rel).read_text().count(old)
        state = "ok" if n == 1 else ("STALE" if n == 0 else "AMBIGUOUS")
        plan.append((mid, target, rel, old, new, tests, what, state))
    if a.list:
        for mid, target, rel, *_, what, state in plan:
            print(f"{mid}  {state:9s} {rel or target}: {what}")
        return 0 if all(s[-1] == "ok" for s in plan) else 1

    results = []
    t_start = time.time()
    with tempfile.TemporaryDirectory(prefix="stickslip-mutants-") as tmp:
        copy = Path(tmp) / "repo"
        _copy_tree(ROOT, copy)
        env = dict(os.environ, PYTHONPATH=str(copy / "src"))
        where = subprocess.run([sys.executable, "-c", "import stickslip; print(stickslip."
                                "__file__)"], cwd=copy, env=env, capture_output=True,
                               text=True).stdout.strip()
        if not where.startswith(str(copy)):
            sys.exit(f"mutation_check: the copy's sources are not the ones imported ({where})")
        warm = Path(tmp) / "numba-warm"
        all_tests = sorted({t for m in plan if m[-1] == "ok" for t in m[5]})
        print(f"baseline: {len(all_tests)} test selections, unmutated ...", flush=True)
        rc, tail, sec = _pytest(copy, all_tests, warm, a.timeout)
        baseline = f"{tail} in {sec:.0f}s"
        fast = _fast_nodes(copy, all_tests)
        print(f"baseline: rc={rc} ({baseline})", flush=True)
        if rc != 0:
            sys.exit("mutation_check: the unmutated selections do not pass; nothing to check")
        for mid, target, rel, old, new, tests, what, state in plan:
            if state != "ok":
                results.append((mid, rel or target, what, tests, state, 0.0, ""))
                print(f"{mid} {state}: {what}", flush=True)
                continue
            path = copy / rel
            text = path.read_text()
            path.write_text(text.replace(old, new, 1))
            kernel = "@njit" in text
            cache = Path(tmp) / f"numba-{mid}" if kernel else warm
            try:
                rc, tail, sec = _pytest(copy, tests, cache, a.timeout)
            finally:
                shutil.copy2(ROOT / rel, path)  # restore bytes and mtime
                if kernel:
                    shutil.rmtree(cache, ignore_errors=True)
            out = _outcome(rc)
            if out.startswith("caught") and _slow_only(tests, fast):
                out += " (slow set only)"
            results.append((mid, rel, what, tests, out, sec, tail))
            print(f"{mid} {out:10s} {sec:6.1f}s  {what}  [{tail}]", flush=True)

    caught = sum(r[4].startswith("caught") for r in results)
    slow_only = ", ".join(r[0] for r in results if r[4].endswith("(slow set only)"))
    print(f"\n{caught}/{len(results)} mutations caught")
    if a.report:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short=12", "HEAD"],
                                capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain",
                                "--untracked-files=no"], capture_output=True,
                               text=True).stdout.strip()
        now = _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
        lines = ["# Mutation check", "",
                 f"{now}, git {commit}{'-dirty' if dirty else ''}; {platform.machine()}, "
                 f"Python {platform.python_version()}.  Command: `make mutation-check` "
                 "(`python benchmarks/mutation_check.py --report "
                 "benchmarks/REPORT-mutation.md`).", "",
                 "Each change is applied alone to a temporary copy of the checkout and the "
                 "listed tests run with `pytest -x`; *caught* means they failed.  Seconds "
                 "include numba recompiling the kernels for kernel changes (empty cache) "
                 "on a shared 2-core machine.", "",
                 f"Baseline, every selection unmutated: {baseline}.  Whole check: "
                 f"{(time.time() - t_start) / 60:.0f} min.", "",
                 f"**{caught} of {len(results)} caught**; caught only by tests of the slow "
                 f"set (`make test-slow`, not `make test`): {slow_only or 'none'}.", "",
                 "| id | file | change | tests | result | s |", "|---|---|---|---|---|---|"]
        for mid, rel, what, tests, out, sec, _ in results:
            names = ", ".join(t.replace("tests/", "") for t in tests)
            lines.append(f"| {mid} | {rel} | {what} | {names} | {out} | {sec:.0f} |")
        Path(a.report).write_text("\n".join(lines) + "\n")
    return 0 if caught == len(results) else 1


if __name__ == "__main__":
    raise SystemExit(main())
