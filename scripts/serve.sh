#!/usr/bin/env bash
# Build the site and serve dist/ on 127.0.0.1 (default port 8000), every file with
# Access-Control-Allow-Origin: * so other sites can embed it (scripts/serve.py).
set -euo pipefail
cd "$(dirname "$0")/.."
port="${1:-8000}"
bash scripts/build.sh
exec python3 scripts/serve.py --port "$port" --directory dist
