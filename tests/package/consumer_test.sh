#!/usr/bin/env bash
# The installed package: `cmake --install` into a temporary prefix, then samples/consumer/ (as
# installed) configured with find_package(oris 0.2), built and run; the same program built with
# pkg-config's flags; the Python sample against the installed liboris_c.so; the installed program.
set -euo pipefail
build=${1:?build dir}
prefix=$(mktemp -d /tmp/oris-prefix.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir=$(dirname "$(find "$prefix" -name 'liboris.so' | head -1)")
share=$prefix/share/oris/samples
mp=$share/mediapipe

cmake -S "$share/consumer" -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$prefix/consumer-build" >/dev/null
out=$("$prefix/consumer-build/consumer" "$mp/canonical_face_model_open_mouth.obj" cm "$mp/landmarks.json" \
      "$mp/starter_library.json" aa)
echo "cmake consumer: $out"
grep -Eq '^aa: width [0-9]+\.[0-9]+ openness [0-9]+\.[0-9]+ ' <<<"$out"

# an older or newer minor version is refused
cat >"$prefix/v.cmake" <<CMK
cmake_minimum_required(VERSION 3.25)
project(v LANGUAGES CXX)
find_package(oris 0.3 QUIET)
if(oris_FOUND)
  message(FATAL_ERROR "oris 0.3 found in a 0.2 install")
endif()
CMK
mkdir -p "$prefix/v" && cp "$prefix/v.cmake" "$prefix/v/CMakeLists.txt"
cmake -S "$prefix/v" -B "$prefix/v/b" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null

# pkg-config
export PKG_CONFIG_PATH=$libdir/pkgconfig
[ "$(pkg-config --modversion oris)" = 0.2.0 ]
g++ "$share/consumer/main.cpp" $(pkg-config --cflags --libs oris) -Wl,-rpath,"$libdir" -o "$prefix/consumer-pc"
out2=$("$prefix/consumer-pc" "$mp/canonical_face_model_open_mouth.obj" cm "$mp/landmarks.json" \
       "$mp/starter_library.json" aa)
[ "$out" = "$out2" ]
echo "pkg-config consumer: same output"

# the C interface from Python, from the installed tree
python3 "$share/python/oris_stream.py" --lib "$libdir/liboris_c.so" --samples "$share" | tail -1
"$prefix/bin/oris" --help >/dev/null
echo "consumer_test: ok"
