# The two commands of the README: `make demo` and `make test`. Both install missing Debian
# packages first (scripts/install-deps.sh, one list in scripts/debian-packages.txt).
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CTEST_ARGS ?=

.PHONY: all deps build test demo clean cli-doc

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

demo: build
	bash Data/demo.sh $(BUILD_DIR)/bin/depvr out/demo

clean:
	rm -rf $(BUILD_DIR) out

# docs/cli.md from the executable's --help (a test checks that they agree).
cli-doc: build
	bash scripts/cli-reference.sh $(BUILD_DIR)/bin/depvr > docs/cli.md

SHELL := /bin/bash

# Issue 5: ASan + UBSan build (clang) running the unit tests, and bounded libFuzzer runs.
SANITIZE_DIR ?= build-sanitize
# pointer-overflow is left out: ITK 5.2's ImageConstIteratorWithIndex adds an offset to the null
# buffer of an empty image inside the registration framework (not depvr's code).
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize=pointer-overflow -fno-sanitize-recover=undefined -fno-omit-frame-pointer -fsanitize=fuzzer-no-link
FUZZ_SECONDS ?= 60
# FUZZ_RUNS > 0: a fixed number of inputs from seed 1 instead of a time budget, so that a CI
# run repeats exactly what passed here (time-bounded runs explore differently each time).
FUZZ_RUNS ?= 0
FUZZ_BOUND = $(if $(filter-out 0,$(FUZZ_RUNS)),-runs=$(FUZZ_RUNS) -seed=1,-max_total_time=$(FUZZ_SECONDS))
# VTK's OpenGL ray caster under Xvfb and the valgrind leak check run in the Release build; under
# ASan the first only adds Mesa's own leaks and the second cannot run.
SANITIZE_CTEST_ARGS ?= -E "VTKRunsSideBySide|TwoHundredFramesLeakNothing|VTKBridgeInRenderWindow|depvr\.cohort\.|RegistrationBenchmarkCases"
FUZZ_TARGETS = Options TransferFunction Scene ReadVolume

.PHONY: build-sanitize test-sanitize fuzz

build-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DDEPVR_BUILD_FUZZERS=ON -DDEPVR_SHARED_LIBS=OFF -DDEPVR_BUILD_INSTALL_TESTS=OFF -DDEPVR_BUILD_PYTHON=OFF \
	  -DDEPVR_BUILD_VIEWER=OFF "-DCMAKE_C_FLAGS=$(SANITIZE_FLAGS)" \
	  "-DCMAKE_CXX_FLAGS=$(SANITIZE_FLAGS) -include $(CURDIR)/Testing/fuzz/depvrClangITKShim.h" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined"
	cmake --build $(SANITIZE_DIR) -j $(JOBS)

test-sanitize: build-sanitize
	cd $(SANITIZE_DIR) && LSAN_OPTIONS=suppressions=$(CURDIR)/Testing/sanitizer/lsan.supp ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) $(SANITIZE_CTEST_ARGS)

fuzz: build-sanitize
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(SANITIZE_DIR)/fuzz-corpus/$$t $(SANITIZE_DIR)/fuzz-artifacts; \
	  echo "fuzz: depvrFuzz$$t ($(FUZZ_BOUND))"; \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/Testing/sanitizer/lsan.supp ASAN_OPTIONS=detect_leaks=1 $(SANITIZE_DIR)/bin/depvrFuzz$$t $(FUZZ_BOUND) -max_len=4096 \
	    -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	    -artifact_prefix=$(SANITIZE_DIR)/fuzz-artifacts/$$t- \
	    $(SANITIZE_DIR)/fuzz-corpus/$$t Testing/fuzz/corpus/$$t 2>&1 | grep -E "stat::number_of_executed_units|stat::new_units_added|ERROR|SUMMARY|Test unit written" ; \
	  test $${PIPESTATUS[0]} -eq 0 || exit 1; \
	done

# CI's fuzzing: each target for a fixed number of inputs from seed 1 (about 30 s each here), so a
# CI run explores about what passed before landing, not exactly: coverage that depends on
# threads (the .nii.gz check runs beside the read) and on timing steers the mutations
# (new units 579 and 610 in two Scene runs). `make fuzz` explores for FUZZ_SECONDS.
FUZZ_CI_RUNS_Options = 100000
FUZZ_CI_RUNS_TransferFunction = 300000
FUZZ_CI_RUNS_Scene = 8000
FUZZ_CI_RUNS_ReadVolume = 1500
.PHONY: fuzz-ci
fuzz-ci: build-sanitize
	@for t in $(FUZZ_TARGETS); do \
	  case $$t in Options) n=$(FUZZ_CI_RUNS_Options);; TransferFunction) n=$(FUZZ_CI_RUNS_TransferFunction);; \
	    Scene) n=$(FUZZ_CI_RUNS_Scene);; *) n=$(FUZZ_CI_RUNS_ReadVolume);; esac; \
	  $(MAKE) --no-print-directory fuzz FUZZ_TARGETS=$$t FUZZ_RUNS=$$n || exit 1; \
	done

# Issue 6: the thesis' figures (docs/exploring.md), from the pots and Debian's mricron-data.
.PHONY: figures
figures: build
	$(BUILD_DIR)/bin/depvr figures --output-dir out/figures --templates "$$(bash Data/mricron-data.sh)"

# Issue 25: a 4-subject synthetic cohort (2 mm T1, 3 mm PET) through the Snakemake workflow:
# out/cohort-demo/derivatives/depvr/report.html.
.PHONY: cohort-demo
cohort-demo: build
	$(BUILD_DIR)/bin/depvr cohort simulate 4 out/cohort-demo/data --factor 2 --pet-voxel 3 \
	  --templates "$$(bash Data/mricron-data.sh)"
	$(BUILD_DIR)/bin/depvr cohort run out/cohort-demo/data --out out/cohort-demo --cores $(JOBS) \
	  --scene Applications/Cohort/scenes/demo.json
	@echo "out/cohort-demo/derivatives/depvr/report.html"
# Issue 22: the library, its headers, the executable and the CMake package (docs/library.md);
# the API reference (Doxygen) in $(BUILD_DIR)/docs.
PREFIX ?= /usr/local
.PHONY: install docs
install: build
	cmake --install $(BUILD_DIR) --prefix $(PREFIX)

docs: $(BUILD_DIR)/CMakeCache.txt
	cmake --build $(BUILD_DIR) --target docs
