"""The claims ledger as text: a markdown table, CSV files of the claims and of the
boundaries (from the ledger dataset of :func:`stickslip.paper.claims.compute_ledger`)."""

from __future__ import annotations

import numpy as np

__all__ = ["ledger_table", "ledger_csv", "boundary_csv", "write_ledger_tables"]


def _verdict_names(ds):
    """Verdict code -> name, read from the dataset's own CF flags."""
    return dict(zip(ds["verdict"].attrs["flag_values"].tolist(),
                    ds["verdict"].attrs["flag_meanings"].split()))


def ledger_table(ds):
    """Markdown table of the ledger: claim, section, verdict, evidence, figure, test.

    Raises
    ------
    KeyError
        If ``ds`` is not a ledger dataset (see :func:`compute_ledger`).
    """
    verdicts = _verdict_names(ds)
    lines = ["| claim | Sec. | statement | verdict | evidence (computed) | figure | test |",
             "|---|---|---|---|---|---|---|"]
    for i, c in enumerate(ds["claim_id"].values):
        row = [str(c), str(ds["section"].values[i]), str(ds["statement"].values[i]),
               verdicts[int(ds["verdict"].values[i])].replace("_", " "),
               str(ds["evidence"].values[i]), str(ds["figure"].values[i]),
               f"`{ds['test'].values[i]}`"]
        lines.append("| " + " | ".join(r.replace("|", "\\|") for r in row) + " |")
    return "\n".join(lines) + "\n"


def write_ledger_tables(ds, out_dir):
    """Write ``claims.csv``, ``claims.md`` (the markdown table) and ``claims_boundaries.csv``
    (:func:`boundary_csv`) into ``out_dir``, atomically.

    Returns the three paths.

    Raises
    ------
    OSError
        If ``out_dir`` cannot be created or written.
    """
    import os
    from pathlib import Path

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in (("claims.csv", ledger_csv(ds)), ("claims.md", ledger_table(ds)),
                       ("claims_boundaries.csv", boundary_csv(ds))):
        path = out / name
        tmp = out / f".{name}.tmp"
        tmp.write_text(text)
        os.replace(tmp, path)
        paths.append(path)
    return paths


def boundary_csv(ds):
    """CSV of the Figs. 7-8 comparison: each analytic boundary at a = 10 and the nearest
    simulated change of response type (eta, condition, Omega, nearest, change, distance).

    Raises
    ------
    KeyError
        If ``ds`` is not a ledger dataset (see :func:`compute_ledger`).
    """
    import csv
    import io as _io

    from stickslip.analysis.classification import RESPONSES

    buf = _io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["eta", "condition", "Omega_boundary", "Omega_nearest_transition",
                "transition", "distance"])
    te = ds["transition_eta"].values
    tw = ds["transition_Omega"].values
    for e, cond, om in zip(ds["boundary_eta"].values, ds["boundary_condition"].values,
                           ds["boundary_Omega"].values):
        m = np.flatnonzero(np.isclose(te, e))
        if m.size:
            k = m[np.argmin(np.abs(tw[m] - om))]
            change = (f"{RESPONSES[int(ds['transition_before'].values[k])]} -> "
                      f"{RESPONSES[int(ds['transition_after'].values[k])]}")
            w.writerow([f"{e:.6g}", str(cond), f"{om:.6f}", f"{tw[k]:.6f}", change,
                        f"{abs(tw[k] - om):.6f}"])
        else:
            w.writerow([f"{e:.6g}", str(cond), f"{om:.6f}", "", "", ""])
    return buf.getvalue()


def ledger_csv(ds):
    """CSV of the ledger, one row per evidence value: claim, section, verdict, quantity, value.

    Raises
    ------
    KeyError
        If ``ds`` is not a ledger dataset (see :func:`compute_ledger`).
    """
    import csv
    import io as _io

    verdicts = _verdict_names(ds)
    per_claim = {str(c): (str(ds["section"].values[i]), verdicts[int(ds["verdict"].values[i])])
                 for i, c in enumerate(ds["claim_id"].values)}
    buf = _io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["claim", "section", "verdict", "quantity", "value"])
    for c, q, v in zip(ds["evidence_claim"].values, ds["evidence_quantity"].values,
                       ds["evidence_value"].values):
        sec, ver = per_claim[str(c)]
        w.writerow([str(c), sec, ver, str(q), repr(float(v))])
    return buf.getvalue()
