#!/usr/bin/env bash
# The layering of README "Layout", checked on the includes and the build files: fails listing
# every offending line. Bottom up: the vocabulary (rig/vocab); rig and speech; capture, fit,
# library, render, media; author and produce; cli on top.
set -u
root=${1:?source root}
cd "$root" || exit 1
bad=0
say() { echo "layering: $1"; shift; [ $# -gt 0 ] && printf '%s\n' "$@"; bad=1; }
sources() { [ -d "$1" ] && find "$1" \( -name '*.h' -o -name '*.cpp' -o -name '*.inc' \) -print; }

# --- project includes: each module sees only the modules below it (and itself) ----------------
# module folder -> the include prefixes it may use besides its own
declare -A allowed=(
    [rig/vocab]=""
    [rig]="rig/vocab"
    [speech]="rig/vocab"
    [render]="rig/vocab"
    [capture]="rig/vocab rig/track_io.h speech"
    [fit]="rig"
    [library]="rig speech"
    [media]="rig render speech"
    [author]="rig speech capture fit library render media"
    [gltf]="rig speech library render media"
    [produce]="rig speech library render media gltf"
    [capi]="rig speech library"
)
# the folders every include names, and the modules they belong to
modules="rig/vocab rig speech render capture fit library media gltf author produce capi cli"
for m in rig/vocab rig speech render capture fit library media gltf author produce capi; do
    files=$(sources "$m")
    [ -z "$files" ] && continue
    [ "$m" = rig ] && files=$(printf '%s\n' $files | grep -v '^rig/vocab/')
    hits=""
    while IFS= read -r hit; do
        [ -z "$hit" ] && continue
        inc=$(sed -E 's/.*#include *"([^"]+)".*/\1/' <<<"$hit")
        case "$inc" in "$m"/*) continue ;; esac
        ok=0
        for a in ${allowed[$m]}; do
            case "$inc" in "$a" | "$a"/*) ok=1 ;; esac
        done
        # an include of a folder that is no module (a system header in quotes) is not ours to check
        top=${inc%%/*}
        known=0
        for k in $modules; do [ "${k%%/*}" = "$top" ] && known=1; done
        [ $known -eq 1 ] && [ $ok -eq 0 ] && hits+="$hit"$'\n'
    done < <(grep -nE '#include *"[^"]+"' $files /dev/null)
    [ -n "$hits" ] && say "$m may include only ${allowed[$m]:-the standard library and GLM} of oris" "$hits"
done

# --- third-party libraries stay private to the module that uses them ---------------------------
check() {  # check DESCRIPTION PATTERN FILES...
    local what=$1 pat=$2; shift 2
    [ $# -eq 0 ] && return
    local hits
    hits=$(grep -nE "$pat" "$@" /dev/null 2>/dev/null)
    [ -n "$hits" ] && say "$what" "$hits"
}
all_but() { for m in rig speech render capture fit library media gltf author produce capi cli; do [ "$m" = "$1" ] || sources "$m"; done; }
check "rig/vocab is header-only over std, GLM (and nlohmann-json in json_io.h)" \
      '#include *[<"](OpenMesh|opencv2|dlib|ceres|CLI/)' $(sources rig/vocab)
check "only rig/vocab/json_io.h of the vocabulary sees nlohmann-json" \
      '#include *[<"]nlohmann' $(sources rig/vocab | grep -v json_io.h)
check "OpenCV and dlib are capture's own" '#include *<(opencv2|dlib)/' $(all_but capture)
check "Ceres is fit's own (and private: not in fit's public headers)" '#include *<ceres/' \
      $(all_but fit) $(find fit -maxdepth 1 -name '*.h')
check "pocketsphinx and espeak-ng are speech's own, and private to its sources" \
      '#include *<(pocketsphinx|sphinxbase|espeak-ng|espeak)' $(all_but speech) $(find speech -maxdepth 1 -name '*.h')
# FFmpeg: speech decodes audio (speech/audio.cpp), media encodes video
check "FFmpeg is media's and speech's own, and private to their sources" \
      '#include *<(libav[a-z]*|libsw[a-z]*)/?' $(all_but media | grep -v '^speech/') \
      $(find media speech -maxdepth 1 -name '*.h')
check "Cairo is media's own, and private to its sources" \
      '#include *<cairo/?' $(all_but media) $(find media -maxdepth 1 -name '*.h')
check "CLI11 is the front end's own" '#include *<CLI/' $(all_but cli)
check "render has no mesh code of rig" '#include *"rig/[a-z_]+\.h"' $(sources render)

# --- build files: who links what ----------------------------------------------------------------
check "capture does not link pocketsphinx or espeak-ng (speech does)" '(pocketsphinx|POCKETSPHINX|espeak|ESPEAK)' \
      capture/CMakeLists.txt
check "no module's build adds sources of cli/ (cli/CMakeLists.txt owns them)" 'cli/[a-z_]+\.cpp' \
      $(for m in rig speech render capture fit library media gltf author produce; do [ -f $m/CMakeLists.txt ] && echo $m/CMakeLists.txt; done) CMakeLists.txt
check "fit and library do not link each other" 'oris::library|oris_library' fit/CMakeLists.txt
check "fit and library do not link each other" 'oris::fit|oris_fit' library/CMakeLists.txt

[ $bad -eq 0 ] && echo "layering: ok"
exit $bad
