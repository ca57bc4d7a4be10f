"""The API's number checks (``beadpath.scalars``): plain Python values answered by their
exact type first, numpy scalars and subclasses as before, a bool never a number."""

from __future__ import annotations

import numpy as np
import pytest
from beadpath.scalars import is_flag, is_real, is_whole


class _Int(int):
    pass


class _Float(float):
    pass


@pytest.mark.parametrize(
    ("value", "whole", "real", "flag"),
    [
        (0, True, True, False),
        (-3, True, True, False),
        (2**70, True, True, False),
        (True, False, False, True),
        (False, False, False, True),
        (1.5, False, True, False),
        (float("nan"), False, True, False),
        (np.int64(3), True, True, False),
        (np.uint8(3), True, True, False),
        (np.float32(2), False, True, False),
        (np.bool_(True), False, False, True),
        (_Int(3), True, True, False),
        (_Float(2.0), False, True, False),
        ("1", False, False, False),
        (None, False, False, False),
        ([], False, False, False),
        (np.array(3), False, False, False),
    ],
)
def test_each_check_names_its_kinds_of_value(value, whole, real, flag):
    assert (is_whole(value), is_real(value), is_flag(value)) == (whole, real, flag)
