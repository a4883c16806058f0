"""The engineering answer of docs/system.md: how the lines' elasticity changes the opening load of
a 28 ft flat circular canopy on 28 lines, and how lines cut to a tolerance share it.

    python systems/study.py [--out docs/system]      (about 2-3 minutes on 2 cores)

Every run is the SSP of systems/parachute-28.json in libcosim (systems/libcosim_run.py), with
parameters changed at initialization. The lines are:
- the report's cord (McCarty's model, src/materials/cord.json);
- linear-elastic at the cord's initial stiffness (systems/materials/linear-elastic.json: 122.991 lbf
  per unit strain, the first coefficient of FCORD);
- linear-elastic at the cord's secant stiffness to its peak strain in the same opening (what a
  linear model fitted at the working load would be);
- nearly rigid: 100 times that secant stiffness.
The linear materials are the linear-elastic file with its load scaled (written to a temporary
folder and given to the lines by absolute path).

Two openings, each with the canopy at the payload's speed at line stretch (no snatch) and
10 m/s slower (a snatch):
- finite mass: the system as written (100 kg, 40 m/s at line stretch, sea level), which gives
  C_x X_1 = F_max / (q0 C_D0 S0) with Knacke's force-reduction factor X_1 of the finite mass;
- "infinite mass": a 1e7 kg payload without gravity or payload drag at 25 m/s, so the speed
  stays put during the filling and F_max / (q0 C_D0 S0) is the opening-force coefficient C_x
  itself, to compare with Knacke's flat circular 1.7.

Load sharing: line 1 cut short by a fraction of its length (0 to 2 %), and all 28 lines spread
evenly over the Navy rule's 2 in on 22 ft (0.76 %): the short line's peak over the mean peak.

Writes study.json (every number below), opening.png, sharing.png and rig.png (the rig check:
eight drop tests 8-2 in co-simulation against `madlot droptest`) into --out.
"""

import argparse
import copy
import csv
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import libcosim_run  # noqa: E402
import master  # noqa: E402

LBF = 4.4482216152605
N_LINES = 28
SYSTEM = "parachute-28"


def build(name, out):
    path = Path(out) / f"{name}.ssp"
    subprocess.run([str(ROOT / "fmu-build"), "--system", str(HERE / f"{name}.json"), "--output", str(path)], check=True, capture_output=True)
    return path


def cord_load(strain):
    """The cord's loading characteristic FS (lbf) at `strain`, from src/materials/cord.json."""
    c = json.loads((ROOT / "src" / "materials" / "cord.json").read_text())["loading"]
    k = c["knots"]
    i = max(j for j in range(len(k) - 1) if k[j] <= strain) if strain < k[-1] else len(k) - 2
    d = strain - k[i]
    a, b, cc = c["coefficients"][i]
    return c["values"][i] + a * d + b * d * d + cc * d ** 3


def linear_material(folder, name, lbf_per_strain):
    """The linear-elastic reference with its load scaled to `lbf_per_strain`."""
    m = json.loads((HERE / "materials" / "linear-elastic.json").read_text())
    f = lbf_per_strain / m["loading"]["coefficients"][0][0]
    m = copy.deepcopy(m)
    m["name"] = name
    m["title"] = f"Linear-elastic line, {lbf_per_strain:.6g} lbf per unit strain"
    m["loading"]["values"] = [v * f for v in m["loading"]["values"]]
    m["loading"]["coefficients"] = [[row[0] * f, 0.0, 0.0] for row in m["loading"]["coefficients"]]
    m["breaking_strength"] *= f
    path = Path(folder) / f"{name}.json"
    path.write_text(json.dumps(m, indent=1))
    return str(path)


def opening(ssp, material, extra, stop):
    over = dict(extra)
    if material is not None:
        over.update({f"line{i}.material": material for i in range(1, N_LINES + 1)})
    rec = ["line1.tension", "line1.strain", "parachute.axialForce", "parachute.payloadVelocity", "parachute.payloadDeceleration"]
    r = libcosim_run.run(ssp, rec, stop_time=stop, overrides=over)
    f = r.series["parachute.axialForce"]
    k = max(range(len(f)), key=f.__getitem__)
    early = [x for t, x in zip(r.time, f) if t <= 0.3]
    return {
        "peak_axial_force_N": f[k],
        "snatch_peak_N": max(early),
        "peak_time_s": r.time[k],
        "peak_line_tension_N": max(r.series["line1.tension"]),
        "peak_line_strain": max(r.series["line1.strain"]),
        "peak_deceleration_g": max(r.series["parachute.payloadDeceleration"]) / 9.80665,
        "series": {"time": r.time[::20], "axial_force_N": f[::20]},
    }


def sharing(ssp, material, lengths, stop):
    over = {f"line{i}.unstretchedLength": lengths[i - 1] for i in range(1, N_LINES + 1)}
    if material is not None:
        over.update({f"line{i}.material": material for i in range(1, N_LINES + 1)})
    rec = [f"line{i}.tension" for i in range(1, N_LINES + 1)]
    r = libcosim_run.run(ssp, rec, stop_time=stop, overrides=over)
    peaks = [max(r.series[n]) for n in rec]
    short = min(range(N_LINES), key=lambda i: lengths[i])
    mean = sum(peaks) / len(peaks)
    return {"short_line_peak_N": peaks[short], "mean_peak_N": mean, "overload": peaks[short] / mean, "max_over_mean": max(peaks) / mean}


def rig_check(out, tmp):
    ssp = build("rig-8-2", tmp)
    ref_csv = Path(tmp) / "drop.csv"
    subprocess.run([str(ROOT / "target" / "release" / "madlot"), "droptest", "--duration", "0.5", "--csv", str(ref_csv)], check=True, capture_output=True)
    with open(ref_csv) as f:
        ref = [(float(r["time_s"]), float(r["load_lbf"]) * LBF) for r in csv.DictReader(f)]
    a = master.run(ssp, ["line1.tension", "line8.tension"])
    b = libcosim_run.run(ssp, ["line1.tension"])
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot([t for t, _ in ref], [v for _, v in ref], color="0.6", lw=4, label="madlot droptest 8-2 (one line, one sled)")
    ax.plot(a.time, a.series["line1.tension"], color="C0", lw=1.2, label="line1, fmpy master (8 lines, rig mode)")
    ax.plot(b.time, b.series["line1.tension"], color="C3", lw=0.8, ls="--", label="line1, libcosim from the SSP")
    ax.set_xlabel("time, s")
    ax.set_ylabel("tension, N")
    ax.set_title("Rig mode: eight drop tests 8-2 co-simulated at a 0.1 ms step")
    ax.legend()
    fig.tight_layout()
    fig.savefig(Path(out) / "rig.png", dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "system"))
    a = ap.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        ssp = build(SYSTEM, tmp)
        s = master.parse_ssd_from_ssp(ssp)
        chute = {k: v for k, (_, v) in s.components[0].parameters.items()}
        length = s.components[1].parameters["unstretchedLength"][1]
        rho, d0, cd = chute["airDensity"], chute["nominalDiameter"], chute["dragCoefficient"]
        cds0 = cd * math.pi * d0 * d0 / 4.0

        result = {"system": SYSTEM, "C_D0_S0_m2": cds0, "cases": {}}
        infinite = {"parachute.payloadMass": 1e7, "parachute.gravity": 0.0, "parachute.payloadDragArea": 0.0, "parachute.initialVelocity": 25.0}
        snatch = {"parachute.snatchVelocity": 10.0}
        v = chute["initialVelocity"]
        setups = {
            "finite mass, no snatch": ({}, v, 2.0),
            "finite mass, snatch 10 m/s": (snatch, v, 2.0),
            "infinite mass, no snatch": (infinite, 25.0, 4.5),
            "infinite mass, snatch 10 m/s": ({**infinite, **snatch}, 25.0, 4.5),
        }
        # the cord first: its peak strain sets the secant stiffness of the linear comparison
        for setup, (extra, v0, stop) in setups.items():
            q0 = 0.5 * rho * v0 * v0
            cases = {"cord": opening(ssp, None, extra, stop)}
            eps = cases["cord"]["peak_line_strain"]
            secant = cord_load(eps) / eps
            mats = {
                "linear, initial stiffness": linear_material(tmp, "linear-initial", 122.991),
                "linear, secant stiffness": linear_material(tmp, "linear-secant", secant),
                "nearly rigid": linear_material(tmp, "rigid", 100.0 * secant),
            }
            for name, path in mats.items():
                cases[name] = opening(ssp, path, extra, stop)
            for c in cases.values():
                c["F_over_q0_CDS0"] = c["peak_axial_force_N"] / (q0 * cds0)
            tf = chute["fillingConstant"] * d0 / v0
            mass = extra.get("parachute.payloadMass", chute["payloadMass"])
            result["cases"][setup] = {
                "V0_m_per_s": v0,
                "q0_Pa": q0,
                "filling_time_s": tf,
                "pflanz_A": 2.0 * mass / (cds0 * rho * v0 * tf),
                "secant_lbf_per_strain": secant,
                "lines": cases,
            }
            print(f"{setup}: done ({time.time() - t0:.0f} s)", file=sys.stderr)

        tolerances = [0.0, 0.0025, 0.005, 0.0075, 0.01, 0.015, 0.02]
        secant = result["cases"]["finite mass, no snatch"]["secant_lbf_per_strain"]
        lin = linear_material(tmp, "linear-secant", secant)
        share = {"one line short": {"cord": [], "linear, secant stiffness": []}}
        for tol in tolerances:
            lengths = [length] * N_LINES
            lengths[0] = length * (1.0 - tol)
            for name, mat in (("cord", None), ("linear, secant stiffness", lin)):
                row = sharing(ssp, mat, lengths, 1.5)
                row["tolerance"] = tol
                share["one line short"][name].append(row)
        navy = 2.0 * 0.0254 / length
        spread = [length * (1.0 - navy * i / (N_LINES - 1)) for i in range(N_LINES)]
        share["navy spread"] = {"tolerance": navy, "cord": sharing(ssp, None, spread, 1.5)}
        result["sharing"] = share
        print(f"sharing: done ({time.time() - t0:.0f} s)", file=sys.stderr)
        rig_check(out, tmp)
    result["wall_time_s"] = time.time() - t0
    plots(result, out)
    for setup in result["cases"].values():
        for c in setup["lines"].values():
            c["series"] = None
    (out / "study.json").write_text(json.dumps(result, indent=1))
    table(result)


def plots(result, out):
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))
    for ax, (setup, data) in zip(axes.flat, result["cases"].items()):
        for name, c in data["lines"].items():
            s = c["series"]
            ax.plot(s["time"], [f / 1000 for f in s["axial_force_N"]], label=f"{name}: C = {c['F_over_q0_CDS0']:.2f}")
        ax.set_title(f"{setup}, V0 {data['V0_m_per_s']:g} m/s")
        ax.set_xlabel("time after line stretch, s")
        ax.set_ylabel("axial line force, kN")
        ax.legend(fontsize=8)
    fig.suptitle("28 ft flat circular canopy on 28 lines: the opening load by line model (C = F_max / q0 CD0 S0)")
    fig.tight_layout()
    fig.savefig(out / "opening.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, rows in result["sharing"]["one line short"].items():
        ax.plot([100 * r["tolerance"] for r in rows], [r["overload"] for r in rows], marker="o", label=f"one line short, {name}")
    nv = result["sharing"]["navy spread"]
    ax.plot([100 * nv["tolerance"]], [nv["cord"]["overload"]], marker="s", color="k", ls="none", label="28 lines spread over 2 in (Navy rule), cord")
    ax.axvline(100 * nv["tolerance"], color="0.7", ls=":")
    ax.set_xlabel("shortest line's deficit, % of 22 ft")
    ax.set_ylabel("short line's peak / mean line peak")
    ax.set_title("Load sharing between lines cut to a tolerance")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "sharing.png", dpi=110)
    plt.close(fig)


def table(result):
    for setup, data in result["cases"].items():
        print(f"\n{setup}: V0 {data['V0_m_per_s']} m/s, q0 {data['q0_Pa']:.0f} Pa, tf {data['filling_time_s']:.2f} s, Pflanz A {data['pflanz_A']:.3g}, secant {data['secant_lbf_per_strain']:.1f} lbf/strain")
        print("| line | peak axial force, kN | at, s | F/(q0 CD0 S0) | peak in the first 0.3 s, kN | peak line tension, N | peak strain | peak deceleration, g |")
        print("|---|---|---|---|---|---|---|---|")
        for name, c in data["lines"].items():
            print(f"| {name} | {c['peak_axial_force_N'] / 1000:.2f} | {c['peak_time_s']:.3f} | {c['F_over_q0_CDS0']:.3f} | {c['snatch_peak_N'] / 1000:.2f} | {c['peak_line_tension_N']:.1f} | {c['peak_line_strain']:.4f} | {c['peak_deceleration_g']:.2f} |")
    print("\n| shortest line's deficit | cord: short / mean | linear (secant): short / mean |")
    print("|---|---|---|")
    rows = result["sharing"]["one line short"]
    for c, l in zip(rows["cord"], rows["linear, secant stiffness"]):
        print(f"| {100 * c['tolerance']:.2f} % | {c['overload']:.3f} | {l['overload']:.3f} |")
    nv = result["sharing"]["navy spread"]
    print(f"\nNavy spread over {100 * nv['tolerance']:.2f} %: shortest / mean {nv['cord']['overload']:.3f}, max / mean {nv['cord']['max_over_mean']:.3f}")
    print(f"\nwall time {result['wall_time_s']:.0f} s")


if __name__ == "__main__":
    main()
