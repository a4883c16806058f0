"""NylonLine.fmu through independent importers: fmpy (validate, simulate, FMU2Slave), fmutool,
libcosimpy, a state restored in another process, and a drop test co-simulated against MADLOT."""

import csv
import math
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmu_common import DATA, FMU, Recorder, cosimulate_drop, madlot_reference, slave, variables


@pytest.fixture(scope="module")
def md():
    return read_model_description(str(FMU), validate=True)


@pytest.fixture(scope="module")
def unzipdir(tmp_path_factory):
    d = tmp_path_factory.mktemp("fmu")
    return extract(str(FMU), unzipdir=str(d))


def started(unzipdir, md, **params):
    fmu, rec = slave(unzipdir, md)
    vr = variables(md)
    fmu.setupExperiment(startTime=0.0)
    for k, v in params.items():
        if isinstance(v, str):
            fmu.setString([vr[k]], [v])
        else:
            fmu.setReal([vr[k]], [v])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, rec, vr


def triangle(t, l0=1.0, strain=0.15, v=1.5):
    half = strain * l0 / v
    k = math.floor(t / half + 1e-9)
    tau = t - k * half
    return (l0 + v * tau, v) if k % 2 == 0 else (l0 + strain * l0 - v * tau, -v)


def drive(fmu, vr, t0, n, h):
    out = []
    for i in range(n):
        t = t0 + i * h
        length, v = triangle(t)
        fmu.setReal([vr["length"], vr["relativeVelocity"]], [length, v])
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out.append(fmu.getReal([vr[n] for n in ("tension", "strain", "creepStrain", "residualStrain", "maxStrain")]))
    return out


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(FMU)) == []


def test_fmutool_check_passes():
    exe = shutil.which("fmutool")
    assert exe, "fmutool (fmu-manipulation-toolbox) not on PATH"
    r = subprocess.run([exe, "-input", str(FMU), "-check"], capture_output=True, text=True)
    text = r.stdout + r.stderr
    assert r.returncode == 0, text
    assert "compliant with FMI-2.0" in text and "No semantic error" in text, text


def test_model_description_capabilities(md):
    cs = md.coSimulation
    assert cs.modelIdentifier == "NylonLine"
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    units = {u.name: {d.name for d in u.displayUnits} for u in md.unitDefinitions}
    assert units["N"] == {"lbf"} and units["m"] == {"ft", "in"} and units["m/s"] == {"ft/s"}


def test_fmpy_simulate_cli_with_an_input_csv(tmp_path, md):
    out = tmp_path / "out.csv"
    r = subprocess.run(
        [shutil.which("fmpy") or "fmpy", "simulate", str(FMU), "--validate", "--input-file", str(DATA / "stretch_release.csv"),
         "--stop-time", "0.5", "--output-interval", "0.001", "--output-file", str(out)],
        capture_output=True, text=True,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    rows = list(csv.DictReader(out.open()))
    t = np.array([float(r["time"]) for r in rows])
    tension = np.array([float(r["tension"]) for r in rows])
    strain = np.array([float(r["strain"]) for r in rows])
    # fmpy holds the inputs over each step and the unit moves length + v*h: the strain follows the
    # prescribed ramp exactly (to rounding), one step after the inputs were given.
    expect = np.array([max(triangle(min(x, 0.4) - 1e-3)[0] + triangle(min(x, 0.4) - 1e-3)[1] * 1e-3 - 1.0, 0.0) if x <= 0.4 else 0.0 for x in t])
    assert np.max(np.abs(strain[1:] - expect[1:])) < 1e-9
    # loading peaks at the turns (0.1 s, 0.3 s), the second lower (history), slack once released
    i1, i2 = np.argmax(tension[t < 0.2]), np.argmax(np.where(t >= 0.2, tension, 0))
    assert abs(t[i1] - 0.1) < 2e-3 and abs(t[i2] - 0.3) < 2e-3
    assert 0 < tension[i2] < tension[i1]
    assert np.all(tension[t > 0.41] == 0.0)


def test_fmu2slave_rejections_are_errors_with_a_logged_reason(unzipdir, md):
    rec = Recorder()
    with pytest.raises(Exception, match="instantiate"):
        slave(unzipdir, md, guid="{not-the-guid}", recorder=rec)  # fmi2Instantiate gave NULL
    assert any("Wrong GUID" in m for m in rec.errors()), rec.messages

    fmu, rec, vr = started(unzipdir, md)
    drive(fmu, vr, 0.0, 10, 1e-3)
    cases = [
        (lambda: fmu.doStep(currentCommunicationPoint=0.01, communicationStepSize=0.0), "communicationStepSize"),
        (lambda: fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=1e-3), "currentCommunicationPoint"),
        (lambda: fmu.setReal([999], [1.0]), "unknown value reference 999"),
        (lambda: fmu.getReal([999]), "unknown value reference 999"),
        (lambda: fmu.setReal([vr["length"]], [float("nan")]), "must be finite"),
        (lambda: fmu.setReal([vr["relativeVelocity"]], [float("inf")]), "must be finite"),
        (lambda: fmu.setReal([vr["KDP"]], [2.0]), "fixed parameter"),
        (lambda: fmu.setString([vr["material"]], ["warp"]), "fixed parameter"),
        (lambda: fmu.exitInitializationMode(), "Illegal call sequence"),
        (lambda: fmu.deSerializeFMUstate(b"MDLTFMU2\x03\x00" + bytes(40)), "checksum"),
        (lambda: fmu.deSerializeFMUstate(b"MDLTFMU2\x02\x00" + bytes(40)), "version 2 is not supported"),
        (lambda: fmu.deSerializeFMUstate(b"garbage" * 10), "bad magic"),
    ]
    for call, needle in cases:
        state = fmu.serializeFMUstate(fmu.getFMUstate())
        rec.messages.clear()
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == 3
        assert any(needle in m for m in rec.errors()), (needle, rec.messages)
        assert fmu.serializeFMUstate(fmu.getFMUstate()) == state, f"{needle}: the instance changed"
    fmu.terminate()
    fmu.freeInstance()


def test_state_restores_bit_for_bit_in_another_process(tmp_path, unzipdir, md):
    fmu, rec, vr = started(unzipdir, md, material="fill", width=0.05)
    drive(fmu, vr, 0.0, 150, 1e-3)
    blob = fmu.serializeFMUstate(fmu.getFMUstate())
    expect = drive(fmu, vr, 0.15, 100, 1e-3)
    fmu.terminate()
    fmu.freeInstance()
    (tmp_path / "state.bin").write_bytes(bytes(blob))
    script = textwrap.dedent(
        f"""
        import json, sys
        sys.path.insert(0, {str(DATA.parent)!r})
        from fmpy import read_model_description
        from fmu_common import slave, variables
        from test_fmu import drive
        md = read_model_description({str(FMU)!r})
        fmu, rec = slave({str(unzipdir)!r}, md)
        vr = variables(md)
        fmu.setFMUstate(fmu.deSerializeFMUstate(open({str(tmp_path / 'state.bin')!r}, 'rb').read()))
        print(json.dumps([[x.hex() for x in row] for row in drive(fmu, vr, 0.15, 100, 1e-3)]))
        """
    )
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    import json

    got = json.loads(r.stdout.strip().splitlines()[-1])
    assert got == [[x.hex() for x in row] for row in expect]


def test_libcosimpy_loads_and_simulates_like_fmpy(unzipdir, md):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    h = 1e-3
    ex = CosimExecution.from_step_size(step_size=int(h * 1e9))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    man = CosimManipulator.create_override()
    ex.add_manipulator(man)
    s = ex.add_local_slave(CosimLocalSlave(fmu_path=str(FMU), instance_name="line1"))
    vrs = {v.name.decode(): v.reference for v in ex.slave_variables(s)}
    ex.real_initial_value(s, vrs["unstretchedLength"], 2.0)
    man.slave_real_values(s, [vrs["length"], vrs["relativeVelocity"]], [2.2, 0.5])
    ex.simulate_until(int(0.2e9))
    cosim = obs.last_real_values(s, [vrs["tension"], vrs["strain"]])

    fmu, rec, vr = started(unzipdir, md, unstretchedLength=2.0, length=2.2, relativeVelocity=0.5)
    for i in range(200):
        fmu.setReal([vr["length"], vr["relativeVelocity"]], [2.2, 0.5])
        fmu.doStep(currentCommunicationPoint=i * h, communicationStepSize=h)
    ref = fmu.getReal([vr["tension"], vr["strain"]])
    fmu.terminate()
    fmu.freeInstance()
    # the override sets length 2.2 m and v 0.5 m/s at every step start, as the fmpy loop does
    assert cosim[0] > 0.0
    assert cosim == pytest.approx(ref, rel=1e-12)


@pytest.mark.parametrize("material,lo,height,mass", [("cord", 3.28, 2.86, 0.274), ("warp", 3.28, 2.0, 0.05)])
def test_droptest_cosimulation_converges_to_madlot(unzipdir, md, material, lo, height, mass):
    ref = madlot_reference(material, lo, height, mass, 0.5)["first_peak_load_lbf"]
    errors = {}
    for h in (1e-3, 1e-4):
        peak, _ = cosimulate_drop(unzipdir, md, material, lo, height, mass, 0.5, h)
        errors[h] = abs(peak - ref) / ref
    assert errors[1e-4] < 0.01, errors
    assert errors[1e-4] <= errors[1e-3] + 1e-6, errors
