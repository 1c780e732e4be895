#!/usr/bin/env bash
# Builds the FMU library for every platform whose toolchain the host has or can install,
# strips it, and stages it as $STAGE/<platform>.<ext> (linux64, aarch64-linux, win64, darwin64
# universal, and its two slices as x86_64-darwin and aarch64-darwin for FMI 3.0); then
# `crf-fmu package` gets one --lib per staged file (`make fmu`, docs/platforms.md).
#
#   scripts/platform-libs.sh STAGE    # prints the --lib arguments on stdout, the rest on stderr
#
# PLATFORMS (default "linux64 aarch64-linux win64 darwin") names the platforms to build, space-
# or comma-separated; linux64, the host build, is always among them (`make fmu PLATFORMS=linux64`
# builds no cross binaries and installs no toolchain). darwin means darwin64 and its two slices.
# The stage is emptied first, so only what this run built can be packed. A platform whose
# toolchain cannot be had is left out with the reason on stderr; a build that fails with the
# toolchain present fails the script (and `make fmu`).
set -euo pipefail

STAGE=${1:?usage: $0 STAGE}
CARGO=${CARGO:-cargo}

say() { echo "platform-libs: $*" >&2; }
leave_out() { say "LEAVING OUT $1: $2"; }

. "$(dirname "$0")/lib/deps.sh"

PLATFORMS=${PLATFORMS:-linux64 aarch64-linux win64 darwin}
PLATFORMS=${PLATFORMS//,/ }
for p in $PLATFORMS; do
    case $p in
        linux64 | aarch64-linux | win64 | darwin) ;;
        *) say "unknown platform '$p' in PLATFORMS (linux64, aarch64-linux, win64, darwin)"; exit 2 ;;
    esac
done
case " $PLATFORMS " in
    *" linux64 "*) ;;
    *) say "PLATFORMS must include linux64, the host build"; exit 2 ;;
esac
wanted() { case " $PLATFORMS " in *" $1 "*) return 0 ;; esac; say "not building $1 (PLATFORMS=$PLATFORMS)"; return 1; }

rm -rf "$STAGE"
mkdir -p "$STAGE"
libs=()

# linux64: the native build `make build` just made (cargo keeps it current).
strip --strip-all -o "$STAGE/linux64.so" target/release/libcrf.so
libs+=("--lib" "linux64=$STAGE/linux64.so")

# The cross targets are checked first and then built by one cargo invocation: cargo schedules
# the targets' crates together on every core, where one build per target leaves cores idle
# while each target's crf compiles alone.
targets=()

# aarch64-linux: rustc's aarch64-unknown-linux-gnu target, Debian's cross gcc as the linker
# against the cross glibc (.cargo/config.toml); tests/python/test_qemu.py runs it under qemu.
aarch64_linux=no
if ! wanted aarch64-linux; then
    :
elif ! apt_have gcc-aarch64-linux-gnu libc6-dev-arm64-cross binutils-aarch64-linux-gnu; then
    leave_out aarch64-linux "$APT_WHY"
elif ! rust_target aarch64-unknown-linux-gnu; then
    leave_out aarch64-linux "rustup cannot add the target aarch64-unknown-linux-gnu"
else
    aarch64_linux=yes
    targets+=(aarch64-unknown-linux-gnu)
fi

# win64: rustc's windows-gnu target, Debian's mingw-w64 as the linker (.cargo/config.toml).
win64=no
if ! wanted win64; then
    :
elif ! apt_have gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64; then
    leave_out win64 "$APT_WHY"
elif ! rust_target x86_64-pc-windows-gnu; then
    leave_out win64 "rustup cannot add the target x86_64-pc-windows-gnu"
else
    win64=yes
    targets+=(x86_64-pc-windows-gnu)
fi

# darwin: rustc's own rust-lld against the libSystem stub in scripts/macos-sdk
# (.cargo/config.toml), one build per Mac architecture; llvm-lipo (Debian llvm) merges them
# into FMI 2.0's universal darwin64, and FMI 3.0 takes the thin files as they are.
darwin=no
darwin_check() {
    local all="darwin64, x86_64-darwin and aarch64-darwin"
    wanted darwin || return 0
    if ! apt_have llvm; then
        leave_out "$all" "$APT_WHY"
        return
    fi
    lipo=$(command -v llvm-lipo || ls /usr/bin/llvm-lipo-* 2>/dev/null | sort -V | tail -n 1 || true)
    if [ -z "$lipo" ]; then
        leave_out "$all" "the Debian package llvm has no llvm-lipo here"
        return
    fi
    for t in x86_64-apple-darwin aarch64-apple-darwin; do
        if ! rust_target "$t"; then
            leave_out "$all" "rustup cannot add the target $t"
            return
        fi
    done
    darwin=yes
    targets+=(x86_64-apple-darwin aarch64-apple-darwin)
}
darwin_check

if [ ${#targets[@]} -gt 0 ]; then
    say "building ${targets[*]}"
    nice "$CARGO" build --release --lib "${targets[@]/#/--target=}"
fi

if [ $aarch64_linux = yes ]; then
    cp target/aarch64-unknown-linux-gnu/release/libcrf.so "$STAGE/aarch64-linux.so"
    libs+=("--lib" "aarch64-linux=$STAGE/aarch64-linux.so")
fi
if [ $win64 = yes ]; then
    cp target/x86_64-pc-windows-gnu/release/crf.dll "$STAGE/win64.dll"
    libs+=("--lib" "win64=$STAGE/win64.dll")
fi
if [ $darwin = yes ]; then
    slices=() thin=()
    for t in x86_64-apple-darwin aarch64-apple-darwin; do
        slices+=("target/$t/release/libcrf.dylib")
        tuple=${t%%-*}-darwin
        cp "target/$t/release/libcrf.dylib" "$STAGE/$tuple.dylib"
        thin+=("--lib" "$tuple=$STAGE/$tuple.dylib")
    done
    "$lipo" -create "${slices[@]}" -output "$STAGE/darwin64.dylib"
    libs+=("--lib" "darwin64=$STAGE/darwin64.dylib" "${thin[@]}")
fi

echo "${libs[@]}"
