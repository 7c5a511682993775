#!/usr/bin/env bash
# Regenerates the generated seeds of the committed corpus with a build's
# `ebnn`: model files of the nearest and mlp plugins (corpus/model_file/) and
# a domain-theory manifest (corpus/domain_theory_manifest/), trained from the
# tiny configs in seeds/. Run it after a change of the model-file or manifest
# format, and commit the result.
# usage: tests/fuzz/make_seeds.sh BUILD_DIR
set -euo pipefail
[[ $# -eq 1 ]] || { sed -n '2,7p' "$0"; exit 2; }
ebnn=$(cd "$1" && pwd)/bin/ebnn
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/ebnn-seeds.XXXXXX")
trap 'rm -rf "$work"' EXIT
unset EBNN_PLUGIN_PATH
for plugin in nearest mlp; do
  "$ebnn" train-domain-theory "$here/seeds/$plugin-domain-theory.json" --out "$work/$plugin" >/dev/null
  cp "$work/$plugin/action-0.ebnnmodel" "$here/corpus/model_file/$plugin-action-0.ebnnmodel"
done
cp "$work/nearest/manifest.json" "$here/corpus/domain_theory_manifest/nearest-manifest.json"
ls -l "$here/corpus/model_file" "$here/corpus/domain_theory_manifest"
