"""The Python module's graph(format="btcpp") is `precon graph --format btcpp`,
byte for byte, through the one choice of formats both use
(src/present/graph_formats.hpp)."""

import pytest

import precon
from conftest import THESIS


@pytest.mark.parametrize("path", THESIS, ids=[p.stem for p in THESIS])
def test_btcpp_tree_is_the_cli_tree(path, cli):
    model = precon.load(str(path))
    assert model.graph(format="btcpp") == cli("graph", str(path), "--format", "btcpp")
    assert model.graph(format="btcpp", confidence="0.01") == \
        cli("graph", str(path), "--format", "btcpp", "--confidence", "0.01")


def test_btcpp_of_one_behavior_is_refused():
    model = precon.load(str(next(p for p in THESIS if p.stem == "sim-3")))
    with pytest.raises(precon.InputError, match="btcpp"):
        model.graph(format="btcpp", behavior="F")


def test_an_unknown_format_names_btcpp_among_the_choices():
    model = precon.load(str(THESIS[0]))
    with pytest.raises(precon.InputError, match="btcpp"):
        model.graph(format="xml")
