# Sourced by the build scripts: install what a build needs when it is missing. The caller
# defines `say` (its own prefix on stderr).

# Debian packages, installed when missing and we are root (as `make sysdeps` does). On failure
# APT_WHY says why.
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

# A rustup target, added when missing.
rust_target() {
    rustup target list --installed 2>/dev/null | grep -qx "$1" && return 0
    say "rustup target add $1"
    rustup target add "$1" >&2
}
