#!/usr/bin/env bash
# Builds libcrf_controller.a (embedded/lib) for one Cortex-M CPU and prints the archive's path.
#   scripts/embedded-lib.sh cortex-m7   the M7's double-precision FPU does the f64 arithmetic
#   scripts/embedded-lib.sh cortex-m4   a Cortex-M4F: single-precision FPU, f64 in software
# Both are the target thumbv7em-none-eabihf (hard-float ABI); only -C target-cpu differs.
# Each CPU has its own target directory, target/embedded/<cpu>, so the two builds do not
# rebuild each other.
set -euo pipefail
cd "$(dirname "$0")/.."
cpu=${1:?usage: scripts/embedded-lib.sh cortex-m7|cortex-m4}
case $cpu in cortex-m7|cortex-m4) ;; *) echo "embedded-lib: unknown cpu $cpu" >&2; exit 2 ;; esac
target=thumbv7em-none-eabihf
rustup target list --installed 2>/dev/null | grep -qx $target || rustup target add $target >&2
dir=$PWD/target/embedded/$cpu
CARGO_TARGET_DIR=$dir RUSTFLAGS="-C target-cpu=$cpu" \
    ${CARGO:-cargo} build --quiet --release --target $target --manifest-path embedded/lib/Cargo.toml \
    2> >(grep -v "dropping unsupported crate type .cdylib." >&2) >&2
echo "$dir/$target/release/libcrf_controller.a"
