"""The sensing bench's errors: known offsets, the headline's tilt range, bad files."""

import numpy as np
import pytest
from trace_factory import sensing_bench

from rsn.grasp.analysis.sensing_errors import read_sensing_bench, sensing_errors


def test_a_constant_offset_is_the_error_and_the_correlation_is_one():
    headline, per_surface = sensing_errors(sensing_bench(1.0), max_tilt_deg=20)
    assert headline["probes"] == 2 * 5 * 8
    assert headline["tilt_error_median_deg"] == pytest.approx(1.0)
    assert headline["tilt_error_p90_deg"] == pytest.approx(1.0)
    assert headline["tilt_correlation"] == pytest.approx(1.0)
    assert headline["tilt_error_median_deg_all"] == pytest.approx(1.0)
    assert set(per_surface) == {"plate", "scalpel"} and per_surface["plate"]["probes"] == 40
    wider, _ = sensing_errors(sensing_bench(1.0), max_tilt_deg=30)
    assert wider["tilt_error_p90_deg"] > 1.0 and wider["tilt_correlation"] < 1.0


def test_an_estimate_that_ignores_tilt_has_no_correlation():
    bench = sensing_bench().assign(estimated_tilt_deg=10.0)
    headline, _ = sensing_errors(bench, max_tilt_deg=20)
    assert headline["tilt_correlation"] is None
    assert headline["tilt_error_median_deg"] == pytest.approx(5.0)


def test_bench_file_errors_name_the_file(tmp_path):
    path = tmp_path / "sensing_bench.csv"
    with pytest.raises(ValueError, match="sensing bench missing"):
        read_sensing_bench(path)
    sensing_bench().drop(columns="azimuth_deg").to_csv(path, index=False)
    with pytest.raises(ValueError, match=r"lacks column\(s\) \['azimuth_deg'\]"):
        read_sensing_bench(path)
    bench = sensing_bench()
    bench.loc[3, "estimated_tilt_deg"] = np.nan
    bench.to_csv(path, index=False)
    with pytest.raises(ValueError, match=f"{path}: column 'estimated_tilt_deg' has missing"):
        read_sensing_bench(path)
    sensing_bench().to_csv(path, index=False)
    assert len(read_sensing_bench(path)) == 2 * 7 * 8
