"""Decision tables: malformed polygons and an empty ``table:`` path are refused as bad input (issue 28, item 19)."""

import io
import json

import pytest

from model.algorithms.registry import get_algorithm
from model.algorithms.table import TABLE_FORMAT, table_from_json, tabulate
from model.errors import InputError
from verify.cli import main


def _table(polygon, ticks=16, n=4):
    return {"format": TABLE_FORMAT, "ticks": ticks, "n": n,
            "entries": [{"view": [0, 1, 2, 3], "target": 5, "direction": 1, "polygon": polygon}]}


@pytest.mark.parametrize("polygon", [[1, 2, 3], [1, 5, 9], [1, 5, 9, 13, 17], [1, 2, 9, 13], [0, 4, 8, 16], [-4, 0, 4, 8], []])
def test_a_polygon_that_is_no_regular_n_gon_is_refused(polygon):
    with pytest.raises(InputError, match="entry 0: the polygon .* is not a regular 4-gon on 16 ticks"):
        table_from_json(_table(polygon), "t.json")


@pytest.mark.parametrize("polygon", [[1, 5, 9, 13], [13, 9, 5, 1], [0, 4, 8, 12]])
def test_a_regular_polygon_is_accepted_in_any_order(polygon):
    table = table_from_json(_table(polygon), "t.json")
    assert table.entries[0][1].polygon == tuple(sorted(polygon))


def test_a_grid_without_regular_polygons_is_refused():
    with pytest.raises(InputError, match="n = 4 does not divide ticks = 18"):
        table_from_json(_table([0, 4, 8, 12], ticks=18), "t.json")


def test_every_tabulated_algorithm_reads_back():
    for name in ("paper", "repaired"):
        t = tabulate(get_algorithm(name).decide_circle, 4, 16)
        assert table_from_json(json.loads(json.dumps(t.to_json()))) == t


@pytest.mark.parametrize("name, words", [("table:", "'table:' needs a file: table:FILE"),
                                          ("table:.", ". is a directory, not a decision table file")])
def test_an_empty_or_directory_table_path_is_one_line_of_bad_input(name, words):
    out, err = io.StringIO(), io.StringIO()
    code = main(["explore", "--ticks", "16", "0,1,3,5", "--algorithm", name], out, err)
    assert code == 2 and words in err.getvalue() and len(err.getvalue().strip().splitlines()) == 1
    assert "Traceback" not in err.getvalue()
