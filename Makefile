# siftqual: every target bootstraps its own virtualenv from pinned PyPI
# packages on first use; nothing installed by hand is assumed.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
STAMP := $(VENV)/.installed
BIN := $(VENV)/bin

.PHONY: all venv test test-fast test-slow qualify bench lint lint-hdl regs clean

all: test

$(STAMP): pyproject.toml setup.py constraints.txt
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -c constraints.txt -e '.[dev]'
	@touch $@

venv: $(STAMP)

# Run a command, then stop the compiler cache's server (it would otherwise idle
# on for SCCACHE_IDLE_SECONDS); the command's exit status is kept.
define and_stop_cache
$(1); rc=$$?; $(BIN)/sccache --stop-server >/dev/null 2>&1; exit $$rc
endef

## make test-fast: the inner loop (< 3 min on 2 cores): every test that builds no RTL
## (a test that does is marked sim in its own file) and one small RTL build
test-fast: $(STAMP)
	$(call and_stop_cache,$(BIN)/python -m pytest -m "(not sim and not slow) or fast_rtl" -n auto --dist loadscope)

## make test: the regression CI runs (small frames, short streams; < 15 min on 2 cores)
test: $(STAMP)
	$(call and_stop_cache,$(BIN)/python -m pytest -m "not slow" -n auto --dist loadscope --durations=25)

## make test-slow: the nightly set (full 2048x1088 frames, long streams)
test-slow: $(STAMP)
	$(call and_stop_cache,$(BIN)/python -m pytest -m slow -n auto --dist loadscope)

## make qualify: the whole main job (model path, tests, regression and campaigns on both
## variants, synthesis, coverage closure) ending in the certification report; prints its path
qualify: $(STAMP)
	$(call and_stop_cache,$(BIN)/siftqual qualify --out build/qualify)

## make bench: speed and quality figures, measured side by side in one run
bench: $(STAMP)
	$(call and_stop_cache,$(BIN)/siftqual bench --out build/bench)

## make regs: regenerate the files made from dut/regs/*.rdl (dut/regs/README.md)
regs: $(STAMP)
	$(BIN)/python -m siftqual.ground.rdl_gen --write

# The RTL verible lints and formats: all but the generated register packages
# (dut/regs: their generator is checked by a drift test) and match_l1_dist.sv,
# whose unpacked-array function arguments verible's parser does not take.
HDL_LINTED := $(filter-out %_reg_pkg.sv %/match_l1_dist.sv,$(wildcard dut/*/rtl/*.sv))
# sift_pkg.sv is generated from the model (its drift test checks it); the
# formatter would put each of its table words on a line of its own.
HDL_FORMATTED := $(filter-out %/sift_pkg.sv,$(HDL_LINTED))

lint: lint-hdl
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

## make lint-hdl: verible's lint and format check of the RTL, clang-format of the harnesses
lint-hdl: $(STAMP)
	$(BIN)/verible-verilog-lint --rules_config=.rules.verible_lint --waiver_files=.verible_lint.waiver $(HDL_LINTED) coverage/sva/match_cover.sv
	$(BIN)/verible-verilog-format --flagfile=.verible_format.flags --verify --inplace $(HDL_FORMATTED)
	$(BIN)/clang-format --style=file --dry-run --Werror $(wildcard dut/*/dv/harness/*.cpp dut/*/dv/harness/*.h dut/dv/harness/*.h fault_injection/harness/*.cpp fault_injection/harness/*.h uvm_env/fastpath/c/*.cpp)

clean:
	rm -rf build .pytest_cache
