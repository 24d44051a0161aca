# Delta6 bilateral teleoperation stack: the two commands are `make demo` and
# `make test`. Each runs the idempotent set-up (scripts/setup) first.
#
#   make            build host, sim and tests into build/host (executables in build/bin)
#   make test       set-up, then the whole suite twice: normal and ASan+UBSan builds
#   make demo       set-up, build, run the demo (scripts/demo)
#   make bench      set-up, optimised build, print every figure as `name: value unit`
#   make fuzz       clang fuzz build in build/fuzz, each target FUZZ_S seconds (default 60),
#                   or FUZZ_RUNS=N executions each (FUZZ_S is then a cap, default 4 h)
#   make firmware   cross-compile the sensor firmware into build/firmware
#   make flash      flash build/firmware to the sensor MCU (see firmware/README.md)
#   make format     clang-format the C/C++ sources
#   make clean      remove build/

JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
BUILD   := build
GEN     := -G Ninja
WERROR  ?= ON
CTEST_ARGS ?=

.PHONY: all setup build test test-normal test-asan demo bench fuzz firmware flash format clean

all: build

setup:
	@bash scripts/setup

$(BUILD)/host/build.ninja:
	cmake -S . -B $(BUILD)/host $(GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DD6_WERROR=$(WERROR) -DD6_BIN_DIR=$(CURDIR)/$(BUILD)/bin
	@ln -sf $(BUILD)/host/compile_commands.json compile_commands.json

build: $(BUILD)/host/build.ninja
	cmake --build $(BUILD)/host -j $(JOBS)

test: setup
	@$(MAKE) --no-print-directory test-normal
	@$(MAKE) --no-print-directory test-asan

test-normal: build
	@bash scripts/pre-test $(BUILD)/host
	@echo "== tests: normal build =="
	cd $(BUILD)/host && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

test-asan:
	cmake -S . -B $(BUILD)/asan $(GEN) -DCMAKE_BUILD_TYPE=Debug -DD6_SANITIZE=ON -DD6_WERROR=$(WERROR) -DD6_BIN_DIR=$(CURDIR)/$(BUILD)/asan/bin
	cmake --build $(BUILD)/asan -j $(JOBS)
	@bash scripts/pre-test $(BUILD)/asan
	@echo "== tests: ASan+UBSan build =="
	cd $(BUILD)/asan && ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: setup build
	@bash scripts/demo

# The build's output goes to build/bench/build.log (shown if it fails), so
# what `make bench` prints is the figures, one `name: value unit` per line.
bench: setup
	@mkdir -p $(BUILD)/bench
	@echo "== bench: optimised build in $(BUILD)/bench (log: $(BUILD)/bench/build.log) =="
	@{ cmake -S . -B $(BUILD)/bench $(GEN) -DCMAKE_BUILD_TYPE=Release -DD6_BIN_DIR=$(CURDIR)/$(BUILD)/bench/bin \
	   && cmake --build $(BUILD)/bench -j $(JOBS); } > $(BUILD)/bench/build.log 2>&1 \
	  || { cat $(BUILD)/bench/build.log; exit 1; }
	@bash scripts/bench $(BUILD)/bench

# libFuzzer + ASan + UBSan with clang; prints fuzz_<target>_execs / _crashes.
FUZZ_S ?=
FUZZ_RUNS ?=
FUZZ_CC ?= $(shell command -v clang-14 || command -v clang)
FUZZ_CXX ?= $(shell command -v clang++-14 || command -v clang++)
fuzz: setup
	@mkdir -p $(BUILD)/fuzz
	@echo "== fuzz: clang build in $(BUILD)/fuzz (log: $(BUILD)/fuzz/build.log), $(if $(FUZZ_RUNS),$(FUZZ_RUNS) executions,$(or $(FUZZ_S),60) s) per target =="
	@{ CC=$(FUZZ_CC) CXX=$(FUZZ_CXX) cmake -S . -B $(BUILD)/fuzz $(GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DD6_FUZZ=ON -DD6_WERROR=$(WERROR) -DD6_BIN_DIR=$(CURDIR)/$(BUILD)/fuzz/bin \
	   && cmake --build $(BUILD)/fuzz -j $(JOBS) --target fuzz_all; } > $(BUILD)/fuzz/build.log 2>&1 \
	  || { cat $(BUILD)/fuzz/build.log; exit 1; }
	@FUZZ_S=$(FUZZ_S) FUZZ_RUNS=$(FUZZ_RUNS) bash scripts/fuzz $(BUILD)/fuzz

firmware:
	cmake -S firmware -B $(BUILD)/firmware $(GEN) -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/firmware/cmake/arm-none-eabi.cmake -DCMAKE_BUILD_TYPE=Release -DD6_WERROR=$(WERROR)
	cmake --build $(BUILD)/firmware -j $(JOBS)

flash: firmware
	@bash firmware/flash.sh $(BUILD)/firmware/delta6-fw.elf

format:
	@command -v clang-format >/dev/null || { echo 'make format needs clang-format: apt-get install clang-format'; exit 1; }
	@find common firmware host sim tests \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' \) -print0 | xargs -0 -r clang-format -i

clean:
	rm -rf $(BUILD) compile_commands.json
