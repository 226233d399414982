"""The sequences through the module: the CLI's values bit for bit, random access, classes."""

import numpy as np
import pytest

import pmjtrace

NAMES = [name for name, _ in pmjtrace.sequences()]


def cli_points(cli, name, count, seed, patterns, dimension, with_classes=False):
    """`pmjtrace points` parsed: a (patterns, count, 2) float32 array (and the classes)."""
    text = cli("points", "--sequence", name, "--count", count, "--seed", seed, "--patterns", patterns,
               "--dimension", dimension, *(["--classes"] if with_classes else []))
    rows = np.array([line.split() for line in text.splitlines() if line], dtype=np.float64)
    rows = rows.reshape(patterns, count, -1)
    # %.17g of a float32 read as a double converts back to the same float32.
    return rows[..., :2].astype(np.float32), rows[..., 2].astype(np.int8) if with_classes else None


def test_every_sequence_is_listed_with_a_summary(cli):
    assert len(NAMES) == 12
    assert all(summary for _, summary in pmjtrace.sequences())
    assert "pmj02" in NAMES and "pmj02bn" in NAMES


@pytest.mark.parametrize("name", NAMES)
def test_points_and_classes_equal_the_command_lines(cli, name):
    for seed, dimension in [(1, 0), (7, 3)]:
        expected, expected_classes = cli_points(cli, name, 200, seed, 3, dimension, with_classes=True)
        for domain in range(3):
            xy = pmjtrace.points(name, 200, seed=seed, domain=domain, dimension=dimension)
            assert xy.dtype == np.float32 and xy.shape == (200, 2)
            assert np.array_equal(xy, expected[domain]), (name, seed, dimension, domain)
            c = pmjtrace.classes(name, 200, seed=seed, domain=domain, dimension=dimension)
            assert c.dtype == np.int8 and np.array_equal(c, expected_classes[domain])


@pytest.mark.parametrize("name", NAMES)
def test_sample_at_any_indices_equals_points_there(name):
    rng = np.random.default_rng(5)
    everything = pmjtrace.points(name, 4096, seed=3, domain=11, dimension=2)
    for dtype in (np.int64, np.uint32, np.int32, np.uint16):
        indices = rng.integers(0, 4096, size=(7, 33)).astype(dtype)
        got = pmjtrace.sample(name, 3, 11, 2, indices)
        assert got.shape == (7, 33, 2) and got.dtype == np.float32
        assert np.array_equal(got, everything[indices.astype(np.int64)])
    # Any start, and non-contiguous index arrays.
    assert np.array_equal(pmjtrace.points(name, 100, seed=3, domain=11, dimension=2, start=1000),
                          everything[1000:1100])
    strided = np.arange(4096, dtype=np.int64)[::-3]
    assert np.array_equal(pmjtrace.sample(name, 3, 11, 2, strided), everything[strided])
    assert pmjtrace.sample(name, 3, 11, 2, np.zeros(0, dtype=np.int64)).shape == (0, 2)
    # Indices up to 2^32 - 1.
    top = pmjtrace.sample(name, 3, 11, 2, [2**32 - 1])
    assert np.array_equal(top[0], pmjtrace.points(name, 1, seed=3, domain=11, dimension=2, start=2**32 - 1)[0])


def test_seeds_up_to_2_to_the_64_equal_the_command_lines(cli):
    seed = 2**64 - 1
    expected, _ = cli_points(cli, "sobol-owen", 16, seed, 1, 0)
    assert np.array_equal(pmjtrace.points("sobol-owen", 16, seed=seed), expected[0])


def test_threads_drawing_at_once_get_what_one_gets():
    """sample() runs without the GIL, so threads draw at once; each gets the same values."""
    import threading
    indices = np.arange(1 << 16, dtype=np.uint32)
    expected = pmjtrace.sample("pmj02", 1, 0, 0, indices)
    results = [None] * 4

    def draw(k):
        results[k] = pmjtrace.sample("pmj02", 1, 0, 0, indices)

    threads = [threading.Thread(target=draw, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(np.array_equal(r, expected) for r in results)
