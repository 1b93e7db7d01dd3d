"""worksplit: which file a --jobs worker takes next (its own run of neighbours first, then another's back)."""
import os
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


# ---- plan: files that share headers together, the costliest first ------------------------------------

def _plan_ok(order, bounds, n):
    assert sorted(order) == list(range(n))
    assert bounds[0] == 0 and bounds[-1] == n
    assert all(bounds[2 * k + 1] == bounds[2 * k + 2] for k in range(len(bounds) // 2 - 1))


def test_plan_keeps_the_files_of_one_header_with_one_worker(tmp_path):
    for d in ("x", "y"):
        (tmp_path / d).mkdir()
        (tmp_path / d / "common.h").write_text(f"float {d}_f(float v) {{ return v; }}\n" * 300)
        for k in range(3):
            (tmp_path / d / f"{k}.cg").write_text('#include "common.h"\nfloat4 main() : COLOR { return 1; }\n')
    items = [(str(tmp_path / d / f"{k}.cg"), ()) for k in range(3) for d in ("x", "y")]   # given interleaved
    order, bounds = worksplit.plan(items, 2)
    _plan_ok(order, bounds, len(items))
    runs = [[os.path.relpath(items[i][0], tmp_path) for i in order[bounds[2 * k]:bounds[2 * k + 1]]] for k in range(2)]
    assert runs == [["x/0.cg", "x/1.cg", "x/2.cg"], ["y/0.cg", "y/1.cg", "y/2.cg"]]


def test_plan_puts_header_less_files_last_and_balances_the_runs(tmp_path):
    (tmp_path / "inc").mkdir()
    (tmp_path / "inc/big.h").write_text("// a long header\n" * 4000)
    (tmp_path / "heavy.cg").write_text('#include <big.h>\nfloat4 main() : COLOR { return 1; }\n')
    for k in range(6):
        (tmp_path / f"a{k}.cg").write_text("float4 main() : COLOR { return 1; }\n")
    items = [(str(p), [str(tmp_path / "inc")]) for p in sorted(tmp_path.glob("*.cg"))]
    order, bounds = worksplit.plan(items, 2)
    _plan_ok(order, bounds, len(items))
    heavy = next(i for i, (p, _) in enumerate(items) if p.endswith("heavy.cg"))
    assert bounds == [0, 1, 1, 7] and order[0] == heavy       # heavy.cg alone; the six small ones beside it
    # an angled include searches only -I folders: without one, heavy.cg is as cheap as the others
    order, bounds = worksplit.plan([(p, ()) for p, _ in items], 2)
    assert abs((bounds[1] - bounds[0]) - (bounds[3] - bounds[2])) <= 1


def test_plan_cuts_between_files_that_share_no_header(tmp_path):
    """Equal halves would cut the three files of a.h; they stay together, the big header-less file apart."""
    (tmp_path / "a.h").write_text("// a\n" * 20000)
    names = ["1.cg", "2.cg", "3.cg", "4.cg"]
    for n in names[:3]:
        (tmp_path / n).write_text('#include "a.h"\nfloat4 main() : COLOR { return 1; }\n')
    (tmp_path / "4.cg").write_text("// b\n" * 30000 + "float4 main() : COLOR { return 1; }\n")
    items = [(str(tmp_path / n), ()) for n in names]
    order, bounds = worksplit.plan(items, 2)
    assert bounds == [0, 3, 3, 4] and order == [0, 1, 2, 3]


def test_plan_follows_nested_includes_and_ignores_commented_ones(tmp_path):
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib/deep.h").write_text("// x\n" * 20000)
    (tmp_path / "lib/top.h").write_text('#include "deep.h"\n')
    (tmp_path / "nested.cg").write_text('  #  include "lib/top.h"\nfloat4 main() : COLOR { return 1; }\n')
    (tmp_path / "commented.cg").write_text('//#include "lib/deep.h"\n/* x */ #include "lib/deep.h"\n'
                                           'float4 main() : COLOR { return 1; }\n')
    scan = worksplit._Scanner()
    assert set(scan.headers(str(tmp_path / "nested.cg"), ())) == {str(tmp_path / "lib/top.h"),
                                                                  str(tmp_path / "lib/deep.h")}
    assert scan.headers(str(tmp_path / "commented.cg"), ()) == {}


def test_plan_never_reads_stdin_a_fifo_or_a_missing_file(tmp_path):
    import threading
    fifo = tmp_path / "stuck.cg"
    os.mkfifo(fifo)
    (tmp_path / "ok.cg").write_text("float4 main() : COLOR { return 1; }\n")
    items = [("-", ()), (str(fifo), ()), (str(tmp_path / "missing.cg"), ()), (str(tmp_path / "ok.cg"), ())]
    got = []
    t = threading.Thread(target=lambda: got.append(worksplit.plan(items, 3)), daemon=True)
    t.start()
    t.join(10)
    if t.is_alive():                       # unblock the thread: a writer end lets open() return
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        pytest.fail("plan opened the FIFO")
    order, bounds = got[0]
    _plan_ok(order, bounds, len(items))


def test_every_planned_file_is_handed_out_once():
    rng = random.Random(5)
    items = [(f"/nonexistent/{k}.cg", ()) for k in range(23)]
    order, bounds = worksplit.plan(items, 3)
    taken = []
    while (pos := worksplit.take(bounds, rng.randrange(3))) is not None:
        taken.append(order[pos])
    assert sorted(taken) == list(range(23))


def test_plan_keeps_a_biggest_header_s_files_together_across_folders(tmp_path):
    """Files in different folders that reach the same big header (blurs/ and crt/'s bloom passes share
    include/blur-functions.h) go to one worker, though other folders sort between them; the lighter groups
    and the header-less files even the runs out."""
    (tmp_path / "include").mkdir()
    (tmp_path / "include/big.h").write_text("// big\n" * 30000)
    (tmp_path / "include/small.h").write_text("// small\n" * 3000)
    files = {"a/0.cg": "big", "a/1.cg": "big", "m/0.cg": "small", "m/1.cg": "small", "m/2.cg": "small",
             "z/0.cg": "big", "n/0.cg": None, "n/1.cg": None}
    for name, header in files.items():
        (tmp_path / name).parent.mkdir(exist_ok=True)
        inc = f'#include "../include/{header}.h"\n' if header else ""
        (tmp_path / name).write_text(inc + "float4 main() : COLOR { return 1; }\n")
    items = [(str(tmp_path / name), ()) for name in files]
    order, bounds = worksplit.plan(items, 2)
    _plan_ok(order, bounds, len(items))
    runs = [[os.path.relpath(items[i][0], tmp_path) for i in order[bounds[2 * k]:bounds[2 * k + 1]]] for k in range(2)]
    assert runs[0] == ["a/0.cg", "a/1.cg", "z/0.cg"]
    assert runs[1][:3] == ["m/0.cg", "m/1.cg", "m/2.cg"] and sorted(runs[1][3:]) == ["n/0.cg", "n/1.cg"]
