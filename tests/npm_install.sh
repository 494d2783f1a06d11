#!/usr/bin/env bash
# Sourced by the tests that check aerobat with an independent Node client (tests/mcap/node,
# tests/foxglove/node): exits 77 (ctest SKIP) when node or npm is missing, else installs the
# pinned packages of the caller's package.json + package-lock.json (in the folder `here`) into
# NODE_DIR with `npm ci` unless every PACKAGE is there already from the same lock file, and
# sets node_dir. A failed install is a failure, never a pass.
#
#   here=FOLDER; source tests/npm_install.sh NODE_DIR "WHAT WAS NOT CHECKED" PACKAGE...
npm_dir_arg=$1
npm_unchecked=$2
shift 2
for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: '$tool' is not installed (Debian: apt-get install nodejs npm); $npm_unchecked"
    exit 77
  fi
done

mkdir -p "$npm_dir_arg"
node_dir=$(cd "$npm_dir_arg" && pwd)
# One installer at a time; reinstall when the lock file changed or a package is missing.
exec 9>"$node_dir/.install.lock"
flock 9
npm_reinstall=0
cmp -s "$here/package-lock.json" "$node_dir/package-lock.json" || npm_reinstall=1
for package in "$@"; do
  [ -f "$node_dir/node_modules/$package/package.json" ] || npm_reinstall=1
done
if [ "$npm_reinstall" = 1 ]; then
  echo "installing the pinned npm packages into $node_dir"
  cp "$here/package.json" "$here/package-lock.json" "$node_dir/"
  (cd "$node_dir" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
flock -u 9
