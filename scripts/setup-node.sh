#!/usr/bin/env bash
# Installs the npm packages of the independent test readers from their lockfiles
# (npm ci: exact versions, from the npm registry only). Idempotent: skipped when
# node_modules matches the lockfile.
set -euo pipefail
cd "$(dirname "$0")/.."
for dir in tests/interop/*/; do
  [[ -f "$dir/package-lock.json" ]] || continue
  stamp="$dir/node_modules/.roverlink-lock-sha"
  want=$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)
  if [[ -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
    continue
  fi
  echo "setup-node: npm ci in $dir"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want" >"$stamp"
done
