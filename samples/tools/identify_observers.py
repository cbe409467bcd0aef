#!/usr/bin/env python3
"""Other machine observers for `oris eval identify`, checked where they cannot flatter themselves.

Reads the --json summary of `oris eval identify` (the real key postures behind the centroids
with every normalised lip dimension and the cavity, and the rendered stimuli) and scores each
observer two ways:

  real LOCO  the observer on the real key postures, leave one clip out (each clip's postures
             against the centroids, spread and any fitted choice of the other clips'): the
             held-out check. The stimuli are fitted to medians of the same postures, so only
             this column can tell whether an observer reads the talker better.
  stimuli    the mean per-class rate on the rendered stimuli (the test itself).

The first row re-implements the observer of author/eval_corpus.cpp and must reproduce its
figures (the "observer on real" mean and the "built" mean the command prints).

    build/oris eval identify --rig samples/makehuman/rig.json \\
        --manifest samples/grid/s1_clips.tsv --jobs 2 --json > ident.json
    python3 samples/tools/identify_observers.py ident.json
    python3 samples/tools/identify_observers.py --check ident.json   # the CTest case

Standard library only.
"""
import itertools
import json
import math
import statistics
import sys

MAD_TO_SIGMA = 1.4826
MIN_SPREAD = 1e-4
# Feature columns: the observer's own (width, openness, outer height, cavity) and more
# frontal lip dimensions the track gives every key posture.
COLUMNS = ["width", "openness", "outer_height", "cavity", "upper_raise", "lower_drop", "corner_raise"]


def vector(entry, with_cavity):
    n = entry["normalised"]
    corner = None
    if n.get("corner_raise_r") is not None and n.get("corner_raise_l") is not None:
        corner = 0.5 * (n["corner_raise_r"] + n["corner_raise_l"])
    cavity = entry["features"][3] if with_cavity and len(entry["features"]) > 3 else None
    return [n["width"], n["openness"], n["outer_height"], cavity, n.get("upper_raise"), n.get("lower_drop"), corner]


def fit(samples, cols, per_phone=False):
    """Centroids (per-feature medians, per class or per phone) and the pooled within-class
    spread (MAD about the class medians), as author/eval_corpus.cpp's Observer."""
    by_class, by_key = {}, {}
    for s in samples:
        by_class.setdefault(s["class"], []).append(s["x"])
        by_key.setdefault((s["class"], s["label"]) if per_phone else s["class"], []).append(s["x"])
    med = lambda g: [statistics.median(v[c] for v in g) for c in cols]
    dev = [[] for _ in cols]
    for g in by_class.values():
        m = med(g)
        for v in g:
            for i, c in enumerate(cols):
                dev[i].append(abs(v[c] - m[i]))
    spread = [max(MAD_TO_SIGMA * statistics.median(d), MIN_SPREAD) for d in dev]
    return {k: med(g) for k, g in by_key.items()}, spread, by_class


def inverse(a):
    n = len(a)
    m = [list(r) + [1.0 if i == j else 0.0 for j in range(n)] for i, r in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        pv = m[c][c]
        m[c] = [v / pv for v in m[c]]
        for r in range(n):
            if r != c:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [r[n:] for r in m]


class Observer:
    """rule: 'centroid' (the command's), 'phone' (nearest per-phone centroid), 'knnK',
    'mahalanobis' (pooled within-class correlation of the spread-scaled deviations, shrunk
    halfway to the identity)."""

    def __init__(self, samples, cols, rule):
        self.cols, self.rule = cols, rule
        self.cent, self.spread, self.by_class = fit(samples, cols, per_phone=(rule == "phone"))
        self.precision = None
        if rule == "mahalanobis":
            z = []
            for k, g in self.by_class.items():
                m = [statistics.median(v[c] for v in g) for c in cols]
                z += [[(v[c] - m[i]) / self.spread[i] for i, c in enumerate(cols)] for v in g]
            n = len(cols)
            corr = [[0.0] * n for _ in range(n)]
            for i in range(n):
                for j in range(n):
                    a, b = [r[i] for r in z], [r[j] for r in z]
                    ma, mb = sum(a) / len(a), sum(b) / len(b)
                    sab = sum((x - ma) * (y - mb) for x, y in zip(a, b))
                    saa, sbb = sum((x - ma) ** 2 for x in a), sum((y - mb) ** 2 for y in b)
                    corr[i][j] = 0.5 * sab / math.sqrt(saa * sbb) + (0.5 if i == j else 0.0)
            self.precision = inverse(corr)

    def distance(self, x, c):
        z = [(x[col] - c[i]) / self.spread[i] for i, col in enumerate(self.cols)]
        if self.precision is None:
            return sum(v * v for v in z)
        return sum(z[i] * self.precision[i][j] * z[j] for i in range(len(z)) for j in range(len(z)))

    def answer(self, x):
        if self.rule.startswith("knn"):
            k = int(self.rule[3:])
            near = sorted((self.distance(x, [v[c] for c in self.cols]), cls)
                          for cls, g in self.by_class.items() for v in g)[:k]
            votes = {}
            for d, cls in near:
                votes[cls] = votes.get(cls, 0) + 1
            return max(votes, key=lambda cls: (votes[cls], -min(d for d, c in near if c == cls)))
        key = min(self.cent, key=lambda k: self.distance(x, self.cent[k]))
        return key[0] if isinstance(key, tuple) else key


def class_mean(hits):
    rates = [h / n for h, n in hits.values() if n]
    return sum(rates) / len(rates) if rates else float("nan")


def real_loco(samples, make):
    hits = {}
    for clip in sorted({s["clip"] for s in samples}):
        train = [s for s in samples if s["clip"] != clip]
        obs = make(train)
        have = {s["class"] for s in train}
        for s in samples:
            if s["clip"] == clip and s["class"] in have:
                h = hits.setdefault(s["class"], [0, 0])
                h[1] += 1
                h[0] += obs.answer(s["x"]) == s["class"]
    return class_mean(hits)


def stimuli_rate(summary, samples, obs, with_cavity):
    hits = {c["class"]: [0, 0] for c in summary["classes"]}
    for s in summary["stimuli"]:
        x = vector(s, with_cavity)
        h = hits[s["presented"]]
        h[1] += 1
        h[0] += obs.answer(x) == s["presented"]
    return sum(h / n for h, n in hits.values()) / len(hits)


def usable(x, cols):
    return all(x[c] is not None for c in cols)


def main(path):
    summary = json.load(open(path))
    with_cavity = "cavity" in summary["features"]
    samples = [{"class": r["class"], "label": r["label"], "clip": r["clip"], "x": vector(r, with_cavity)}
               for r in summary["real"]]
    base = [0, 1, 2] + ([3] if with_cavity else [])
    rows = [("the command's observer", base, "centroid")]
    more = [4, 5, 6]
    rows.append(("+ upper raise, lower drop", base + [4, 5], "centroid"))
    rows.append(("+ upper raise, lower drop, corner raise", base + more, "centroid"))
    rows.append(("without openness (dlib's inner lips)", [c for c in base if c != 1], "centroid"))
    rows.append(("per-phone centroids", base, "phone"))
    for k in (1, 3, 5):
        rows.append(("%d nearest postures" % k, base, "knn%d" % k))
    rows.append(("Mahalanobis, pooled correlation", base, "mahalanobis"))
    print("%s: %d real key postures, %d stimuli" % (summary["rig"], len(samples), len(summary["stimuli"])))
    print("%-58s %10s %9s" % ("observer", "real LOCO", "stimuli"))
    for name, cols, rule in rows:
        s = [x for x in samples if usable(x["x"], cols)]
        loco = real_loco(s, lambda train: Observer(train, cols, rule))
        stim = stimuli_rate(summary, s, Observer(s, cols, rule), with_cavity)
        print("%-58s %9.0f%% %8.0f%%" % (name, 100 * loco, 100 * stim))
    # Choosing the features on the real LOCO is itself a fit: its honest figure is nested (the
    # choice made on the other clips only, then scored on the held-out clip).
    pool = base + more
    subsets = [list(c) for n in range(1, len(pool) + 1) for c in itertools.combinations(pool, n)]
    best_on_all = max(subsets, key=lambda cols: (real_loco(samples, lambda t: Observer(t, cols, "centroid")), -len(cols)))
    best_loco = real_loco(samples, lambda t: Observer(t, best_on_all, "centroid"))

    def chosen_on(train):  # the feature choice made on the training clips alone
        cols = max(subsets, key=lambda c: (real_loco(train, lambda t: Observer(t, c, "centroid")), -len(c)))
        return Observer(train, cols, "centroid")

    nested = real_loco(samples, chosen_on)
    names = ", ".join(COLUMNS[c] for c in best_on_all)
    print("%-58s %9.0f%% %8.0f%%" % ("best features on real LOCO: " + names, 100 * best_loco,
                                     100 * stimuli_rate(summary, samples, Observer(samples, best_on_all, "centroid"), with_cavity)))
    print("%-58s %9.0f%%" % ("  the same choice, nested (its honest figure)", 100 * nested))


# Rates are fractions of 16 stimuli and of 77 real key postures: equal up to rounding.
CHECK_TOLERANCE = 1e-9


def check(path):
    """Exit 1 unless this re-implementation of the command's observer gives the command's own
    figures: every stimulus's answer, the per-class and mean rates, and the real leave-one-clip-
    out mean (the CTest case eval_identify_<face> runs this)."""
    summary = json.load(open(path))
    with_cavity = "cavity" in summary["features"]
    samples = [{"class": r["class"], "label": r["label"], "clip": r["clip"], "x": vector(r, with_cavity)}
               for r in summary["real"]]
    cols = [0, 1, 2] + ([3] if with_cavity else [])
    problems = []
    obs = Observer(samples, cols, "centroid")
    for s in summary["stimuli"]:
        a = obs.answer(vector(s, with_cavity))
        if a != s["answered"]:
            problems.append("stimulus %s: the command answered %s, the re-implementation %s" % (s["code"], s["answered"], a))
    stim = stimuli_rate(summary, samples, obs, with_cavity)
    if abs(stim - summary["mean_built"]) > CHECK_TOLERANCE:
        problems.append("mean: the command %.4f, the re-implementation %.4f" % (summary["mean_built"], stim))
    loco = real_loco(samples, lambda t: Observer(t, cols, "centroid"))
    if abs(loco - summary["real_leave_one_out_mean"]) > CHECK_TOLERANCE:
        problems.append("real leave one clip out: the command %.4f, the re-implementation %.4f"
                        % (summary["real_leave_one_out_mean"], loco))
    for p in problems:
        print("identify_observers --check: " + p, file=sys.stderr)
    if problems:
        sys.exit(1)
    print("%s: the re-implemented observer gives the command's answers (mean %.0f %%, real %.0f %%)"
          % (summary["rig"], 100 * stim, 100 * loco))


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) == 2 and args[0] == "--check":
        check(args[1])
    elif len(args) == 1:
        main(args[0])
    else:
        sys.exit("usage: identify_observers.py [--check] ident.json  (the --json of oris eval identify)")
