# make demo: install what is missing, build, run the main job.  make test: install, build, run the test suite.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: deps build test demo demo-depth train-depth sanitize fuzz bench accuracy regression clean

deps:
	./scripts/install-deps.sh

build: deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

demo: build
	BUILD=$(BUILD) ./scripts/demo.sh

# The second demo: colour frames -> the shipped depth network -> registration -> ground truth (about 15 min on 2 cores).
demo-depth: build
	BUILD=$(BUILD) ./scripts/demo-depth.sh

# Train the depth network from scratch, as the shipped one was (python/depth_net; about 80 min on 2 cores): the data
# recipe, a seeded training, the ONNX export and its scores on the held-out splits, in $(BUILD)/depth_net.
train-depth: build
	BUILD=$(BUILD) ./scripts/train-depth.sh

# The suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build folder.
sanitize: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DC3REG_SANITIZE=ON
	cmake --build build-asan -j $(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=0 ctest --output-on-failure -j $(JOBS)

# Every libFuzzer harness of tests/fuzz for FUZZ_SECONDS each (clang, ASan + UBSan, in $(BUILD)/fuzz); what they learn
# stays in $(BUILD)/fuzz/corpus, findings go to $(BUILD)/fuzz/findings/ and fail the target. The test suite runs each
# briefly (ctest -R fuzz).
FUZZ_SECONDS ?= 60
fuzz: deps
	JOBS=$(JOBS) ./scripts/fuzz.sh build $(BUILD)/fuzz
	./scripts/fuzz.sh run $(BUILD)/fuzz $(FUZZ_SECONDS)

bench: build
	./benchmarks/run.sh $(BUILD)

clean:
	rm -rf $(BUILD) build-asan demo-out

accuracy: build
	./benchmarks/accuracy.sh $(BUILD)

# The regression suite (12 min on 2 cores) against the baseline kept in the repo; fails on a regression.
regression: build
	./benchmarks/suite.sh $(BUILD) $(BUILD)/bench-results.json
	$(BUILD)/bin/c3reg bench compare benchmarks/baseline/full.json $(BUILD)/bench-results.json
