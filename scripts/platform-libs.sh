#!/usr/bin/env bash
# Builds the FMU library for every platform whose toolchain this machine has or can install,
# strips it, and stages it as $STAGE/<platform>.<ext> (linux64, win64, darwin64); then
# `crf-fmu package` gets one --lib per staged file (`make fmu`, docs/platforms.md).
#
#   scripts/platform-libs.sh STAGE    # prints the --lib arguments on stdout, the rest on stderr
#
# The stage is emptied first, so only what this run built can be packed. A platform whose
# toolchain cannot be had is left out with the reason on stderr; a build that fails with the
# toolchain present fails the script (and `make fmu`).
set -euo pipefail

STAGE=${1:?usage: $0 STAGE}
CARGO=${CARGO:-cargo}

say() { echo "platform-libs: $*" >&2; }
leave_out() { say "LEAVING OUT $1: $2"; }

# Debian packages, installed when missing and we are root (as `make sysdeps` does).
apt_have() {
    local missing=()
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'ok installed' || missing+=("$p")
    done
    [ ${#missing[@]} -eq 0 ] && return 0
    if [ "$(id -u)" != 0 ]; then
        APT_WHY="Debian packages ${missing[*]} are missing and we are not root to install them"
        return 1
    fi
    say "installing ${missing[*]}"
    if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; }; then
        APT_WHY="apt-get install ${missing[*]} failed"
        return 1
    fi
}

rust_target() {
    rustup target list --installed 2>/dev/null | grep -qx "$1" && return 0
    say "rustup target add $1"
    rustup target add "$1" >&2
}

rm -rf "$STAGE"
mkdir -p "$STAGE"
libs=()

# linux64: the native build `make build` just made (cargo keeps it current).
strip --strip-all -o "$STAGE/linux64.so" target/release/libcrf.so
libs+=("--lib" "linux64=$STAGE/linux64.so")

# win64: rustc's windows-gnu target, Debian's mingw-w64 as the linker (.cargo/config.toml).
if ! apt_have gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64; then
    leave_out win64 "$APT_WHY"
elif ! rust_target x86_64-pc-windows-gnu; then
    leave_out win64 "rustup cannot add the target x86_64-pc-windows-gnu"
else
    say "building win64"
    nice "$CARGO" build --release --lib --target x86_64-pc-windows-gnu
    cp target/x86_64-pc-windows-gnu/release/crf.dll "$STAGE/win64.dll"
    libs+=("--lib" "win64=$STAGE/win64.dll")
fi

# darwin64: rustc's own rust-lld against the libSystem stub in scripts/macos-sdk
# (.cargo/config.toml), one build per Mac architecture; llvm-lipo (Debian llvm) merges them.
darwin() {
    if ! apt_have llvm; then
        leave_out darwin64 "$APT_WHY"
        return
    fi
    local lipo
    lipo=$(command -v llvm-lipo || ls /usr/bin/llvm-lipo-* 2>/dev/null | sort -V | tail -n 1 || true)
    if [ -z "$lipo" ]; then
        leave_out darwin64 "the Debian package llvm has no llvm-lipo here"
        return
    fi
    local slices=()
    for t in x86_64-apple-darwin aarch64-apple-darwin; do
        if ! rust_target "$t"; then
            leave_out darwin64 "rustup cannot add the target $t"
            return
        fi
        say "building $t"
        nice "$CARGO" build --release --lib --target "$t"
        slices+=("target/$t/release/libcrf.dylib")
    done
    "$lipo" -create "${slices[@]}" -output "$STAGE/darwin64.dylib"
    libs+=("--lib" "darwin64=$STAGE/darwin64.dylib")
}
darwin

echo "${libs[@]}"
