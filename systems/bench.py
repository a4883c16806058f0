"""Benchmark of the 8-line parachute system (docs/performance.md): 2 s simulated at the SSP's
0.1 ms communication step, in libcosim (from the SSP file) and in the fmpy master.

    python systems/bench.py [--repeat 3] [--stop 2]

Prints, per master, the wall time of each repeat (the best is the one to quote), the real-time
factor (simulated time over wall time) and, for the fmpy master, the share of the wall time spent
inside each unit's fmi2DoStep (timed around each call). For libcosim the share per library comes
from a sampling profiler: run `perf record -F 999 -- python systems/bench.py --libcosim-only` and
`perf report --sort dso` (NylonLine.so and Parachute.so are separate files of the same library).
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import libcosim_run  # noqa: E402
import master  # noqa: E402


def fmpy_timed(ssp, stop):
    """The fmpy master's loop with each unit's fmi2DoStep timed; returns (wall, {model: seconds})."""
    m = master.Master(ssp, stop_time=stop)
    h = m.structure.step_size
    n = int(round(stop / h))
    spent = {}
    kinds = {name: u.md.coSimulation.modelIdentifier for name, u in m.units.items()}
    t0 = time.perf_counter()
    for i in range(n):
        for name, u in m.units.items():
            s = time.perf_counter()
            u.fmu.doStep(currentCommunicationPoint=m.time, communicationStepSize=h)
            spent[kinds[name]] = spent.get(kinds[name], 0.0) + time.perf_counter() - s
        m.steps += 1
        m.time = m.start_time + m.steps * h
        m.exchange()
    wall = time.perf_counter() - t0
    m.close()
    return wall, spent


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--stop", type=float, default=2.0)
    ap.add_argument("--system", default="parachute-8")
    ap.add_argument("--libcosim-only", action="store_true")
    ap.add_argument("--worker-threads", type=int, help="libcosim's numWorkerThreads (default: the system file's; -1: none set, libcosim's own pool)")
    a = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        ssp = Path(tmp) / f"{a.system}.ssp"
        system = HERE / f"{a.system}.json"
        if a.worker_threads is not None:
            desc = json.loads(system.read_text())
            desc["worker_threads"] = a.worker_threads
            if a.worker_threads < 0:
                del desc["worker_threads"]
            desc["line"]["material"] = str((HERE / desc["line"]["material"]).resolve()) if desc["line"]["material"].endswith(".json") else desc["line"]["material"]
            system = Path(tmp) / f"{a.system}.json"
            system.write_text(json.dumps(desc))
        subprocess.run([str(HERE.parent / "fmu-build"), "--system", str(system), "--output", str(ssp)], check=True, capture_output=True)
        threads = {None: "as the system file sets them", -1: "libcosim's own pool"}.get(a.worker_threads, a.worker_threads)
        print(f"{a.system}: {a.stop} s simulated at the SSP's step, best of {a.repeat}; libcosim worker threads: {threads}")
        walls = []
        for _ in range(a.repeat):
            r = libcosim_run.run(ssp, ["line1.tension"], stop_time=a.stop, every=1000)
            walls.append(r.wall_time)
        best = min(walls)
        print(f"libcosim: wall {', '.join(f'{w:.2f}' for w in walls)} s; best {best:.2f} s, real-time factor {a.stop / best:.2f}")
        if a.libcosim_only:
            return
        walls, shares = [], []
        for _ in range(a.repeat):
            w, spent = fmpy_timed(ssp, a.stop)
            walls.append(w)
            shares.append(spent)
        i = min(range(len(walls)), key=walls.__getitem__)
        parts = ", ".join(f"{k} fmi2DoStep {100 * v / walls[i]:.0f} %" for k, v in sorted(shares[i].items()))
        print(f"fmpy master: wall {', '.join(f'{w:.2f}' for w in walls)} s; best {walls[i]:.2f} s, real-time factor {a.stop / walls[i]:.2f}; {parts}; the rest is the master (Python, ctypes)")


if __name__ == "__main__":
    main()
