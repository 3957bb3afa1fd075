#!/usr/bin/env bash
# Runs the fuzz targets (see README.md). Usage:
#   bash fuzz/run.sh [seconds per target, default 600] [target ...]
# Needs the nightly toolchain and cargo-fuzz (`cargo install --locked cargo-fuzz`).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
secs="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(glb_import decode_state api_sequence mesh_import)
# The test fixtures (the WebXR hand) are import seeds too.
seeds=../tests/fixtures
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  extra=()
  [ -d "seeds/$t" ] && extra+=("seeds/$t")
  [ "$t" = glb_import ] && extra+=("$seeds")
  [ "$t" = api_sequence ] && max=(-max_len=512) || max=()
  echo "== $t for $secs s"
  cargo +nightly fuzz run -O "$t" "corpus/$t" "${extra[@]}" -- \
    -max_total_time="$secs" -timeout=20 -rss_limit_mb=3000 -print_final_stats=1 "${max[@]}"
  # Keep the corpus small: only inputs that add coverage.
  cargo +nightly fuzz cmin -O "$t" "corpus/$t"
done
echo "== corpus sizes"
du -sh corpus/*
