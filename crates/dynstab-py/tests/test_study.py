"""dynstab.study: the local run against the CLI's CSV and summary, and Dask, Ray and a
concurrent.futures pool against the local run (one Dask and one Ray cluster per session, on
loopback); a worker killed mid-study loses no case; a failing case is a row with its error.

Every case depends only on the plan and its number, so the tables must be equal value for
value whatever the engine: the comparisons are exact (the CLI's CSV to 1e-12 relative, the
precision a table writer may round to)."""

import csv
import faulthandler
import json
import math
import os
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import dynstab

from conftest import EXAMPLES, cli, cli_json

# A Navion grid with cases that fail: the CG at 3 chords aft of the leading edge does not
# linearize, and a negative mass is refused; 5 × 2 × 2 = 20 cases, 8 ok.
NAVION = {
    "title": "navion-cg",
    "base": "navion",
    "class": "I",
    "category": "B",
    "parameter": [
        {"field": "xcg", "values": [0.1, 0.2, 0.3, 0.4, 3.0]},
        {"field": "aero.Cn_beta", "values": [0.02, 0.07]},
        {"field": "mass", "values": [1200.0, -5.0]},
    ],
}

NAVION_TOML = """\
title = "navion-cg"
base = "navion"
class = "I"
category = "B"
[[parameter]]
field = "xcg"
values = [0.1, 0.2, 0.3, 0.4, 3.0]
[[parameter]]
field = "aero.Cn_beta"
values = [0.02, 0.07]
[[parameter]]
field = "mass"
values = [1200.0, -5.0]
"""

# The built-in UAV geometry with its mass file, relative to the plan's folder: 4 lattice cases.
UAV_TOML = """\
base = "uav"
mass = "uav.mass"
speed = 20
[[parameter]]
field = "xcg"
values = [0.2, 0.3]
[[parameter]]
field = "speed"
values = [18, 24]
"""

# Longest a test of this file may take before the run is stopped with every thread's stack
# (the engines' start-up is a few seconds; each test here takes a few more at most).
TEST_SECONDS = 180


@pytest.fixture(autouse=True)
def bounded():
    faulthandler.dump_traceback_later(TEST_SECONDS, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


@pytest.fixture(scope="session")
def navion_local():
    return dynstab.study(NAVION)


@pytest.fixture(scope="session")
def dask_client():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
        dashboard_address=None, worker_dashboard_address=None, silence_logs=50,
    )
    client = distributed.Client(cluster)
    client.wait_for_workers(2, timeout=60)
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="session")
def ray_session():
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False,
             object_store_memory=100 * 2**20, _node_ip_address="127.0.0.1")
    yield ray
    ray.shutdown()


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_table_is_csv(result, path):
    """Every column of the result equals the CLI's CSV: reals to 1e-12 relative (an empty
    cell is NaN), integers exactly (an empty cell is <NA>), text exactly."""
    header, rows = read_csv(path)
    frame = result.table
    assert list(frame.columns) == header == result.columns
    assert len(frame) == len(rows)
    for j, name in enumerate(header):
        cells = [r[j] for r in rows]
        kind = result.kinds[j]
        col = frame[name]
        if kind == "real":
            assert col.dtype == np.float64, name
            for i, (cell, value) in enumerate(zip(cells, col)):
                if cell == "":
                    assert math.isnan(value), (name, i, value)
                else:
                    expected = float(cell)
                    assert value == expected or abs(value - expected) <= 1e-12 * abs(expected), (name, i, value, cell)
        elif kind == "integer":
            assert str(col.dtype) == "Int64", name
            for i, (cell, value) in enumerate(zip(cells, col)):
                if cell == "":
                    assert value is pd.NA, (name, i, value)
                else:
                    assert value == int(cell), (name, i, value, cell)
        else:
            assert [str(v) for v in col] == cells, name


def summary(result_or_doc):
    doc = result_or_doc if isinstance(result_or_doc, dict) else result_or_doc.to_dict()
    return {k: v for k, v in doc.items() if k != "written"}


def test_local_study_equals_the_cli_csv_summary_and_text(tmp_path):
    plan = tmp_path / "navion-cg.toml"
    plan.write_text(NAVION_TOML)
    doc = cli_json("study", plan, "-o", tmp_path / "cli.csv", "--json")
    code, text, err = cli("study", plan, "-o", tmp_path / "cli2.csv")
    assert code == 0, err
    result = dynstab.study(plan, output=tmp_path / "py.csv")
    assert summary(result) == summary(doc)
    assert repr(result) == text.rstrip("\n")
    assert_table_is_csv(result, tmp_path / "cli.csv")
    # The same files as the CLI's: the table byte for byte, the echo's plan and columns.
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    echo = json.loads((tmp_path / "py.plan.json").read_text())
    cli_echo = json.loads((tmp_path / "cli.plan.json").read_text())
    assert echo == cli_echo
    assert result.written == [str(tmp_path / "py.csv"), str(tmp_path / "py.plan.json")]
    assert result.plan == echo["plan"]
    assert dict(zip(result.columns, result.units)) == {c["name"]: c["unit"] for c in echo["columns"]}
    # The dict of the same keys gives the same table (the title is the plan's in both).
    assert result.table.equals(dynstab.study(NAVION).table)


def test_geometry_study_with_a_mass_file_relative_to_the_plan_equals_the_cli(tmp_path):
    (tmp_path / "uav.mass").write_text((EXAMPLES / "uav.mass").read_text())
    plan = tmp_path / "uav.toml"
    plan.write_text(UAV_TOML)
    doc = cli_json("study", plan, "-o", tmp_path / "cli.csv", "--json")
    result = dynstab.study(str(plan), threads=1)
    assert summary(result) == summary(doc) and doc["ok"] == 4
    assert_table_is_csv(result, tmp_path / "cli.csv")
    assert result.plan["mass"] == str(tmp_path / "uav.mass")


def test_a_failing_case_is_a_row_with_its_error(navion_local):
    t = navion_local.table
    failed = t[t["status"] == "error"]
    ok = t[t["status"] == "ok"]
    # mass -5: half the cases; xcg = 3.0 with mass 1200: 2 more.
    assert len(failed) == 12 and len(ok) == 8
    negative = failed[failed["param.mass"] < 0]
    assert len(negative) == 10
    assert all("mass.mass must be positive, got -5" in e for e in negative["error"])
    aft = failed[(failed["param.mass"] > 0)]
    assert list(aft["param.xcg"]) == [3.0, 3.0]
    assert all(e != "" for e in aft["error"])
    # A failed row has its parameters and nothing computed.
    assert failed["trim.alpha_rad"].isna().all() and failed["worst_level"].isna().all()
    assert (ok["error"] == "").all() and ok["trim.alpha_rad"].notna().all()
    assert list(t["case"]) == list(range(20))
    d = navion_local.to_dict()
    assert (d["ok"], d["failed"], d["cases"]) == (8, 12, 20)
    assert [case for case, _ in d["failures"]] == list(failed["case"])


def test_the_table_without_pandas_is_numpy_arrays(navion_local):
    arrays = navion_local.arrays()
    case = arrays["case"]
    assert isinstance(case, np.ma.MaskedArray) and case.dtype == np.int64
    assert list(case) == list(range(20)) and not case.mask.any()
    level = arrays["worst_level"]
    assert level.mask.sum() == 12
    assert arrays["trim.alpha_rad"].dtype == np.float64
    assert np.isnan(arrays["trim.alpha_rad"]).sum() == 12
    assert isinstance(arrays["status"], list) and arrays["status"].count("ok") == 8


def test_a_thread_pool_and_a_shard_give_the_local_rows(navion_local, tmp_path):
    with ThreadPoolExecutor(max_workers=2) as pool:
        pooled = dynstab.study(NAVION, pool, chunk_size=3)
        shard = dynstab.study(NAVION, pool, shard=(2, 3), output=tmp_path / "s2.csv")
    pd.testing.assert_frame_equal(pooled.table, navion_local.table, check_exact=True)
    assert summary(pooled) == summary(navion_local)
    local_shard = dynstab.study(NAVION, shard="2/3", output=tmp_path / "l2.csv")
    assert list(shard.table["case"]) == list(range(1, 20, 3))
    pd.testing.assert_frame_equal(shard.table, local_shard.table, check_exact=True)
    assert (tmp_path / "s2.csv").read_bytes() == (tmp_path / "l2.csv").read_bytes()
    assert shard.to_dict()["shard"] == "2/3"


def test_dask_study_equals_the_local_run(dask_client, navion_local, tmp_path):
    result = dynstab.study(NAVION, dask_client, output=tmp_path / "dask.csv")
    pd.testing.assert_frame_equal(result.table, navion_local.table, check_exact=True)
    assert summary(result) == summary(navion_local)
    local = dynstab.study(NAVION, output=tmp_path / "local.csv")
    assert (tmp_path / "dask.csv").read_bytes() == (tmp_path / "local.csv").read_bytes()


class KillFirstChunk:
    """A Dask worker plugin: the first worker to start a chunk of the study dies at once
    (os._exit, as a node lost mid-study), once — a marker file says it happened."""

    name = "dynstab-kill-first-chunk"

    def __init__(self, marker):
        self.marker = marker

    def setup(self, worker):
        pass

    def teardown(self, worker):
        pass

    def transition(self, key, start, finish, **kwargs):
        name = key if isinstance(key, str) else str(key)
        if finish == "executing" and "run_chunk" in name:
            try:
                fd = os.open(self.marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                return
            os.write(fd, str(os.getpid()).encode())
            os.close(fd)
            os._exit(1)


def test_a_dask_worker_killed_mid_study_loses_no_case(dask_client, navion_local, tmp_path):
    import cloudpickle
    from distributed.diagnostics.plugin import WorkerPlugin

    # The plugin travels by value: the workers cannot import this test module.
    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    marker = tmp_path / "killed"
    plugin = type("Kill", (KillFirstChunk, WorkerPlugin), {})(str(marker))
    dask_client.register_plugin(plugin, name=KillFirstChunk.name)
    pids_before = set(dask_client.run(os.getpid).values())
    try:
        result = dynstab.study(NAVION, dask_client, chunk_size=2)
    finally:
        dask_client.unregister_worker_plugin(KillFirstChunk.name)
        cloudpickle.unregister_pickle_by_value(sys.modules[__name__])
    assert marker.exists(), "no worker was killed"
    assert int(marker.read_text()) in pids_before
    pd.testing.assert_frame_equal(result.table, navion_local.table, check_exact=True)
    assert summary(result) == summary(navion_local)
    # The nanny restarted the killed worker: the cluster has two again for the tests after.
    dask_client.wait_for_workers(2, timeout=60)


def test_ray_study_equals_the_local_run(ray_session, navion_local, tmp_path):
    result = dynstab.study(NAVION, "ray", output=tmp_path / "ray.csv", chunk_size=3)
    pd.testing.assert_frame_equal(result.table, navion_local.table, check_exact=True)
    assert summary(result) == summary(navion_local)
    local = dynstab.study(NAVION, output=tmp_path / "local.csv")
    assert (tmp_path / "ray.csv").read_bytes() == (tmp_path / "local.csv").read_bytes()
    # The default chunking (4 chunks per CPU) too.
    pd.testing.assert_frame_equal(dynstab.study(NAVION, ray_session).table, navion_local.table, check_exact=True)


def test_bad_plans_and_executors_are_refused_before_any_case(tmp_path):
    with pytest.raises(dynstab.DynstabError, match="csv or .parquet"):
        dynstab.study(NAVION, ThreadPoolExecutor(1), output=tmp_path / "r.txt")
    with pytest.raises(dynstab.DynstabError, match="unknown field 'nope'"):
        dynstab.study({"base": "navion", "parameter": [{"field": "nope", "values": [1]}]}, ThreadPoolExecutor(1))
    with pytest.raises(dynstab.DynstabError, match="shard"):
        dynstab.study(NAVION, ThreadPoolExecutor(1), shard="4/3")
    with pytest.raises(dynstab.DynstabError, match="resume"):
        dynstab.study(NAVION, ThreadPoolExecutor(1), output=tmp_path / "r.csv", resume=True)
    with pytest.raises(TypeError, match="executor"):
        dynstab.study(NAVION, 42)
    with pytest.raises(ValueError, match="chunk_size"):
        dynstab.study(NAVION, ThreadPoolExecutor(1), chunk_size=0)
    with pytest.raises(dynstab.DynstabError, match="finite"):
        dynstab.study({"base": "navion", "parameter": [{"field": "xcg", "values": [float("nan")]}]})
    assert not any(tmp_path.iterdir())


def test_an_error_on_a_worker_reaches_the_client_as_dynstab_error(tmp_path):
    # A base that cannot be read is the chunk's error (not a row): raised by the worker.
    import pickle

    err = dynstab.DynstabError("x")
    assert type(pickle.loads(pickle.dumps(err))) is dynstab.DynstabError
    from dynstab import _study

    plan_json, count, _ = dynstab._native.study_plan(json.dumps({"plan_document": NAVION}))
    assert count == 20
    with pytest.raises(dynstab.DynstabError, match="case 20"):
        _study.run_chunk(plan_json, [19, 20])


HOSTILE = [None, -1, 0, 1e308, -1e308, "", "x", "1/0", [], [""], {}, True, 10**30]


def test_no_option_or_plan_value_makes_anything_but_a_result_or_a_dynstab_error(tmp_path, monkeypatch):
    # Files a hostile value may name (html="x") land in the test's folder.
    monkeypatch.chdir(tmp_path)
    small = {"base": "navion", "parameter": [{"field": "xcg", "values": [0.2, 0.3]}]}
    calls = []
    for key in dynstab.defaults("study"):
        if key != "plan_document":
            calls += [{"plan_document": small, key: v} for v in HOSTILE]
    for key in ("field", "values", "range", "distribution", "apply", "name", "surface", "section"):
        calls += [{"plan_document": {**small, "parameter": [{**small["parameter"][0], key: v}]}} for v in HOSTILE]
    for key in ("base", "title", "sampling", "mass", "speed"):
        calls += [{"plan_document": {**small, key: v}} for v in HOSTILE]
    outcomes = {"ok": 0, "error": 0}
    for request in calls:
        try:
            dynstab.run("study", request)
            plan_json, count, _ = dynstab._native.study_plan(json.dumps(request))
            from dynstab import _study

            rows = _study.run_chunk(plan_json, list(range(count)))
            dynstab._native.study_finish(plan_json, [rows])
            outcomes["ok"] += 1
        except dynstab.DynstabError as e:
            assert str(e) and "internal error" not in str(e), (request, e)
            outcomes["error"] += 1
        except BaseException as e:  # a PanicException or anything else is a defect
            pytest.fail(f"study {request!r} raised {type(e).__name__}: {e}")
    assert outcomes["error"] > 0 and outcomes["ok"] > 0


def test_gathered_rows_must_be_each_case_of_the_run_once_in_any_order(navion_local):
    from dynstab import _study

    plan_json, count, _ = dynstab._native.study_plan(json.dumps({"plan_document": NAVION}))
    chunks = [_study.run_chunk(plan_json, c) for c in _study.chunks_of(range(count), 1, 6)]
    assert len(chunks) == 4
    # Chunks in any order give the table in case order.
    raw = dynstab._native.study_finish(plan_json, chunks[::-1])
    pd.testing.assert_frame_equal(dynstab.StudyResult("study", raw).table, navion_local.table, check_exact=True)
    with pytest.raises(dynstab.DynstabError, match="case 18 of the run has no row"):
        dynstab._native.study_finish(plan_json, chunks[:3])
    with pytest.raises(dynstab.DynstabError, match="missing or twice"):
        dynstab._native.study_finish(plan_json, chunks + chunks[1:2])
    # A shard's rows are its cases only: 1, 4, 7, … for shard 2/3.
    shard = json.loads(dynstab._native.study_finish(plan_json, [_study.run_chunk(plan_json, range(1, 20, 3))], shard="2/3")["json"])
    assert shard["cases_in_run"] == 7 and shard["shard"] == "2/3"
    with pytest.raises(dynstab.DynstabError, match="not a case of this run|expected"):
        dynstab._native.study_finish(plan_json, [_study.run_chunk(plan_json, range(0, 20, 3))], shard="2/3")
