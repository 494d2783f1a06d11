#!/usr/bin/env bash
# The independent-client test (ctest FoxgloveNodeClient.SeesTheFlightLive): installs the pinned
# @foxglove/ws-protocol, ws and ajv (package.json + package-lock.json beside this script) into
# NODE_DIR with `npm ci` unless they are there already, then runs foxglove_client.mjs, which
# starts `aerobat foxglove`, subscribes to every channel and flies a short lockstep MISSION
# with DDS on DOMAIN. Exit 77 (ctest SKIP) only when node or npm is missing; a failed install is
# a failure, never a pass.
#
#   run_foxglove_client.sh AEROBAT MISSION DOMAIN NODE_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
aerobat=$1
mission=$2
domain=$3

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: '$tool' is not installed (Debian: apt-get install nodejs npm);" \
         "the live view was not checked by an independent Foxglove client"
    exit 77
  fi
done

mkdir -p "$4"
node_dir=$(cd "$4" && pwd)
# One installer at a time; reinstall when the lock file changed.
exec 9>"$node_dir/.install.lock"
flock 9
if ! cmp -s "$here/package-lock.json" "$node_dir/package-lock.json" ||
   [ ! -f "$node_dir/node_modules/@foxglove/ws-protocol/package.json" ] ||
   [ ! -f "$node_dir/node_modules/ws/package.json" ] ||
   [ ! -f "$node_dir/node_modules/ajv/package.json" ]; then
  echo "installing the pinned npm packages into $node_dir"
  cp "$here/package.json" "$here/package-lock.json" "$node_dir/"
  (cd "$node_dir" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
fi
flock -u 9
cp "$here/foxglove_client.mjs" "$node_dir/"

version() { node -p "require('$node_dir/node_modules/$1/package.json').version"; }
echo "node $(node --version), @foxglove/ws-protocol $(version @foxglove/ws-protocol), ws $(version ws), ajv $(version ajv)"
node "$node_dir/foxglove_client.mjs" --aerobat "$aerobat" --mission "$mission" --domain "$domain"
