#!/usr/bin/env bash
# Short, bounded libFuzzer run of every fuzz target (a few seconds each), on stable Rust and
# without cargo-fuzz: libfuzzer-sys links libFuzzer, and the coverage instrumentation cargo-fuzz
# would add comes from the stable `-C passes=sancov-module` / `-C llvm-args` flags below.
#
#   fuzz/smoke.sh                                  # every target, FUZZ_SECONDS (default 10) each
#   FUZZ_SECONDS=600 fuzz/smoke.sh model_text      # a longer run of one target
#   CARGO_PROFILE_RELEASE_OPT_LEVEL=2 CARGO_TARGET_DIR=target/opt FUZZ_SECONDS=3600 fuzz/smoke.sh
#                                                  # long runs: optimised (fast to run, slow to build)
#
# Exits non-zero if a target crashes (panics, times out on one input, or exceeds the memory
# limit); libFuzzer then writes the input as fuzz/artifacts/<target>/crash-… (see README.md).
# New inputs a run finds go to fuzz/target/new-corpus/<target>/, never into the committed
# corpus (fuzz/corpus/<target>/, read here as seeds).
set -euo pipefail
cd "$(dirname "$0")"
seconds=${FUZZ_SECONDS:-10}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(params_file cli_values model_text)
host=$(rustc -vV | sed -n 's/^host: //p')
# --target keeps the flags off build scripts and proc macros (which must not be instrumented).
export RUSTFLAGS="${RUSTFLAGS:-} -Cpasses=sancov-module \
  -Cllvm-args=-sanitizer-coverage-level=4 \
  -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
  -Cllvm-args=-sanitizer-coverage-pc-table \
  -Cllvm-args=-sanitizer-coverage-trace-compares \
  --cfg fuzzing"
cargo build --release --locked --target "$host" --bins
bin_dir="${CARGO_TARGET_DIR:-target}/$host/release"
for t in "${targets[@]}"; do
  new="target/new-corpus/$t"
  mkdir -p "$new" "artifacts/$t"
  dict=()
  [ -f "dict/$t.dict" ] && dict=(-dict="dict/$t.dict")
  echo "fuzz: $t for ${seconds} s"
  "$bin_dir/$t" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="artifacts/$t/" "$new" "corpus/$t"
done
echo "fuzz: ${#targets[@]} target(s) ran ${seconds} s each without a crash"
