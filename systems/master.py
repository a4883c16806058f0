"""A plain fmpy master for the flat SSP systems that `./fmu-build --system` writes.

It reads the same SystemStructure.ssd that libcosim runs (components, their FMUs, their inline
parameter sets, the connections and the OSP fixed step), and steps every instance in turn:

    initialization: enter initialization mode everywhere, set the parameters, then pass the
        outputs along the connections until nothing changes (the units have no direct
        feedthrough, so one pass settles), exit initialization mode;
    each communication step from t to t + h (Jacobi, as libcosim's fixed-step algorithm):
        every unit steps from t with the inputs it holds; then every connection copies its
        start's output at t + h to its end's input.

    python systems/master.py systems/parachute-8.ssp [--stop 2] [--step 1e-4] [--csv out.csv]
        [--set parachute.payloadMass=120 --set line3.unstretchedLength=6.68 ...]

As a module: `run(ssp, ...)` returns the recorded series (see `Result`); `systems/sweep.py`
uses it for the Monte-Carlo sweeps.
"""

import argparse
import csv
import shutil
import sys
import tempfile
import zipfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}


@dataclass
class Component:
    name: str
    source: str
    parameters: dict  # name -> (type, value)


@dataclass
class SystemStructure:
    components: list
    connections: list  # (start element, start connector, end element, end connector)
    step_size: float
    stop_time: float


def parse_ssd(path):
    root = ET.parse(path).getroot()
    comps = []
    for c in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        params = {}
        for p in c.findall(".//ssv:Parameter", NS):
            (v,) = list(p)
            kind = v.tag.split("}")[1]
            text = v.get("value")
            value = float(text) if kind == "Real" else (text == "true") if kind == "Boolean" else text
            params[p.get("name")] = (kind, value)
        comps.append(Component(c.get("name"), c.get("source"), params))
    conns = [
        (x.get("startElement"), x.get("startConnector"), x.get("endElement"), x.get("endConnector"))
        for x in root.findall("ssd:System/ssd:Connections/ssd:Connection", NS)
    ]
    exp = root.find("ssd:DefaultExperiment", NS)
    step = exp.find(".//osp:FixedStepAlgorithm", NS)
    return SystemStructure(comps, conns, float(step.get("baseStepSize")), float(exp.get("stopTime")))


@dataclass
class Result:
    """Series at every communication point: `time` and one list per recorded `element.variable`."""

    time: list = field(default_factory=list)
    series: dict = field(default_factory=dict)


class Instance:
    def __init__(self, comp, unzipdir):
        self.name = comp.name
        self.md = read_model_description(unzipdir)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=comp.name,
        )
        self.fmu.instantiate(loggingOn=False)
        self.parameters = comp.parameters

    def set(self, name, value):
        t, r = self.types[name], [self.vr[name]]
        if t == "Real":
            self.fmu.setReal(r, [float(value)])
        elif t == "Boolean":
            self.fmu.setBoolean(r, [bool(value)])
        elif t == "String":
            self.fmu.setString(r, [str(value)])
        else:
            raise ValueError(f"{self.name}.{name}: type {t} not supported")

    def get_real(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])


class Master:
    """The system's instances, initialized and ready to step."""

    def __init__(self, ssp, overrides=None, start_time=0.0, stop_time=None):
        self._dir = Path(tempfile.mkdtemp(prefix="madlot-ssp-"))
        with zipfile.ZipFile(ssp) as z:
            z.extractall(self._dir)
        self.structure = parse_ssd(self._dir / "SystemStructure.ssd")
        unzipped = {}
        self.units = {}
        for c in self.structure.components:
            if c.source not in unzipped:
                unzipped[c.source] = extract(str(self._dir / c.source), unzipdir=str(self._dir / (c.source + ".d")))
            self.units[c.name] = Instance(c, unzipped[c.source])
        self.start_time = start_time
        self.steps = 0
        self.time = start_time
        stop = stop_time if stop_time is not None else self.structure.stop_time
        # connections grouped per (start, end) pair so that each exchange is two calls
        self._links = {}
        for se, sc, ee, ec in self.structure.connections:
            self._links.setdefault((se, ee), ([], []))
            self._links[(se, ee)][0].append(self.units[se].vr[sc])
            self._links[(se, ee)][1].append(self.units[ee].vr[ec])
        overrides = overrides or {}
        for u in self.units.values():
            u.fmu.setupExperiment(startTime=start_time, stopTime=stop)
        for u in self.units.values():
            u.fmu.enterInitializationMode()
            for name, (_, value) in u.parameters.items():
                u.set(name, value)
        for key, value in overrides.items():
            element, name = key.split(".", 1)
            self.units[element].set(name, value)
        self.exchange()
        self.exchange()
        for u in self.units.values():
            u.fmu.exitInitializationMode()

    def exchange(self):
        """Every connection: the start's output to the end's input."""
        for (se, ee), (src, dst) in self._links.items():
            self.units[ee].fmu.setReal(dst, self.units[se].fmu.getReal(src))

    def step(self, h):
        for u in self.units.values():
            # fmpy raises on fmi2Error and fmi2Fatal; fmi2Warning is logged by the unit
            u.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.steps += 1
        # the clock as a product, not a running sum, so that it does not drift
        self.time = self.start_time + self.steps * h
        self.exchange()

    def close(self):
        for u in self.units.values():
            u.fmu.terminate()
            u.fmu.freeInstance()
        # each instance holds a dlopen of its FMU's library (from this run's own folder): close
        # them all, or a process that runs many systems (a sweep's worker) keeps every copy mapped
        for u in self.units.values():
            u.fmu.freeLibrary()
        shutil.rmtree(self._dir, ignore_errors=True)


def run(ssp, record, stop_time=None, step_size=None, overrides=None, every=1):
    """Runs the system; records the Real variables `record` ("element.variable") every `every` steps."""
    m = Master(ssp, overrides=overrides, stop_time=stop_time)
    try:
        h = step_size or m.structure.step_size
        stop = stop_time if stop_time is not None else m.structure.stop_time
        n = int(round(stop / h))
        res = Result(series={r: [] for r in record})
        # one fmi2GetReal per element and sample, not one per variable
        by_element = {}
        for key in record:
            e, v = key.split(".", 1)
            by_element.setdefault(e, ([], []))
            by_element[e][0].append(m.units[e].vr[v])
            by_element[e][1].append(res.series[key])

        def sample():
            res.time.append(m.time)
            for e, (vrs, lists) in by_element.items():
                for out, x in zip(lists, m.units[e].fmu.getReal(vrs)):
                    out.append(x)

        sample()
        for i in range(1, n + 1):
            m.step(h)
            if i % every == 0:
                sample()
        return res
    finally:
        m.close()


def parse_set(items):
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        if value in ("true", "false"):
            out[key] = value == "true"
        else:
            try:
                out[key] = float(value)
            except ValueError:
                out[key] = value
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp")
    ap.add_argument("--stop", type=float)
    ap.add_argument("--step", type=float)
    ap.add_argument("--csv", help="write the series here (default: stdout)")
    ap.add_argument("--every", type=int, default=10, help="record every N-th step (default 10)")
    ap.add_argument("--set", action="append", default=[], metavar="ELEMENT.NAME=VALUE")
    ap.add_argument("--record", action="append", help="element.variable to record (default: the parachute's outputs and every tension)")
    a = ap.parse_args(argv)
    structure = parse_ssd_from_ssp(a.ssp)
    record = a.record or default_record(structure)
    res = run(a.ssp, record, stop_time=a.stop, step_size=a.step, overrides=parse_set(a.set), every=a.every)
    write_csv(res, record, a.csv)


def write_csv(res, record, path=None):
    """The series as CSV (time, then each recorded variable; shortest round-trip floats), to
    `path` or stdout."""
    out = open(path, "w", newline="") if path else sys.stdout
    w = csv.writer(out)
    w.writerow(["time"] + record)
    for i, t in enumerate(res.time):
        w.writerow([repr(t)] + [repr(res.series[r][i]) for r in record])
    if path:
        out.close()


def parse_ssd_from_ssp(ssp):
    with zipfile.ZipFile(ssp) as z, tempfile.TemporaryDirectory() as d:
        z.extract("SystemStructure.ssd", d)
        return parse_ssd(Path(d) / "SystemStructure.ssd")


def default_record(structure):
    lines = [c.name for c in structure.components if c.name != "parachute"]
    return [
        "parachute.payloadVelocity",
        "parachute.canopyVelocity",
        "parachute.axialForce",
        "parachute.payloadDeceleration",
    ] + [f"{line}.tension" for line in lines]


if __name__ == "__main__":
    main()
