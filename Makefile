# The README's two commands, and nothing else:
#   make run    install missing Debian packages, build Release, run the dam break
#   make test   the same install and build, then the default test suite
# Extra targets: test-slow (validation tests labelled "slow"), asan (Debug + sanitizers),
# fuzz (both libFuzzer targets, FUZZ_SECONDS = 60 s each, clang, build-fuzz/): fuzz-scene
# (the scene loader), fuzz-checkpoint (the checkpoint reader).

BUILD ?= build
JOBS ?= $(shell nproc)
# make asan: Debug (assertions on) at -O1, the level AddressSanitizer's documentation advises for
# usable speed, with ASan and UBSan; the whole default unit suite (-LE slow) runs under them.
# UBSan stops at its first report (a test fails); the suppression files name third-party code
# only (tests/sanitizers/README.md). TIDE_SANITIZE=ON also defines TIDE_SANITIZED for the few
# tests that take a reduced size there (they assert the same properties).
SAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 \
          LSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/lsan.supp:print_suppressions=0 \
          UBSAN_OPTIONS=suppressions=$(CURDIR)/tests/sanitizers/ubsan.supp:halt_on_error=1:print_stacktrace=1
FUZZ_SECONDS ?= 60
PACKAGES = cmake g++ make pkg-config libeigen3-dev libtbb-dev libsuitesparse-dev \
           libyaml-cpp-dev libgtest-dev libbenchmark-dev \
           libpng-dev ffmpeg libglfw3-dev libimgui-dev libgl-dev libgl1-mesa-dri xvfb xauth \
           python3-matplotlib
# libpng-dev: rendered frames and plots (required). ffmpeg: `tide run --video` (optional at run
# time). libglfw3-dev, libimgui-dev, libgl-dev: the `tide view` window (built when present).
# libgl1-mesa-dri, xvfb, xauth: software OpenGL under a virtual X server for the viewer's test.
# python3-matplotlib (for /usr/bin/python3): the plots of `tide study` (apps/study_plots.py).

.PHONY: deps build run test test-slow asan fuzz fuzz-build fuzz-scene fuzz-checkpoint

deps:
	@missing=$$(for p in $(PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null \
	  | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

run: build
	$(BUILD)/bin/tide run configs/dam_break.yaml --force

test: build
	ctest --test-dir $(BUILD) -LE slow --output-on-failure -j$(JOBS)

test-slow: build
	ctest --test-dir $(BUILD) -L slow --output-on-failure -j$(JOBS)

asan: deps
	cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DTIDE_SANITIZE=ON -DTIDE_LTO=OFF \
	  "-DCMAKE_CXX_FLAGS_DEBUG=-g -O1"
	cmake --build build-asan -j$(JOBS)
	$(SAN_ENV) ctest --test-dir build-asan -LE slow --output-on-failure -j$(JOBS)

# Fuzzing: clang with libFuzzer, ASan and UBSan, in a build directory of its own.
FUZZ_BUILD ?= build-fuzz
FUZZ_PACKAGES = clang libclang-rt-14-dev

fuzz-build: deps
	@missing=$$(for p in $(FUZZ_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null \
	  | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	fi
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DTIDE_FUZZ=ON -DTIDE_BUILD_TESTS=OFF -DTIDE_VIEWER=OFF -DTIDE_LTO=OFF
	cmake --build $(FUZZ_BUILD) -j$(JOBS)

# The seed corpus is real checkpoints of every scene in configs/ (tests/fuzz/make_checkpoint_corpus.sh);
# new inputs go to $(FUZZ_BUILD)/corpus/checkpoint, crashes to $(FUZZ_BUILD)/crashes/.
fuzz-checkpoint: fuzz-build
	tests/fuzz/make_checkpoint_corpus.sh $(FUZZ_BUILD)/bin/tide $(FUZZ_BUILD)/corpus/checkpoint_seed
	mkdir -p $(FUZZ_BUILD)/corpus/checkpoint $(FUZZ_BUILD)/crashes
	$(FUZZ_BUILD)/fuzz/checkpoint_fuzzer -max_total_time=$(FUZZ_SECONDS) \
	  -artifact_prefix=$(FUZZ_BUILD)/crashes/checkpoint- \
	  $(FUZZ_BUILD)/corpus/checkpoint $(FUZZ_BUILD)/corpus/checkpoint_seed

# The scene loader's fuzzer: configs/ is the read-only seed corpus, new inputs go to
# $(FUZZ_BUILD)/corpus/scene. A crash leaves crash-<sha1> in the working directory: rerun it with
# $(FUZZ_BUILD)/fuzz/scene_fuzzer FILE.
fuzz-scene: fuzz-build
	mkdir -p $(FUZZ_BUILD)/corpus/scene
	$(FUZZ_BUILD)/fuzz/scene_fuzzer -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=4096 \
	  -dict=tests/fuzz/scene.dict $(FUZZ_BUILD)/corpus/scene configs

fuzz: fuzz-scene fuzz-checkpoint
