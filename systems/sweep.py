"""Monte-Carlo sweeps of a parachute SSP (`./fmu-build --system`) on Dask: how unevenly the lines share the opening load.

    python systems/sweep.py systems/parachute-28.ssp --runs 1000 [--workers 2] [--seed 1]
        [--stop 1.2] [--out results.csv] [--histogram overload.png]
        [--length-tolerance 0.0075] [--speed-scatter 0.05] [--material-scatter 0.05]
        [--scheduler tcp://host:8786] [--from-csv TABLE (plot and summarize a table, run nothing)]

Distributions (every run draws all of them; nominal values come from the SSP's own parameter sets,
or from the FMU's start value where the SSD sets none, so any of our systems works):

    line length   each line's `unstretchedLength` uniform in nominal * (1 +- tolerance/2); the
                  tolerance is the spread between the shortest and the longest line, as a fraction
                  of the nominal length (default 0.0075: the Navy rule of at most 2 in between the
                  shortest and the longest of a 28 ft canopy's 22 ft lines).
    deployment    the parachute's `initialVelocity` (V0 at line stretch) normal, mean the nominal,
                  relative sd `--speed-scatter` (default 0.05), clipped at >= 0.
    material      each line's `KRL` (residual strain factor) nominal * N(1, `--material-scatter`),
                  default sd 0.05, clipped at >= 0 (`--strength-scatter` is the same option). The
                  FMU has no stiffness or strength parameter, so this is the material scatter there
                  is; KRL acts only through the residual strain, i.e. on the reloading after the
                  snatch: its effect on the opening peak is small (about -0.04 % for KRL 1.15, +0.6 %
                  for KRL 0 on one line of eight).

The parachute's own `lineLength` (the geometry at line stretch) stays nominal: a line drawn shorter
starts the run stretched, one drawn longer starts slack.

All parameters are drawn up front from `numpy.random.default_rng(seed)`, run by run (the line lengths,
the speed, the KRLs), so a sweep of N runs is the first N runs of any longer sweep with the same seed,
and the table records every drawn value under its `element.parameter` name.

Each run is one Dask task (`client.map`: one future per run, so the progress bar, the results as they
finish and each run's failure are per run; a crashed worker fails only its own runs) that runs the
whole system with `master.run` (fmpy, Jacobi, every communication step recorded). The default cluster
is a `LocalCluster(n_workers=W, threads_per_worker=1, processes=True)` on this machine. A remote
worker needs fmpy, numpy, dask and distributed (the scheduler numpy, dask and distributed), nothing
of this repository: `systems/master.py` and this file are sent to the scheduler and every worker with
`client.upload_file`, and the SSP's bytes are scattered to the workers once; a task uses the SSP path
if that file exists on its machine with the same SHA-256 (a shared file system), else it writes the
bytes to a temporary file there, once per worker machine.

An existing cluster (`--scheduler tcp://host:8786`):

    dask scheduler                                  # prints tcp://host:8786
    dask worker tcp://host:8786 --nworkers 2 --nthreads 1     # on each machine, one process per core
    # on SLURM: cluster = dask_jobqueue.SLURMCluster(cores=1, processes=1, memory="2GB");
    # cluster.scale(jobs=N); pass cluster.scheduler_address to --scheduler, or
    # sweep.sweep(ssp, runs, client=distributed.Client(cluster)). docs/sweep.md has more.

Per run the table has: the drawn parameters; each line's peak tension (`lineK.peakTension`, over the
communication points); their mean; the overload factor = the largest line peak / the mean line peak;
which line that was and whether it was the shortest line; the peak total axial force
(`parachute.axialForce`) and its time; the payload's peak deceleration in g
(`parachute.payloadDeceleration` / 9.80665); the run's wall and CPU time; and for a failed run
`status` = failed with the error (failed runs are rows, never dropped). The histogram marks the
median and the 95th and 99th percentiles of the overload factor; a summary goes to stderr.
"""

import argparse
import csv
import hashlib
import math
import os
import socket
import sys
import tempfile
import time
import traceback
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np



def _master():
    """systems/master.py, imported when first needed (the scheduler of a remote cluster imports this
    module to read the task graph and so needs numpy, but not fmpy)."""
    try:
        import master
    except ImportError:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import master
    return master


G0 = 9.80665
LINE_PARAMETERS = ("unstretchedLength", "KRL")
PARACHUTE_PARAMETERS = ("initialVelocity", "axialForce", "payloadDeceleration")


# --- the nominal system -------------------------------------------------------------------------


@dataclass
class Nominal:
    """What the sweep varies, read from the SSP: element names and nominal values."""

    name: str
    parachute: str
    lines: list  # element names, in the SSD's order
    length: dict  # line -> nominal unstretchedLength (m)
    krl: dict  # line -> nominal KRL
    velocity: float  # parachute initialVelocity (m/s)
    step_size: float
    stop_time: float


def _start_values(ssp_zip, source):
    """name -> start value (float, bool or str) of the FMU `source` inside the SSP archive."""
    from fmpy import read_model_description

    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "unit.fmu"
        p.write_bytes(ssp_zip.read(source))
        md = read_model_description(str(p))
    out = {}
    for v in md.modelVariables:
        if v.start is None:
            continue
        if v.type == "Real":
            out[v.name] = float(v.start)
        elif v.type == "Boolean":
            out[v.name] = str(v.start).lower() in ("true", "1")
        else:
            out[v.name] = v.start
    return out


def read_nominal(ssp):
    """The parachute and the lines of the SSP, with the nominal values of the swept parameters."""
    structure = _master().parse_ssd_from_ssp(ssp)
    with zipfile.ZipFile(ssp) as z:
        starts = {src: _start_values(z, src) for src in {c.source for c in structure.components}}
        name = ET.fromstring(z.read("SystemStructure.ssd")).get("name") or Path(ssp).stem
    parachute, lines, length, krl, velocity = None, [], {}, {}, None

    def value(c, p):
        if p in c.parameters:
            return c.parameters[p][1]
        return starts[c.source][p]

    for c in structure.components:
        s = starts[c.source]
        if all(p in s or p in c.parameters for p in LINE_PARAMETERS):
            lines.append(c.name)
            length[c.name] = float(value(c, "unstretchedLength"))
            krl[c.name] = float(value(c, "KRL"))
        elif "initialVelocity" in s or "initialVelocity" in c.parameters:
            if parachute is not None:
                raise ValueError(f"{ssp}: two parachutes ({parachute}, {c.name})")
            parachute = c.name
            velocity = float(value(c, "initialVelocity"))
    if parachute is None or not lines:
        raise ValueError(f"{ssp}: needs one parachute (initialVelocity) and NylonLine lines (unstretchedLength, KRL)")
    return Nominal(name, parachute, lines, length, krl, velocity, structure.step_size, structure.stop_time)


# --- the draws ----------------------------------------------------------------------------------


@dataclass
class Distributions:
    length_tolerance: float = 0.0075  # shortest-to-longest spread, fraction of the nominal length
    speed_scatter: float = 0.05  # relative sd of initialVelocity
    material_scatter: float = 0.05  # sd of KRL / nominal KRL

    def check(self):
        for k, v in vars(self).items():
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{k} must be finite and >= 0, not {v}")
        if self.length_tolerance >= 2:
            raise ValueError("length_tolerance must be below 2 (lengths would reach 0)")


def draw(nominal, runs, seed, dist=None):
    """`runs` override dicts ({"line3.unstretchedLength": ..., "parachute.initialVelocity": ...,
    "line3.KRL": ...}), drawn run by run from one `default_rng(seed)`: per run first one uniform per
    line, then one normal for the speed, then one normal per line; every number is drawn whatever
    the scatter (a zero scatter only scales it away), so the draws of one quantity do not depend on
    the others' settings and a shorter sweep is a prefix of a longer one."""
    dist = dist or Distributions()
    dist.check()
    rng = np.random.default_rng(seed)
    n = len(nominal.lines)
    out = []
    for _ in range(runs):
        u = rng.uniform(-0.5, 0.5, size=n)
        z_speed = rng.standard_normal()
        z_krl = rng.standard_normal(size=n)
        o = {}
        for line, ui in zip(nominal.lines, u):
            o[f"{line}.unstretchedLength"] = float(nominal.length[line] * (1.0 + dist.length_tolerance * ui))
        o[f"{nominal.parachute}.initialVelocity"] = float(max(0.0, nominal.velocity * (1.0 + dist.speed_scatter * z_speed)))
        for line, zi in zip(nominal.lines, z_krl):
            o[f"{line}.KRL"] = float(nominal.krl[line] * max(0.0, 1.0 + dist.material_scatter * zi))
        out.append(o)
    return out


# --- one run (a Dask task) ----------------------------------------------------------------------


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def local_ssp(path, data, digest):
    """The SSP on this machine: `path` if it exists here with the right SHA-256, else the bytes
    `data` written once to a temporary file named after the digest."""
    if path and os.path.isfile(path) and _sha256(path) == digest:
        return path
    if data is None:
        raise FileNotFoundError(f"{path} is not on this worker ({socket.gethostname()}) and no SSP bytes were sent")
    cache = Path(tempfile.gettempdir()) / f"madlot-sweep-{digest[:20]}.ssp"
    if not (cache.is_file() and _sha256(cache) == digest):
        tmp = cache.with_name(f"{cache.name}.{os.getpid()}.tmp")
        tmp.write_bytes(data)
        os.replace(tmp, cache)
    return str(cache)


def run_one(task, ssp, ssp_data, digest, nominal, stop):
    """One system run; returns the row (a dict). Never raises: a failure is a row with its error."""
    index, overrides = task
    row = {"run": index, "status": "ok", "error": ""}
    row.update(overrides)
    t_wall, t_cpu = time.perf_counter(), time.thread_time()
    try:
        path = local_ssp(ssp, ssp_data, digest)
        p = nominal.parachute
        record = [f"{p}.axialForce", f"{p}.payloadDeceleration"] + [f"{line}.tension" for line in nominal.lines]
        res = _master().run(path, record, stop_time=stop, overrides=overrides, every=1)
        t = np.asarray(res.time)
        peaks = np.array([np.max(res.series[f"{line}.tension"]) for line in nominal.lines])
        if not np.all(np.isfinite(peaks)):
            raise FloatingPointError("a line's tension is not finite")
        for line, pk in zip(nominal.lines, peaks):
            row[f"{line}.peakTension"] = float(pk)
        mean = float(np.mean(peaks))
        k = int(np.argmax(peaks))
        lengths = np.array([overrides.get(f"{line}.unstretchedLength", nominal.length[line]) for line in nominal.lines])
        axial = np.asarray(res.series[f"{p}.axialForce"])
        decel = np.asarray(res.series[f"{p}.payloadDeceleration"])
        line_k = np.asarray(res.series[f"{nominal.lines[k]}.tension"])
        row.update(
            {
                "meanPeakTension": mean,
                "maxPeakTension": float(peaks[k]),
                "overloadFactor": float(peaks[k] / mean) if mean > 0 else float("nan"),
                "maxLine": nominal.lines[k],
                "maxLineIsShortest": bool(lengths[k] == lengths.min()),
                "shortestLine": nominal.lines[int(np.argmin(lengths))],
                "maxLinePeakTime": float(t[int(np.argmax(line_k))]),
                "peakAxialForce": float(axial.max()),
                "peakAxialForceTime": float(t[int(np.argmax(axial))]),
                "peakDecelerationG": float(decel.max() / G0),
                "peakDecelerationTime": float(t[int(np.argmax(decel))]),
            }
        )
    except Exception as e:  # noqa: BLE001  (every failure becomes a row)
        row["status"] = "failed"
        row["error"] = f"{type(e).__name__}: {e}".replace("\n", " ")[:2000]
        row["traceback"] = traceback.format_exc()
    row["wallSeconds"] = time.perf_counter() - t_wall
    row["cpuSeconds"] = time.thread_time() - t_cpu
    row["worker"] = f"{socket.gethostname()}:{os.getpid()}"
    return row


# --- the sweep ----------------------------------------------------------------------------------


@dataclass
class SweepResult:
    nominal: Nominal
    dist: Distributions
    seed: int
    stop: float
    rows: list  # one dict per run, in run order
    wall_seconds: float
    columns: list = field(default_factory=list)

    def ok(self):
        return [r for r in self.rows if r["status"] == "ok"]

    def failures(self):
        return [r for r in self.rows if r["status"] != "ok"]

    def overload(self):
        return np.array([r["overloadFactor"] for r in self.ok()])


def upload_code(client):
    """Sends systems/master.py and this file to the scheduler and every worker, present and future
    (`client.upload_file`; they land in each one's local directory, which is on its sys.path), so
    that a cluster's machines need no copy of this repository."""
    here = Path(__file__).resolve().parent
    client.upload_file(str(here / "master.py"), load=False)
    client.upload_file(str(here / "sweep.py"), load=False)


def _columns(nominal):
    p = nominal.parachute
    cols = ["run", "status", "error", f"{p}.initialVelocity"]
    cols += [f"{line}.unstretchedLength" for line in nominal.lines]
    cols += [f"{line}.KRL" for line in nominal.lines]
    cols += [
        "overloadFactor",
        "maxLine",
        "maxLineIsShortest",
        "shortestLine",
        "maxPeakTension",
        "meanPeakTension",
        "maxLinePeakTime",
        "peakAxialForce",
        "peakAxialForceTime",
        "peakDecelerationG",
        "peakDecelerationTime",
    ]
    cols += [f"{line}.peakTension" for line in nominal.lines]
    cols += ["wallSeconds", "cpuSeconds", "worker"]
    return cols


class _Progress:
    """Dask's text progress bar on a terminal; on a pipe or a log file, one line every 5 %."""

    def __init__(self, futures, show):
        self.n = len(futures)
        self.done = 0
        self.failed = 0
        self.t0 = time.perf_counter()
        self.next_log = 0.05
        self.thread = None
        self.tty = show and sys.stdout.isatty()
        self.log = show and not self.tty
        if self.tty:
            import threading

            from distributed.diagnostics.progressbar import progress

            self.thread = threading.Thread(target=progress, args=(futures,), kwargs={"notebook": False, "multi": False}, daemon=True)
            self.thread.start()

    def update(self, row):
        self.done += 1
        self.failed += row["status"] != "ok"
        if self.log and (self.done / self.n >= self.next_log or self.done == self.n):
            el = time.perf_counter() - self.t0
            eta = el / self.done * (self.n - self.done)
            print(f"sweep: {self.done}/{self.n} runs ({self.failed} failed), {el:.0f} s, about {eta:.0f} s to go", file=sys.stderr, flush=True)
            while self.next_log <= self.done / self.n:
                self.next_log += 0.05

    def close(self):
        if self.thread is not None:
            self.thread.join(timeout=5)


def sweep(ssp, runs, seed=1, stop=1.2, dist=None, client=None, workers=2, scheduler=None, out=None, progress=False):
    """Runs `runs` draws of the system `ssp`; returns a `SweepResult`. `client`: an existing
    dask.distributed Client; else `scheduler` (an address) or a LocalCluster of `workers` processes.
    `out`: a CSV path that gets each row as it finishes (completion order; `write_csv` rewrites it
    in run order at the end)."""
    from distributed import Client, LocalCluster, as_completed

    dist = dist or Distributions()
    ssp = str(Path(ssp).resolve())
    nominal = read_nominal(ssp)
    tasks = list(enumerate(draw(nominal, runs, seed, dist)))
    data = Path(ssp).read_bytes()
    digest = hashlib.sha256(data).hexdigest()
    cluster = own_client = None
    if client is None:
        if scheduler:
            client = own_client = Client(scheduler)
        else:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = own_client = Client(cluster)
    cols = _columns(nominal)
    rows = []
    t0 = time.perf_counter()
    try:
        upload_code(client)
        data_f = client.scatter(data, broadcast=True, hash=False)
        futures = client.map(
            run_one, tasks, ssp=ssp, ssp_data=data_f, digest=digest, nominal=nominal, stop=stop, pure=False
        )
        index = {f.key: i for f, (i, _) in zip(futures, tasks)}
        bar = _Progress(futures, progress)
        live = None
        if out:
            live = open(out, "w", newline="")
            w = csv.DictWriter(live, fieldnames=cols, extrasaction="ignore")
            w.writeheader()
        try:
            for fut in as_completed(futures):
                if fut.status == "finished":
                    row = fut.result()
                else:  # the task itself failed (e.g. its worker died): still a row
                    i = index[fut.key]
                    try:
                        exc = fut.exception()
                    except BaseException as e:  # noqa: BLE001  (cancelled)
                        exc = e
                    row = {"run": i, "status": "failed", "error": f"{type(exc).__name__}: {exc}"[:2000], **tasks[i][1]}
                rows.append(row)
                if live:
                    w.writerow(row)
                    live.flush()
                bar.update(row)
                fut.release()
        finally:
            if live:
                live.close()
            bar.close()
    finally:
        wall = time.perf_counter() - t0
        if own_client is not None:
            own_client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: r["run"])
    return SweepResult(nominal, dist, seed, stop, rows, wall, cols)


# --- outputs ------------------------------------------------------------------------------------


def write_csv(result, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=result.columns, extrasaction="ignore")
        w.writeheader()
        for r in result.rows:
            w.writerow(r)


def percentiles(result):
    x = result.overload()
    if len(x) == 0:
        return {}
    return {"p50": float(np.percentile(x, 50)), "p95": float(np.percentile(x, 95)), "p99": float(np.percentile(x, 99)), "max": float(x.max())}


def histogram(result, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = result.overload()
    pc = percentiles(result)
    fig, ax = plt.subplots(figsize=(8, 4.8), dpi=110)
    if len(x):
        ax.hist(x, bins=max(10, min(60, int(np.sqrt(len(x)) * 2))), color="#7a9cc6", edgecolor="white")
        for key, label, style in (("p50", "median", "-"), ("p95", "95th percentile", "--"), ("p99", "99th percentile", ":")):
            ax.axvline(pc[key], color="k", linestyle=style, label=f"{label} {pc[key]:.4f}")
        ax.legend()
    d = result.dist
    n_ok, n = len(x), len(result.rows)
    ax.set_title(
        f"{result.nominal.name}: overload factor of the most loaded line, {n_ok} runs"
        + (f" ({n - n_ok} failed)" if n_ok != n else "")
        + (f"\nmedian {pc['p50']:.4f}, p95 {pc['p95']:.4f}, p99 {pc['p99']:.4f}" if pc else "")
        + f"\nlength tolerance {d.length_tolerance:g}, speed sd {d.speed_scatter:g}, KRL sd {d.material_scatter:g}, seed {result.seed}",
        fontsize=9,
    )
    ax.set_xlabel("overload factor = max line peak tension / mean line peak tension")
    ax.set_ylabel("runs")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)


_TEXT_COLUMNS = ("status", "error", "maxLine", "shortestLine", "worker")


def read_csv(path, ssp, seed=None, stop=1.2, dist=None):
    """A table of `write_csv` (or the rows an interrupted sweep had written) as a `SweepResult`, to
    summarize and plot again; `ssp` gives the element names, the other arguments only label it."""
    nominal = read_nominal(ssp)
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if k in _TEXT_COLUMNS:
                    row[k] = v
                elif k == "run":
                    row[k] = int(v)
                elif k == "maxLineIsShortest":
                    row[k] = v == "True"
                else:
                    row[k] = float(v) if v != "" else None
            rows.append(row)
    rows.sort(key=lambda r: r["run"])
    return SweepResult(nominal, dist or Distributions(), seed, stop, rows, float("nan"), _columns(nominal))


def summary(result, planned=None):
    ok = result.ok()
    wall = f", wall {result.wall_seconds:.1f} s" if math.isfinite(result.wall_seconds) else ""
    part = f" (partial: {len(result.rows)} of {planned} planned)" if planned and planned != len(result.rows) else ""
    lines = [f"sweep {result.nominal.name}: {len(result.rows)} runs{part}, {len(result.failures())} failed{wall}"]
    if ok:
        pc = percentiles(result)
        cpu = np.array([r["cpuSeconds"] for r in ok])
        dec = np.array([r["peakDecelerationG"] for r in ok])
        shortest = np.mean([r["maxLineIsShortest"] for r in ok])
        late = sum(r["peakAxialForceTime"] >= result.stop - 2 * result.nominal.step_size for r in ok)
        lines.append(f"  overload factor: median {pc['p50']:.4f}, p95 {pc['p95']:.4f}, p99 {pc['p99']:.4f}, max {pc['max']:.4f}")
        lines.append(f"  the shortest line was the most loaded in {100 * shortest:.1f} % of the runs")
        lines.append(f"  peak deceleration: {dec.min():.2f} .. {dec.max():.2f} g (median {np.median(dec):.2f} g)")
        lines.append(f"  CPU per run: mean {cpu.mean():.2f} s (min {cpu.min():.2f}, max {cpu.max():.2f})")
        if late:
            lines.append(f"  WARNING: {late} runs peak at the end of the window ({result.stop} s): the stop time is too short")
    for r in result.failures()[:5]:
        lines.append(f"  run {r['run']} failed: {r['error']}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog=__doc__.split("\n\n", 2)[2],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("ssp", help="the system (an SSP of ./fmu-build --system)")
    ap.add_argument("--runs", type=int, help="number of runs (required unless --from-csv)")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (default: a LocalCluster here)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stop", type=float, default=1.2, help="simulated seconds per run (default 1.2; the opening peak of parachute-28 is at about 0.8 s)")
    ap.add_argument("--out", default="sweep.csv", help="the table (default sweep.csv)")
    ap.add_argument("--histogram", default="overload.png", help="the overload-factor histogram, PNG (default overload.png)")
    ap.add_argument("--length-tolerance", type=float, default=0.0075, help="shortest-to-longest line length spread as a fraction of the nominal; uniform (default 0.0075)")
    ap.add_argument("--speed-scatter", type=float, default=0.05, help="relative sd of the deployment speed initialVelocity; normal (default 0.05)")
    ap.add_argument("--material-scatter", "--strength-scatter", dest="material_scatter", type=float, default=0.05, help="sd of each line's KRL around its nominal; normal, clipped at >= 0 (default 0.05)")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--from-csv", metavar="TABLE", help="run nothing: summarize and plot TABLE (a sweep's table, or what an interrupted sweep had written); the options label it")
    a = ap.parse_args(argv)
    dist = Distributions(a.length_tolerance, a.speed_scatter, a.material_scatter)
    try:
        dist.check()
    except ValueError as e:
        ap.error(str(e))
    if a.from_csv:
        res = read_csv(a.from_csv, a.ssp, seed=a.seed, stop=a.stop, dist=dist)
        histogram(res, a.histogram)
        print(summary(res, planned=a.runs), file=sys.stderr)
        print(f"  wrote {a.histogram}", file=sys.stderr)
        return 1 if not res.ok() else 0
    if a.runs is None or a.runs < 1:
        ap.error("--runs N (>= 1) is required")
    res = sweep(a.ssp, a.runs, seed=a.seed, stop=a.stop, dist=dist, workers=a.workers, scheduler=a.scheduler, out=a.out, progress=not a.no_progress)
    write_csv(res, a.out)
    histogram(res, a.histogram)
    print(summary(res), file=sys.stderr)
    print(f"  wrote {a.out} and {a.histogram}", file=sys.stderr)
    return 1 if not res.ok() else 0


if __name__ == "__main__":
    sys.exit(main())
