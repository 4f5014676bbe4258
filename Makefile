# rollroller: build, run, test.  `make run` and `make test` are the two commands README gives.
# Sources are found by wildcard: a new src/*.c, src/*.cc, ui/*.c or tests/test_*.c joins the build.

BUILD    ?= build
CC       ?= gcc
CXX      ?= g++
OPT      ?= -O2
SAN      ?=
WARN     := -Wall -Wextra -Wpedantic -Wmissing-prototypes -Wshadow
CFLAGS   += -std=c11 $(OPT) -g $(WARN) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -MMD -MP $(SAN)
CXXFLAGS += -std=c++17 $(OPT) -g -Wall -Wextra -Wpedantic -fno-exceptions -MMD -MP $(SAN) \
            $(shell pkg-config --cflags box2d fmt 2>/dev/null)
CPPFLAGS += -Isrc
LDLIBS_CORE := $(shell pkg-config --libs box2d 2>/dev/null || echo -lbox2d) \
               $(shell pkg-config --libs fmt 2>/dev/null || echo -lfmt) -lstdc++ -lm
LDLIBS_UI   := $(shell pkg-config --libs ncursesw 2>/dev/null || echo -lncursesw) -lreadline
LDLIBS_TEST := -lcmocka

SRC_C   := $(wildcard src/*.c)
SRC_CC  := $(wildcard src/*.cc)
UI_C    := $(wildcard ui/*.c)
TEST_C  := $(wildcard tests/test_*.c)

CORE_OBJ := $(SRC_C:%.c=$(BUILD)/obj/%.o) $(SRC_CC:%.cc=$(BUILD)/obj/%.o)
UI_OBJ   := $(UI_C:%.c=$(BUILD)/obj/%.o)
TESTS    := $(TEST_C:tests/%.c=$(BUILD)/tests/%)
LIB      := $(BUILD)/librr.a
BIN      := $(BUILD)/rollroller

.PHONY: cycles all deps run test check unit macros e2e sanitize fuzz fuzz-short bench figures clean help
.DEFAULT_GOAL := all

all: $(BIN)

help:
	@echo "make            build $(BIN)"
	@echo "make run        install missing packages, build, open the dashboard"
	@echo "make test       install missing packages, build, run every test (unit, macros, terminal, short fuzz)"
	@echo "make sanitize   the whole test suite under ASan + UBSan"
	@echo "make bench      speed figures and ratios"
	@echo "make figures    thesis figures as PNG into $(BUILD)/figures/"
	@echo "make fuzz       fuzz the macro interpreter and the INI loader (FUZZ_SECONDS=$(FUZZ_SECONDS) each)"

deps:
	@scripts/deps.sh

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(BUILD)/obj/%.o: %.cc
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@

$(LIB): $(CORE_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(BIN): $(UI_OBJ) $(LIB)
	$(CC) $(SAN) $(UI_OBJ) $(LIB) $(LDLIBS_UI) $(LDLIBS_CORE) -o $@

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(LIB)
	@mkdir -p $(@D)
	$(CC) $(SAN) $< $(LIB) $(LDLIBS_TEST) $(LDLIBS_CORE) -o $@

run: deps
	@$(MAKE) --no-print-directory $(BIN)
	$(BIN)

# The whole suite, without installing anything: used by `test` and `sanitize`.
check: $(BIN) $(TESTS)
	@tests/include_cycles.sh --self-test
	@tests/include_cycles.sh src ui
	@tests/run_unit.sh $(BUILD) $(TESTS)
	@tests/run_macros.sh $(BIN)
	@tests/sweep_check.sh $(BIN)
	@tests/reset_check.sh $(BIN)
	@tests/files.sh $(BIN)
	@if [ -x tests/e2e.sh ]; then tests/e2e.sh $(BIN); fi

test: deps
	@$(MAKE) --no-print-directory check
	@$(MAKE) --no-print-directory fuzz-short

sanitize: deps
	@$(MAKE) --no-print-directory BUILD=build/san OPT=-O1 \
	   SAN="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" check

# libFuzzer targets tests/fuzz_NAME.c, each over the core built once with coverage and sanitizers.
# They run in a sandbox directory (tests/fuzz_sandbox.h), so paths given to them are absolute.
FUZZ_SECONDS ?= 120
FUZZ_DIR     := build/fuzz
FUZZ_SAN     := -fsanitize=fuzzer-no-link,address,undefined
FUZZ_OBJ     := $(SRC_C:src/%.c=$(FUZZ_DIR)/obj/%.o) $(SRC_CC:src/%.cc=$(FUZZ_DIR)/obj/%.o)
FUZZ_BINS    := $(FUZZ_DIR)/fuzz_script $(FUZZ_DIR)/fuzz_ini
FUZZ_ABS     := $(abspath $(FUZZ_DIR))
FUZZ_RUN      = -max_total_time=$(FUZZ_SECONDS) -timeout=10 -artifact_prefix=$(FUZZ_ABS)/
$(FUZZ_DIR)/obj/%.o: src/%.c
	@mkdir -p $(@D)
	clang -std=c11 -O1 -g $(FUZZ_SAN) -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -MMD -MP $(CPPFLAGS) -c $< -o $@
$(FUZZ_DIR)/obj/%.o: src/%.cc
	@mkdir -p $(@D)
	clang++ -std=c++17 -O1 -g $(FUZZ_SAN) -MMD -MP $(CPPFLAGS) $$(pkg-config --cflags box2d) -c $< -o $@
$(FUZZ_DIR)/fuzz_%: tests/fuzz_%.c tests/fuzz_sandbox.h $(FUZZ_OBJ)
	clang -std=c11 -O1 -g -fsanitize=fuzzer,address,undefined -fsanitize-link-c++-runtime \
	    -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE $(CPPFLAGS) $< $(FUZZ_OBJ) $(LDLIBS_CORE) -o $@

# Each target for FUZZ_SECONDS: the macro language (file commands included), then INI configs.
# The corpora grow in build/fuzz; the seeds and the inputs once found (regress) start each run.
FUZZ_CORPUS     ?= $(FUZZ_ABS)/corpus
FUZZ_CORPUS_INI ?= $(FUZZ_ABS)/corpus_ini
fuzz: deps $(FUZZ_BINS)
	@mkdir -p $(FUZZ_CORPUS) $(FUZZ_CORPUS_INI)
	$(FUZZ_DIR)/fuzz_script $(FUZZ_RUN) -max_len=2048 -dict=$(abspath tests/fuzz/macro.dict) \
	    $(FUZZ_CORPUS) $(abspath $(wildcard tests/fuzz/seeds tests/fuzz/regress))
	$(FUZZ_DIR)/fuzz_ini $(FUZZ_RUN) -max_len=4096 -dict=$(abspath tests/fuzz/ini.dict) \
	    $(FUZZ_CORPUS_INI) $(abspath $(wildcard tests/fuzz/ini/seeds tests/fuzz/ini/regress))

# The module include graph of src/ and ui/ has no cycle (issue 14; also the first step of `check`).
cycles:
	@tests/include_cycles.sh --self-test
	@tests/include_cycles.sh src ui

# In `make test`: 10 s each from the seeds alone (a grown corpus would take its own time to replay).
fuzz-short:
	@rm -rf $(FUZZ_ABS)/short
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=10 FUZZ_CORPUS=$(FUZZ_ABS)/short/corpus \
	    FUZZ_CORPUS_INI=$(FUZZ_ABS)/short/corpus_ini

# Every bench/bench_*.c is one benchmark program; each is run with the program's path.
BENCH_C   := $(wildcard bench/bench_*.c)
BENCH_BIN := $(BENCH_C:bench/%.c=$(BUILD)/bench/%)
$(BUILD)/bench/%: bench/%.c $(LIB)
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) $< $(LIB) $(LDLIBS_CORE) -o $@

bench: deps $(BIN) $(BENCH_BIN)
	@for b in $(BENCH_BIN); do $$b $(BIN) || exit 1; done
	@bench/bench_sweep.sh $(BIN)

figures: deps $(BIN)
	scripts/figures.sh $(BIN) $(BUILD)/figures

clean:
	rm -rf build

-include $(FUZZ_OBJ:.o=.d)
-include $(CORE_OBJ:.o=.d) $(UI_OBJ:.o=.d) $(TEST_C:tests/%.c=$(BUILD)/obj/tests/%.d)
