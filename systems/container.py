"""The whole system as one FMU, for simulators that load one FMU and no SSP: an FMU container
(fmu-manipulation-toolbox's `fmucontainer`) built from an SSP of `./fmu-build --system`.

    python systems/container.py systems/parachute-8.ssp [--out parachute-8.fmu]
    fmpy simulate parachute-8.fmu --stop-time 2 --output-interval 1e-3

fmucontainer 2.0 reads an SSP's connections but not its parameter sets, so this writes its JSON
description instead: the SSD's components as embedded FMUs (instances of the two FMUs), its
connections as links, every parameter set as start values, and as the container's outputs the
Parachute's outputs and each line's tension and strain (`line[i].tension`, `line[i].strain`). The lines' inputs also get start values:
the Parachute's initial outputs (asked of the Parachute FMU itself in initialization mode), so
that each line starts at the length and rate the Parachute will give it (the container
initializes the loop Parachute -> lines -> Parachute without passing values around it).
"""

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

from fmpy import extract

sys.path.insert(0, str(Path(__file__).resolve().parent))
import master  # noqa: E402

PARACHUTE_OUTPUTS = ["canopyPosition", "canopyVelocity", "payloadPosition", "payloadVelocity", "axialForce", "payloadDeceleration", "canopyDragArea"]


def initial_outputs(fmu_path, parameters, names):
    """The Parachute's outputs at line stretch for these parameters."""
    d = extract(str(fmu_path))
    u = master.Instance(master.Component("parachute", "", parameters), d)
    u.fmu.setupExperiment(startTime=0.0)
    u.fmu.enterInitializationMode()
    for name, (_, value) in parameters.items():
        u.set(name, value)
    values = dict(zip(names, u.get_real(names)))
    u.fmu.freeInstance()
    shutil.rmtree(d, ignore_errors=True)
    return values


def describe(structure, chute_initial):
    fmus, paths, starts, outputs = [], {}, [], []
    for c in structure.components:
        name = f"{c.name}.fmu"
        fmus.append(name)
        paths[name] = Path(c.source).name
        for p, (_, value) in c.parameters.items():
            starts.append([name, p, value])
    links = [[f"{se}.fmu", sc, f"{ee}.fmu", ec] for se, sc, ee, ec in structure.connections]
    for se, sc, ee, ec in structure.connections:
        if se == "parachute":
            starts.append([f"{ee}.fmu", ec, chute_initial[sc]])
    for o in PARACHUTE_OUTPUTS:
        outputs.append(["parachute.fmu", o, o])
    for i, c in enumerate(structure.components[1:], 1):
        for port in ("tension", "strain"):
            outputs.append([f"{c.name}.fmu", port, f"line[{i}].{port}"])
    return {"name": "system.fmu", "step_size": structure.step_size, "fmu": fmus, "path": paths, "link": links, "start": starts, "output": outputs}


def build(ssp, out):
    out = Path(out).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        with zipfile.ZipFile(ssp) as z:
            z.extractall(tmp / "ssp")
        structure = master.parse_ssd(tmp / "ssp" / "SystemStructure.ssd")
        fmus = tmp / "fmus"
        fmus.mkdir()
        for c in structure.components:
            shutil.copy(tmp / "ssp" / c.source, fmus / Path(c.source).name)
        chute = structure.components[0]
        ports = sorted({sc for se, sc, _, _ in structure.connections if se == "parachute"})
        desc = describe(structure, initial_outputs(fmus / Path(chute.source).name, chute.parameters, ports))
        desc["name"] = out.name
        (fmus / "container.json").write_text(json.dumps(desc, indent=1))
        exe = shutil.which("fmucontainer") or str(Path(sys.executable).parent / "fmucontainer")
        r = subprocess.run([exe, "-container", "container.json", "-fmu-directory", str(fmus)], capture_output=True, text=True)
        built = fmus / out.name
        if r.returncode != 0 or not built.exists():
            raise RuntimeError(f"fmucontainer failed:\n{r.stdout}\n{r.stderr}")
        shutil.move(str(built), out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ssp")
    ap.add_argument("--out", help="default: the SSP's name with .fmu, in the working directory")
    a = ap.parse_args(argv)
    out = a.out or Path(a.ssp).with_suffix(".fmu").name
    print(f"container.py: wrote {build(a.ssp, out)}", file=sys.stderr)


if __name__ == "__main__":
    main()
