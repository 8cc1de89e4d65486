"""The relabelling rules of ``classify_dataset`` on constructed Poincare records.

Each record is built with a known structure, so its label follows from the rules the
module documents, not from the classifier: a period-2 and a period-1 orbit (their
stick phases and reversals per period counted from the construction), a golden-ratio
rotation (no period: its label from the stored label, else the stored exponent --
chaotic above ``lyap_tol``, quasi-periodic for a non-negative exponent within it,
undetermined for a negative one -- else undetermined), a record recurring at 4 while
the dataset stores period 2 (the stored period kept, counts per stored period), and
a record recurring only at 20 of its 40 samples (its second half cannot confirm it:
not converged).
"""

import math

import numpy as np
import xarray as xr

import stickslip
from stickslip.analysis.classification import DEFAULTS, RESPONSE_CODES as RC

N = 40
K = np.arange(N)
GOLD = (math.sqrt(5) - 1) / 2


def _records():
    rot = (np.cos(2 * math.pi * GOLD * K), np.sin(2 * math.pi * GOLD * K), 0, 2)
    rows = [
        (np.where(K % 2, 0.5, -0.3), np.where(K % 2, 0.1, 0.2), 1, 0),  # p 2, 1 stick each
        rot, rot, rot,                                                   # no period
        (0.7, 0.02, 0, 2),                                               # p 1 sliding, RR
        (np.choose(K % 4, [0.5, -0.3, 0.6, -0.3]), np.choose(K % 4, [0.1, 0.2, 0.1, 0.2]),
         1, 0),                                                          # p 4 in the record
        (np.cos(2 * math.pi * GOLD * (K % 20)), np.sin(2 * math.pi * GOLD * (K % 20)), 1, 1),
    ]
    cols = [np.stack([np.broadcast_to(np.asarray(r[i], float), (N,)) for r in rows])
            for i in range(4)]
    n = len(rows)
    return xr.Dataset({"poincare_x": (("point", "record"), cols[0]),
                       "poincare_v": (("point", "record"), cols[1]),
                       "poincare_stick_starts": (("point", "record"), cols[2]),
                       "poincare_reversals": (("point", "record"), cols[3]),
                       "status": ("point", np.zeros(n, np.int8))},
                      coords={"Omega": ("point", np.full(n, 0.5))})


def _labels(ds):
    lab = stickslip.classify_dataset(ds, p_max=32).compute()
    return {v: lab[v].values.tolist() for v in lab.data_vars}


SS, SL, QP, CH, UN = RC["stick-slip"], RC["slide"], RC["quasi-periodic"], RC["chaotic"], \
    RC["undetermined"]


def test_from_the_record_alone():
    got = _labels(_records())
    assert got["response"] == [SS, UN, UN, UN, SL, SS, SS]
    assert got["period"] == [2, 0, 0, 0, 1, 4, 20]
    assert got["n_stick_per_period"] == [2, 0, 0, 0, 0, 4, 20]
    assert got["n_reversals_per_period"] == [0, 0, 0, 0, 2, 0, 20]
    assert got["aperiodic"] == [0, 1, 1, 1, 0, 0, 0]
    assert got["converged"] == [1, 0, 0, 0, 1, 1, 0]  # p 20: the second half cannot show it
    assert got["label_source"] == [0, 3, 3, 3, 0, 0, 0]


def test_the_stored_exponent_decides_where_the_record_shows_no_period():
    tol = DEFAULTS["lyap_tol"]
    lyap = [np.nan, 0.0, 10 * tol, -0.1, np.nan, np.nan, np.nan]
    got = _labels(_records().assign(lyapunov=("point", lyap)))
    assert got["response"] == [SS, QP, CH, UN, SL, SS, SS]
    assert got["label_source"] == [0, 2, 2, 3, 0, 0, 0]
    # just within the tolerance: still quasi-periodic
    lyap[2] = 0.5 * tol
    assert _labels(_records().assign(lyapunov=("point", lyap)))["response"][2] == QP


def test_the_stored_label_stands_and_a_stored_period_dividing_the_records_is_kept():
    stored = {"response": ("point", np.array([SS, CH, CH, CH, SL, SS, SS], np.int8)),
              "period": ("point", np.array([2, 0, 0, 0, 1, 2, 20], np.int32))}
    got = _labels(_records().assign(**stored))
    assert got["response"] == [SS, CH, CH, CH, SL, SS, SS]
    assert got["period"] == [2, 0, 0, 0, 1, 2, 20]
    # the period-4 record of a stored period-2 orbit: 2 stick phases per stored period
    assert got["n_stick_per_period"] == [2, 0, 0, 0, 0, 2, 20]
    assert got["n_reversals_per_period"] == [0, 0, 0, 0, 2, 0, 20]
    assert got["label_source"] == [0, 1, 1, 1, 0, 1, 0]
