# Quick start: `make demo` (build both FMUs, run the paper scenario through fmpy, print the
# result table, write the plots to results/) and `make test` (every test). `make fmu` builds
# fmu/ContinuumRobot.fmu, fmu/AftcController.fmu and fmu/ClosedLoop.ssp from source, with the
# linux64, aarch64-linux, win64 and darwin64 binaries (docs/platforms.md), fmu/fmi3/*.fmu
# (FMI 3.0, docs/fmi3.md) and fmu/ClosedLoop.fmu (docs/interoperability.md §7); `make dist`
# the C/C++ archives; `make compat` the FMUs with reference results in the FMI Cross-Check
# layout, in target/compat (docs/compat.md). `make help` lists every target with one line each.

CARGO ?= cargo
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
FMUS := fmu/ContinuumRobot.fmu fmu/AftcController.fmu
CLOSED_LOOP_FMU := fmu/ClosedLoop.fmu

.PHONY: help all build fmu dist venv cff-venv test lint rust-test py-test embedded demo figures bench generate clean sysdeps interop wheel wheel-venv py-crf compat

all: fmu ## The default target: the same as make fmu

# `make help` prints every target with the `## ` text on its rule line; tests/python/
# test_make_help.py fails when a target has none.
help: ## List every target with one line each (this list)
	@awk -F':[^#]*## ' '/^[A-Za-z0-9_-]+:[^=].*## / { printf "  %-15s %s\n", $$1, $$2 }' $(MAKEFILE_LIST)

build: ## Build the release library (libcrf) and the binaries crf and crf-fmu
	$(CARGO) build --release --workspace --lib --bins

# Tools built from crates.io once per machine (fmi-sim), outside the clone and keyed by
# version, so a second CI run on the same machine does not rebuild them (CRF_TOOLS moves it).
TOOLS := $(or $(CRF_TOOLS),$(HOME)/.cache/crf-tools)
export CRF_TOOLS := $(TOOLS)

# Always rebuilt: cargo decides what is stale, the packer is quick. The script cross-builds
# aarch64-linux, win64 and darwin (installing the toolchains when missing, or saying which one
# it left out and why) into a stage it empties first, so only this run's binaries are packed.
LIB_STAGE := target/fmu-libs

# RECORD=1 on a measuring target (fmu, bench, bench-fmi, bench-fmi-ir, campaign, bench-campaign,
# bench-py)
# writes what it measured into the one results file, docs/figures.json; `make generate` then
# rewrites the tables of README.md and docs/ from it (scripts/figures.py;
# tests/python/test_figures.py fails when a table differs from the file).
FIGURES := $(PYTHON) scripts/figures.py
BENCH_OUT := target/bench-fmi
# ClosedLoop.fmu is fmpy's container_fmu (so the venv) around fmu/fmi3/*.fmu, wired from the SSD.
# PLATFORMS picks the binaries packed: `make fmu PLATFORMS=linux64` builds no cross binaries
# (every FMU then carries linux64 / x86_64-linux only; docs/getting-started.md).
PLATFORMS ?= linux64 aarch64-linux win64 darwin
fmu: build venv ## Build every FMU (FMI 2.0, FMI 3.0, ClosedLoop.fmu) and fmu/ClosedLoop.ssp; PLATFORMS=linux64 for Linux only
	@libs=$$(CARGO=$(CARGO) PLATFORMS="$(PLATFORMS)" scripts/platform-libs.sh $(LIB_STAGE)) && \
	    ./target/release/crf-fmu package $$libs --out fmu
	@$(PY) scripts/closed_loop_fmu.py --ssp fmu/ClosedLoop.ssp --fmi3 fmu/fmi3 --out $(CLOSED_LOOP_FMU)
	@ls -l $(FMUS) $(CLOSED_LOOP_FMU) | awk '{ print "fmu: " $$NF ", " $$5 " bytes" }'
	$(if $(RECORD),$(FIGURES) record sizes)

# One archive per platform for C/C++ users: include/crf.h, include/crf_fmi2.h and the library
# (Windows: crf.dll, its MinGW import library and a .def for MSVC's lib.exe); dist/.
dist: fmu ## Build the C/C++ archives (header and library), one per platform, into dist/
	PY=$(PYTHON) scripts/dist.sh $(LIB_STAGE) dist

# Every FMU with its inputs, reference results and options in the FMI Cross-Check layout,
# target/compat/fmus/<2.0|3.0>/cs/<platform>/crf/<version>/<Model>/, from a native run of the
# paper scenario, then checked by fmpy's validate_vendor_repo (docs/compat.md);
# `make compat COMPAT_FLAGS=--check` also runs fmpy's cross-check of this platform's folders.
COMPAT := target/compat
compat: fmu build venv ## Write every FMU with reference results in the FMI Cross-Check layout
	$(PY) scripts/compat.py --crf target/release/crf --fmu fmu --out $(COMPAT) $(COMPAT_FLAGS)

# The Python packages the tests and the demo need, pinned, in a local virtual environment.
$(VENV)/.installed: tests/python/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
	touch $@

venv: $(VENV)/.installed ## Create .venv with the pinned packages of tests/python/requirements.txt

# cffconvert, which validates CITATION.cff (tests/python/test_citation.py), in a venv of its own:
# it requires jsonschema < 4, and .venv pins jsonschema 4.
CFF_VENV := .venv-cff
$(CFF_VENV)/.installed: tests/python/requirements-cff.txt
	$(PYTHON) -m venv $(CFF_VENV)
	$(CFF_VENV)/bin/python -m pip install --quiet --disable-pip-version-check \
	    -r tests/python/requirements-cff.txt
	touch $@

cff-venv: $(CFF_VENV)/.installed ## Create .venv-cff with the pinned cffconvert (tests/python/requirements-cff.txt)

# maturin, zig, cffi and twine, pinned, in a venv of their own (tests/python/requirements-wheel.txt).
WHEEL_VENV := .venv-wheel
$(WHEEL_VENV)/.installed: tests/python/requirements-wheel.txt
	$(PYTHON) -m venv $(WHEEL_VENV)
	$(WHEEL_VENV)/bin/python -m pip install --quiet --disable-pip-version-check \
	    -r tests/python/requirements-wheel.txt
	touch $@

wheel-venv: $(WHEEL_VENV)/.installed ## Create .venv-wheel with the pinned maturin, zig, cffi and twine

# The crf Python package (python/crf: the cffi binding maturin generates from include/crf.h,
# the campaign on Dask) as wheels bundling libcrf, built by maturin (pyproject.toml) for
# WHEEL_PLATFORMS (default: PLATFORMS): manylinux2014 x86-64 and aarch64 linked by zig,
# win_amd64, macOS x86-64 and arm64 (scripts/wheels.sh); `pip install` of one is all a Dask
# worker needs (docs/campaign.md §6). Always rebuilt: cargo decides what is stale.
WHEEL_DIR := target/wheels
WHEEL_PLATFORMS ?= $(PLATFORMS)
wheel: wheel-venv ## Build the crf Python package (cffi binding, Dask campaign) as manylinux, Windows and macOS wheels
	WHEEL_PLATFORMS="$(WHEEL_PLATFORMS)" scripts/wheels.sh $(WHEEL_VENV) $(WHEEL_DIR)

# The Linux x86-64 wheel only (a target-specific value reaches the wheel prerequisite), so
# `make test` builds no cross wheel; reinstalled every time, as a stale library would fail the
# identity check.
py-crf: WHEEL_PLATFORMS = linux64
py-crf: wheel venv ## Install the Linux x86-64 crf wheel into .venv
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --force-reinstall \
	    $(WHEEL_DIR)/crf-*manylinux*_x86_64.whl

lint: ## cargo fmt --check and cargo clippy -D warnings
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --workspace --all-targets -- -D warnings

# One cargo invocation with the fault-injection feature, so the panic tests (which need it) are
# built with the rest: a second `cargo test -p crf --features fault-injection` resolves other
# features for the shared dependencies and rebuilds them and crf. The fault
# sites do nothing unless a test arms them on its own thread (src/fmi/fault.rs), and the shipped
# build (`make fmu`) never has the feature (tests/python/test_hostile.py checks).
rust-test: ## cargo test of the workspace, the panic tests included (the fault-injection feature)
	$(CARGO) test --workspace --features crf/fault-injection

# The Cortex-M builds the tests use (docs/embedded.md): libcrf_controller.a for both CPUs and the
# Rust example firmware as tests/python/test_embedded_rust.py builds it. Side by side, since each
# ends in a single-threaded LTO step; the tests and `make pil` then find them built.
embedded: ## Build libcrf_controller.a (Cortex-M7, Cortex-M4F) and the Rust example firmware
	@scripts/embedded-lib.sh cortex-m7 >/dev/null & m7=$$!; \
	scripts/embedded-lib.sh cortex-m4 >/dev/null & m4=$$!; \
	(cd examples/embedded/rust && env -u RUSTFLAGS CRF_FIRMWARE_PRINT_EVERY=1 \
	    $(CARGO) build --quiet --release --locked) & fw=$$!; \
	wait $$m7 && wait $$m4 && wait $$fw

py-test: fmu dist venv interop py-crf cff-venv embedded ## The Python tests (pytest tests/python), after building what they need
	$(PY) -m pytest -q tests/python

test: lint rust-test py-test pil ## Every test: lint, rust-test, py-test and pil

# What the interoperability tests (tests/python/test_masters_*.py) need beyond the venv: the
# Debian packages libtbb12 (Ecos's library) and libclang-dev (to build fmi-sim), for
# tests/python/test_platforms.py and test_wine.py wine64, mingw-w64 and llvm, and for
# test_qemu.py qemu-user and the aarch64 cross gcc and glibc, for the Cortex-M library and
# firmware (docs/embedded.md) the GNU Arm toolchain, newlib and qemu-system-arm, installed when
# missing and we are root; the run bit on the ecospy wheel's ecos and proxyfmu (pip drops it);
# and fmi-sim 0.7.0 in the tool cache (built once per machine; its time: docs/platforms.md).
SYSDEPS := libtbb12 libclang-dev wine64 gcc-mingw-w64-x86-64 llvm qemu-user gcc-aarch64-linux-gnu \
    libc6-dev-arm64-cross binutils-arm-none-eabi gcc-arm-none-eabi libnewlib-arm-none-eabi \
    qemu-system-arm
FMI_SIM_ROOT := $(TOOLS)/fmi-sim-0.7.0
FMI_SIM := $(FMI_SIM_ROOT)/bin/fmi-sim

sysdeps: venv ## apt-install the Debian packages the interoperability tests need (as root)
	@missing=$$(for p in $(SYSDEPS); do dpkg-query -W -f='$${Status}' $$p 2>/dev/null \
	    | grep -q 'ok installed' || echo $$p; done); \
	if [ -n "$$missing" ] && [ "$$(id -u)" = 0 ]; then \
	    echo "sysdeps: installing" $$missing; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	        apt-get install -y -qq --no-install-recommends $$missing >/dev/null; \
	elif [ -n "$$missing" ]; then \
	    echo "sysdeps: missing $$missing and not root: the tests that need them will skip"; \
	fi
	chmod +x $(VENV)/lib/python3*/site-packages/ecospy/binaries/ecos \
	    $(VENV)/lib/python3*/site-packages/ecospy/binaries/proxyfmu

$(FMI_SIM): | sysdeps
	@if dpkg-query -W -f='$${Status}' libclang-dev 2>/dev/null | grep -q 'ok installed'; then \
	    nice $(CARGO) install fmi-sim --version 0.7.0 --locked --root $(FMI_SIM_ROOT); \
	else echo "fmi-sim: libclang-dev is missing, not building it (its test will skip)"; fi

interop: sysdeps $(FMI_SIM) ## sysdeps, and fmi-sim 0.7.0 built once into the tool cache

# The demo also refreshes the README's Fig. 2 (docs/img/fig2_tracking_errors.png).
demo: figures ## Run the paper scenario through fmpy: the result table, the plots, the README figure

figures: fmu venv ## The demo's plots into results/ and the README's Fig. 2 into docs/img/
	$(PY) examples/python/paper_demo.py --out results --docs-img docs/img

bench: ## The criterion benchmarks of the core (RECORD=1: and crf simulate, into docs/figures.json)
	@mkdir -p target && touch target/.bench-start
	$(CARGO) bench -p crf --bench core
	$(if $(RECORD),$(FIGURES) record core && $(CARGO) build --release --bins && $(FIGURES) simulate)

# FMI overhead (docs/performance.md §2): the C harness through dlopen, the adapter beside the
# core in criterion, the loop from fmpy; bench-fmi-ir gives the load-independent callgrind
# instruction counts per call.
.PHONY: bench-fmi bench-fmi-ir
bench-fmi: fmu venv ## FMI overhead: the C harness, the adapter in criterion, the fmpy loop
	@mkdir -p $(BENCH_OUT)
	PY=$(PY) benches/fmi_overhead.sh > $(BENCH_OUT)/harness.txt; s=$$?; cat $(BENCH_OUT)/harness.txt; exit $$s
	$(CARGO) bench -p crf --bench fmi2
	$(PY) benches/fmpy_loop.py > $(BENCH_OUT)/fmpy_loop.txt; s=$$?; cat $(BENCH_OUT)/fmpy_loop.txt; exit $$s
	$(if $(RECORD),$(FIGURES) record fmi-calls $(BENCH_OUT)/harness.txt)
	$(if $(RECORD),$(FIGURES) record fmpy-loop $(BENCH_OUT)/fmpy_loop.txt)

bench-fmi-ir: fmu venv ## FMI overhead as callgrind instruction counts per call
	PY=$(PY) benches/fmi_overhead.sh --quick >/dev/null
	@mkdir -p $(BENCH_OUT)
	benches/fmi_callgrind.sh > $(BENCH_OUT)/ir.txt; s=$$?; cat $(BENCH_OUT)/ir.txt; exit $$s
	$(if $(RECORD),$(FIGURES) record instructions $(BENCH_OUT)/ir.txt)

# The foreign platforms' closed-loop runs (qemu, wine) and the masters' runs, from the tests'
# own output (pytest -s), into docs/figures.json.
.PHONY: record-platforms record-masters
record-platforms: fmu venv sysdeps ## Run the qemu and wine tests and record their runs into docs/figures.json
	$(PY) -m pytest -q -s tests/python/test_qemu.py tests/python/test_wine.py \
	    > target/figures-platforms.txt; s=$$?; cat target/figures-platforms.txt; exit $$s
	$(FIGURES) record platforms target/figures-platforms.txt

# Model Exchange against Co-Simulation and the native runner (docs/model-exchange.md).
.PHONY: record-model-exchange
record-model-exchange: fmu venv ## Run the Model Exchange tests and record their differences and times into docs/figures.json
	$(PY) -m pytest -q -s tests/python/test_model_exchange.py > target/figures-me.txt; \
	    s=$$?; cat target/figures-me.txt; exit $$s
	$(FIGURES) record model-exchange target/figures-me.txt

MASTER_TESTS := test_masters_fmpy.py test_masters_libcosim.py test_masters_ecos.py \
    test_masters_fmi3.py test_masters_fmi_sim.py test_fmi3.py test_closed_loop_fmu.py
record-masters: fmu venv interop ## Run the master tests and record their results and times into docs/figures.json
	$(PY) -m pytest -q -s $(addprefix tests/python/,$(MASTER_TESTS)) \
	    > target/figures-masters.txt; s=$$?; cat target/figures-masters.txt; exit $$s
	$(FIGURES) record masters target/figures-masters.txt

# Processor-in-the-loop (docs/embedded.md): the controller library built for the Cortex-M7
# and the Cortex-M4, linked into the firmware of examples/embedded/c, run under
# qemu-system-arm against the plant on the host; one `PIL <law> <scenario>` line per case.
.PHONY: pil record-pil
pil: ## PIL runs of every law on the Cortex-M7 (mps2-an500) and Cortex-M4 (mps2-an386) under qemu
	scripts/pil.sh

record-pil: ## make pil, and its cost figures (instructions, stack, flash, RAM) into docs/figures.json
	@mkdir -p target/pil && rm -f target/pil/report.jsonl
	PIL_REPORT=$(CURDIR)/target/pil/report.jsonl scripts/pil.sh
	$(FIGURES) record pil target/pil/report.jsonl

# Regenerate the checked-in generated files (model descriptions, terminals, C headers, the
# generated pages of docs/reference/: variables, C API, scenario keys, CSV columns, CLI, and the
# figure tables of README.md and docs/ from docs/figures.json).
generate: ## Regenerate the checked-in generated files (model descriptions, headers, docs/reference, fuzz corpus, figure tables)
	CRF_REGENERATE=1 $(CARGO) test -p crf --test fmi -- model_description:: fuzz_fmi::seed_corpus
	CRF_REGENERATE=1 $(CARGO) test -p crf --test capi -- header::
	CRF_REGENERATE=1 $(CARGO) test -p crf --test core -- scenario::checked_in_
	CRF_REGENERATE=1 $(CARGO) test -p crf-cli --test campaign --test cli checked_in_
	$(FIGURES) render

clean: ## Remove the build, the FMUs, results/, dist/ and the virtual environments
	$(CARGO) clean
	rm -rf $(FMUS) fmu/fmi3 fmu/ClosedLoop.ssp $(CLOSED_LOOP_FMU) results dist $(VENV) $(CFF_VENV) \
	    $(WHEEL_VENV)

# The controller robustness campaign (docs/campaign.md §1; 1000 random fault scenarios x 3
# controllers, 60 s each, on all cores); `crf campaign --help` for the options.
.PHONY: campaign
campaign: build ## The robustness campaign: 1000 random fault scenarios x 3 controllers
	$(if $(RECORD),$(FIGURES) time campaign 1000 --) ./target/release/crf campaign --n 1000 \
	    --seed 42 --out results/campaign

# Campaign throughput, crf campaign against Dask on 1 and 2 local workers, interleaved
# (docs/campaign.md §7).
.PHONY: bench-campaign
bench-campaign: py-crf ## Campaign throughput: crf campaign against Dask on 1 and 2 workers (RECORD=1: into docs/figures.json)
	@mkdir -p target
	$(PY) benches/campaign_dask.py --n 32 --chunk 4 --repeat 2 > target/bench-campaign.txt; \
	    s=$$?; cat target/bench-campaign.txt; exit $$s
	$(if $(RECORD),$(FIGURES) record campaign-throughput target/bench-campaign.txt)

# crf.simulate against the native runner, the 60 s paper scenario, interleaved
# (docs/python.md): the Python package must stay within twice `crf simulate`'s time.
.PHONY: bench-py
bench-py: py-crf build ## crf.simulate against crf simulate, 60 s paper scenario (RECORD=1: into docs/figures.json)
	@mkdir -p target
	$(PY) benches/python_simulate.py --runs 11 > target/bench-py.txt; \
	    s=$$?; cat target/bench-py.txt; exit $$s
	$(if $(RECORD),$(FIGURES) record python-simulate target/bench-py.txt)

# The same campaign as Dask tasks on a local cluster of 2 worker processes (docs/campaign.md
# §6); the files are byte for byte those of `make campaign`.
.PHONY: campaign-dask
campaign-dask: py-crf ## The campaign as Dask tasks on a local cluster of 2 workers
	$(PY) -m crf.campaign --n 1000 --seed 42 --workers 2 --out results/campaign-dask

# The long fuzz run from fresh seeds (make test runs a fixed case count from fixed seeds);
# CRF_FUZZ_SECONDS is per fuzzer.
.PHONY: fuzz-long
fuzz-long: ## The long fuzz run (CRF_FUZZ_SECONDS per fuzzer, default 3600)
	CRF_FUZZ_SECONDS=$${CRF_FUZZ_SECONDS:-3600} $(CARGO) test -p crf --release --test fmi -- fuzz_fmi:: --nocapture
