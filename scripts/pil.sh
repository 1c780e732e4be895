#!/usr/bin/env bash
# Processor-in-the-loop run of the controller (docs/embedded.md): libcrf_controller.a built for
# each CPU (scripts/embedded-lib.sh), the firmware of examples/embedded/c linked against it, and
# tools/crf-pil running every case under qemu-system-arm, one line per case.
#
#   scripts/pil.sh firmware CPU     build target/pil/CPU/pil.elf (cortex-m7 | cortex-m4), print its path
#   scripts/pil.sh                  build and run the cases (make pil)
#
# PIL_CPUS (default "cortex-m7 cortex-m4"), PIL_T_END (s, default 2), PIL_SCENARIOS_M7
# (default "paper campaign:1:4", the second a stuck-actuator fault at 1.61 s), PIL_SCENARIOS_M4
# (default "paper") and PIL_REPORT (a file to append the cost figures to, as JSON lines) select
# what runs. Each case costs some 3 s of CPU per simulated second, nearly all of it QEMU
# passing UART bytes, so the Cortex-M4 runs the paper scenario only.
set -euo pipefail

cd "$(dirname "$0")/.."
CARGO=${CARGO:-cargo}
say() { echo "pil: $*" >&2; }

. scripts/lib/deps.sh

deps() {
    apt_have gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm ||
        { say "$APT_WHY"; return 1; }
    rust_target thumbv7em-none-eabihf
}

# PIL_CONTROLLER=stub links the C stand-in instead of the library (the link and the framing
# only; its e1 is not the AFTC's).
firmware() {
    local cpu=$1 lib
    if [ "${PIL_CONTROLLER:-lib}" = stub ]; then
        make -s -C examples/embedded/c CPU="$cpu" CONTROLLER=stub \
            OUT="$PWD/target/pil/$cpu-stub" >&2
        echo "target/pil/$cpu-stub/pil.elf"
        return
    fi
    lib=$(scripts/embedded-lib.sh "$cpu")
    make -s -C examples/embedded/c CPU="$cpu" LIB="$(realpath "$lib")" \
        OUT="$PWD/target/pil/$cpu" >&2
    echo "target/pil/$cpu/pil.elf"
}

machine() {
    case $1 in
    cortex-m7) echo mps2-an500 ;;
    cortex-m4) echo mps2-an386 ;;
    *) say "unknown CPU $1 (cortex-m7 or cortex-m4)"; exit 2 ;;
    esac
}

if [ "${1:-}" = firmware ]; then
    deps >&2
    machine "${2:?usage: $0 firmware CPU}" >/dev/null
    firmware "$2"
    exit 0
fi

deps
CPUS=${PIL_CPUS:-cortex-m7 cortex-m4}
T_END=${PIL_T_END:-2}
nice "$CARGO" build -q --release -p crf-pil
declare -A elf
for cpu in $CPUS; do
    elf[$cpu]=$(firmware "$cpu")
done
args=(--t-end "$T_END")
[ -n "${PIL_REPORT:-}" ] && args+=(--report "$PIL_REPORT")
# The CPUs' runs overlap (each case waits on its UART far more than it computes); each CPU's
# lines are printed together, in order, under a line naming the CPU.
pids=()
for cpu in $CPUS; do
    case $cpu in
    cortex-m7) scenarios=${PIL_SCENARIOS_M7:-paper campaign:1:4} ;;
    *) scenarios=${PIL_SCENARIOS_M4:-paper} ;;
    esac
    cases=()
    for s in $scenarios; do cases+=(--scenario "$s"); done
    target/release/crf-pil --firmware "${elf[$cpu]}" --machine "$(machine "$cpu")" "${args[@]}" \
        "${cases[@]}" > "target/pil/$cpu.out" &
    pids+=($!)
done
status=0
i=0
for cpu in $CPUS; do
    wait "${pids[$i]}" || status=1
    echo "== $cpu on $(machine "$cpu")"
    cat "target/pil/$cpu.out"
    i=$((i + 1))
done
exit $status
