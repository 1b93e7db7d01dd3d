"""worksplit: which file a --jobs worker takes next (its own run of neighbours first, then another's back)."""
import random

import pytest

from cg2glsl import worksplit


@pytest.mark.parametrize("items,workers", [(0, 1), (1, 2), (5, 2), (7, 3), (121, 2), (10, 4), (3, 8)])
def test_every_file_is_handed_out_once_whatever_order_the_workers_ask_in(items, workers):
    rng = random.Random(items * 31 + workers)
    bounds = worksplit.split(items, workers)
    taken = []
    while True:
        idx = worksplit.take(bounds, rng.randrange(workers))
        if idx is None:
            break
        taken.append(idx)
    assert sorted(taken) == list(range(items))
    assert all(worksplit.take(bounds, w) is None for w in range(workers))


def test_runs_are_contiguous_and_near_equal():
    assert worksplit.split(10, 3) == [0, 3, 3, 6, 6, 10]
    assert worksplit.split(4, 1) == [0, 4]


def test_a_worker_takes_its_own_run_in_order_then_the_last_of_the_longest_run_left():
    bounds = worksplit.split(12, 3)                 # runs [0,4) [4,8) [8,12)
    assert [worksplit.take(bounds, 0) for _ in range(4)] == [0, 1, 2, 3]
    assert worksplit.take(bounds, 2) == 8           # worker 2 starts its own run
    assert worksplit.take(bounds, 0) == 7           # worker 0's is done: the back of the longest (worker 1's)
    assert worksplit.take(bounds, 1) == 4           # worker 1 still takes its own from the front
    assert worksplit.take(bounds, 0) == 11          # now worker 2's run is the longest (9..11)


def test_a_worker_numbered_past_the_runs_shares_one():
    bounds = worksplit.split(4, 2)
    assert worksplit.take(bounds, 3) == 2           # a replacement worker: 3 % 2 -> run 1
