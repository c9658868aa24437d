# Two entry points for a fresh machine with only cargo and python3:
#   make demo   sets everything up and runs the main job
#   make test   sets everything up and passes every test (Rust and Python, and the sdist and
#               manylinux wheel installed into fresh venvs outside the repository)
PYTHON ?= python3
VENV   := .venv
VPY    := $(VENV)/bin/python
STAMP  := $(VENV)/.deps-stamp
OUT    ?= out

DOC_CRATES := -p braitenberg-fuzzy -p braitenberg-robot -p braitenberg-control -p braitenberg-sim

.PHONY: changelog-check msrv docs demo test venv browser fuzzylite-tool python-build rust-lint rust-test nostd python-test bench bench-python fuzz clean package-data sdist wheel package-check

demo: python-build
	$(VPY) -m braitenberg thesis --out $(OUT)/thesis --overwrite
	@echo "open $(OUT)/thesis/report.html (or report.md): every thesis experiment, its figures and numbers"

test: changelog-check rust-lint docs rust-test nostd msrv python-test package-check

$(STAMP): python/requirements-dev.txt
	$(PYTHON) -m venv $(VENV)
	$(VPY) -m pip install --quiet --upgrade pip
	$(VPY) -m pip install --quiet -r python/requirements-dev.txt
	touch $(STAMP)

venv: $(STAMP)

python-build: venv
	VIRTUAL_ENV=$(CURDIR)/$(VENV) PATH=$(CURDIR)/$(VENV)/bin:$$PATH \
		$(VENV)/bin/maturin develop --quiet --release -m python/Cargo.toml
	@# An editable install skips the wheel's start-up line (gymnasium.make without an import).
	cp python/py_src/braitenberg_gym.pth "$$($(VPY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/"

rust-lint: venv
	cargo fmt --all -- --check
	PYO3_PYTHON=$(CURDIR)/$(VPY) cargo clippy --workspace --all-targets -- -D warnings
	cargo clippy -p braitenberg-fuzzy --no-default-features --features libm -- -D warnings

# The API docs with every warning an error, for the default features and the no_std sets a
# microcontroller build uses, and the simulator's `libm,fs` (links to items of a missing feature
# would break there).
docs:
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps $(DOC_CRATES)
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p braitenberg-fuzzy --no-default-features --features libm
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p braitenberg-fuzzy --no-default-features --features libm,alloc
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p braitenberg-fuzzy --no-default-features --features libm,fs
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p braitenberg-robot --no-default-features --features libm
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps -p braitenberg-control --no-default-features

rust-test:
	cargo test
	cargo test -p braitenberg-fuzzy --no-default-features --features libm,alloc
	cargo test -p braitenberg-e2e --test golden
	cargo test -p braitenberg-e2e --test golden --features std-float
	cargo bench --no-run

# Packaging (ARCHITECTURE.md, "The Python package"). The extension embeds python/scenarios/, a
# copy of scenarios/ (an sdist holds python/ but not the repository root): after editing
# scenarios/, `make package-data` (python/tests/test_data.py fails until the two agree).
# Release builds use their own cargo target directory, so they never wait for, or invalidate,
# the development build in target/release.
DIST       := target/dist
PKG_TARGET := $(CURDIR)/target/package-check
PKG_DIR    := $(or $(TMPDIR),/tmp)/braitenberg-package-check

package-data:
	rm -f python/scenarios/*.toml
	cp scenarios/*.toml python/scenarios/

sdist: venv
	rm -f $(DIST)/braitenberg-*.tar.gz
	$(VENV)/bin/maturin sdist -m python/Cargo.toml -o $(DIST)

# The release wheel: zig links the extension against glibc 2.17, maturin tags it manylinux2014
# and refuses it if any symbol is newer; auditwheel prints the tag the symbols allow.
wheel: venv
	$(VPY) -m pip install --quiet -r python/requirements-release.txt
	rm -f $(DIST)/braitenberg-*.whl
	PATH=$(CURDIR)/$(VENV)/bin:$$PATH CARGO_TARGET_DIR=$(PKG_TARGET) $(VENV)/bin/maturin build \
		--release --zig --compatibility manylinux2014 -m python/Cargo.toml -o $(DIST)
	$(VPY) -m auditwheel show $(DIST)/braitenberg-*.whl

# What a pip user gets: the sdist installed (compiled) into a fresh venv outside the
# repository, README.md's Python block run there in an empty folder; then the release wheel
# in a second fresh venv, the same block.
package-check: sdist wheel
	rm -rf $(PKG_DIR) && mkdir -p $(PKG_DIR)/sdist-run $(PKG_DIR)/wheel-run
	$(VPY) ci/readme_python_block.py README.md > $(PKG_DIR)/readme.py
	$(PYTHON) -m venv $(PKG_DIR)/sdist-venv
	@echo "pip install $$(ls $(DIST)/braitenberg-*.tar.gz) (compiles the extension)"
	@# A target folder of its own, emptied first: the sdist's files all carry one fixed mtime,
	@# so cargo would take an older build of the same crates in a shared folder as fresh.
	rm -rf $(PKG_TARGET)-sdist
	CARGO_TARGET_DIR=$(PKG_TARGET)-sdist $(PKG_DIR)/sdist-venv/bin/pip install --quiet \
		"$$(ls $(DIST)/braitenberg-*.tar.gz)[plot,data,gym]"
	cd $(PKG_DIR)/sdist-run && $(PKG_DIR)/sdist-venv/bin/python ../readme.py
	cd $(PKG_DIR)/sdist-run && $(PKG_DIR)/sdist-venv/bin/python $(CURDIR)/ci/gym_make_check.py
	$(PYTHON) -m venv $(PKG_DIR)/wheel-venv
	$(PKG_DIR)/wheel-venv/bin/pip install --quiet "$$(ls $(DIST)/braitenberg-*.whl)[plot,data,gym]"
	cd $(PKG_DIR)/wheel-run && $(PKG_DIR)/wheel-venv/bin/python ../readme.py
	cd $(PKG_DIR)/wheel-run && $(PKG_DIR)/wheel-venv/bin/python $(CURDIR)/ci/gym_make_check.py
	$(VPY) ci/readme_cli_lines.py README.md > $(PKG_DIR)/readme_cli.sh
	cd $(PKG_DIR)/wheel-run && PATH=$(PKG_DIR)/wheel-venv/bin:$$PATH sh ../readme_cli.sh
	@echo "package-check: the sdist and the manylinux wheel install, run README's Python block, its checked command lines and gymnasium.make without an import"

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

# Every user-visible change updates CHANGELOG.md in the same commit (ci/changelog_check.py).
changelog-check:
	$(PYTHON) ci/changelog_check.py HEAD

# The minimum supported Rust versions are what the Cargo.toml files say (read from them here):
# each crate is built with that very toolchain (installed if missing; skipped with a message
# only where rustup cannot install it).
MSRV       := $(shell sed -n 's/^rust-version = "\(.*\)"/\1/p' Cargo.toml)
MSRV_FUZZY := $(shell sed -n 's/^rust-version = "\(.*\)"/\1/p' crates/fuzzy/Cargo.toml)
MSRV_CHECK  = CARGO_TARGET_DIR=$(CURDIR)/target/msrv PYO3_PYTHON=$(CURDIR)/$(VPY) cargo
msrv: venv
	@for v in $(MSRV) $(MSRV_FUZZY); do \
		rustup toolchain list | grep -q "^$$v-" || rustup toolchain install $$v --profile minimal || \
		{ echo "msrv: Rust $$v cannot be installed here: skipped"; exit 0; }; \
	done; \
	set -e; \
	$(MSRV_CHECK) +$(MSRV_FUZZY) check -q -p braitenberg-fuzzy --all-features; \
	$(MSRV_CHECK) +$(MSRV_FUZZY) check -q -p braitenberg-fuzzy --no-default-features --features libm; \
	$(MSRV_CHECK) +$(MSRV) check -q -p braitenberg-robot -p braitenberg-control -p braitenberg-sim \
		-p braitenberg-python --all-features; \
	$(MSRV_CHECK) +$(MSRV) check -q --manifest-path ci/nostd-check/Cargo.toml; \
	echo "msrv: braitenberg-fuzzy builds with Rust $(MSRV_FUZZY), the other crates with $(MSRV)"

# The viewer's browser tests drive Debian's chromium through chromedriver (Selenium).
browser:
	@command -v chromium >/dev/null && command -v chromedriver >/dev/null || \
		(apt-get update -q && apt-get install -y -q chromium chromium-driver)

# fuzzylite's own command-line tool (Debian's fuzzylite 6.0) for python/tests/test_fuzzylite_tool.py
# and crates/fuzzy/data/conformance/fuzzylite6/regenerate.py.
fuzzylite-tool:
	@command -v fuzzylite >/dev/null || \
		(apt-get update -q && apt-get install -y -q fuzzylite) || \
		echo "fuzzylite could not be installed: python/tests/test_fuzzylite_tool.py skips"

python-test: python-build browser fuzzylite-tool
	$(VPY) -m pytest python/tests -q

bench:
	cargo bench

# Python benchmarks against pyfuzzylite, scikit-fuzzy and IR-SIM (python/bench/README.md).
bench-python: python-build
	$(VPY) -m pip install --quiet -r python/requirements-bench.txt
	$(VPY) python/bench/bench_fuzzy.py
	$(VPY) python/bench/bench_sim.py

# Ten minutes of libFuzzer per target: the three fuzzy-file readers and the scenario text
# (nightly toolchain + `cargo install cargo-fuzz`). `make test` does not fuzz: it replays the
# committed corpora (crates/fuzzy/tests/formats_corpus.rs, crates/sim/tests/scenario_corpus.rs).
FUZZ_SECONDS ?= 600
fuzz:
	cd crates/fuzzy/fuzz && for t in fis fll fcl; do \
		cargo +nightly fuzz run -O $$t -- -max_total_time=$(FUZZ_SECONDS) -dict=dict/$$t.dict -max_len=8192 || exit 1; \
	done
	cd crates/sim/fuzz && cargo +nightly fuzz run -O scenario -- -max_total_time=$(FUZZ_SECONDS) \
		-dict=dict/scenario.dict -max_len=16384

clean:
	cargo clean
	rm -rf $(VENV) $(OUT)
