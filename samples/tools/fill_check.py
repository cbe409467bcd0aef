#!/usr/bin/env python3
"""How well would a viseme no clip covers be filled? Leave one observed viseme out.

`oris build` fills an unobserved viseme from the median of the observed visemes of its lip class
(speech/phone_table.h, author/build.cpp). This scores that rule, and a finer grouping, on the
visemes that were observed: each observed viseme in turn is treated as unobserved and predicted
from the others' pooled normalised targets, and the prediction is compared with its own pooled
target (mean absolute difference over width, openness, outer height, upper raise, lower drop and
the two corner raises, in face scales). The groupings:

  lip class        the build's rule (the phone table's LipClass)
  meta, else class the phone table's Meta/Oculus viseme name where another observed viseme
                   shares it, else the lip class

    build/oris build --rig samples/makehuman/rig.json --manifest samples/grid/s1_clips.tsv \\
        -o library.json --targets pooled.json --jobs 2
    python3 samples/tools/fill_check.py pooled.json

Reads the phone table from speech/phone_table.h (the one table; path relative to this file).
Standard library only.
"""
import json
import os
import re
import statistics
import sys

DIMS = ["width", "openness", "outer_height", "upper_raise", "lower_drop", "corner_raise_r", "corner_raise_l"]
TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "speech", "phone_table.h")
VISEMES = 56


def phone_table():
    src = open(TABLE).read()
    rows = re.findall(r'\{"([^"]+)", "[^"]*", (?:true|false), LipClass::(\w+), (?:\'\w\'|0), "([^"]*)"\}', src)
    if len(rows) != VISEMES:
        sys.exit(f"{TABLE}: read {len(rows)} rows of kPhoneTable, expected {VISEMES}")
    start = src.index("kArpabetNames = {{")
    arpabet = dict(re.findall(r'\{"([a-z]+)", "([a-z]+)"\}', src[start:src.index("}};", start)]))
    if len(arpabet) != 39:
        sys.exit(f"{TABLE}: read {len(arpabet)} ARPAbet names, expected 39")
    return {c: l for c, l, _ in rows}, {c: m for c, _, m in rows}, arpabet


def main(path):
    lip, meta, arpabet = phone_table()
    with open(path) as f:
        targets = json.load(f)["targets"]
    observed = {}
    for label, t in targets.items():
        code = arpabet.get(label, label)
        n = t["normalised"]
        if code in lip and code != "_" and all(n.get(d) is not None for d in DIMS):
            observed[code] = [n[d] for d in DIMS]
    median = lambda group: [statistics.median(v[i] for v in group) for i in range(len(DIMS))]
    error = lambda a, b: statistics.fmean(abs(x - y) for x, y in zip(a, b))
    by_class, by_meta = [], []
    print("viseme  lip class     meta  from class              |err|   from meta (else class)  |err|")
    for v, x in sorted(observed.items()):
        cls = [c for c in observed if c != v and lip[c] == lip[v]]
        if not cls:
            continue
        same_meta = [c for c in observed if c != v and meta[v] and meta[c] == meta[v]]
        finer = same_meta or cls
        a = error(median([observed[c] for c in cls]), x)
        b = error(median([observed[c] for c in finer]), x)
        by_class.append(a)
        by_meta.append(b)
        print("%-7s %-13s %-5s %-22s %.4f   %-22s %.4f" % (v, lip[v], meta[v], " ".join(cls)[:22], a, " ".join(finer)[:22], b))
    if not by_class:
        sys.exit("no observed viseme shares its lip class with another")
    print("mean |error| over %d visemes, face scales: lip class %.4f, meta else class %.4f"
          % (len(by_class), statistics.fmean(by_class), statistics.fmean(by_meta)))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
