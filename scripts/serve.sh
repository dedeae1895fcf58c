#!/usr/bin/env bash
# Build the site and serve dist/ on 127.0.0.1 (default port 8000).
set -euo pipefail
cd "$(dirname "$0")/.."
port="${1:-8000}"
bash scripts/build.sh
echo "pglab: open http://127.0.0.1:${port}/"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory dist
