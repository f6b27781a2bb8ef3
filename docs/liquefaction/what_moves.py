#!/usr/bin/env python3
"""What moves while a torsion specimen consolidates: per particle snapshot of a torsion stage
(records.snapshots), the plate's settlement, how many free grains have risen above the plate's
lowest centre at the stage start, and, in bands of a sixth of the width along y, the plate
elements over the band at the start and the mean z and y displacement (mm) of the free grains in
the bed's upper half. A plate that leaves a strip of the top bare shows grains under it flowing
into that strip and up (docs/liquefaction.md, "Specimen size"). Reads the result with h5dump
(the hdf5-tools package). Usage: what_moves.py RESULT.h5"""
import subprocess
import sys

from cycle_table import dataset, raw_dataset

BANDS = 6
FREE, PLATE = 0, 2


def snapshot(result, name):
    position = dataset(result, "/snapshots/%s/position" % name)
    radius = dataset(result, "/snapshots/%s/radius" % name)
    return [position[3 * i:3 * i + 3] for i in range(len(radius))], radius, list(raw_dataset(result, "/snapshots/%s/type" % name))


def main(result):
    listing = subprocess.run(["h5ls", result + "/snapshots"], check=True, capture_output=True, text=True).stdout
    names = sorted(line.split()[0] for line in listing.splitlines() if line.strip())
    x0, radius, kind = snapshot(result, names[0])
    width = max(x[1] + r for x, r in zip(x0, radius))
    band = [min(BANDS - 1, int(x[1] / width * BANDS)) for x in x0]
    plate = [i for i, k in enumerate(kind) if k == PLATE]
    free = [i for i, k in enumerate(kind) if k == FREE]
    plate_bottom = min(x0[i][2] for i in plate)
    upper = [i for i in free if x0[i][2] > 0.5 * plate_bottom]
    print("plate elements per band of %.1f mm: %s" % (1e3 * width / BANDS,
          " ".join(str(sum(1 for i in plate if band[i] == b)) for b in range(BANDS))))
    for name in names:
        x, _, _ = snapshot(result, name)
        dz = lambda i: 1e3 * (x[i][2] - x0[i][2])
        dy = lambda i: 1e3 * (x[i][1] - x0[i][1])
        risen = sum(1 for i in free if x[i][2] > plate_bottom)
        cells = []
        for b in range(BANDS):
            members = [i for i in upper if band[i] == b]
            cells.append("%+.2f/%+.2f" % (sum(map(dz, members)) / len(members), sum(map(dy, members)) / len(members))
                         if members else "-")
        print("snapshot %s: plate dz %+.2f mm, free grains above the plate's bottom %d, upper free dz/dy per band %s" % (
            name, sum(map(dz, plate)) / len(plate), risen, " ".join(cells)))


if __name__ == "__main__":
    main(sys.argv[1])
