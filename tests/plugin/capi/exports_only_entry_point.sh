#!/bin/sh
# Checks that a shared library exports exactly one defined symbol: usolver_get_api.
set -eu
lib="$1"
exported=$(nm -D --defined-only "$lib" | awk '$2 != "A" { print $3 }' | sed 's/@.*//' | sort -u)
echo "exported: $exported"
[ "$exported" = "usolver_get_api" ] || { echo "expected only usolver_get_api" >&2; exit 1; }
