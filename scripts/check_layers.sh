#!/usr/bin/env bash
# The layering of DESIGN.md §1, checked twice: on the link graph CMake configured
# (tests/architecture/CMakeLists.txt writes it) and on the #include lines of the sources.
#
#   core  <-  model  <-  sim, estimation, mapping, planning, control  <-  apps
#   planning may also use mapping and control; no algorithm module links or includes sim
#   (sim itself aside), middleware, dds or apps. worlds (the world generator, a tool like sim)
#   may use core, model and sim, and nothing of the stack.
#
# Usage: scripts/check_layers.sh GRAPH_FILE SOURCE_DIR
#   GRAPH_FILE: lines `node <module>` and `edge <module> <dependency>` (direct links).
# Exit status 0 when every rule holds; otherwise each violation is printed and the status is 1.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 GRAPH_FILE SOURCE_DIR" >&2
  exit 2
fi
graph=$1
src=$2

# Modules each layered module may depend on, directly or through others (itself aside).
declare -A allowed=(
  [core]=""
  [model]="core"
  [sim]="core model"
  [estimation]="core model"
  [mapping]="core model"
  [control]="core model"
  [planning]="core model mapping control"
  [worlds]="core model sim"
)
checked="core model sim estimation mapping control planning worlds"

declare -A edges=()
declare -A nodes=()
while read -r kind a b; do
  case $kind in
    node) nodes[$a]=1 ;;
    edge) edges[$a]="${edges[$a]:-} $b" ;;
  esac
done <"$graph"

failures=0
fail() {
  echo "layer violation: $*"
  failures=$((failures + 1))
}

# Every module the closure of `m`'s links reaches.
closure() {
  local -A seen=()
  local stack=(${edges[$1]:-})
  while [[ ${#stack[@]} -gt 0 ]]; do
    local d=${stack[-1]}
    unset 'stack[-1]'
    [[ -n ${seen[$d]:-} ]] && continue
    seen[$d]=1
    stack+=(${edges[$d]:-})
  done
  echo "${!seen[@]}"
}

echo "module link graph (direct):"
for m in core model middleware dds sim estimation mapping planning control worlds app; do
  [[ -n ${nodes[$m]:-} ]] && echo "  $m ->${edges[$m]:- (nothing)}"
done

for m in $checked; do
  if [[ -z ${nodes[$m]:-} ]]; then
    fail "module '$m' is missing from the link graph $graph"
    continue
  fi
  for d in $(closure "$m"); do
    [[ $d == "$m" ]] && continue
    if [[ " ${allowed[$m]} " != *" $d "* ]]; then
      fail "aerobat::$m links aerobat::$d (allowed: ${allowed[$m]:-nothing})"
    fi
  done
done

# Includes: `#include "aerobat/<module>/..."` in a module's headers and sources.
for m in $checked; do
  dir="$src/$m"
  [[ -d $dir ]] || { fail "no source folder $dir"; continue; }
  while IFS= read -r hit; do
    file=${hit%%:*}
    rest=${hit#*:}
    line=${rest%%:*}
    inc=$(sed -E 's/.*aerobat\/([a-z_]+)\/.*/\1/' <<<"$rest")
    [[ $inc == "$m" ]] && continue
    if [[ " ${allowed[$m]} " != *" $inc "* ]]; then
      fail "${file#"$src"/}:$line includes aerobat/$inc/ (aerobat::$m may use: ${allowed[$m]:-nothing})"
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]aerobat/[a-z_]+/' "$dir" \
             --include='*.hpp' --include='*.cpp' --include='*.h' | cut -d: -f1-3 || true)
done

if [[ $failures -gt 0 ]]; then
  echo "$failures layer violation(s)"
  exit 1
fi
echo "layers ok: every algorithm module stays within core <- model <- {sim, estimation, mapping, planning, control}"
