#!/usr/bin/env python3
"""Check the iBUG-68 landmark files of the sample meshes and draw them.

Plain Python 3 (no numpy).  For each sample mesh it loads the OBJ and its
landmarks.json ({"scheme": "ibug68", "vertices": [68 zero-based indices]}) and
prints:
  - whether all indices are in range (-1 = absent is allowed),
  - the x of the midline points (must be 0),
  - the worst mirror mismatch of the left/right pairs (|mirror(P_right) - P_left|),
  - mouth width |P48-P54|, inner corner width |P60-P64|, eye-corner distance
    |P36-P45|, outer height y(P51)-y(P57), inner gap y(P62)-y(P66), all in mm.
It also writes, next to this script, <mesh>_landmarks.png (front view, x-y) and
<mesh>_profile.png (side view, z-y, face toward the right): mesh vertices as
small grey dots (darker = nearer the viewer), landmarks as coloured numbered dots.

Usage:  python3 samples/tools/check_landmarks.py [--no-png]
"""
import json
import math
import os
import struct
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SAMPLES = os.path.dirname(HERE)

# name, obj path, landmarks path, millimetres per mesh unit
MESHES = [
    ("mediapipe", "mediapipe/canonical_face_model_open_mouth.obj", "mediapipe/landmarks.json", 10.0),
    ("makehuman", "makehuman/makehuman_head_y5.9.obj", "makehuman/landmarks.json", 100.0),
]

MIDLINE = [8, 27, 28, 29, 30, 33, 51, 57, 62, 66]
# (subject's right, subject's left)
PAIRS = ([(i, 16 - i) for i in range(8)] + [(17 + i, 26 - i) for i in range(5)] +
         [(31, 35), (32, 34), (36, 45), (37, 44), (38, 43), (39, 42), (40, 47), (41, 46),
          (48, 54), (49, 53), (50, 52), (59, 55), (58, 56), (60, 64), (61, 63), (67, 65)])

GROUPS = [  # first, last, colour
    (0, 16, (230, 120, 0)),     # jaw
    (17, 26, (140, 60, 0)),     # brows
    (27, 35, (0, 150, 0)),      # nose
    (36, 47, (0, 90, 230)),     # eyes
    (48, 59, (220, 0, 0)),      # outer lip
    (60, 67, (200, 0, 200)),    # inner lip
]


def load_obj(path):
    verts = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                verts.append(tuple(float(t) for t in line.split()[1:4]))
    return verts


def dist(a, b):
    return math.sqrt(sum((x - y) ** 2 for x, y in zip(a, b)))


# ---------------------------------------------------------------- tiny PNG canvas
FONT = {'0': ['111', '101', '101', '101', '111'], '1': ['010', '110', '010', '010', '111'],
        '2': ['111', '001', '111', '100', '111'], '3': ['111', '001', '111', '001', '111'],
        '4': ['101', '101', '111', '001', '001'], '5': ['111', '100', '111', '001', '111'],
        '6': ['111', '100', '111', '101', '111'], '7': ['111', '001', '010', '010', '010'],
        '8': ['111', '101', '111', '101', '111'], '9': ['111', '101', '111', '001', '111']}


class Canvas:
    def __init__(self, w, h):
        self.w, self.h = w, h
        self.px = bytearray(b"\xff" * (3 * w * h))

    def set(self, x, y, c):
        x, y = int(round(x)), int(round(y))
        if 0 <= x < self.w and 0 <= y < self.h:
            i = 3 * (y * self.w + x)
            self.px[i:i + 3] = bytes(c)

    def dot(self, x, y, c, r=1):
        for dx in range(-r, r + 1):
            for dy in range(-r, r + 1):
                if dx * dx + dy * dy <= r * r + r:
                    self.set(x + dx, y + dy, c)

    def text(self, x, y, s, c, scale=2):
        for k, ch in enumerate(s):
            for r, row in enumerate(FONT.get(ch, [])):
                for q, b in enumerate(row):
                    if b == '1':
                        for a in range(scale):
                            for bb in range(scale):
                                self.set(x + (k * 4 + q) * scale + a, y + r * scale + bb, c)

    def save(self, path):
        raw = b"".join(b"\x00" + bytes(self.px[3 * y * self.w:3 * (y + 1) * self.w])
                       for y in range(self.h))

        def chunk(t, d):
            return (struct.pack(">I", len(d)) + t + d +
                    struct.pack(">I", zlib.crc32(t + d) & 0xffffffff))
        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n" +
                    chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0)) +
                    chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def plot(verts, lm, path, view="front", width=900):
    """Orthographic scatter plot: view 'front' = (x, y), 'profile' = (z, y)."""
    if view == "front":
        hx, dep = (lambda v: v[0]), (lambda v: v[2])
    else:
        hx, dep = (lambda v: v[2]), (lambda v: -v[0])
    xs = [hx(v) for v in verts]
    ys = [v[1] for v in verts]
    ds = [dep(v) for v in verts]
    x0, x1, y0, y1 = min(xs), max(xs), min(ys), max(ys)
    pad = 0.04 * max(x1 - x0, y1 - y0)
    x0, x1, y0, y1 = x0 - pad, x1 + pad, y0 - pad, y1 + pad
    sc = width / (x1 - x0)
    height = int((y1 - y0) * sc)
    cv = Canvas(width, height)
    d0, d1 = min(ds), max(ds)
    P = lambda v: ((hx(v) - x0) * sc, (y1 - v[1]) * sc)
    order = sorted(range(len(verts)), key=lambda i: ds[i])  # far first
    for i in order:
        g = int(200 - 110 * (ds[i] - d0) / ((d1 - d0) or 1))
        cv.dot(*P(verts[i]), (g, g, g), 1 if len(verts) < 2000 else 0)
    colour = {}
    for a, b, c in GROUPS:
        for k in range(a, b + 1):
            colour[k] = c
    for k, vi in enumerate(lm):
        if vi < 0:
            continue
        x, y = P(verts[vi])
        cv.dot(x, y, colour[k], 3)
    for k, vi in enumerate(lm):
        if vi < 0:
            continue
        x, y = P(verts[vi])
        # profile view: label only the subject's right side and the midline
        if view != "front" and verts[vi][0] > 1e-9:
            continue
        cv.text(x + 4, y - 12 if k % 2 else y + 3, str(k), colour[k], 2)
    cv.save(path)


def check(name, obj, lmpath, mm, png=True):
    verts = load_obj(os.path.join(SAMPLES, obj))
    with open(os.path.join(SAMPLES, lmpath)) as f:
        data = json.load(f)
    lm = data["vertices"]
    ok = True
    print("== %s: %s (%d vertices), %s" % (name, obj, len(verts), lmpath))
    if data.get("scheme") != "ibug68" or len(lm) != 68:
        print("   BAD: scheme %r, %d points" % (data.get("scheme"), len(lm)))
        ok = False
    bad = [(k, v) for k, v in enumerate(lm) if not (v == -1 or 0 <= v < len(verts))]
    absent = [k for k, v in enumerate(lm) if v == -1]
    print("   indices in range: %s%s" % ("yes" if not bad else "NO %r" % bad,
                                         ", absent: %r" % absent if absent else ", none absent"))
    ok &= not bad
    if bad:
        return False
    dup = len(set(v for v in lm if v >= 0)) != len([v for v in lm if v >= 0])
    if dup:
        print("   WARNING: a vertex is used for two landmarks")
    P = lambda k: verts[lm[k]]
    mx = max(abs(P(k)[0]) for k in MIDLINE if lm[k] >= 0)
    print("   midline points %s: max |x| = %.3g mesh units" % (MIDLINE, mx))
    ok &= mx <= 1e-6
    worst, wpair = 0.0, None
    for r, l in PAIRS:
        if lm[r] < 0 or lm[l] < 0:
            continue
        a, b = P(r), P(l)
        d = dist((-a[0], a[1], a[2]), b) * mm
        if d > worst:
            worst, wpair = d, (r, l)
        if a[0] >= 0 or b[0] <= 0:
            print("   BAD side: pair %d/%d x = %.4f / %.4f" % (r, l, a[0], b[0]))
            ok = False
    print("   mirror pairs: worst mismatch %.4f mm%s" % (worst, " (pair %d/%d)" % wpair if wpair else ""))
    print("   mouth width |P48-P54|      = %7.2f mm" % (dist(P(48), P(54)) * mm))
    print("   inner corners |P60-P64|    = %7.2f mm" % (dist(P(60), P(64)) * mm))
    print("   eye corners |P36-P45|      = %7.2f mm" % (dist(P(36), P(45)) * mm))
    print("   inner eye |P39-P42|        = %7.2f mm" % (dist(P(39), P(42)) * mm))
    print("   outer height y51-y57       = %7.2f mm" % ((P(51)[1] - P(57)[1]) * mm))
    print("   inner gap y(P62)-y(P66)    = %7.2f mm   (3-D |P62-P66| = %.2f mm)" %
          ((P(62)[1] - P(66)[1]) * mm, dist(P(62), P(66)) * mm))
    print("   nose tip z(P30)-z(P33)     = %7.2f mm" % ((P(30)[2] - P(33)[2]) * mm))
    print("   chin to nasion y27-y8      = %7.2f mm" % ((P(27)[1] - P(8)[1]) * mm))
    if png:
        for view in ("front", "profile"):
            out = os.path.join(HERE, "%s_%s.png" % (name, "landmarks" if view == "front" else "profile"))
            plot(verts, lm, out, view)
            print("   wrote %s" % os.path.relpath(out, SAMPLES))
    print("   %s" % ("OK" if ok else "FAILED"))
    return ok


def main():
    png = "--no-png" not in sys.argv
    allok = True
    for m in MESHES:
        allok &= check(*m, png=png)
    return 0 if allok else 1


if __name__ == "__main__":
    sys.exit(main())
