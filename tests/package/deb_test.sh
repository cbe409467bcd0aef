#!/usr/bin/env bash
# `cpack -G DEB` makes a Debian package; unpacked into a scratch root (dpkg -x, as a real install
# would lay it out under /usr), its consumer sample builds against it and runs, and its Depends
# name the run-time libraries.
set -euo pipefail
build=${1:?build dir}
scratch=$(mktemp -d /tmp/oris-deb.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
(cd "$scratch" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/out" >/dev/null)
deb=$(find "$scratch/out" -maxdepth 1 -name 'oris_0.2.0_*.deb' | head -1)
[ -n "$deb" ] || { echo "no oris_0.2.0_*.deb made"; exit 1; }
echo "package: $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
grep -q 'libglm-dev' <<<"$depends"
grep -q 'libc6' <<<"$depends"  # dpkg-shlibdeps ran
contents=$(dpkg-deb -c "$deb")  # (grep -q on the pipe would cut it short)
grep -Eq '\./usr/lib/(.*/)?cmake/oris/orisConfig\.cmake' <<<"$contents"
grep -Eq '\./usr/include/oris/oris\.h' <<<"$contents"
root=$scratch/root
dpkg -x "$deb" "$root"
libdir=$(dirname "$(find "$root" -name 'liboris.so' | head -1)")
share=$root/usr/share/oris/samples
mp=$share/mediapipe
cmake -S "$share/consumer" -B "$scratch/consumer-build" -DCMAKE_PREFIX_PATH="$root/usr" >/dev/null
cmake --build "$scratch/consumer-build" >/dev/null
LD_LIBRARY_PATH=$libdir "$scratch/consumer-build/consumer" "$mp/canonical_face_model_open_mouth.obj" cm \
    "$mp/landmarks.json" "$mp/starter_library.json" uw | tee "$scratch/out.txt"
grep -Eq '^uw: width [0-9]+\.[0-9]+ ' "$scratch/out.txt"
"$root/usr/bin/oris" --help >/dev/null
echo "deb_test: ok"
