"""Prints the co-simulation first-peak error against the communication step h (docs/fmu.md).

    python tests/python/droptest_table.py      (after ./fmu-build)
"""

from fmpy import extract, read_model_description

from fmu_common import FMU, cosimulate_drop, madlot_reference

CASES = [("cord", 3.28, 2.86, 0.274), ("warp", 3.28, 2.0, 0.05)]
STEPS = [1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5]


def main():
    md = read_model_description(str(FMU))
    d = extract(str(FMU))
    print("| material | LO ft | drop height ft | M slug | MADLOT first peak, lbf | " + " | ".join(f"h = {h * 1e3:g} ms" for h in STEPS) + " |")
    print("|---|---|---|---|---|" + "---|" * len(STEPS))
    for material, lo, height, mass in CASES:
        ref = madlot_reference(material, lo, height, mass, 0.5)
        errs = []
        for h in STEPS:
            peak, _ = cosimulate_drop(d, md, material, lo, height, mass, 0.5, h)
            errs.append(f"{100.0 * (peak - ref['first_peak_load_lbf']) / ref['first_peak_load_lbf']:+.3f} %")
        print(f"| {material} | {lo} | {height} | {mass} | {ref['first_peak_load_lbf']:.3f} | " + " | ".join(errs) + " |")


if __name__ == "__main__":
    main()
