#!/usr/bin/env bash
# Sourced by the Node reader tests: exits 77 (ctest SKIP) when node or npm is missing, else
# installs the pinned packages (package.json + package-lock.json beside this script) into
# NODE_DIR with `npm ci` unless they are there already, and sets node_dir. A failed install
# is a failure, never a pass.
#
#   source npm_install.sh NODE_DIR      (with `here` set to this script's folder)
for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: '$tool' is not installed (Debian: apt-get install nodejs npm);" \
         "the MCAP files were not checked by an independent reader"
    exit 77
  fi
done

mkdir -p "$1"
node_dir=$(cd "$1" && pwd)
# One installer at a time; reinstall when the lock file changed.
exec 9>"$node_dir/.install.lock"
flock 9
if ! cmp -s "$here/package-lock.json" "$node_dir/package-lock.json" ||
   [ ! -f "$node_dir/node_modules/@mcap/core/package.json" ] ||
   [ ! -f "$node_dir/node_modules/@mcap/support/package.json" ]; then
  echo "installing the pinned npm packages into $node_dir"
  cp "$here/package.json" "$here/package-lock.json" "$node_dir/"
  (cd "$node_dir" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
flock -u 9
