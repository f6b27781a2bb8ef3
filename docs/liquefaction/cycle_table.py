#!/usr/bin/env python3
"""Per child of a `liqdem sweep run` folder: ru at each cycle's end, N_L, and the specimen's
interior porosity and coordination number when the cycles start; then per cycle the mean and
sample standard deviation of ru over the children. Reads the HDF5 results with h5dump (the
hdf5-tools package), the table from DIR/table.json. Usage: cycle_table.py DIR [DIR ...]
(docs/liquefaction.md)."""
import json
import os
import statistics
import struct
import subprocess
import sys
import tempfile


def raw_dataset(result, path):
    """A dataset of the result as h5dump's little-endian binary output (bytes)."""
    with tempfile.NamedTemporaryFile() as out:
        subprocess.run(["h5dump", "-d", path, "-b", "LE", "-o", out.name, result],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return out.read()


def dataset(result, path):
    """A float64 dataset of the result."""
    data = raw_dataset(result, path)
    return list(struct.unpack("<%dd" % (len(data) // 8), data))


def diagnostics(result):
    """The /diagnostics attributes (numbers as floats, strings as text), from h5dump's listing."""
    text = subprocess.run(["h5dump", "-A", "-g", "/diagnostics", result], check=True, capture_output=True,
                          text=True).stdout
    out, name = {}, None
    for line in text.splitlines():
        line = line.strip()
        if line.startswith('ATTRIBUTE "'):
            name = line[len('ATTRIBUTE "'):line.rindex('"')]
        elif name and line.startswith("(0):"):
            value = line[4:].strip()
            try:
                out[name] = float(value)
            except ValueError:
                out[name] = value.strip('"')
            name = None
    return out


def child_figures(result, stage="shear"):
    series = "/series/%s/" % stage
    state_time = dataset(result, series + "specimen_state/time")
    cycle = dataset(result, series + "specimen_state/cycle")
    porosity = dataset(result, series + "specimen_state/interior_porosity")
    coordination = dataset(result, series + "specimen_state/coordination_number")
    ru_time = dataset(result, series + "pore_pressure_ratio/time")
    ru = dataset(result, series + "pore_pressure_ratio/ru")
    ends, peaks = [], []
    # One row at the cycles' start (cycle 0), one at each whole cycle's end, one at the stage's end.
    for t, c in zip(state_time[1:], cycle[1:]):
        if abs(c - round(c)) > 1e-9 or c < 1:
            continue
        k = min(range(len(ru_time)), key=lambda i: abs(ru_time[i] - t))
        ends.append(ru[k])
        start = state_time[0] + (c - 1) * (t - state_time[0]) / c
        peaks.append(max(v for tt, v in zip(ru_time, ru) if start <= tt <= t))
    return {"ru_at_cycle_ends": ends, "ru_peaks": peaks, "porosity0": porosity[0], "coordination0": coordination[0],
            "max_ru": max(ru), "diagnostics": diagnostics(result)}


def main(folders):
    for folder in folders:
        with open(os.path.join(folder, "table.json")) as f:
            table = json.load(f)
        print("##", folder)
        per_cycle = {}
        for row in table["rows"]:
            result = os.path.join(folder, "child-%d.h5" % row["child"])
            if row["state"] != "succeeded" or not os.path.exists(result):
                print("child", row["child"], row["values"], row["state"], row.get("error"))
                continue
            fig = child_figures(result, row.get("stage") or "shear")
            key = json.dumps({k: v for k, v in row["values"].items() if k not in table.get("seed_axes", [])})
            per_cycle.setdefault(key, []).append(fig["ru_at_cycle_ends"])
            print("child %d %s: N_L %s, porosity %.3f, Z_m %.2f, ru at cycle ends %s" % (
                row["child"], json.dumps(row["values"]), row["cycles_to_liquefaction"], fig["porosity0"],
                fig["coordination0"], " ".join("%.3f" % v for v in fig["ru_at_cycle_ends"])) +
              ", peaks per cycle " + " ".join("%.3f" % v for v in fig["ru_peaks"]))
        for key, runs in per_cycle.items():
            cycles = min(len(r) for r in runs)
            for n in range(cycles):
                values = [r[n] for r in runs]
                sd = statistics.stdev(values) if len(values) > 1 else float("nan")
                print("state %s cycle %d: ru mean %.3f sd %.3f over %d" % (key, n + 1, statistics.mean(values), sd, len(values)))


if __name__ == "__main__":
    main(sys.argv[1:])
