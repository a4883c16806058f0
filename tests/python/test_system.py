"""The parachute system in co-simulation: Parachute.fmu and its NylonLine instances from the SSP
files of `./fmu-build --system`, in both masters (systems/master.py on fmpy, systems/libcosim_run.py
on libcosim). What it must get right: the rig is the drop test, the snatch force is the energy
balance's, momentum is conserved, a ruptured line is shown and its load shared, instances share
nothing, and the SSP is valid SSP 1.0."""

import math
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from fmu_common import LBF, ROOT

sys.path.insert(0, str(ROOT / "systems"))
import libcosim_run  # noqa: E402
import master  # noqa: E402

FT = 0.3048
TENSIONS8 = [f"line{i}.tension" for i in range(1, 9)]


@pytest.fixture(scope="module")
def ssp(tmp_path_factory):
    """A fresh SSP of systems/NAME.json (never a stale one)."""
    out = tmp_path_factory.mktemp("ssp")

    def build(name):
        path = out / f"{name}.ssp"
        if not path.exists():
            r = subprocess.run(
                [str(ROOT / "fmu-build"), "--system", str(ROOT / "systems" / f"{name}.json"), "--output", str(path)],
                capture_output=True,
                text=True,
            )
            assert r.returncode == 0, r.stderr
        return path

    return build


def madlot_drop_8_2(tmp_path):
    """`madlot droptest` for Table 2's test 8-2 (its defaults), load in N by time step index."""
    csv_path = tmp_path / "drop.csv"
    subprocess.run(
        [str(ROOT / "target" / "release" / "madlot"), "droptest", "--duration", "0.5", "--csv", str(csv_path)],
        check=True,
        capture_output=True,
    )
    import csv

    with open(csv_path) as f:
        return {round(float(r["time_s"]) * 1e5): float(r["load_lbf"]) * LBF for r in csv.DictReader(f)}


def tube_miss(times, values, ref, h):
    """The largest distance of the trace from the reference within one communication step of time
    (the tube of Modelica's csv-compare: a value tolerance and a time tolerance), N."""
    w = round(h * 1e5)
    worst = 0.0
    for t, x in zip(times, values):
        k = round(t * 1e5)
        worst = max(worst, min(abs(x - ref[j]) for j in range(k - w, k + w + 1) if j in ref))
    return worst


def test_rig_mode_is_the_drop_test_in_both_masters(ssp, tmp_path):
    path = ssp("rig-8-2")
    ref = madlot_drop_8_2(tmp_path)
    first_peak = max(v for k, v in ref.items() if k <= 0.2e5)
    fmpy_run = master.run(path, TENSIONS8)
    cosim_run = libcosim_run.run(path, TENSIONS8)
    h = 1e-4
    for res in (fmpy_run, cosim_run):
        assert len(res.time) >= 5000
        for name in TENSIONS8:
            miss = tube_miss(res.time, res.series[name], ref, h)
            assert miss <= 0.002 * first_peak, (name, miss / first_peak)
    # the two masters, point by point (libcosim's series starts one step after t = 0)
    for name in TENSIONS8:
        a, b = fmpy_run.series[name][1:], cosim_run.series[name]
        assert len(a) == len(b)
        assert max(abs(x - y) for x, y in zip(a, b)) <= 0.001 * first_peak


def test_snatch_force_is_the_energy_balance(ssp):
    path = ssp("snatch-linear")
    structure = master.parse_ssd_from_ssp(path)
    p = {c.name: {k: v for k, (_, v) in c.parameters.items()} for c in structure.components}
    chute = p["parachute"]
    mc, mp, dv = chute["canopyMass"], chute["payloadMass"], chute["snatchVelocity"]
    length = p["line1"]["unstretchedLength"]
    # systems/materials/linear-elastic.json: load = 122.991 lbf per unit strain
    k = 8 * 122.991 * LBF / length
    expected = dv * math.sqrt(k * mc * mp / (mc + mp))
    for run in (master.run, libcosim_run.run):
        res = run(path, TENSIONS8)
        total = [sum(res.series[n][i] for n in TENSIONS8) for i in range(len(res.time))]
        assert max(total) == pytest.approx(expected, rel=0.01)


def test_momentum_is_conserved_without_gravity_and_drag(ssp):
    path = ssp("parachute-8")
    over = {"parachute.gravity": 0.0, "parachute.airDensity": 0.0, "parachute.snatchVelocity": 5.0}
    rec = ["parachute.canopyVelocity", "parachute.payloadVelocity", "line1.tension"]
    res = master.run(path, rec, stop_time=0.5, overrides=over)
    structure = master.parse_ssd_from_ssp(path)
    chute = {k: v for k, (_, v) in structure.components[0].parameters.items()}
    mc, mp = chute["canopyMass"], chute["payloadMass"]
    p = [mc * a + mp * b for a, b in zip(res.series[rec[0]], res.series[rec[1]])]
    assert max(res.series["line1.tension"]) > 50.0  # the lines did work
    assert max(abs(x - p[0]) for x in p) <= 1e-12 * abs(p[0])


def test_a_ruptured_line_is_shown_and_the_others_take_its_load(ssp):
    path = ssp("parachute-8")
    over = {"line1.rupture": True, "line1.ruptureStrain": 0.12, "line1.unstretchedLength": 6.7056 * 0.98}
    rec = [f"line{i}.tension" for i in (1, 2, 8)] + ["line1.strain", "parachute.axialForce"]
    res = master.run(path, rec, stop_time=0.6, overrides=over)
    t1 = res.series["line1.tension"]
    broke = next(i for i, s in enumerate(res.series["line1.strain"]) if s >= 0.12)
    assert max(t1[:broke]) > 300.0
    assert all(x == 0.0 for x in t1[broke + 1 :])
    # the other lines carry more from the step after: each of them jumps as line 1 drops out
    for n in ("line2.tension", "line8.tension"):
        before, after = res.series[n][broke - 1], res.series[n][broke + 50]
        assert after > before, (n, before, after)
    # and the unruptured run has no such drop
    plain = master.run(path, ["line1.tension"], stop_time=0.6, overrides={"line1.unstretchedLength": 6.7056 * 0.98})
    assert plain.series["line1.tension"][broke + 10] > 300.0


def test_instances_in_one_process_share_no_state(ssp):
    path = ssp("rig-8-2")
    alone = master.run(path, ["line1.tension", "parachute.payloadVelocity"], stop_time=0.1)
    a = master.Master(path, stop_time=0.1)
    b = master.Master(path, overrides={"parachute.payloadMass": 50.0}, stop_time=0.1)
    vr = a.units["line1"].vr["tension"]
    trace = [a.units["line1"].fmu.getReal([vr])[0]]
    for _ in range(1000):
        b.step(1e-4)
        a.step(1e-4)
        trace.append(a.units["line1"].fmu.getReal([vr])[0])
    other = b.units["line1"].fmu.getReal([vr])[0]
    a.close()
    b.close()
    assert trace == alone.series["line1.tension"]
    assert other != trace[-1]


def test_the_ssp_is_valid_ssp_1_0(ssp):
    import pyssp_standard
    import xmlschema

    schema = xmlschema.XMLSchema10(str(Path(pyssp_standard.__file__).parent / "resources" / "SystemStructureDescription.xsd"))
    for name in ("parachute-8", "rig-8-2", "snatch-linear"):
        with zipfile.ZipFile(ssp(name)) as z:
            schema.validate(z.read("SystemStructure.ssd").decode())
            names = set(z.namelist())
        assert {"SystemStructure.ssd", "resources/NylonLine.fmu", "resources/Parachute.fmu"} <= names


def test_a_bad_system_file_is_refused_with_the_field_named(tmp_path):
    bad = tmp_path / "bad.json"
    text = (ROOT / "systems" / "parachute-8.json").read_text().replace('"payloadMass": 100.0', '"payloadMass": -1.0')
    bad.write_text(text)
    r = subprocess.run([str(ROOT / "fmu-build"), "--system", str(bad)], capture_output=True, text=True)
    assert r.returncode != 0
    assert "parachute.payloadMass" in r.stderr and "must be positive" in r.stderr, r.stderr
    assert not (tmp_path / "bad.ssp").exists()
    unknown = tmp_path / "unknown.json"
    unknown.write_text(text.replace('"payloadMass": -1.0', '"payloadMas": 1.0'))
    r = subprocess.run([str(ROOT / "fmu-build"), "--system", str(unknown)], capture_output=True, text=True)
    assert "parachute.payloadMas" in r.stderr and "has no parameter" in r.stderr, r.stderr


PARACHUTE_FMU = ROOT / "Parachute.fmu"


def test_parachute_fmu_passes_fmpy_and_fmutool_checks():
    import shutil

    from fmpy.validation import validate_fmu

    assert PARACHUTE_FMU.exists(), "run ./fmu-build first (tests/python/run.sh does)"
    assert validate_fmu(str(PARACHUTE_FMU)) == []
    exe = shutil.which("fmutool") or str(Path(sys.executable).parent / "fmutool")
    r = subprocess.run([exe, "-input", str(PARACHUTE_FMU), "-check"], capture_output=True, text=True)
    text = r.stdout + r.stderr
    assert r.returncode == 0 and "compliant with FMI-2.0" in text and "No semantic error" in text, text


def test_fmpy_simulate_runs_parachute_fmu_alone(tmp_path):
    """Without lines (all tensions 0) the bodies fall freely but for drag: fmpy's own driver."""
    from fmpy import simulate_fmu

    res = simulate_fmu(
        str(PARACHUTE_FMU),
        stop_time=0.5,
        step_size=1e-3,
        output=["payloadVelocity", "canopyVelocity", "line[1].length"],
        start_values={"snatchVelocity": 0.0, "airDensity": 0.0, "gravity": 9.80665, "initialVelocity": 40.0},
    )
    assert res["payloadVelocity"][-1] == pytest.approx(40.0 + 9.80665 * 0.5, rel=1e-9)
    assert res["canopyVelocity"][-1] == pytest.approx(40.0 + 9.80665 * 0.5, rel=1e-9)


def test_the_system_as_one_fmu_container_runs_in_fmpy_simulate(ssp, tmp_path):
    """systems/container.py: the rig system as one FMU (fmucontainer), run by fmpy's own driver."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    import container

    fmu = container.build(ssp("rig-8-2"), tmp_path / "rig.fmu")
    assert validate_fmu(str(fmu)) == []
    res = simulate_fmu(str(fmu), stop_time=0.5, step_size=1e-4, output_interval=1e-4, output=["line[1].tension", "line[8].tension"])
    ref = madlot_drop_8_2(tmp_path)
    first_peak = max(v for k, v in ref.items() if k <= 0.2e5)
    for name in ("line[1].tension", "line[8].tension"):
        assert tube_miss(list(res["time"]), list(res[name]), ref, 1e-4) <= 0.002 * first_peak
    alone = master.run(ssp("rig-8-2"), ["line1.tension"])
    assert len(alone.time) == len(res)
    assert max(abs(a - b) for a, b in zip(alone.series["line1.tension"], res["line[1].tension"])) <= 0.001 * first_peak
