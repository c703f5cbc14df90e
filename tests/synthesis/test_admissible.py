"""Per-input bounds of a halfspace cut of the input box, against brute-force sampling."""

import numpy as np
import pytest

from pyspect_compiler.backends.policy import Admissible, halfspace_bounds


def _sampled(normal, offset, lo, hi):
    axes = [np.linspace(a, b, 201) for a, b in zip(lo, hi, strict=True)]
    pts = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(lo))
    ok = pts[pts @ np.asarray(normal) <= offset]
    return ok.min(0), ok.max(0)


@pytest.mark.parametrize("normal, offset", [((1.0, 0.0), 0.5), ((-2.0, 1.0), -0.5),
                                            ((1.0, 1.0), 0.0), ((0.5, -1.0), 1.2)])
def test_bounds_match_sampling(normal, offset):
    lo, hi = np.array([-1.0, -1.0]), np.array([1.0, 1.0])
    got_lo, got_hi = halfspace_bounds(np.array(normal), offset, lo, hi)
    want_lo, want_hi = _sampled(normal, offset, lo, hi)
    np.testing.assert_allclose(got_lo, want_lo, atol=0.011)
    np.testing.assert_allclose(got_hi, want_hi, atol=0.011)


def test_empty_cut_reports_empty():
    lo, hi = halfspace_bounds(np.array([1.0, 1.0]), -3.0, -np.ones(2), np.ones(2))
    adm = Admissible(("a", "b"), lo, hi)
    assert adm.empty and np.all(lo > hi)


def test_whole_box_when_the_cut_misses_it():
    lo, hi = halfspace_bounds(np.array([1.0, -1.0]), 5.0, -np.ones(2), np.ones(2))
    np.testing.assert_array_equal(lo, -np.ones(2))
    np.testing.assert_array_equal(hi, np.ones(2))
