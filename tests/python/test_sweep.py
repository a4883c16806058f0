"""systems/sweep.py: Monte-Carlo sweeps of a parachute SSP on Dask (a LocalCluster of 2 worker
processes, and a `dask scheduler` + `dask worker` started from the command line as an existing cluster).

The system is parachute-8 (8 lines; docs/sweep.md has the 1000-run sweep of parachute-28), built
fresh; 1.1 s simulated holds the opening peak (about 0.84 s at 40 m/s, later at lower speeds: the
test checks that every run's peak axial force is inside the window)."""

import csv
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

from fmu_common import ROOT

sys.path.insert(0, str(ROOT / "systems"))
import sweep  # noqa: E402

PYTHON = sys.executable
STOP = 1.1
SEED = 2026
RUNS = 20
DIST = sweep.Distributions(length_tolerance=0.0075, speed_scatter=0.05, material_scatter=0.05)


@pytest.fixture(scope="module")
def ssp(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "p8.ssp"
    subprocess.run([str(ROOT / "fmu-build"), "--system", str(ROOT / "systems/parachute-8.json"), "--output", str(out)], check=True, cwd=ROOT)
    return out


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def swept(ssp, client, tmp_path_factory):
    d = tmp_path_factory.mktemp("sweep-out")
    res = sweep.sweep(ssp, RUNS, seed=SEED, stop=STOP, dist=DIST, client=client)
    sweep.write_csv(res, d / "runs.csv")
    sweep.histogram(res, d / "overload.png")
    return res, d


def _params(row, nominal):
    keys = [f"{nominal.parachute}.initialVelocity"]
    keys += [f"{line}.{p}" for line in nominal.lines for p in ("unstretchedLength", "KRL")]
    return {k: row[k] for k in keys}


RESULTS = ("overloadFactor", "maxLine", "maxLineIsShortest", "peakAxialForce", "peakDecelerationG", "meanPeakTension")


def test_nominal_read_from_the_ssp(ssp):
    n = sweep.read_nominal(ssp)
    assert n.parachute == "parachute"
    assert n.lines == [f"line{i}" for i in range(1, 9)]
    assert all(v == 6.7056 for v in n.length.values())
    assert all(v == 1.0 for v in n.krl.values())  # not in the SSD: the FMU's start value
    assert n.velocity == 40.0


def test_sweep_rows_and_physics(swept):
    res, d = swept
    n = res.nominal
    assert len(res.rows) == RUNS
    assert [r["run"] for r in res.rows] == list(range(RUNS))
    assert res.failures() == [], [r["error"] for r in res.failures()]
    for r in res.rows:
        # the draws within their distributions' support
        for line in n.lines:
            rel = r[f"{line}.unstretchedLength"] / n.length[line] - 1.0
            assert abs(rel) <= DIST.length_tolerance / 2
            assert r[f"{line}.KRL"] >= 0.0
            assert abs(r[f"{line}.KRL"] - 1.0) < 6 * DIST.material_scatter
        v = r["parachute.initialVelocity"]
        assert v > 0 and abs(v / n.velocity - 1) < 6 * DIST.speed_scatter
        lengths = [r[f"{line}.unstretchedLength"] for line in n.lines]
        assert max(lengths) - min(lengths) <= DIST.length_tolerance * n.length["line1"]
        # the table's figures from the per-line peaks
        peaks = np.array([r[f"{line}.peakTension"] for line in n.lines])
        assert np.all(peaks > 0)
        assert r["overloadFactor"] >= 1.0
        assert r["overloadFactor"] == pytest.approx(peaks.max() / peaks.mean(), rel=1e-12)
        assert r["maxLine"] == n.lines[int(np.argmax(peaks))]
        assert r["maxLineIsShortest"] == (r["maxLine"] == r["shortestLine"])
        # the opening peak is inside the window (not cut off at the stop time)
        assert 0.5 < r["peakAxialForceTime"] < STOP - 0.05
        # the axial force is (d/l) sum(T): below the sum of the line peaks, and above cos(theta) times
        # it (the lines stretch at a fixed skirt radius, so d/l rises above cos(theta) = 0.94 at line
        # stretch; the 8 peaks come within a few ms of each other)
        assert np.cos(0.3490658503988659) * peaks.sum() * 0.995 < r["peakAxialForce"] < peaks.sum()
        assert 1.0 < r["peakDecelerationG"] < 10.0
    # a 0.75 % spread loads the shortest line most in most runs
    assert sum(r["maxLineIsShortest"] for r in res.rows) >= 0.75 * RUNS
    # a faster deployment, a harder opening
    v = np.array([r["parachute.initialVelocity"] for r in res.rows])
    f = np.array([r["peakAxialForce"] for r in res.rows])
    assert np.corrcoef(v, f)[0, 1] > 0.9


def test_outputs(swept):
    res, d = swept
    with open(d / "runs.csv", newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == RUNS
    assert set(res.columns) <= set(table[0])
    for row, t in zip(res.rows, table):
        assert float(t["overloadFactor"]) == row["overloadFactor"]
        assert float(t["line3.unstretchedLength"]) == row["line3.unstretchedLength"]
        assert t["status"] == "ok" and t["error"] == ""
    png = (d / "overload.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    pc = sweep.percentiles(res)
    assert 1.0 <= pc["p50"] <= pc["p95"] <= pc["p99"] <= pc["max"]
    s = sweep.summary(res)
    assert f"{RUNS} runs, 0 failed" in s and "WARNING" not in s


def test_table_read_back(swept, ssp):
    res, d = swept
    back = sweep.read_csv(d / "runs.csv", ssp, seed=SEED, stop=STOP, dist=DIST)
    assert len(back.rows) == RUNS
    for a, b in zip(back.rows, res.rows):
        assert {k: a[k] for k in res.columns} == {k: b[k] for k in res.columns}
    assert sweep.percentiles(back) == sweep.percentiles(res)
    assert "partial: 20 of 50 planned" in sweep.summary(back, planned=50)


def test_draws_reproducible_and_distributed(ssp):
    n = sweep.read_nominal(ssp)
    a = sweep.draw(n, RUNS, SEED, DIST)
    assert a == sweep.draw(n, RUNS, SEED, DIST)
    assert a != sweep.draw(n, RUNS, SEED + 1, DIST)
    assert sweep.draw(n, 3, SEED, DIST) == a[:3]  # run by run: a shorter sweep is a prefix
    # the distributions themselves, on many draws (no simulation)
    big = sweep.draw(n, 4000, 5, DIST)
    u = np.array([[o[f"{line}.unstretchedLength"] / 6.7056 - 1 for line in n.lines] for o in big]).ravel()
    assert np.abs(u).max() <= DIST.length_tolerance / 2
    assert u.std() == pytest.approx(DIST.length_tolerance / np.sqrt(12), rel=0.03)  # uniform
    assert u.min() < -0.49 * DIST.length_tolerance and u.max() > 0.49 * DIST.length_tolerance
    v = np.array([o["parachute.initialVelocity"] for o in big]) / 40.0 - 1
    assert abs(v.mean()) < 0.005 and v.std() == pytest.approx(DIST.speed_scatter, rel=0.05)
    k = np.array([[o[f"{line}.KRL"] for line in n.lines] for o in big]).ravel()
    assert abs(k.mean() - 1) < 0.002 and k.std() == pytest.approx(DIST.material_scatter, rel=0.03)
    # clipped at >= 0 when the scatter is wide
    wide = sweep.draw(n, 200, 5, sweep.Distributions(0.0075, 0.05, 1.5))
    krl = [o[f"{line}.KRL"] for o in wide for line in n.lines]
    assert min(krl) == 0.0 and max(krl) > 1.0


def test_rerun_same_seed_same_results(swept, ssp, client):
    res, _ = swept
    again = sweep.sweep(ssp, 3, seed=SEED, stop=STOP, dist=DIST, client=client)
    for a, b in zip(again.rows, res.rows[:3]):
        assert _params(a, res.nominal) == _params(b, res.nominal)
        for k in RESULTS:
            assert a[k] == b[k], k
        for line in res.nominal.lines:
            assert a[f"{line}.peakTension"] == b[f"{line}.peakTension"]


def test_identical_lines_share_the_load_equally(ssp, client):
    res = sweep.sweep(ssp, 2, seed=SEED, stop=STOP, dist=sweep.Distributions(0.0, 0.0, 0.0), client=client)
    assert res.failures() == []
    for r in res.rows:
        assert all(r[f"{line}.unstretchedLength"] == 6.7056 and r[f"{line}.KRL"] == 1.0 for line in res.nominal.lines)
        assert r["parachute.initialVelocity"] == 40.0
        assert abs(r["overloadFactor"] - 1.0) < 1e-9
        assert r["maxLineIsShortest"]
    assert res.rows[0]["peakAxialForce"] == res.rows[1]["peakAxialForce"]


def test_ssp_bytes_when_the_path_is_not_on_the_worker(ssp, client, tmp_path):
    import hashlib

    data = ssp.read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    path = client.submit(sweep.local_ssp, str(tmp_path / "not-there.ssp"), data, digest, pure=False).result()
    assert path != str(tmp_path / "not-there.ssp") and sweep._sha256(path) == digest
    # a file at the path with other content is not used either
    other = tmp_path / "other.ssp"
    other.write_bytes(b"not this one")
    assert sweep.local_ssp(str(other), data, digest) == path
    assert sweep.local_ssp(str(ssp), data, digest) == str(ssp)
    with pytest.raises(FileNotFoundError):
        sweep.local_ssp(str(tmp_path / "not-there.ssp"), None, digest)


def test_command_on_an_existing_cluster(swept, ssp, tmp_path):
    """`dask scheduler` and `dask worker` started from a folder of their own, with no PYTHONPATH: the
    code reaches them by upload_file, the results are those of the LocalCluster."""
    res, _ = swept
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    bindir = os.path.dirname(PYTHON)
    sched_file = tmp_path / "scheduler.json"
    (tmp_path / "cluster").mkdir()
    procs = []
    try:
        procs.append(subprocess.Popen(
            [os.path.join(bindir, "dask"), "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)],
            cwd=tmp_path / "cluster", env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        ))
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        procs.append(subprocess.Popen(
            [os.path.join(bindir, "dask"), "worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard", "--local-directory", str(tmp_path / "cluster")],
            cwd=tmp_path / "cluster", env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        ))
        out, png = tmp_path / "cli.csv", tmp_path / "cli.png"
        p = subprocess.run(
            [PYTHON, str(ROOT / "systems/sweep.py"), str(ssp), "--runs", "2", "--seed", str(SEED), "--stop", str(STOP), "--scheduler", address, "--out", str(out), "--histogram", str(png)],
            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=240,
        )
        assert p.returncode == 0, p.stderr
        assert "2 runs, 0 failed" in p.stderr
        with open(out, newline="") as f:
            table = list(csv.DictReader(f))
        assert len(table) == 2
        for t, r in zip(table, res.rows):
            assert t["status"] == "ok"
            assert float(t["overloadFactor"]) == r["overloadFactor"]
            assert float(t["parachute.initialVelocity"]) == r["parachute.initialVelocity"]
        assert png.read_bytes()[:4] == b"\x89PNG"
    finally:
        for proc in reversed(procs):
            proc.terminate()
        for proc in reversed(procs):
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()


def test_help_documents_the_distributions():
    p = subprocess.run([PYTHON, str(ROOT / "systems/sweep.py"), "--help"], capture_output=True, text=True, check=True)
    for word in ("uniform", "normal", "--length-tolerance", "--speed-scatter", "--material-scatter", "KRL", "dask scheduler", "dask worker", "SLURM"):
        assert word in p.stdout, word
