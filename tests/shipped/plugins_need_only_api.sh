#!/usr/bin/env bash
# Every plugin of the build links the api library and no other ebnn library
# (core/CMakeLists.txt: plugins see only the interfaces they implement).
#   plugins_need_only_api.sh PLUGIN_DIR
set -euo pipefail
dir=${1:?usage: plugins_need_only_api.sh PLUGIN_DIR}
shopt -s nullglob
plugins=("$dir"/ebnn-*.so)
(( ${#plugins[@]} > 0 )) || { echo "no plugins in $dir" >&2; exit 1; }
status=0
for plugin in "${plugins[@]}"; do
    needed=$(readelf -d "$plugin" | sed -n 's/.*(NEEDED).*\[\(libebnn[^]]*\)\].*/\1/p' | sort -u | tr '\n' ' ')
    if [[ $needed != "libebnn_api.so.0 " ]]; then
        echo "$(basename "$plugin") needs: ${needed:-no ebnn library} (expected exactly libebnn_api.so.0)"
        status=1
    fi
done
(( status == 0 )) && echo "${#plugins[@]} plugins need exactly libebnn_api.so.0"
exit $status
