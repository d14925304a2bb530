#!/usr/bin/env bash
# Quick start, step 1: install what is missing, build, and run the verification report.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/lsma verify --out out/verify
echo "report: out/verify/report.md"
