"""help(Classification) documents every field; the labels' definitions say what the code does;
a forcing with no common period of at most 64 base periods says so."""

import dataclasses
import math
import pydoc
import re

import numpy as np
import pytest

from stickslip import Classification, System, classify
from stickslip.analysis import classification as cl
from stickslip.model.system import COMMON_PERIOD_MAX


def _documented_fields(doc):
    """Names listed in the numpydoc Attributes section (``a, Omega, eta : float`` too)."""
    section = doc.split("Attributes\n    ----------\n", 1)[1]
    names = set()
    for line in section.splitlines():
        m = re.match(r"^    ([A-Za-z_][\w, ]*) : ", line)
        if m:
            names.update(n.strip() for n in m.group(1).split(","))
    return names


def test_help_documents_every_field():
    text = pydoc.render_doc(Classification, renderer=pydoc.plaintext)
    fields = {f.name for f in dataclasses.fields(Classification)}
    assert _documented_fields(Classification.__doc__) == fields
    assert "0 means not periodic" in text and "NaN when not periodic" in text
    for code in cl.SETTLED_BY.values():
        assert code in Classification.__doc__ or code == "recurrence"


def test_each_response_label_is_defined_in_the_docs():
    labels = re.findall(r"^``([a-z-]+)``", cl.__doc__, flags=re.MULTILINE)
    assert labels == list(cl.RESPONSES.values())


def test_multipliers_nan_and_period_0_for_a_chaotic_point():
    """The documented meaning, on the paper's chaotic point (Fig. 9: a = 10, Omega = 0.118)."""
    c = classify(10.0, 0.118, 1 / 3, n_transient=100, n_record=100, max_periods=400)
    assert c.response == "chaotic" and c.period == 0 and c.lyapunov > 0.02
    assert np.all(np.isnan(c.multipliers)) and c.n_stick_per_period == 0
    assert c.forcing_period == 1


@pytest.mark.parametrize("ratio,q", [(1.0, 1), (1.5, 2), (17 / 12, 12), (65 / 64, 64),
                                     (68 / 67, 0), (math.sqrt(2), 0)])
def test_forcing_period_names_the_common_period_or_0_above_64(ratio, q):
    s = System(2.0, 0.6, 0.5, zeta=0.05, a_A=1.0, Omega_A=0.6 * ratio)
    assert s.common_period == q
    # 0 exactly where no q <= COMMON_PERIOD_MAX gives Omega_A/Omega = p/q
    best = min(abs(ratio - round(ratio * d) / d) for d in range(1, COMMON_PERIOD_MAX + 1))
    assert (q == 0) == (best > 1e-12 * ratio)


def test_incommensurate_stable_response_is_labelled_as_documented():
    """A stable response to two incommensurate frequencies: quasi-periodic with lambda < 0,
    not periodic, unconfirmed (one record, no map), forcing_period 0."""
    s = System(2.0, 0.6, 0.5, a_A=1.0, Omega_A=0.6 * math.sqrt(2))
    c = classify(s, n_transient=100, n_record=100)
    assert c.forcing_period == 0 and c.period == 0
    assert c.response == "quasi-periodic" and c.lyapunov < -0.02
    assert not c.converged and c.settled_by == "unsettled"
    assert np.all(np.isnan(c.multipliers))
    # only one record: the first run, nothing more
    assert c.periods_simulated == 200
