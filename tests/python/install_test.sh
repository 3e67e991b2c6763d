#!/usr/bin/env bash
# ctest: the install command of docs/python.md works offline: a venv that sees Debian's
# packages, `pip install --no-build-isolation` of a copy of python/ (the source folder
# stays clean), then the installed package imports from outside the source tree.
# Usage: install_test.sh PYTHON3 PYTHON_PACKAGE_DIR
set -euo pipefail
py=$1 src=$2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dpw_pyinstall_XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cp -r "$src" "$tmp/python"
rm -rf "$tmp/python/build" "$tmp/python"/*.egg-info
cd "$tmp"
"$py" -m venv --system-site-packages .venv > venv.log 2>&1 || { cat venv.log; fail "venv (python3-venv installed?)"; }
PIP_NO_INDEX=1 .venv/bin/pip install --no-build-isolation ./python > pip.log 2>&1 ||
  { cat pip.log; fail "pip install --no-build-isolation ./python"; }
tail -1 pip.log
cd /
where=$("$tmp/.venv/bin/python" -c 'import dpwsweep; print(dpwsweep.__file__, dpwsweep.__version__)')
echo "installed: $where"
case "$where" in "$tmp/.venv/"*) ;; *) fail "dpwsweep imported from $where, not the venv" ;; esac
"$tmp/.venv/bin/python" -c 'import dpwsweep, sys
try:
    dpwsweep.open("/nonexistent/results.db")
except FileNotFoundError as e:
    assert "/nonexistent/results.db" in str(e), e
else:
    sys.exit("opened a missing file")' || fail "the installed package does not work"
echo "install_test: ok"
