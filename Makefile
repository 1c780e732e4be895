# Quick start: `make demo` (build both FMUs, run the paper scenario, print the table, write
# plots) and `make test` (every test). `make fmu` builds fmu/ContinuumRobot.fmu and
# fmu/AftcController.fmu.

CARGO ?= cargo

.PHONY: all build test rust-test lint demo bench clean

all: build

build:
	$(CARGO) build --release

lint:
	$(CARGO) fmt --all -- --check
	$(CARGO) clippy --all-targets -- -D warnings

rust-test:
	$(CARGO) test

test: lint rust-test

demo: build
	@for c in aftc pid afftc; do ./target/release/crf simulate --controller $$c | sed -n '1,14p'; done

bench:
	$(CARGO) bench --bench core

clean:
	$(CARGO) clean
	rm -rf fmu/*.fmu results .venv
