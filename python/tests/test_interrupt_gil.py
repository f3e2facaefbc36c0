"""Long runs release the GIL and answer Ctrl-C.

Ctrl-C: a timer thread sends SIGINT to this process during a run that would last ~100 s; the run must raise
KeyboardInterrupt within 1 s of the signal (the calling thread checks for signals every 50 ms while the run, on a
thread of its own, polls its stop flag at every right-hand side or step, so also when no output falls in that time:
dt_out = t_end). The flag is the run's own: a run in another thread at the same time completes.

The GIL: while one thread runs an integration, the main thread must keep running Python code. With the GIL held
for the whole call, not one of the main thread's loop iterations could fall inside the call (minus 0.1 s margins),
so the test counts them there (not a timing ratio, which a loaded machine could spoil); a build without the
release fails it for all three runs. A second test runs two integrations in two threads at once and requires
them to end together with the results of one alone.
"""

import os
import signal
import threading
import time

import numpy as np
import pytest

import gyro

# each about 100 s on this machine (cardan 300 s: 0.7 s; horizon 3e8 s: 1.1 s; gyrocompass 1e6 s: 1.3 s)
LONG = [
    ("cardan", lambda dt_out: gyro.cardan(t_end=4e4, **({"dt_out": 4e4} if dt_out else {}))),
    ("horizon", lambda dt_out: gyro.horizon(t_end=3e10, dt_out=3e10 if dt_out else 1e8)),
    ("gyrocompass", lambda dt_out: gyro.gyrocompass(t_end=1e8, dt_out=1e8 if dt_out else 1e5)),
    # a Floquet grid on worker threads (0.3 ms a point): stopped through a flag the calling thread sets
    ("floquet-grid", lambda threads: gyro.gyrocompass(omega_range="0.2:3:300000", threads=1 if threads else 0)),
]
# about 1 s each
SHORT = {
    "cardan": lambda: gyro.cardan(t_end=400.0),
    "horizon": lambda: gyro.horizon(t_end=3e8, dt_out=1e8),
    "gyrocompass": lambda: gyro.gyrocompass(t_end=1e6, dt_out=2.5e5),
}


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
@pytest.mark.parametrize("sparse", [False, True], ids=["outputs", "no-outputs"])  # grid: all threads, one
@pytest.mark.parametrize("name, run", LONG, ids=[n for n, _ in LONG])
def test_ctrl_c(name, run, sparse):
    sent = []

    def send():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(0.3, send)
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            run(sparse)
        caught = time.perf_counter()
    finally:
        timer.cancel()
        timer.join()
    assert sent, "the run ended before the signal was sent"
    assert caught - sent[0] < 1.0, f"{name}: KeyboardInterrupt {caught - sent[0]:.2f} s after SIGINT"
    assert caught - start < 5.0
    # and the module still works afterwards
    assert len(gyro.cardan(t_end=0.01).columns["t"]) == 1001


@pytest.fixture(scope="module", autouse=True)
def warm_up():
    """One short run of each kind in a thread first, so that no one-time initialisation (the thread's GIL state
    when the run first polls for signals) falls inside a measured call."""
    for run in (lambda: gyro.cardan(t_end=1.0), lambda: gyro.horizon(t_end=3e4),
                lambda: gyro.gyrocompass(t_end=1e3)):
        th = threading.Thread(target=run)
        th.start()
        th.join()


@pytest.mark.parametrize("name", list(SHORT))
def test_gil_released_during_run(name):
    window = {}

    def worker():
        window["start"] = time.perf_counter()
        SHORT[name]()
        window["end"] = time.perf_counter()

    th = threading.Thread(target=worker)
    stamps = []
    th.start()
    while th.is_alive():
        stamps.append(time.perf_counter())
    th.join()
    lo, hi = window["start"] + 0.1, window["end"] - 0.1
    assert hi - lo > 0.3, "the run was too short to tell"
    inside = sum(lo < s < hi for s in stamps)
    # the main thread's loop runs ~1e6 times a second while the GIL is free; held, it could not run at all
    assert inside > 1000, f"{name}: the main thread ran {inside} times during a {hi - lo:.2f} s call"


def test_two_threads_run_concurrently():
    """Two threads start a run each at once (a barrier) and must end together, with the results of a run alone
    (no shared state between concurrent runs). A whole-run serialisation would end them a run's time apart.
    (This alone does not prove the GIL released: with it held, the runs would still take turns at each 0.1 s
    signal check, as a build without the release showed. test_gil_released_during_run proves it: that build
    fails it.) Not a wall-time ratio against one run, which a busy machine spoils: on this 2-core machine with
    another build running it was 1.9 with the GIL released."""
    run = SHORT["gyrocompass"]
    t = time.perf_counter()
    alone = run()
    single = time.perf_counter() - t
    gaps = []
    for _ in range(3):
        barrier = threading.Barrier(2)
        ends, results = [0.0, 0.0], [None, None]

        def worker(i):
            barrier.wait()
            results[i] = run()
            ends[i] = time.perf_counter()

        ths = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
        for th in ths:
            th.start()
        for th in ths:
            th.join()
        for r in results:
            assert all((r.columns[k] == alone.columns[k]).all() for k in alone.columns)
        gaps.append(abs(ends[0] - ends[1]) / single)
        if gaps[-1] < 0.3:
            break
    assert min(gaps) < 0.3, f"the two runs ended {gaps} run-times apart (serialised: ~1)"


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
def test_ctrl_c_stops_only_its_own_run():
    """SIGINT during a run in the main thread stops that run; a run in another thread at the same time goes on
    and gives the results of a run alone (the stop flag is per run, not the process's)."""
    run = SHORT["gyrocompass"]
    alone = run()
    result = {}
    th = threading.Thread(target=lambda: result.setdefault("r", run()))
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    th.start()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            LONG[0][1](False)
    finally:
        timer.cancel()
        timer.join()
        th.join()
    r = result["r"]
    assert r.summary["status"] == "completed"
    assert all(np.array_equal(r.columns[k], alone.columns[k]) for k in alone.columns)


@pytest.mark.skipif(threading.current_thread() is not threading.main_thread(), reason="signals need the main thread")
def test_ctrl_c_stops_a_sweep(tmp_path):
    """A sweep's points run on its worker threads, each under a context of its own: the stop reaches them through
    their parent, the sweep's context (400 points of ~50 ms each on 2 threads: ~10 s without the stop)."""
    spec = tmp_path / "spec.toml"
    spec.write_text('command = "cardan"\nkeep = ["final_beta_rad"]\n[fixed]\nt-end = 20.0\ndriver = "dop853"\n'
                    '[grid]\nbeta0 = "0.1:0.4:400"\n')
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            gyro.sweep(spec=spec, threads=2)
        caught = time.perf_counter()
    finally:
        timer.cancel()
        timer.join()
    assert caught - start < 1.3, f"the sweep stopped {caught - start:.2f} s after its start (SIGINT at 0.3 s)"

