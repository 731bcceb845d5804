#!/usr/bin/env bash
# `cmake --install` gives a working tool: the binary, the analysis package and the docs under
# the prefix, and the installed `uamc report` runs the installed package (found next to its
# own bin/, not in the source tree), also after the prefix is moved.
# Arguments: UAMC SRC BUILD_DIR CMAKE
set -u
source "$(dirname "$0")/common.sh"
BUILD=$3
CMAKE=$4
P=$T/prefix
check() { if [ -e "$1" ]; then echo "ok: $2"; else echo "FAIL: $2: $1 missing"; fail=1; fi; }

expect 0 "cmake --install into a temporary prefix" -- "$CMAKE" --install "$BUILD" --prefix "$P"
check "$P/bin/uamc" "the binary is installed"
check "$P/share/uamc/python/uamc_analysis/__main__.py" "the analysis package is installed"
check "$P/share/doc/uamc/FORMAT.md" "the docs are installed"
check "$P/share/doc/uamc/README.md" "the README is installed"

expect 0 "the installed binary runs a small campaign" -- "$P/bin/uamc" run "$SRC/campaigns/ci_smoke.yaml" -o "$T/ci.h5" --trials 4 -q
# Moved prefix: the package is found relative to /proc/self/exe, wherever the prefix is.
mv "$P" "$T/moved"
P=$T/moved
expect 0 "the installed uamc report writes a report" -- \
  env -u UAMC_ANALYSIS_DIR -u PYTHONPATH -u PYTHONDONTWRITEBYTECODE "$P/bin/uamc" report "$T/ci.h5" -o "$T/rep" -- --no-nominal
check "$T/rep/index.html" "the report page exists"
check "$T/rep/summary.json" "the report summary exists"
# Python compiled the modules it imported where it found them: the installed copy.
if ls "$P/share/uamc/python/uamc_analysis/__pycache__/"report.*.pyc > /dev/null 2>&1; then
  echo "ok: the report ran from the installed package"
else
  echo "FAIL: the installed package was not the one imported"; fail=1
fi
# UAMC_ANALYSIS_DIR still overrides: a folder without the package is refused (exit 2).
expect 2 "UAMC_ANALYSIS_DIR overrides the installed package" -- \
  env UAMC_ANALYSIS_DIR="$T/nowhere" "$P/bin/uamc" report "$T/ci.h5" -o "$T/rep2"
exit $fail
