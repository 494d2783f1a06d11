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

# shellcheck source=../../npm_install.sh
source "$here/../../npm_install.sh" "$4" "the live view was not checked by an independent Foxglove client" \
  @foxglove/ws-protocol ws ajv
cp "$here/foxglove_client.mjs" "$node_dir/"

version() { node -p "require('$node_dir/node_modules/$1/package.json').version"; }
echo "node $(node --version), @foxglove/ws-protocol $(version @foxglove/ws-protocol), ws $(version ws), ajv $(version ajv)"
node "$node_dir/foxglove_client.mjs" --aerobat "$aerobat" --mission "$mission" --domain "$domain"
