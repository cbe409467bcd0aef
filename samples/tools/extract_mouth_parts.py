#!/usr/bin/env python3
"""Extracts the teeth, gums, tongue and eyeballs of the ICT Face Model Light into
samples/mouth_parts/ict_mouth_parts.obj (pure Python, run once; the output is bundled).

Source: ICT-VGL/ICT-FaceKit commit da5f95a607f5, FaceXModel/generic_neutral_mesh.obj (MIT,
Copyright (c) 2020 USC Institute for Creative Technologies), gzip-compressed,
with its jawOpen shape. Parts are its usemtl groups; what moves between the neutral and the
jawOpen head is what the jaw carries:
  upper_teeth   M_Teeth vertices the jaw does not move     lower_teeth  those it moves
  upper_gum     M_GumsTongue vertices the jaw does not move
  lower_mouth   M_GumsTongue vertices the jaw moves (lower gum, floor of the mouth, tongue)
  sclera_l/r, iris_l/r   M_ScleraLeft/Right, M_IrisLeft/Right
Faces are kept as they are (quads and triangles), vertices renumbered per file, units cm.
The 68 iBUG landmark positions of the ICT face (ict_face_only.landmarks.json) are written as
comment lines `# landmark i x y z` so that the parts can be registered to any face.

usage: extract_mouth_parts.py ICT_DIR OUT.obj
"""
import gzip
import json
import math
import sys


def read(path):
    verts, faces, group = [], {}, None
    with gzip.open(path, "rt") as f:
        for line in f:
            if line.startswith("v "):
                verts.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("usemtl"):
                group = line.split()[1]
            elif line.startswith("f "):
                faces.setdefault(group, []).append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    return verts, faces


def main(ict_dir, out):
    V, F = read(ict_dir + "/generic_neutral_mesh.obj.gz")
    J, _ = read(ict_dir + "/jawOpen_full_head.obj.gz")
    moved = lambda i: math.dist(V[i], J[i]) > 1e-3
    landmarks = json.load(open(ict_dir + "/ict_face_only.landmarks.json"))["vertices"]
    parts = []  # (name, faces)
    for name, group, jaw in [("upper_teeth", "M_Teeth", False), ("lower_teeth", "M_Teeth", True),
                             ("upper_gum", "M_GumsTongue", False), ("lower_mouth", "M_GumsTongue", True)]:
        # a face goes with the jaw when most of its vertices do
        parts.append((name, [f for f in F[group] if (sum(moved(i) for i in f) * 2 > len(f)) == jaw]))
    for name, group in [("sclera_l", "M_ScleraLeft"), ("iris_l", "M_IrisLeft"),
                        ("sclera_r", "M_ScleraRight"), ("iris_r", "M_IrisRight")]:
        parts.append((name, F[group]))
    index, order = {}, []
    for _, faces in parts:
        for f in faces:
            for i in f:
                if i not in index:
                    index[i] = len(order)
                    order.append(i)
    with open(out, "w") as o:
        o.write("# Teeth, gums, tongue and eyeballs of the ICT Face Model Light (MIT, Copyright (c) 2020\n"
                "# USC Institute for Creative Technologies; LICENSE.MIT.txt beside this file), extracted\n"
                "# by samples/tools/extract_mouth_parts.py from ICT-FaceKit da5f95a607f5 generic_neutral_mesh.\n"
                "# Units: cm; y up, the face looks toward +z, x toward the subject's left.\n")
        for k, v in enumerate(landmarks):
            p = V[v]
            o.write("# landmark %d %.6f %.6f %.6f\n" % (k, p[0], p[1], p[2]))
        for i in order:
            o.write("v %.4f %.4f %.4f\n" % tuple(V[i]))
        for name, faces in parts:
            o.write("g %s\n" % name)
            for f in faces:
                o.write("f " + " ".join(str(index[i] + 1) for i in f) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
