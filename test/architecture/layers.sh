#!/usr/bin/env bash
# The folders' layering and the OCP's vocabulary, read from the sources:
# 1. every #include "folder/..." of a source folder names the folder itself or one the table
#    below allows (a lower layer never includes a higher one);
# 2. every namespace a source folder declares is splitmpc::FOLDER (or nested in it); the one
#    exception is splitmpc::ConfigError's own splitmpc (model/config_error.hpp), the error type of
#    every loader;
# 3. no option name of the ADMM (the top-level keys of config/admm.yaml) appears as a word under
#    ocp/ or kkt/: the OCP offers generic terms and knows nothing of the consensus. A key that is
#    also a key of config/ocp.yaml (accept_infeasibility) is the OCP's own setting.
# Usage: layers.sh SOURCE_DIR
set -euo pipefail
src=${1:?usage: layers.sh SOURCE_DIR}
cd "$src"
fail=0

# folder -> the folders it may include (splitmpc/ is the generated LCM types' include prefix).
declare -A allowed=(
  [model]=""
  [app]="model"
  [kkt]=""
  [ipc]=""
  [lcmtypes]="splitmpc"
  [ocp]="model kkt"
  [admm]="model ocp"
  [gait]="model ocp"
  [runtime]="model ocp admm ipc app"
  [coordinator]="model ocp admm gait ipc runtime lcmtypes splitmpc app"
  [simulator]="model lcmtypes splitmpc app"
  [teleop]="model ocp gait lcmtypes splitmpc app"
)
checked=0
for folder in "${!allowed[@]}"; do
  [ -d "$folder" ] || { echo "layers: folder $folder/ is in the table but not in the tree"; fail=1; continue; }
  while IFS=: read -r file line inc; do
    target=${inc#*\"}
    target=${target%%/*}
    checked=$((checked + 1))
    [ "$target" = "$folder" ] && continue
    ok=0
    for a in ${allowed[$folder]}; do [ "$a" = "$target" ] && ok=1; done
    if [ $ok = 0 ]; then
      echo "layers: $file:$line includes $target/ (expected only: $folder ${allowed[$folder]})"
      fail=1
    fi
  done < <(grep -rnE '^#include "[a-z_]+/' "$folder" --include='*.hpp' --include='*.cpp' || true)
done
# Every source folder is in the table (a new folder needs its place in the layering).
for d in */; do
  d=${d%/}
  case $d in build*|docs|config|scripts|test|bench) continue ;; esac
  ls "$d"/*.hpp "$d"/*.cpp >/dev/null 2>&1 || continue
  [ -n "${allowed[$d]+x}" ] || { echo "layers: folder $d/ has sources but no row in the table"; fail=1; }
done
# Namespaces match folders.
for folder in "${!allowed[@]}"; do
  while IFS=: read -r file line ns; do
    ns=${ns#namespace }
    ns=${ns%% *}
    case $ns in
      "splitmpc::$folder" | "splitmpc::$folder::"*) ;;
      splitmpc) [ "$file" = model/config_error.hpp ] || { echo "layers: $file:$line declares namespace splitmpc (expected splitmpc::$folder)"; fail=1; } ;;
      *) echo "layers: $file:$line declares namespace $ns (expected splitmpc::$folder)"; fail=1 ;;
    esac
  done < <(grep -rnE '^namespace splitmpc' "$folder" --include='*.hpp' --include='*.cpp' || true)
done
[ "$checked" -ge 100 ] || { echo "layers: only $checked includes seen (expected the tree's hundreds)"; fail=1; }

keys=$(grep -oE '^[a-z_]+:' config/admm.yaml | tr -d ':')
nkeys=$(echo "$keys" | wc -w)
[ "$nkeys" -ge 10 ] || { echo "layers: only $nkeys keys read from config/admm.yaml"; fail=1; }
for k in $keys; do
  grep -qE "^[[:space:]]*$k:" config/ocp.yaml && continue
  if hits=$(grep -rnw "$k" ocp kkt --include='*.hpp' --include='*.cpp'); then
    echo "layers: the ADMM option $k appears under ocp/ or kkt/:"
    echo "$hits"
    fail=1
  fi
done
echo "layers: $checked includes checked, $nkeys ADMM keys searched under ocp/ and kkt/"
exit $fail
