#!/usr/bin/env bash
# Installs web/node_modules from web/package-lock.json (npm ci: the pinned gltf-validator and
# three.js, from the npm registry) when it is missing or older than the lock file. Idempotent;
# needs no network when up to date. oris itself fetches nothing at run time: `oris view` bundles
# three.js from this installed copy.
set -euo pipefail
cd "$(dirname "$0")"
if ! command -v npm >/dev/null; then  # Debian's nodejs comes without npm: its own package
  if [ "$(id -u)" -eq 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm
  else
    echo "web/install.sh: npm not found (Debian: apt-get install npm)" >&2
    exit 1
  fi
fi
stamp=node_modules/.oris-installed
if [ -f "$stamp" ] && [ "$stamp" -nt package-lock.json ] && [ -f node_modules/three/build/three.module.js ] \
   && [ -f node_modules/gltf-validator/index.js ]; then
  echo "web/install.sh: up to date"
  exit 0
fi
npm ci --no-audit --no-fund --loglevel=error
touch "$stamp"
echo "web/install.sh: installed $(ls node_modules | tr '\n' ' ')"
