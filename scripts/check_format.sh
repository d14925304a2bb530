#!/usr/bin/env bash
# Fails if a C++ file of the repository is not formatted by clang-format with the
# repository's .clang-format (Debian 12's clang-format 14). Fix with:
#   git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files -z '*.cpp' '*.hpp' | xargs -0 clang-format --dry-run --Werror
echo "check_format: $(git ls-files '*.cpp' '*.hpp' | wc -l) files formatted"
