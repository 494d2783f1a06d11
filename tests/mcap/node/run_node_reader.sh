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

for tool in node npm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "SKIP: '$tool' is not installed (Debian: apt-get install nodejs npm);" \
         "the MCAP files were not checked by an independent reader"
    exit 77
  fi
done

mkdir -p "$2"
node_dir=$(cd "$2" && pwd)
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
cp "$here/read_mcap.mjs" "$node_dir/"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
version() { node -p "require('$node_dir/node_modules/$1/package.json').version"; }
core_version=$(version @mcap/core)
support_version=$(version @mcap/support)
echo "node $(node --version), @mcap/core $core_version, @mcap/support $support_version"
node "$node_dir/read_mcap.mjs" --writer "$writer" --dir "$work"
