# Thin wrapper over CMake. `make demo` and `make test` are the whole quick start.
BUILD      ?= build
TESTBUILD  ?= build-test
JOBS       ?= $(shell nproc 2>/dev/null || echo 2)

.PHONY: all build demo test bench deps deps-test clean check-clang fuzz ctrl-arm python

all: build

deps:
	@scripts/install-deps

deps-test:
	@scripts/install-deps --test

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DDDH_TESTS=OFF

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	@echo
	$(BUILD)/ddh simulate models/prototype2.yaml --out $(BUILD)/prototype2.csv

# the Python package (docs/python.md) for Debian's python3: the package and libddh into
# build/python, on that Python's path through a .pth file in its user site-packages
PYTHON ?= /usr/bin/python3
python: build
	@scripts/install-deps --python
	rm -rf $(BUILD)/python && mkdir -p $(BUILD)/python/ddh/data
	cp python/ddh/*.py python/ddh/_cdef.h $(BUILD)/python/ddh/
	cp -L $(BUILD)/libddh.so.0 $(BUILD)/python/ddh/
	cp data/pumps.yaml $(BUILD)/python/ddh/data/
	site=$$($(PYTHON) -m site --user-site) && mkdir -p "$$site" && \
	  echo "$(CURDIR)/$(BUILD)/python" > "$$site/ddh.pth" && \
	  echo "installed: $$site/ddh.pth -> $(CURDIR)/$(BUILD)/python"
	cd / && $(PYTHON) -c "import ddh; print('ddh', ddh.__version__, 'for', ddh.library_path)"

# the suite under ASan + UBSan, then the command under valgrind (release build)
test: deps-test build
	cmake -S . -B $(TESTBUILD) -DCMAKE_BUILD_TYPE=Debug -DDDH_SANITIZE=ON
	cmake --build $(TESTBUILD) -j $(JOBS)
	cd $(TESTBUILD) && ctest --output-on-failure -j $(JOBS)
	scripts/valgrind-check $(BUILD)/ddh

# the drive's control program for an ARM Cortex-M4F: code and RAM size
ctrl-arm: deps-test
	scripts/ctrl-arm build-arm

# the same sources must build warning-free with clang too (-Werror)
check-clang: deps-test
	CC=clang cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=Debug
	cmake --build build-clang -j $(JOBS)

# fuzz every reader (libFuzzer): the YAML model with its compiler, the flat (FMU) model, a
# measured CSV, the pump catalog, an FMU/simulation state; and the CSV's number writer
# (doubles from the input's bytes); FUZZ_SECONDS each (default 60)
FUZZ_SECONDS ?= 60
fuzz: deps-test
	CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DDDH_FUZZ=ON -DDDH_TESTS=OFF -DDDH_MPI=OFF
	cmake --build build-fuzz -j $(JOBS) --target fuzz_model fuzz_flat fuzz_csv fuzz_catalog fuzz_state fuzz_dtoa
	mkdir -p build-fuzz/corpus-model build-fuzz/corpus-flat build-fuzz/corpus-csv build-fuzz/corpus-catalog
	cp models/*.yaml build-fuzz/corpus-model/
	cp tests/fuzz/seeds/flat/*.ddh build-fuzz/corpus-flat/
	cp tests/fuzz/seeds/csv/*.csv build-fuzz/corpus-csv/
	cp data/pumps.yaml build-fuzz/corpus-catalog/
	export LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp; \
	build-fuzz/fuzz_model -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 build-fuzz/corpus-model && \
	build-fuzz/fuzz_flat -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 build-fuzz/corpus-flat && \
	build-fuzz/fuzz_csv -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 build-fuzz/corpus-csv && \
	build-fuzz/fuzz_catalog -max_total_time=$(FUZZ_SECONDS) -max_len=8192 -timeout=10 build-fuzz/corpus-catalog && \
	build-fuzz/fuzz_state -max_total_time=$(FUZZ_SECONDS) -max_len=768 -timeout=10 && \
	build-fuzz/fuzz_dtoa -max_total_time=$(FUZZ_SECONDS) -max_len=512 -timeout=10

bench: build
	$(BUILD)/ddh-bench models/prototype2.yaml
	$(BUILD)/ddh-bench models/prototype2-thermal.yaml
	$(BUILD)/ddh-bench --pair models/prototype2-thermal.yaml models/bench/prototype2-isothermal.yaml
	$(BUILD)/ddh-bench models/prototype1.yaml
	$(BUILD)/ddh-bench models/prototype2-position.yaml 20
	$(BUILD)/ddh-bench --zones models/bench/zones-%d.yaml
	$(BUILD)/ddh-bench --zones models/bench/zones-bus-%d.yaml
	$(BUILD)/ddh-bench --zones models/bench/zones-position-%d.yaml 1e-6 3
	$(BUILD)/ddh-bench models/excavator-zonal.yaml 3
	$(BUILD)/ddh-bench models/excavator-ls.yaml 10
	$(BUILD)/ddh-bench --netlist
	$(BUILD)/ddh-bench --csv models/prototype2.yaml 1e-3
	$(BUILD)/ddh-bench --csv models/prototype2.yaml 1e-3 20 /dev/null
	$(BUILD)/ddh-bench-ctrl
	@rm -f $(BUILD)/bench-sweep-1.csv $(BUILD)/bench-sweep-2.csv
	$(BUILD)/ddh sweep models/prototype2.yaml --vary payload.mass=100kg:200kg:100 --jobs 1 --out $(BUILD)/bench-sweep-1.csv
	$(BUILD)/ddh sweep models/prototype2.yaml --vary payload.mass=100kg:200kg:100 --jobs 2 --out $(BUILD)/bench-sweep-2.csv
	@scripts/install-deps --python
	$(PYTHON) bench/bench_sweep.py $(BUILD)

clean:
	rm -rf $(BUILD) $(TESTBUILD) build-clang build-fuzz
