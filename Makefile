# Quick start: `make demo` (build both FMUs, run the paper scenario through fmpy, print the
# result table, write the plots to results/) and `make test` (every test). `make fmu` builds
# fmu/ContinuumRobot.fmu and fmu/AftcController.fmu from source.

CARGO ?= cargo
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
FMUS := fmu/ContinuumRobot.fmu fmu/AftcController.fmu

.PHONY: all build fmu venv test lint rust-test py-test demo bench generate clean

all: fmu

build:
	$(CARGO) build --release --lib --bins

# Always rebuilt: cargo decides what is stale, the packer is quick.
fmu: build
	./target/release/crf-fmu package --lib target/release/libcrf.so --out fmu

# The Python packages the tests and the demo need, pinned, in a local virtual environment.
$(VENV)/.installed: tests/python/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt
	touch $@

venv: $(VENV)/.installed

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

rust-test:
	$(CARGO) test

py-test: fmu venv
	$(PY) -m pytest -q tests/python

test: lint rust-test py-test

demo: fmu venv
	$(PY) examples/python/paper_demo.py --out results

bench:
	$(CARGO) bench --bench core

# Regenerate the checked-in generated files (model descriptions, C headers).
generate:
	CRF_REGENERATE=1 $(CARGO) test --test model_description --test header --test fmi2_header
	CRF_REGENERATE=1 $(CARGO) test --test fuzz_fmi2 seed_corpus

clean:
	$(CARGO) clean
	rm -rf $(FMUS) results $(VENV)

# The long fuzz run (make test runs 30 s per fuzzer); CRF_FUZZ_SECONDS is per fuzzer.
.PHONY: fuzz-long
fuzz-long:
	CRF_FUZZ_SECONDS=$${CRF_FUZZ_SECONDS:-3600} $(CARGO) test --release --test fuzz_fmi2 -- --nocapture
