#!/usr/bin/env bash
# Every Catch2 test name must reach CTest whole: catch_discover_tests splits a
# name at ';' (a CMake list), and a name starting with '-' is read as an
# option. Either way CTest runs a filter that matches nothing, which Catch2
# reports as "No tests ran" with exit code 0: the test silently never runs.
#   test_names_run.sh SOURCE_DIR
set -euo pipefail
bad=$(grep -rnoE --include='*.cpp' 'TEST_CASE\("([^"\\]|\\.)*"' "$1/tests" "$1/examples" | grep -E 'TEST_CASE\("-|TEST_CASE\("[^"]*;' || true)
if [[ -n $bad ]]; then
    echo "test names CTest cannot run (a ';' inside, or a leading '-'):"
    echo "$bad"
    exit 1
fi
echo "test names: all can be run by name"
