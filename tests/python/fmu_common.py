"""Shared helpers for the NylonLine.fmu tests: paths, a logger that records, the drop-test master."""

import json
import math
import os
import subprocess
from pathlib import Path

from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2StepFinishedTYPE,
)

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("NYLONLINE_FMU", ROOT / "NylonLine.fmu"))
DATA = Path(__file__).resolve().parent / "data"

FT = 0.3048
LBF = 4.4482216152605
G = 32.155  # the listings' gravity, ft/s^2


def variables(md):
    return {v.name: v.valueReference for v in md.modelVariables}


class Recorder:
    """fmi2 callbacks whose logger keeps (status, category, message)."""

    def __init__(self):
        self.messages = []

        def log(env, name, status, category, message):
            self.messages.append((status, category.decode() if category else "", message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(0)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(0)
        self.callbacks.stepFinished = fmi2StepFinishedTYPE(0)
        self.callbacks.componentEnvironment = None

    def errors(self):
        return [m for s, c, m in self.messages if s == 3]


def slave(unzipdir, md, name="line", guid=None, logging=True, recorder=None):
    rec = recorder or Recorder()
    fmu = FMU2Slave(guid=guid or md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate(callbacks=rec.callbacks, loggingOn=logging)
    return fmu, rec


def madlot_reference(material, lo_ft, height_ft, mass_slug, duration, dt=1e-5):
    """The library's own MADLOT run (examples/fmu_droptest_ref.rs)."""
    exe = ROOT / "target" / "release" / "examples" / "fmu_droptest_ref"
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "--example", "fmu_droptest_ref"], cwd=ROOT, check=True)
    out = subprocess.run([str(exe), material, str(lo_ft), str(height_ft), str(mass_slug), str(duration), str(dt)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def cosimulate_drop(unzipdir, md, material, lo_ft, height_ft, mass_slug, duration, h):
    """A sled of mass M hanging from the line (the FMU), dropped from `height` ft.

    The sled's equation of motion dV/dt = g - F/M is integrated here; the line only sees its length
    and the relative velocity. Per step: inputs (X_i, V_mid) with the predicted midpoint velocity
    V_mid = V_i + a_i h/2, fmi2DoStep, then the trapezoid rule with F_i and F_{i+1}.
    Returns (first peak load lbf, its time s): the largest load while the sled still moves down.
    """
    vr = variables(md)
    fmu, _ = slave(unzipdir, md, name="drop", logging=False)
    v0 = math.sqrt(2.0 * G * height_ft)
    fmu.setupExperiment(startTime=0.0)
    fmu.setString([vr["material"]], [material])
    fmu.setReal([vr["unstretchedLength"], vr["length"], vr["relativeVelocity"]], [lo_ft * FT, lo_ft * FT, v0 * FT])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    x, v = lo_ft, v0
    f = fmu.getReal([vr["tension"]])[0] / LBF
    n = int(round(duration / h))
    peak, peak_t = f, 0.0
    for i in range(n):
        t = i * h
        a = G - f / mass_slug
        v_mid = v + 0.5 * h * a
        fmu.setReal([vr["length"], vr["relativeVelocity"]], [x * FT, v_mid * FT])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        f1 = fmu.getReal([vr["tension"]])[0] / LBF
        v1 = v + h * (G - 0.5 * (f + f1) / mass_slug)
        x += h * v_mid
        v, f = v1, f1
        if v < 0.0:
            break
        if f > peak:
            peak, peak_t = f, t + h
    fmu.terminate()
    fmu.freeInstance()
    return peak, peak_t
