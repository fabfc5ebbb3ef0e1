from rsn.seeding import int_seed, rng


def test_same_keys_same_stream_and_different_keys_differ() -> None:
    assert (rng(1, "a", 2).random(5) == rng(1, "a", 2).random(5)).all()
    assert (rng(1, "a", 2).random(5) != rng(1, "a", 3).random(5)).all()
    assert (rng(1, "a").random(5) != rng(2, "a").random(5)).all()
    assert 0 <= int_seed(1, "x") < 2**31 - 1
