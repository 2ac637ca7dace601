"""Typed rows (ujoint/rows.py): read by attribute and as a mapping, saved and loaded back
inside their result, refused with the field named; the one "no value"."""

import json

import numpy as np
import pytest

from ujoint.errors import InputError
from ujoint.results import MultiplierResult, ZonesResult
from ujoint.rows import NO_VALUE, ZoneInterval, value


def _zones():
    iv = ZoneInterval(nu_lo=0.06, nu_hi=0.07, width_rpm=27.0, label="I: nu1/1",
                      kind="principal", modes=(1,), order=1, coincident=(("principal", (1,), 1),))
    return ZonesResult(case="c", model="m", gamma=1e-3, nu_range=(0.05, 0.08), scan_step=1e-4,
                       intervals=[iv])


def test_a_row_reads_as_a_mapping_and_by_attribute():
    iv = _zones().intervals[0]
    assert iv["nu_lo"] == iv.nu_lo == 0.06 and iv.centre == pytest.approx(0.065)
    assert {**iv}["label"] == "I: nu1/1" and iv.get("paper_name") is None
    assert iv.contains(0.0701, tol=2e-4) and not iv.contains(0.0701)
    assert iv.replace(paper_name="I").paper_name == "I" and iv.paper_name is None


def test_rows_round_trip_inside_their_result(tmp_path):
    z = _zones()
    back = ZonesResult.from_dict(json.loads(json.dumps(z.to_dict())))
    assert back.intervals == z.intervals and isinstance(back.intervals[0], ZoneInterval)
    z.save(tmp_path / "z.npz")
    assert ZonesResult.load(tmp_path / "z.npz").intervals == z.intervals


def test_a_bad_row_names_the_field():
    with pytest.raises(InputError, match="intervals\\[0\\]: unknown field 'nu_low'"):
        ZonesResult(case="c", model="m", gamma=0.0, nu_range=(0.0, 1.0), scan_step=0.1,
                    intervals=[{"nu_low": 0.1, "nu_hi": 0.2, "width_rpm": 1.0, "label": "x"}])
    with pytest.raises(InputError, match="lacks field 'label'"):
        ZoneInterval.from_mapping({"nu_lo": 0.1, "nu_hi": 0.2, "width_rpm": 1.0})


def test_no_value_is_none():
    assert value(float("nan")) is NO_VALUE is None and value(float("inf")) is None
    assert value(np.float64(2.5)) == 2.5
    r = MultiplierResult(case="c", model="m", nu=0.1, gamma=0.0, multipliers=np.array([0.9 + 0j]),
                         growth_per_second=np.array([-0.1]),
                         growth_per_revolution=np.array([-0.2]), mode_index=np.array([0]),
                         mode_nu_n=np.array([0.1]), mode_share=np.array([1.0]),
                         error_estimate=0.0, liouville_error=0.0, settings={})
    assert r.of_mode(0) == -0.1 and r.of_mode(1) is None
    assert r.of_pair(0) == -0.1 and r.of_pair(3) is None
