#!/usr/bin/env bash
# The one command: install dependencies, configure, build and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
cmake --workflow --preset default
