#!/usr/bin/env bash
# The layering check must be able to fail: in a copy of the tree's layout, plant one violation of
# each kind and expect tests/layering_test.sh to refuse it, naming the offending file.
set -u
root=${1:?source root}
check=$root/tests/layering_test.sh
tmp=$(mktemp -d "${TMPDIR:-/tmp}/oris_layering.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fails=0
# plant DESCRIPTION FILE LINE: a fresh minimal tree, one planted line, the check must fail on FILE
plant() {
    local what=$1 file=$2 line=$3
    rm -rf "$tmp/tree"; mkdir -p "$tmp/tree"
    for m in rig/vocab speech render capture fit library media author produce cli; do
        mkdir -p "$tmp/tree/$m"; echo '#include <vector>' > "$tmp/tree/$m/ok.h"
    done
    for m in capture fit library; do echo 'oris_add_module(x SOURCES a.cpp)' > "$tmp/tree/$m/CMakeLists.txt"; done
    echo 'add_subdirectory(cli)' > "$tmp/tree/CMakeLists.txt"
    mkdir -p "$(dirname "$tmp/tree/$file")"
    echo "$line" >> "$tmp/tree/$file"
    local out
    out=$(bash "$check" "$tmp/tree" 2>&1)
    if [ $? -eq 0 ] || ! grep -q "$file" <<<"$out"; then
        echo "FAIL: not refused: $what ($file: $line)"; echo "$out"; fails=$((fails + 1))
    else
        echo "ok: refused: $what"
    fi
}
plant "a module includes cli" library/x.cpp '#include "cli/common.h"'
plant "fit includes library" fit/x.cpp '#include "library/viseme_library.h"'
plant "library includes fit" library/x.h '#include "fit/fit_pose.h"'
plant "speech includes rig's mesh code" speech/x.cpp '#include "rig/mesh.h"'
plant "capture includes rig's mesh code" capture/x.cpp '#include "rig/deform.h"'
plant "media includes author" media/x.cpp '#include "author/validate.h"'
plant "the vocabulary includes rig" rig/vocab/x.h '#include "rig/mesh.h"'
plant "capture includes pocketsphinx" capture/x.cpp '#include <pocketsphinx.h>'
plant "capture links pocketsphinx" capture/CMakeLists.txt 'target_link_libraries(oris_capture PRIVATE ${ORIS_POCKETSPHINX_LINK_LIBRARIES})'
plant "a module builds a cli source" library/CMakeLists.txt 'set(X ${PROJECT_SOURCE_DIR}/cli/cmd_animate.cpp)'
plant "OpenCV outside capture" library/x.cpp '#include <opencv2/core.hpp>'
plant "FFmpeg in a public header" media/x.h '#include <libavcodec/avcodec.h>'
plant "fit links library" fit/CMakeLists.txt 'target_link_libraries(oris_fit PUBLIC oris::library)'
# and the real tree passes
if bash "$check" "$root" > /dev/null; then echo "ok: the tree passes"; else echo "FAIL: the tree itself"; fails=$((fails + 1)); fi
[ $fails -eq 0 ] && echo "layering self-test: ok"
exit $fails
