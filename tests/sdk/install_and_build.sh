#!/usr/bin/env bash
# The plugin SDK round trip, as a plugin author meets it:
#   install this build into a fresh prefix, build examples/rbf-plugin and a
#   tiny consumer program against the installed package only, then run the
#   INSTALLED ebnn: plugins, check-plugin (by name and by path), and a short
#   experiment with the rbf plugin as Q function when `ebnn run` exists.
# usage: install_and_build.sh BUILD_DIR SOURCE_DIR [CMAKE] [MAKE_PROGRAM]
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cmake=${3:-cmake}
make_program=${4:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-sdk-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
gen=()
if [[ -n "$make_program" && "$make_program" == *ninja* ]]; then gen=(-G Ninja "-DCMAKE_MAKE_PROGRAM=$make_program"); fi
# Nothing from the environment may help the installed program find things.
unset EBNN_PLUGIN_PATH EBNN_SCHEMA_DIR LD_LIBRARY_PATH

step() { echo "== $*"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
run_logged() {  # run a command quietly; show its output only if it fails
    local log=$work/last.log
    if ! "$@" >"$log" 2>&1; then cat "$log" >&2; fail "command failed: $*"; fi
}

step "install $build into $prefix"
run_logged "$cmake" --install "$build" --prefix "$prefix"
config=$(find "$prefix" -path '*/cmake/ebnn/ebnnConfig.cmake' | head -n1)
[[ -n "$config" ]] || fail "no ebnnConfig.cmake under $prefix"
for f in ebnnConfigVersion.cmake ebnnTargets.cmake EbnnPlugin.cmake; do
    [[ -f "$(dirname "$config")/$f" ]] || fail "package file $f missing"
done
libdir=$(dirname "$(dirname "$(dirname "$config")")")
for lib in api host ebl rl experiment testing; do
    [[ -f "$libdir/libebnn_$lib.so" ]] || fail "libebnn_$lib.so not in $libdir"
done
[[ -f "$prefix/include/ebnn/approximator.hpp" && -f "$prefix/include/ebnn/version.hpp" ]] || fail "headers missing"
[[ -x "$prefix/bin/ebnn" ]] || fail "bin/ebnn missing"
ls "$libdir/ebnn/plugins/"ebnn-*.so >/dev/null 2>&1 || fail "no plugins installed in $libdir/ebnn/plugins"
[[ -f "$prefix/share/ebnn/schemas/experiment.schema.json" ]] || fail "experiment.schema.json not installed in $prefix/share/ebnn/schemas"
for plugin in "$libdir/ebnn/plugins/"ebnn-*.so; do  # each plugin's schema, for its users to read
    name=$(basename "$plugin" .so); name=${name#ebnn-}
    [[ -f "$prefix/share/ebnn/schemas/plugins/$name.schema.json" ]] || fail "schema of plugin $name not installed in $prefix/share/ebnn/schemas/plugins"
done
readelf -d "$prefix/bin/ebnn" | grep -q 'R.*PATH.*\$ORIGIN/\.\./' || fail "bin/ebnn has no \$ORIGIN-relative RPATH"

step "installed ebnn finds the installed plugins, and nothing of the build tree"
"$prefix/bin/ebnn" plugins --search-path >"$work/plugins.txt" 2>&1 || { cat "$work/plugins.txt"; fail "ebnn plugins"; }
cat "$work/plugins.txt"
grep -q "$libdir/ebnn/plugins/ebnn-" "$work/plugins.txt" || fail "installed plugins not listed"
! grep -q "$build" "$work/plugins.txt" || fail "the installed ebnn looks into the build tree $build"

step "consumer program against the installed package"
run_logged "$cmake" -S "$src/tests/sdk/consumer" -B "$work/consumer" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_PREFIX_PATH=$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
run_logged "$cmake" --build "$work/consumer"
"$work/consumer/where" | tee "$work/where.txt"
grep -qx "schemas $prefix/share/ebnn/schemas" "$work/where.txt" || fail "installed core does not use $prefix/share/ebnn/schemas"
! grep -q "$build" "$work/where.txt" || fail "installed core searches the build tree"

step "build examples/rbf-plugin against the installed package"
run_logged "$cmake" -S "$src/examples/rbf-plugin/project" -B "$work/rbf" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_PREFIX_PATH=$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
grep -q "ebnn_DIR:PATH=$(dirname "$config")" "$work/rbf/CMakeCache.txt" || fail "the example did not use the installed package"
run_logged "$cmake" --build "$work/rbf"
plugin=$work/rbf/plugins/ebnn-rbf.so
[[ -f "$plugin" ]] || fail "$plugin was not built"
nm -D --defined-only "$plugin" | grep -q ' ebnn_plugin_entry$' || fail "ebnn_plugin_entry not exported"
exported=$(nm -D --defined-only "$plugin" | awk '$2 ~ /^[TD]$/ {print $3}' | grep -v '^ebnn_plugin_entry$' | grep -v '^_init$\|^_fini$' || true)
[[ -z "$exported" ]] || { echo "$exported" | head; fail "the plugin exports more than ebnn_plugin_entry"; }

step "installed ebnn check-plugin rbf (--plugin-path)"
"$prefix/bin/ebnn" --plugin-path "$work/rbf/plugins" check-plugin rbf || fail "rbf does not conform"
step "installed ebnn check-plugin <path> with non-default params"
"$prefix/bin/ebnn" check-plugin "$plugin" --input-dim 4 --output-dim 1 \
    --params '{"centres": 30, "width": 0.7, "centre_selection": "sample"}' >"$work/check2.txt" \
    || { cat "$work/check2.txt"; fail "rbf by path does not conform"; }
tail -n1 "$work/check2.txt"
step "EBNN_PLUGIN_PATH finds it too; bad params are a clear error"
EBNN_PLUGIN_PATH="$work/rbf/plugins" "$prefix/bin/ebnn" plugins | grep -q "^rbf " || fail "rbf not found via EBNN_PLUGIN_PATH"
if "$prefix/bin/ebnn" --plugin-path "$work/rbf/plugins" check-plugin rbf --params '{"width": -1}' >"$work/bad.txt" 2>&1; then
    fail "a negative width was accepted"
fi
grep -q "width" "$work/bad.txt" || { cat "$work/bad.txt"; fail "the error does not name the bad parameter"; }

step "install the example into the same prefix: found without any path"
run_logged "$cmake" --install "$work/rbf" --prefix "$prefix"
"$prefix/bin/ebnn" plugins | grep -q "^rbf .*$libdir/ebnn/plugins/ebnn-rbf.so" || fail "installed rbf not found"

experiment=$src/examples/rbf-plugin/experiment.json
if "$prefix/bin/ebnn" run --help >/dev/null 2>&1 && [[ -f "$experiment" ]]; then
    step "ebnn run with rbf as the Q function"
    (cd "$work" && "$prefix/bin/ebnn" run "$experiment" --out "$work/run" --quiet) >"$work/run.log" 2>&1 \
        || { cat "$work/run.log"; fail "ebnn run $experiment"; }
    cat "$work/run.log"
    [[ -n "$(ls -A "$work/run")" ]] || fail "ebnn run wrote nothing into $work/run"
else
    step "skipped: ebnn run or $experiment not available"
fi
step "installed shipped approximators conform"
for name in $(sed -n 's|^\([a-z0-9_-]*\) *approximator .*|\1|p' "$work/plugins.txt"); do
    [[ "$name" == rbf ]] && continue
    "$prefix/bin/ebnn" check-plugin "$name" >"$work/check-$name.txt" 2>&1 \
        || { cat "$work/check-$name.txt"; fail "installed $name does not conform"; }
    echo "$name: $(tail -n1 "$work/check-$name.txt")"
done

step "the prefix is relocatable: move it, everything is still found"
mv "$prefix" "$work/moved"
"$work/moved/bin/ebnn" plugins >"$work/moved.txt" 2>&1 || { cat "$work/moved.txt"; fail "moved ebnn plugins"; }
grep -q "^rbf .*$work/moved/" "$work/moved.txt" || { cat "$work/moved.txt"; fail "moved prefix: rbf not found"; }
run_logged "$cmake" -S "$src/tests/sdk/consumer" -B "$work/consumer-moved" "${gen[@]}" -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_PREFIX_PATH=$work/moved" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
run_logged "$cmake" --build "$work/consumer-moved"
"$work/consumer-moved/where" | grep -qx "schemas $work/moved/share/ebnn/schemas" || fail "moved prefix: schemas not found"
echo "install_and_build: all steps passed"
