"""Cost of the multi-contact engine (a building on a friction base) beside the isolator.

Not a test; run on demand (``python benchmarks/bench_multi_contact.py --report
benchmarks/REPORT-multi-contact.md``; needs the ``[records]`` extra for El Centro).
One process, one thread, after JIT warm-up; interleaved repeats (every case once per
round), thread CPU time; medians and ratios of medians from this one run.

* the single-block isolator (:func:`stickslip.isolator_response`, its own closed-form
  kernel) on El Centro, T_b = 2.5 s, mu = 0.05, mu_static = 0.07, zeta_b = 0.05;
* the same base under a 3-storey shear building (:func:`stickslip.solve.multi_run.
  run_multi_contact`, the building's 9 peak quantities: base displacement, drifts,
  absolute accelerations, base shear), and with a friction damper in each storey;
* n = 1, 3, 10 storeys (uniform: 2e5 kg, storey stiffness so that the fixed-base
  period is 0.1 n s; 2 % modal damping), the base alone: the growth with n.

"by forms": the steps that were whole sample intervals of a phase with its interval
forms built (``kernels/pwl/multi_forms``: the energies as forms of the start state).

The building's matrices are built here from their definition (coordinates relative to
the ground, ``q = (u_b, x_0, ...)``, the fixed-base modal damping), made dimensionless
with ``tau = omega_1 t``, masses over the total, forces over ``M_tot g``.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics

import numpy as np
from report_output import add_report_option, emit_report  # benchmarks/, this script's folder
from run_timing import cpu_name, interleaved_times  # benchmarks/, this script's folder
from scipy.linalg import eigh

from stickslip import isolator_response, read_record
from stickslip.solve.multi_run import run_multi_contact

G = 9.80665
T_B, MU, MU_S, ZETA_B = 2.5, 0.05, 0.07, 0.05


def building_system(masses, stiffnesses, zeta, dampers=()):
    """Dimensionless (mass, K, C, G, f_kin, f_static, outputs, w1) of the building."""
    m = np.asarray(masses, float)
    k = np.asarray(stiffnesses, float)
    n = m.size
    Ks = np.diag(k + np.concatenate((k[1:], [0.0]))) - np.diag(k[1:], 1) - np.diag(k[1:], -1)
    w2, Phi = eigh(Ks, np.diag(m))
    om = np.sqrt(w2)
    Cs = np.diag(m) @ Phi @ np.diag(2 * zeta * om) @ Phi.T @ np.diag(m)
    mass = np.concatenate(([m[0]], m))
    Mt = mass.sum()
    wb = 2 * math.pi / T_B
    T = np.hstack((-np.ones((n, 1)), np.eye(n)))
    K = T.T @ Ks @ T
    K[0, 0] += Mt * wb * wb
    C = T.T @ Cs @ T
    C[0, 0] += 2 * ZETA_B * Mt * wb
    N = n + 1
    rows = [np.eye(N)[0]]
    fk, fs = [MU * Mt * G], [MU_S * Mt * G]
    for storey, slip, static in dampers:
        g = np.zeros(N)
        g[storey + 1], g[storey] = 1.0, -1.0
        rows.append(g)
        fk.append(slip)
        fs.append(static)
    D = np.zeros((n, N))
    for j in range(n):
        D[j, j + 1], D[j, j] = 1.0, -1.0
    Dq = np.vstack([np.eye(N)[0], D, np.zeros((N + 1, N))])
    Da = np.vstack([np.zeros((1 + n, N)), np.eye(N), np.concatenate(([0.0], m)) / Mt])
    dg = np.concatenate((np.zeros(1 + n), np.ones(N), [m.sum() / Mt]))
    w1 = float(om[0])
    outs = {"Dq": Dq, "Dv": np.zeros_like(Dq), "Da": Da, "dg": dg}
    return (mass / Mt, K / (Mt * w1 ** 2), C / (Mt * w1), np.array(rows),
            np.array(fk) / (Mt * G), np.array(fs) / (Mt * G), outs, w1)


def building_call(rec, system):
    mass, K, C, Gm, fk, fs, outs, w1 = system

    def call():
        return run_multi_contact(mass, K, C, Gm, fk, fs, record=rec.acceleration / G,
                                 h_rec=w1 * rec.dt, t_end=w1 * (rec.npts * rec.dt + 600.0),
                                 outputs=outs)
    return call


def split(rec, repeats):
    """Where the 3-storey run's time goes: the quantities, the damping integral."""
    mass, K, C, Gm, fk, fs, outs, w1 = building_system([2.0e5, 2.0e5, 1.5e5],
                                                       [4.0e8, 3.5e8, 3.0e8], 0.05)
    base = {"record": rec.acceleration / G, "h_rec": w1 * rec.dt,
            "t_end": w1 * (rec.npts * rec.dt + 600.0)}
    one = {k: np.asarray(v)[:1] for k, v in outs.items()}
    calls = {
        "the isolator": lambda: isolator_response(rec, T_B, MU, MU_S, ZETA_B),
        "the isolator without its energies": lambda: isolator_response(
            rec, T_B, MU, MU_S, ZETA_B, energy=False),
        "3-storey, its 9 quantities": lambda: run_multi_contact(mass, K, C, Gm, fk, fs,
                                                                outputs=outs, **base),
        "3-storey, its 9 quantities by monitor rows": lambda: run_multi_contact(
            mass, K, C, Gm, fk, fs, outputs=outs, peak_method="monitor", **base),
        "1 quantity (the base displacement)": lambda: run_multi_contact(
            mass, K, C, Gm, fk, fs, outputs=one, **base),
        "no quantities": lambda: run_multi_contact(mass, K, C, Gm, fk, fs, **base),
        "no quantities, C = 0 (no damping integral)": lambda: run_multi_contact(
            mass, K, np.zeros_like(C), Gm, fk, fs, **base),
    }
    times = interleaved_times(calls, repeats)
    med = {k: statistics.median(v) for k, v in times.items()}
    iso = med["the isolator"]
    lines = ["", "Where the 3-storey run's time goes (interleaved, same process):", "",
             "| variant | median (ms) | / isolator |", "|---|---:|---:|"]
    lines += [f"| {k} | {1e3 * t:.2f} | {t / iso:.2f} |" for k, t in med.items()]
    return lines


def uniform(n):
    """n storeys of 2e5 kg, the stiffness giving a fixed-base period of 0.1 n s."""
    unit = (np.diag(np.concatenate((np.full(n - 1, 2.0), [1.0])))
            - np.diag(np.ones(n - 1), 1) - np.diag(np.ones(n - 1), -1))
    w2 = float(np.linalg.eigvalsh(unit)[0])
    k = 2.0e5 * (2 * math.pi / (0.1 * n)) ** 2 / w2
    return [2.0e5] * n, [k] * n


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=7)
    add_report_option(p)
    args = p.parse_args()
    rec = read_record("el_centro")
    masses, stiff = [2.0e5, 2.0e5, 1.5e5], [4.0e8, 3.5e8, 3.0e8]
    three = building_system(masses, stiff, 0.05)
    damped = building_system(masses, stiff, 0.05,
                             dampers=[(0, 1.5e5, 2e5), (1, 1e5, 1.2e5), (2, 5e4, 6e4)])
    calls = {
        "isolator (single block)": lambda: isolator_response(rec, T_B, MU, MU_S, ZETA_B),
        "3-storey, base only": building_call(rec, three),
        "3-storey, a damper per storey": building_call(rec, damped),
    }
    sizes = (1, 3, 10)
    for n in sizes:
        calls[f"n = {n}, uniform, base only"] = building_call(rec, building_system(
            *uniform(n), 0.02))
    runs = {name: f() for name, f in calls.items()}
    load0 = os.getloadavg()[0]
    times = interleaved_times(calls, args.repeats)
    load1 = os.getloadavg()[0]
    med = {k: statistics.median(v) for k, v in times.items()}
    iso = med["isolator (single block)"]
    lines = ["# The multi-contact engine: cost per run on El Centro", "",
             f"CPU: {cpu_name()}; one thread, thread CPU time, median of {args.repeats} "
             "interleaved rounds after warm-up (this one run); load average (1 min) "
             f"{load0:.1f} before, {load1:.1f} after.", "",
             "| case | median (ms) | / isolator | events | transitions | steps | "
             "by forms | us per step | rested |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for name, t in med.items():
        r = runs[name]
        if name.startswith("isolator"):
            n_ev = int(r.sizes.get("event", 0))
            lines.append(f"| {name} | {1e3 * t:.2f} | 1.00 | {n_ev} | - | {rec.npts} samples"
                         f" | - | {1e6 * t / rec.npts:.2f} per sample | yes |")
            continue
        lines.append(f"| {name} | {1e3 * t:.2f} | {t / iso:.2f} | {len(r.events)} | "
                     f"{r.n_transitions} | {r.n_steps} | {r.n_form_steps} | "
                     f"{1e6 * t / r.n_steps:.2f} | "
                     f"{'yes' if r.rested else 'no'} |")
    lines += ["", "Growth with n (base only, uniform storeys): "
              + ", ".join(f"n = {n}: {1e3 * med[f'n = {n}, uniform, base only']:.2f} ms"
                          for n in sizes)]
    t1, t10 = med["n = 1, uniform, base only"], med["n = 10, uniform, base only"]
    lines.append(f"; t(10) / t(1) = {t10 / t1:.1f} (quadratic in N = n + 1 would be "
                 f"{(11 / 2) ** 2:.1f}).")
    lines += split(rec, args.repeats)
    emit_report(lines, args.report)


if __name__ == "__main__":
    main()
