#!/usr/bin/env bash
# The independent-reader test (ctest McapNodeReader.ReadsTheWriterOutput): installs the pinned
# @mcap/core and @mcap/support (package.json + package-lock.json beside this script) into
# NODE_DIR with `npm ci` unless they are there already, then runs read_mcap.mjs against files
# that WRITER (write_mcap_fixture) writes. Exit 77 (ctest SKIP) only when node or npm is missing;
# a failed install is a failure, never a pass.
#
#   run_node_reader.sh WRITER NODE_DIR
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
writer=$1

# shellcheck source=../../npm_install.sh
source "$here/../../npm_install.sh" "$2" "the MCAP files were not checked by an independent reader" @mcap/core @mcap/support
cp "$here/read_mcap.mjs" "$node_dir/"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
version() { node -p "require('$node_dir/node_modules/$1/package.json').version"; }
core_version=$(version @mcap/core)
support_version=$(version @mcap/support)
echo "node $(node --version), @mcap/core $core_version, @mcap/support $support_version"
node "$node_dir/read_mcap.mjs" --writer "$writer" --dir "$work"
