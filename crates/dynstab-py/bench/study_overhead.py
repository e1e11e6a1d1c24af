"""Cases per second of a design study on each engine, and each engine's per-case overhead
against the library on one local thread.

    python crates/dynstab-py/bench/study_overhead.py [--cases-xcg 8] [--cases-speed 16] [--repeat 3]

The study: the built-in UAV geometry with examples/uav.mass at 20 m/s, a grid over the CG
(xcg) and the speed — every case a vortex-lattice solution, trim, modes and levels. Each
engine runs it with 2 worker slots: local threads (`threads=1`, `threads=2`), a Dask
`LocalCluster(n_workers=2, threads_per_worker=1)` and Ray (`num_cpus=2`), with the default
chunks (about 4 per slot) and with one case per chunk (the per-task cost laid bare). The
clusters are started (and warmed up with a small study, so the workers have imported dynstab)
before the clock runs; their start-up is printed apart. Each figure is the best of --repeat.

Two overheads per case against the local 1-thread run:

* CPU: (processor time of the whole process tree — this process, its threads, the Dask
  scheduler in it, the workers, Ray's raylet and object store — minus the 1-thread run's) /
  cases. What the engine costs in work, and the figure that holds on a loaded machine.
* slot: (slots × wall − wall of the 1-thread run) / cases, in slot-milliseconds: 0 for
  perfect scaling; on a machine whose cores other jobs share it mostly measures them.
"""

import argparse
import os
import time
from pathlib import Path

import dynstab

REPO = Path(__file__).resolve().parents[3]


def plan(n_xcg, n_speed):
    return {
        "title": "uav-bench",
        "base": "uav",
        "mass": str(REPO / "examples" / "uav.mass"),
        "speed": 20,
        "parameter": [
            {"field": "xcg", "range": [0.15, 0.35, n_xcg]},
            {"field": "speed", "range": [16.0, 26.0, n_speed]},
        ],
    }


def tree_cpu():
    """Processor seconds so far of this process and every live descendant (None without
    psutil, which distributed installs)."""
    try:
        import psutil
    except ImportError:
        return None
    me = psutil.Process()
    t = me.cpu_times()
    total = t.user + t.system
    for child in me.children(recursive=True):
        try:
            c = child.cpu_times()
            total += c.user + c.system
        except psutil.Error:
            pass
    return total


def idle_cpu(seconds=2.0):
    """Processor seconds per second the process tree spends doing nothing (an engine's
    heartbeats and polling), or None without psutil."""
    cpu = tree_cpu()
    if cpu is None:
        return None
    time.sleep(seconds)
    return (tree_cpu() - cpu) / seconds


def best(repeat, call):
    """The shortest wall time of `repeat` calls, the least CPU time, and the result."""
    walls, cpus, result = [], [], None
    for _ in range(repeat):
        cpu = tree_cpu()
        start = time.perf_counter()
        result = call()
        walls.append(time.perf_counter() - start)
        if cpu is not None:
            cpus.append(tree_cpu() - cpu)
    return min(walls), (min(cpus) if cpus else None), result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases-xcg", type=int, default=8)
    parser.add_argument("--cases-speed", type=int, default=16)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    p = plan(args.cases_xcg, args.cases_speed)
    warm = plan(2, 2)

    runs = []  # (label, slots, wall seconds, CPU seconds)
    reference = None

    def record(label, slots, call):
        nonlocal reference
        wall, cpu, result = best(args.repeat, call)
        d = result.to_dict()
        assert d["ok"] == d["cases"], d
        runs.append((label, slots, wall, cpu))
        if reference is None:
            reference = result.table
        else:
            assert result.table.equals(reference), f"{label}: the table differs from the local run"
        return d["cases"]

    dynstab.study(warm, threads=1)
    print(f"this process idle: {idle_cpu() or 0:.3f} CPU s/s")
    cases = record("local, 1 thread", 1, lambda: dynstab.study(p, threads=1))
    record("local, 2 threads", 2, lambda: dynstab.study(p, threads=2))

    try:
        import distributed

        start = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           host="127.0.0.1", dashboard_address=None, silence_logs=50)
        client = distributed.Client(cluster)
        client.wait_for_workers(2)
        dynstab.study(warm, client, chunk_size=1)
        print(f"Dask LocalCluster start-up and warm-up: {time.perf_counter() - start:.1f} s; "
              f"idle: {idle_cpu() or 0:.3f} CPU s/s")
        record("Dask, 2 workers", 2, lambda: dynstab.study(p, client))
        record("Dask, 2 workers, 1 case/chunk", 2, lambda: dynstab.study(p, client, chunk_size=1))
        client.close()
        cluster.close()
    except ImportError:
        print("Dask not installed: pip install 'dask[distributed]'")

    try:
        os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
        import ray

        start = time.perf_counter()
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
                 object_store_memory=100 * 2**20, _node_ip_address="127.0.0.1")
        dynstab.study(warm, "ray", chunk_size=1)
        print(f"Ray start-up and warm-up: {time.perf_counter() - start:.1f} s; "
              f"idle: {idle_cpu() or 0:.3f} CPU s/s")
        record("Ray, num_cpus=2", 2, lambda: dynstab.study(p, "ray"))
        record("Ray, num_cpus=2, 1 case/chunk", 2, lambda: dynstab.study(p, "ray", chunk_size=1))
        ray.shutdown()
    except ImportError:
        print("Ray not installed: pip install ray")

    t1, c1 = runs[0][2], runs[0][3]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"\n{cases} cases (UAV lattice, xcg × speed grid), best of {args.repeat}, "
          f"{os.cpu_count()} cores, load average {load:.1f}:")
    print(f"{'engine':<32}{'wall s':>7}{'cases/s':>8}{'speed-up':>9}{'CPU s':>7}{'CPU ratio':>10}"
          f"{'CPU overhead':>13}{'slot overhead':>14}")
    print(f"{'':<32}{'':>7}{'':>8}{'':>9}{'':>7}{'':>10}{'ms/case':>13}{'ms/case':>14}")
    for label, slots, wall, cpu in runs:
        slot_ms = (slots * wall - t1) / cases * 1e3
        if cpu is None or c1 is None:
            cpu_cols = f"{'-':>7}{'-':>10}{'-':>13}"
        else:
            cpu_cols = f"{cpu:7.2f}{cpu / c1:10.2f}{(cpu - c1) / cases * 1e3:13.2f}"
        print(f"{label:<32}{wall:7.2f}{cases / wall:8.1f}{t1 / wall:9.2f}{cpu_cols}{slot_ms:14.2f}")
    print(f"(the library on one thread: {t1 / cases * 1e3:.1f} ms wall"
          + (f", {c1 / cases * 1e3:.1f} ms CPU" if c1 is not None else "") + " per case)")


if __name__ == "__main__":
    main()
