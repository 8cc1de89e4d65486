"""Every response label the classifiers give has its own colour, the same in every figure."""

from stickslip.analysis.classification import RESPONSES
from stickslip.paper import beyond
from stickslip.paper.plotting import RESPONSE_COLOURS


def test_every_response_label_has_a_colour():
    missing = [label for label in RESPONSES.values() if label not in RESPONSE_COLOURS]
    assert not missing, f"no colour for {missing}: drawn black"


def test_the_colours_are_distinct():
    colours = [RESPONSE_COLOURS[label] for label in RESPONSES.values()]
    assert len(set(colours)) == len(colours)


def test_the_viscous_maps_use_the_shared_colours_in_code_order():
    cmap, norm = beyond._response_cmap()
    assert cmap.N == len(RESPONSES)
    for code, label in RESPONSES.items():
        r, g, b, _ = cmap(norm(code))
        hexed = "#{:02x}{:02x}{:02x}".format(round(r * 255), round(g * 255), round(b * 255))
        assert hexed == RESPONSE_COLOURS[label].lower()
