#!/usr/bin/env python3
"""Drive an oris face live from Python through the C interface (capi/oris.h) with ctypes:
standard library only. Loads the MakeHuman face and its starter library, streams "hello" as
ARPAbet phones arriving one by one (each open until the next starts) with a smile, prints each
frame's strongest Oculus viseme as soon as the frame is final, then poses the open vowel and
measures the lips.

usage: python3 oris_stream.py [--lib PATH/liboris_c.so] [--samples DIR]
(default: the installed liboris_c.so, and the samples beside this script)
"""
import argparse
import ctypes
import ctypes.util
import math
import os
import sys

ACTUATORS = 26
LIP_DIMS = 10


class OrisError(RuntimeError):
    pass


def load(path):
    lib = ctypes.CDLL(path)
    vp, dp, cp, d, i, sz = ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_char_p, \
        ctypes.c_double, ctypes.c_int, ctypes.c_size_t
    sigs = {
        "oris_version": (cp, []),
        "oris_last_error": (cp, []),
        "oris_face_load": (i, [cp, ctypes.POINTER(vp)]),
        "oris_face_free": (None, [vp]),
        "oris_face_vertex_count": (sz, [vp]),
        "oris_face_measure": (i, [vp, dp, dp]),
        "oris_lip_dimension_name": (cp, [i]),
        "oris_library_load": (i, [cp, ctypes.POINTER(vp)]),
        "oris_library_free": (None, [vp]),
        "oris_library_posture": (i, [vp, vp, i, cp, d, d, dp]),
        "oris_viseme_index": (i, [cp]),
        "oris_stream_new": (i, [vp, vp, vp, ctypes.POINTER(vp)]),
        "oris_stream_free": (None, [vp]),
        "oris_stream_push_phone": (i, [vp, d, d, cp]),
        "oris_stream_push_emotion": (i, [vp, d, cp, d]),
        "oris_stream_finish": (i, [vp, d]),
        "oris_stream_final_until": (d, [vp]),
        "oris_stream_weights": (i, [vp, d, cp, dp, sz]),
        "oris_stream_contractions": (i, [vp, d, dp]),
        "oris_morph_count": (i, [cp]),
        "oris_morph_name": (cp, [cp, i]),
    }
    for name, (res, args) in sigs.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args
    return lib


def check(lib, status):
    if status != 0:
        raise OrisError(f"oris status {status}: {lib.oris_last_error().decode()}")


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--lib", default=os.environ.get("ORIS_C_LIBRARY") or ctypes.util.find_library("oris_c"))
    ap.add_argument("--samples", default=here.rsplit(os.sep, 1)[0])
    args = ap.parse_args()
    if not args.lib:
        sys.exit("oris_stream.py: liboris_c.so not found (pass --lib)")
    lib = load(args.lib)
    face, library, stream = ctypes.c_void_p(), ctypes.c_void_p(), ctypes.c_void_p()
    face_dir = os.path.join(args.samples, "makehuman")
    check(lib, lib.oris_face_load(os.path.join(face_dir, "rig.json").encode(), ctypes.byref(face)))
    check(lib, lib.oris_library_load(os.path.join(face_dir, "starter_library.json").encode(), ctypes.byref(library)))
    # a bad event is refused with a message, and nothing crashes
    status = lib.oris_library_load(b"/nonexistent.json", ctypes.byref(ctypes.c_void_p()))
    assert status == 2 and b"/nonexistent.json" in lib.oris_last_error(), lib.oris_last_error()

    check(lib, lib.oris_stream_new(library, face, None, ctypes.byref(stream)))
    table = b"oculus"
    names = [lib.oris_morph_name(table, k).decode() for k in range(lib.oris_morph_count(table))]
    weights = (ctypes.c_double * len(names))()
    check(lib, lib.oris_stream_push_emotion(stream, 0.0, b"happiness", 0.5))
    phones = [(0.0, "sil"), (0.15, "HH"), (0.22, "AH0"), (0.32, "L"), (0.40, "OW1"), (0.62, "sil")]
    fps, frame, shown = 30.0, 0, []
    for start, phone in phones:  # each phone arrives at its start; it lasts until the next
        check(lib, lib.oris_stream_push_phone(stream, start, -1.0, phone.encode()))
        while frame / fps <= lib.oris_stream_final_until(stream):
            check(lib, lib.oris_stream_weights(stream, frame / fps, table, weights, len(names)))
            best = max(range(len(names)), key=lambda k: weights[k])
            shown.append((frame / fps, names[best], weights[best], start))
            frame += 1
    check(lib, lib.oris_stream_finish(stream, 0.8))
    assert math.isinf(lib.oris_stream_final_until(stream))
    while frame / fps < 0.8:
        check(lib, lib.oris_stream_weights(stream, frame / fps, table, weights, len(names)))
        best = max(range(len(names)), key=lambda k: weights[k])
        shown.append((frame / fps, names[best], weights[best], 0.8))
        frame += 1
    for t, name, w, known in shown:
        print(f"t {t:5.3f} s  {name:11s} {w:4.2f}  (written when events reached {known:4.2f} s)")
    assert any(name == "viseme_aa" for _, name, _, _ in shown), "the open vowel never shows"
    assert any(name == "viseme_O" for _, name, _, _ in shown), "the rounded vowel never shows"

    # the open vowel's posture through the library, measured on the posed face
    rest = (ctypes.c_double * ACTUATORS)()
    aa = (ctypes.c_double * ACTUATORS)()
    lips0, lips1 = (ctypes.c_double * LIP_DIMS)(), (ctypes.c_double * LIP_DIMS)()
    check(lib, lib.oris_library_posture(library, face, lib.oris_viseme_index(b"aa"), None, 0.0, 1.0, aa))
    check(lib, lib.oris_face_measure(face, rest, lips0))
    check(lib, lib.oris_face_measure(face, aa, lips1))
    dims = [lib.oris_lip_dimension_name(k).decode() for k in range(LIP_DIMS)]
    opened = lips1[dims.index("openness")] - lips0[dims.index("openness")]
    print(f"oris {lib.oris_version().decode()}: {frame} frames, {lib.oris_face_vertex_count(face)} vertices;"
          f" aa opens the lips by {opened:.1f} mm")
    assert opened > 3.0
    lib.oris_stream_free(stream)
    lib.oris_library_free(library)
    lib.oris_face_free(face)


if __name__ == "__main__":
    main()
