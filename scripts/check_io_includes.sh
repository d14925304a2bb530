#!/usr/bin/env bash
# Layering of the deck reader: io/ may include only core/ (errors, the vocabulary) and io/
# itself, so that reading a deck never depends on a solver, a mesh or an element. Prints each
# offending include as file:line and exits 1 if there is any.
set -euo pipefail
cd "$(dirname "$0")/.."
bad=$(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]+"lsma/' src/lsma/io/*.hpp src/lsma/io/*.cpp |
  grep -vE '"lsma/(core|io)/' || true)
if [[ -n "$bad" ]]; then
  echo "check_io_includes: io/ may include only lsma/core/ and lsma/io/:"
  echo "$bad"
  exit 1
fi
echo "check_io_includes: io/ includes only core/ and io/"
