"""Runs an SSP of `./fmu-build --system` in libcosim (libcosimpy), straight from the file.

    python systems/libcosim_run.py systems/parachute-8.ssp [--stop 2] [--csv out.csv]
        [--set parachute.payloadMass=120 ...]

libcosim reads the SSD itself (`CosimExecution.from_ssp_file`): components, inline parameter
sets, connections and the step of the OSP `FixedStepAlgorithm` annotation. `--set` values are
applied after loading with `real_initial_value` / `boolean_initial_value`, which libcosim
applies at initialization. `run(...)` returns the same `Result` as `systems/master.py`.
"""

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import master  # noqa: E402  (the Result type and the SSD reader are shared)

from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402


def run(ssp, record, stop_time=None, overrides=None, every=1):
    """Runs the system to `stop_time` (default: the SSD's); records `record` ("element.variable")
    at every `every`-th communication point after the start (t = every*h, 2*every*h, ...)."""
    log_output_level(CosimLogLevel.ERROR)
    structure = master.parse_ssd_from_ssp(ssp)
    stop = stop_time if stop_time is not None else structure.stop_time
    ex = CosimExecution.from_ssp_file(ssp_path=str(ssp))
    index = {s.name.decode(): s.index for s in ex.slave_infos()}
    refs = {}
    for name, i in index.items():
        refs[name] = {v.name.decode(): (v.reference, v.type) for v in ex.slave_variables(i)}
    for key, value in (overrides or {}).items():
        element, name = key.split(".", 1)
        ref, _ = refs[element][name]
        if isinstance(value, bool):
            ex.boolean_initial_value(index[element], ref, value)
        elif isinstance(value, str):
            ex.string_initial_value(index[element], ref, value)
        else:
            ex.real_initial_value(index[element], ref, float(value))
    h = structure.step_size
    n = int(round(stop / h))
    obs = CosimObserver.create_time_series(buffer_size=n + 2)
    ex.add_observer(obs)
    targets = []
    for key in record:
        element, name = key.split(".", 1)
        ref, _ = refs[element][name]
        obs.start_time_series(index[element], value_reference=ref, variable_type=CosimVariableType.REAL)
        targets.append((key, index[element], ref))
    t0 = time.perf_counter()
    if not ex.simulate_until(int(round(stop * 1e9))):
        raise RuntimeError(f"libcosim stopped before {stop} s: {ex.status()}")
    wall = time.perf_counter() - t0
    res = master.Result()
    for j, (key, i, ref) in enumerate(targets):
        # From step 1: libcosimpy 0.0.6 trims its sample arrays by counting step numbers equal
        # to 0, so asking from step 0 drops the last sample instead of none.
        times, steps, values = obs.time_series_real_samples(i, ref, from_step=1, sample_count=n)
        if len(values) != n:
            raise RuntimeError(f"libcosim returned {len(values)} samples of {key}, expected {n}")
        if j == 0:
            res.time = [t * 1e-9 for t in times][every - 1 :: every]
        res.series[key] = values[every - 1 :: every]
    res.wall_time = wall
    return res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp")
    ap.add_argument("--stop", type=float)
    ap.add_argument("--csv")
    ap.add_argument("--every", type=int, default=10)
    ap.add_argument("--set", action="append", default=[], metavar="ELEMENT.NAME=VALUE")
    ap.add_argument("--record", action="append")
    a = ap.parse_args(argv)
    structure = master.parse_ssd_from_ssp(a.ssp)
    record = a.record or master.default_record(structure)
    res = run(a.ssp, record, stop_time=a.stop, overrides=master.parse_set(a.set), every=a.every)
    master.write_csv(res, record, a.csv)
    print(f"libcosim: {res.time[-1]} s simulated in {res.wall_time:.2f} s wall", file=sys.stderr)


if __name__ == "__main__":
    main()
