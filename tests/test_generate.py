"""Obstacle generators: determinism, keep-out, lattice shapes, errors."""

from __future__ import annotations

import numpy as np
import pytest
from beadpath import generate
from beadpath.errors import InvalidInputError


def test_random_is_documented_default_rng_stream():
    c = generate.random_circles(50, 800, 600, seed=42, radius=3)
    rng = np.random.default_rng(42)
    x = rng.uniform(0, 800, 50)
    y = rng.uniform(0, 600, 50)
    assert np.array_equal(c, np.column_stack([x, y, np.full(50, 3.0)]))


def test_random_same_seed_same_bytes():
    a = generate.random_circles(256, 800, 800, seed=1)
    b = generate.random_circles(256, 800, 800, seed=1)
    assert a.tobytes() == b.tobytes()
    assert a.tobytes() != generate.random_circles(256, 800, 800, seed=2).tobytes()
    assert ((a[:, :2] >= 0) & (a[:, :2] <= 800)).all()


def test_keep_out_is_respected_and_deterministic():
    verts = [(100, 100), (700, 700)]
    a = generate.random_circles(300, 800, 800, seed=3, radius=5, keep_out=60, vertices=verts)
    d = np.hypot(a[:, None, 0] - np.array(verts)[None, :, 0], a[:, None, 1] - np.array(verts)[None, :, 1])
    assert (d - 5 >= 60).all()
    b = generate.random_circles(300, 800, 800, seed=3, radius=5, keep_out=60, vertices=verts)
    assert a.tobytes() == b.tobytes()
    # Without keep-out some centres of the same seed fall inside the zones (so the option did work).
    raw = generate.random_circles(300, 800, 800, seed=3, radius=5)
    assert not np.array_equal(raw, a)


def test_keep_out_impossible_is_a_clear_error():
    with pytest.raises(InvalidInputError, match="keep_out"):
        generate.random_circles(10, 100, 100, seed=0, keep_out=500, vertices=[(50, 50)])
    with pytest.raises(InvalidInputError, match="vertices"):
        generate.random_circles(10, 100, 100, seed=0, keep_out=5)


@pytest.mark.parametrize(
    ("count", "shape"), [(1, (1, 1)), (64, (8, 8)), (128, (8, 16)), (12, (3, 4)), (7, (3, 3)), (13, (4, 4))]
)
def test_most_square_lattice(count, shape):
    assert generate.most_square_lattice(count) == shape


def test_periodic_rows_cols_cell_centred():
    c = generate.periodic_circles(800, 600, rows=3, cols=4, radius=2)
    assert c.shape == (12, 3)
    assert sorted(set(c[:, 0])) == [100, 300, 500, 700]
    assert sorted(set(c[:, 1])) == [100, 300, 500]
    assert (c[:, 2] == 2).all()


def test_periodic_count_and_prime_truncation():
    c = generate.periodic_circles(800, 800, count=128)
    assert c.shape == (128, 3)
    assert len(set(c[:, 0])) == 16 and len(set(c[:, 1])) == 8
    p = generate.periodic_circles(800, 800, count=13)
    assert p.shape == (13, 3)
    assert len(set(p[:, 0])) == 4  # a 4 x 4 lattice truncated to 13


def test_periodic_spacing_and_offset():
    c = generate.periodic_circles(1000, 500, spacing=200, offset=(5, -5))
    assert c.shape == (10, 3)
    xs = sorted(set(c[:, 0]))
    assert np.allclose(np.diff(xs), 200)
    assert xs[0] == pytest.approx(100 + 5)
    assert sorted(set(c[:, 1]))[0] == pytest.approx(50 + 100 - 5)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"rows": 2}, "cols"),
        ({"count": 4, "spacing": 10}, "lattice"),
        ({}, "lattice"),
        ({"rows": 0, "cols": 2}, "rows"),
        ({"count": -1}, "count"),
        ({"spacing": 0}, "spacing"),
        ({"spacing": 5000}, "spacing"),
        ({"count": 4, "offset": (float("nan"), 0)}, "offset"),
        ({"count": 4, "radius": -1}, "radius"),
    ],
)
def test_periodic_errors_name_the_field(kwargs, field):
    with pytest.raises(InvalidInputError, match=field):
        generate.periodic_circles(800, 800, **kwargs)


@pytest.mark.parametrize(
    ("args", "field"),
    [
        ((-1, 800, 800, 0), "count"),
        ((5, 0, 800, 0), "width"),
        ((5, 800, float("inf"), 0), "height"),
        ((5, 800, 800, -2), "seed"),
    ],
)
def test_random_errors_name_the_field(args, field):
    with pytest.raises(InvalidInputError, match=field):
        generate.random_circles(*args)
