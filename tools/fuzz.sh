#!/usr/bin/env bash
# Builds and runs the libFuzzer targets in fuzz/ on the stable toolchain, without cargo-fuzz:
# plain `cargo build` with the sanitizer-coverage flags cargo-fuzz passes for `--sanitizer none`
# (libfuzzer-sys compiles libFuzzer itself from its C++ sources with the system C++ compiler).
#
#   tools/fuzz.sh build                      build every target (fuzz/target or CARGO_TARGET_DIR)
#   tools/fuzz.sh run TARGET [libFuzzer flags]   fuzz TARGET from fuzz/corpus/TARGET + seeds
#   tools/fuzz.sh smoke SECONDS [JOBS]       every target for SECONDS each, JOBS at a time (CI)
#
# Seeds: fuzz/seeds/TARGET (copies of examples/ and crates/*/tests/data, hand-written files
# for the formats without examples); new inputs go to fuzz/corpus/TARGET (not committed).
# A crash leaves its input in fuzz/artifacts/TARGET/ and fails the run. docs/robustness.md.
set -euo pipefail
cd "$(dirname "$0")/../fuzz"

TARGETS=(aircraft_toml geometry_toml scenario_toml avl avl_mass airfoil record_csv inputs_csv cli_specs cli_args su2 fluent vspaero oscillate_args fit_forced_args)
TRIPLE="$(rustc -vV | sed -n 's/^host: //p')"
# Where cargo puts the targets and the smoke logs: fuzz/target, or CARGO_TARGET_DIR when set.
TARGET_DIR="${CARGO_TARGET_DIR:-target}"
BIN="$TARGET_DIR/$TRIPLE/release"

build() {
    # The flags of cargo-fuzz's `--sanitizer none` build (coverage counters, the PC table and
    # comparison tracing for libFuzzer's value profile); `--target` keeps them off build scripts
    # and proc macros. `--cfg fuzzing` as cargo-fuzz sets it.
    RUSTFLAGS="-Cpasses=sancov-module \
        -Cllvm-args=-sanitizer-coverage-level=4 \
        -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
        -Cllvm-args=-sanitizer-coverage-pc-table \
        -Cllvm-args=-sanitizer-coverage-trace-compares \
        --cfg fuzzing -Cdebug-assertions -Coverflow-checks" \
        cargo build --release --target "$TRIPLE" --bins "$@"
}

run() {
    local target=$1
    shift
    mkdir -p "corpus/$target" "artifacts/$target"
    "$BIN/$target" -artifact_prefix="artifacts/$target/" -max_len=8192 "$@" \
        "corpus/$target" "seeds/$target"
}

case "${1:-}" in
    build) shift; build "$@" ;;
    run) shift; run "$@" ;;
    smoke)
        # JOBS targets at a time (default 2, the CI machine's cores: a libFuzzer run is one
        # process on one core); logs in the target directory, reported in TARGETS' order.
        seconds=${2:-10}
        jobs=${3:-2}
        build
        for ((i = 0; i < ${#TARGETS[@]}; i += jobs)); do
            batch=("${TARGETS[@]:i:jobs}")
            pids=()
            for t in "${batch[@]}"; do
                run "$t" -max_total_time="$seconds" -print_final_stats=1 \
                    >"$TARGET_DIR/smoke-$t.log" 2>&1 &
                pids+=($!)
            done
            for k in "${!batch[@]}"; do
                t=${batch[$k]}
                log="$TARGET_DIR/smoke-$t.log"
                if ! wait "${pids[$k]}"; then
                    tail -40 "$log"
                    echo "fuzz target $t failed: the input is in fuzz/artifacts/$t/"
                    exit 1
                fi
                echo "fuzz $t: $(grep -E '^Done' "$log" || tail -1 "$log")"
            done
        done ;;
    *) sed -n 2,13p "$0"; exit 2 ;;
esac
