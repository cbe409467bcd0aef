#!/usr/bin/env python3
"""Where `oris eval resynth --lip-closure` loses against the default: which frames, and whether
the tracked reference or the library built from it moves the figure.

Reads two `oris eval resynth --json` summaries of the same clips and rig, one without and one
with `--lip-closure` (each clip's "series": the compared frames' phone, pause flag, tracked
openness and the rig's animated openness), and prints per clip and as the mean over clips
(Pearson r of openness, all compared frames unless said):

  default      the default track against the default library's animation (the command's r)
  closure      the closure track against the closure library's animation (the command's r)
  trk x lib    the closure track against the default library's animation: the same animation,
               only the reference changed
  lib x trk    the default track against the closure library's animation: the same reference,
               only the library changed
  -closed sp   closure, leaving out the speech frames the closure reads closed (openness 0
               outside a pause): what those frames cost
  -closed ps   closure, leaving out the pause frames it reads closed
  anim@closed  mean animated openness (mm, closure library) on the closed speech frames, against
               its mean on the closed pause frames: whether the animation closes where the
               talker does

    build/oris eval resynth --rig samples/makehuman/rig.json --manifest samples/grid/s1_clips.tsv \\
        --jobs 2 --json > off.json
    build/oris eval resynth ... --lip-closure --json > on.json
    python3 samples/tools/resynth_closure.py off.json on.json
    python3 samples/tools/resynth_closure.py --check off.json on.json   # the CTest case

--check fails unless the first two columns, recomputed from the series, reproduce every clip's
and the mean openness r the command printed (so the series are what the command scored).

Standard library only.
"""
import json
import math
import statistics
import sys


def pearson(a, b):
    if len(a) < 3 or len(a) != len(b):
        return None
    ma, mb = statistics.fmean(a), statistics.fmean(b)
    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
    saa = sum((x - ma) ** 2 for x in a)
    sbb = sum((y - mb) ** 2 for y in b)
    if saa <= 0 or sbb <= 0:
        return None
    return sab / math.sqrt(saa * sbb)


def keep(v, mask):
    return [x for x, k in zip(v, mask) if k]


def text(x, fmt="%5.2f"):
    return fmt % x if x is not None else "    -"


def load(path):
    with open(path) as f:
        d = json.load(f)
    if d.get("command") != "eval resynth":
        sys.exit(f"{path}: not an `oris eval resynth --json` summary")
    clips = {c["clip"]: c for c in d["clips"] if c.get("status") == "used"}
    for name, c in clips.items():
        if "series" not in c:
            sys.exit(f"{path}: clip {name} has no series (an older oris)")
    return d, clips


TOLERANCE = 1e-9  # r recomputed from the series against the command's, both in double precision


def check(summary, clips):
    for name, c in clips.items():
        s = c["series"]
        for library in ("built", "starter"):
            r = pearson(s["real_openness_mm"], s[library + "_openness_mm"])
            want = c[library]["openness_r"]
            if r is None or want is None or abs(r - want) > TOLERANCE:
                sys.exit(f"{name}: {library} openness r from the series {r} != the command's {want}")
    r = statistics.fmean(pearson(c["series"]["real_openness_mm"], c["series"]["built_openness_mm"]) for c in clips.values())
    if abs(r - summary["mean_built"]["openness_r"]) > TOLERANCE:
        sys.exit(f"mean built openness r from the series {r} != the command's {summary['mean_built']['openness_r']}")


def main(off_path, on_path, checking=False):
    off, off_clips = load(off_path)
    on, on_clips = load(on_path)
    if checking:
        check(off, off_clips)
        check(on, on_clips)
    if off.get("lip_closure") or not on.get("lip_closure"):
        sys.exit("give the summary without --lip-closure first, then the one with it")
    if off["rig"] != on["rig"]:
        sys.exit(f"different rigs: {off['rig']} and {on['rig']}")
    cols = ["default", "closure", "trk x lib", "lib x trk", "-closed sp", "-closed ps"]
    print("clip                " + " ".join("%10s" % c for c in cols) + "   closed sp/ps   anim@closed sp / ps (mm)")
    rows = []
    for name in sorted(off_clips):
        if name not in on_clips:
            continue
        a, b = off_clips[name]["series"], on_clips[name]["series"]
        if a["frame"] != b["frame"]:
            print(f"{name}: the two runs compared different frames; skipped")
            continue
        closed = [x == 0 for x in b["real_openness_mm"]]
        closed_sp = [c and not p for c, p in zip(closed, b["pause"])]
        closed_ps = [c and p for c, p in zip(closed, b["pause"])]
        not_sp = [not x for x in closed_sp]
        not_ps = [not x for x in closed_ps]
        row = [
            pearson(a["real_openness_mm"], a["built_openness_mm"]),
            pearson(b["real_openness_mm"], b["built_openness_mm"]),
            pearson(b["real_openness_mm"], a["built_openness_mm"]),
            pearson(a["real_openness_mm"], b["built_openness_mm"]),
            pearson(keep(b["real_openness_mm"], not_sp), keep(b["built_openness_mm"], not_sp)),
            pearson(keep(b["real_openness_mm"], not_ps), keep(b["built_openness_mm"], not_ps)),
        ]
        anim_sp = keep(b["built_openness_mm"], closed_sp)
        anim_ps = keep(b["built_openness_mm"], closed_ps)
        m_sp = statistics.fmean(anim_sp) if anim_sp else None
        m_ps = statistics.fmean(anim_ps) if anim_ps else None
        rows.append(row + [m_sp, m_ps])
        short = name.rsplit("/", 1)[-1]
        print("%-20s" % short[:20] + " ".join("%10s" % text(x) for x in row) +
              "   %3d / %3d of %3d / %3d" % (sum(closed_sp), sum(closed_ps), len(closed) - sum(b["pause"]), sum(b["pause"])) +
              "   %s / %s" % (text(m_sp), text(m_ps)))
    if not rows:
        sys.exit("no clip in both summaries")
    means = []
    for i in range(len(rows[0])):
        v = [r[i] for r in rows if r[i] is not None]
        means.append(statistics.fmean(v) if v else None)
    print("%-20s" % "mean" + " ".join("%10s" % text(x) for x in means[:len(cols)]) +
          "                            %s / %s" % (text(means[-2]), text(means[-1])))
    if checking:
        print("check: every clip's and the mean openness r reproduced from the series")


if __name__ == "__main__":
    args = sys.argv[1:]
    checking = bool(args) and args[0] == "--check"
    if checking:
        args = args[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], checking)
