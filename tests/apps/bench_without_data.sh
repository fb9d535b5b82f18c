#!/usr/bin/env bash
# embed-bench without its data folder: exit 2, the folder named, no table.
# Usage: bench_without_data.sh EMBED_BENCH_EXE
set -uo pipefail
missing=/nonexistent/le-shared-data
out=$("$1" --data "$missing" 2>&1)
rc=$?
echo "$out"
[ "$rc" -eq 2 ] && grep -q "$missing" <<<"$out" && ! grep -q "case" <<<"$out"
