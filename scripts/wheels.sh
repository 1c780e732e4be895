#!/usr/bin/env bash
# Builds the crf wheels with maturin (pyproject.toml), one per platform, into OUT (`make wheel`,
# docs/campaign.md §6):
#
#   scripts/wheels.sh VENV OUT    # VENV: the venv of tests/python/requirements-wheel.txt
#
# WHEEL_PLATFORMS (default "linux64 aarch64-linux win64 darwin", the names of PLATFORMS in
# scripts/platform-libs.sh) picks them:
#   linux64, aarch64-linux  manylinux2014 (manylinux_2_17): zig (the pinned ziglang) links
#                           against glibc 2.17's symbols, where gcc would tie the wheel to the
#                           build host's glibc; maturin's auditwheel check passes.
#   win64                   win_amd64: Debian's mingw-w64, as for the FMUs (.cargo/config.toml).
#   darwin                  macosx x86_64 and arm64, one wheel each: rust-lld against the
#                           libSystem stub (.cargo/config.toml); zig's linker exports every Rust
#                           symbol there.
# A platform whose toolchain is missing is left out with the reason on stderr, as
# scripts/platform-libs.sh does; a build that fails with the toolchain present fails the script.
#
# The builds share CARGO_TARGET_DIR (default target/wheel-build): maturin compiles the library
# with `--crate-type cdylib`, which in target/ would replace the `cargo build` artifacts the
# FMUs are packed from (and be replaced by them), so each side would recompile crf every time.
set -euo pipefail

VENV=${1:?usage: $0 VENV OUT}
OUT=${2:?usage: $0 VENV OUT}
TARGET_DIR=${CARGO_TARGET_DIR:-target/wheel-build}
PLATFORMS=${WHEEL_PLATFORMS:-linux64 aarch64-linux win64 darwin}
PLATFORMS=${PLATFORMS//,/ }

say() { echo "wheels: $*" >&2; }

. "$(dirname "$0")/lib/deps.sh"

# The pinned maturin, its zig (ziglang's python-zig) and the venv's Python, which generates the
# cffi module (cffi is in the same venv).
export PATH="$PWD/$VENV/bin:$PATH"
build() {
    local target=$1
    shift
    maturin build --release --quiet --target "$target" --target-dir "$TARGET_DIR" \
        --interpreter "$VENV/bin/python" --out "$OUT" "$@" >&2
}

mkdir -p "$OUT"
rm -f "$OUT"/crf-*.whl
for p in $PLATFORMS; do
    case $p in
        linux64)
            build x86_64-unknown-linux-gnu --zig --compatibility manylinux2014 ;;
        aarch64-linux)
            if rust_target aarch64-unknown-linux-gnu; then
                build aarch64-unknown-linux-gnu --zig --compatibility manylinux2014
            else
                say "LEAVING OUT aarch64-linux: rustup cannot add the target aarch64-unknown-linux-gnu"
            fi ;;
        win64)
            if ! command -v x86_64-w64-mingw32-gcc >/dev/null; then
                say "LEAVING OUT win64: no x86_64-w64-mingw32-gcc (Debian gcc-mingw-w64-x86-64; make sysdeps)"
            elif rust_target x86_64-pc-windows-gnu; then
                build x86_64-pc-windows-gnu
            else
                say "LEAVING OUT win64: rustup cannot add the target x86_64-pc-windows-gnu"
            fi ;;
        darwin)
            for t in x86_64-apple-darwin aarch64-apple-darwin; do
                if rust_target "$t"; then
                    build "$t"
                else
                    say "LEAVING OUT $t: rustup cannot add the target"
                fi
            done ;;
        *) say "unknown platform '$p' in WHEEL_PLATFORMS (linux64, aarch64-linux, win64, darwin)"; exit 2 ;;
    esac
done
ls "$OUT"/crf-*.whl
