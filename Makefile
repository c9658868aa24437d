# Two entry points for a fresh machine with only cargo and python3:
#   make demo   sets everything up and runs the main job
#   make test   sets everything up and passes every test (Rust and Python)
PYTHON ?= python3
VENV   := .venv
VPY    := $(VENV)/bin/python
STAMP  := $(VENV)/.deps-stamp
OUT    ?= out

.PHONY: demo test venv browser python-build rust-lint rust-test nostd python-test bench bench-python fuzz clean

demo: python-build
	$(VPY) -m braitenberg thesis --out $(OUT)/thesis
	@echo "open $(OUT)/thesis/report.html (or report.md): every thesis experiment, its figures and numbers"

test: rust-lint rust-test nostd python-test

$(STAMP): python/requirements-dev.txt
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet -r python/requirements-dev.txt
	touch $(STAMP)

venv: $(STAMP)

python-build: venv
	VIRTUAL_ENV=$(CURDIR)/$(VENV) PATH=$(CURDIR)/$(VENV)/bin:$$PATH \
		$(VENV)/bin/maturin develop --quiet --release -m python/Cargo.toml

rust-lint: venv
	cargo fmt --all -- --check
	PYO3_PYTHON=$(CURDIR)/$(VPY) cargo clippy --workspace --all-targets -- -D warnings
	cargo clippy -p braitenberg-fuzzy --no-default-features --features libm -- -D warnings

rust-test:
	cargo test
	cargo test -p braitenberg-fuzzy --no-default-features --features libm,alloc
	cargo test -p braitenberg-e2e --test golden
	cargo test -p braitenberg-e2e --test golden --features std-float
	cargo bench --no-run

# The no_std crates (fuzzy, robot, control) in a #![no_std] staticlib: built for the host and
# linked into a C harness that runs one thesis control tick, and built for a Cortex-M4F.
NOSTD_TARGET := thumbv7em-none-eabihf
nostd:
	cargo build --release --manifest-path ci/nostd-check/Cargo.toml
	$(CC) -O2 -o ci/nostd-check/target/harness ci/nostd-check/harness.c \
		ci/nostd-check/target/release/libnostd_check.a -lm
	ci/nostd-check/target/harness
	rustup target list --installed | grep -qx $(NOSTD_TARGET) || rustup target add $(NOSTD_TARGET)
	cargo build --release --manifest-path ci/nostd-check/Cargo.toml --target $(NOSTD_TARGET)
	cargo build -p braitenberg-control -p braitenberg-robot --no-default-features --target $(NOSTD_TARGET)
	cargo build --manifest-path ci/robot-loop-check/Cargo.toml && ci/robot-loop-check/target/debug/robot_loop crates/control/examples/data/sonar_log.txt > ci/robot-loop-check/target/wheels.txt && test $$(wc -l < ci/robot-loop-check/target/wheels.txt) -eq 300

# The viewer's browser tests drive Debian's chromium through chromedriver (Selenium).
browser:
	@command -v chromium >/dev/null && command -v chromedriver >/dev/null || \
		(apt-get update -q && apt-get install -y -q chromium chromium-driver)

python-test: python-build browser
	$(VPY) -m pytest python/tests -q

bench:
	cargo bench

# Python benchmarks against pyfuzzylite, scikit-fuzzy and IR-SIM (python/bench/README.md).
bench-python: python-build
	$(VPY) -m pip install --quiet -r python/requirements-bench.txt
	$(VPY) python/bench/bench_fuzzy.py
	$(VPY) python/bench/bench_sim.py

# Ten minutes of libFuzzer per format parser (nightly toolchain + `cargo install cargo-fuzz`).
# `make test` does not fuzz: it replays the committed corpus (crates/fuzzy/tests/formats_corpus.rs).
FUZZ_SECONDS ?= 600
fuzz:
	cd crates/fuzzy/fuzz && for t in fis fll fcl; do \
		cargo +nightly fuzz run -O $$t -- -max_total_time=$(FUZZ_SECONDS) -dict=dict/$$t.dict || exit 1; \
	done

clean:
	cargo clean
	rm -rf $(VENV) $(OUT)
