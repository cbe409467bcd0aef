#!/usr/bin/env python3
"""`oris align` against GRID's own word alignments (.align, HTK units of 1/25000 s here).

For every .align given, its clip (the .mpg beside it) is aligned to the .align's words with
`oris align --text ... --json`, and each word's start and end is compared with the corpus's.
Prints per clip the low-confidence flag and the score behind it, then over all word boundaries
the mean, median and largest error and how many are off by more than 50 ms.

    python3 samples/tools/align_against_grid.py --oris build/oris \\
        samples/grid/s1_*.align tests/data/capture/swwp2s.align

Standard library only.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

GRID_UNITS_PER_S = 25000.0
PAUSES = {"sil", "sp"}
OFF_S = 0.05


def grid_words(path):
    words = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            fields = line.split()
            if not fields:
                continue
            if len(fields) != 3:
                sys.exit(f"{path}:{n}: expected 'start end word', got {line.strip()!r}")
            start, end, word = fields
            if word not in PAUSES:
                words.append((int(start) / GRID_UNITS_PER_S, int(end) / GRID_UNITS_PER_S, word))
    return words


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oris", default="build/oris", help="the oris program")
    ap.add_argument("align", nargs="+", help="GRID .align files, each beside its .mpg")
    args = ap.parse_args()
    errors = []
    worst = (0.0, "")
    for path in args.align:
        ref = grid_words(path)
        clip = os.path.splitext(path)[0] + ".mpg"
        text = " ".join(w for _, _, w in ref)
        run = subprocess.run([args.oris, "align", clip, "--text", text, "--json"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            sys.exit(f"{clip}: oris align failed: {run.stderr.strip()}")
        summary = json.loads(run.stdout[run.stdout.index("{"):])
        got = summary["words"]
        if [w["word"] for w in got] != [w for _, _, w in ref]:
            sys.exit(f"{clip}: aligned words {[w['word'] for w in got]} differ from {path}'s")
        for (start, end, word), w in zip(ref, got):
            for e in (abs(start - w["start_s"]), abs(end - w["end_s"])):
                errors.append(e)
                if e > worst[0]:
                    worst = (e, f"{os.path.basename(path)} '{word}'")
        score = summary["short_phone_share"] + summary["silenced_speech_share"]
        print(f"{os.path.basename(clip):16s} low_confidence {str(summary['low_confidence']):5s}  score {score:.2f}")
    print(f"{len(errors)} word boundaries: mean error {1000 * statistics.mean(errors):.0f} ms, "
          f"median {1000 * statistics.median(errors):.0f} ms, largest {1000 * worst[0]:.0f} ms ({worst[1]}), "
          f"{sum(e > OFF_S for e in errors)} over {1000 * OFF_S:.0f} ms")


if __name__ == "__main__":
    main()
