# gjpt: spectral, polarization-aware path tracer (generalized Jones calculus, OpenCL).
#
#   make            build build/render and build/gjm
#   make test       build and run the cmocka suite (kernels on PoCL's CPU device),
#                   host tests again under AddressSanitizer + UndefinedBehaviorSanitizer
#   make run        render the default scene (scenes/cornell_box) to out/
#   make bench      benchmarks (bench/), not part of the tests
#   make occupancy  static GPU registers/stack/occupancy of the stages (tools/occupancy.sh), and
#                   every kernel program compiled for sm_90, gfx90a, gfx1030 (tools/gpu_compile_check.sh)
#   make check-ub   the kernels under Oclgrind's memory, uninitialised-value and race checks
#   make install    PREFIX=/usr/local (DESTDIR honoured): bin/render, bin/gjm, share/gjpt (kernels,
#                   data), share/doc/gjpt, share/man/man1/render.1; `make uninstall` removes them
#
# Missing Debian packages are installed by tools/install_deps.sh (apt-get, as root).

BUILD    ?= build
CC       := cc
CXX      := c++
ROOT     := $(abspath .)

OPENEXR_CFLAGS := -I/usr/include/OpenEXR -I/usr/include/Imath
WARN     := -Wall -Wextra -Werror
DEFS     := -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -DCL_TARGET_OPENCL_VERSION=120 \
            -DGJPT_SOURCE_DIR=\"$(ROOT)\"
CFLAGS   ?= -O2 -g
CXXFLAGS ?= -O2 -g
# Includes: host headers by their path under host/ ("cl/runtime.h"), the kernel headers the
# host shares by their path from the root ("kernels/render/frame.h"); -Ikernels resolves the
# kernel headers' own includes (kernel-root paths, as the OpenCL program builder does).
INCLUDES := -Ihost -I. -Ikernels
ALL_CFLAGS   := -std=c11 $(WARN) $(DEFS) $(INCLUDES) $(OPENEXR_CFLAGS) $(CFLAGS)
ALL_CXXFLAGS := -std=c++17 $(WARN) $(DEFS) $(INCLUDES) $(CXXFLAGS)
LDLIBS   := -ltinygltf -lOpenEXRCore-3_1 -lcjson -lOpenCL -lstdc++ -lpthread -lm
SAN      := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
# ThreadSanitizer: the render built again with it (build/tsan/render) for tests/threads_test.sh,
# the film's, read-back's and devices' threads of a render.
TSAN     := -fsanitize=thread -fno-omit-frame-pointer
# Whether $(CC) links a ThreadSanitizer program (not every compiler and target has its runtime):
# without, test-build leaves build/tsan/render out and the test is skipped.
TSAN_OK  := $(shell echo 'int main(void){return 0;}' | $(CC) -fsanitize=thread -x c - -o /dev/null 2>/dev/null && echo 1)

# Host library: every host source except the programs' mains.
MAINS      := host/cli/main.c host/tools/gjm/main.c
HOST_C     := $(filter-out $(MAINS),$(shell find host -name '*.c' | sort))
HOST_CXX   := $(shell find host -name '*.cpp' | sort)
LIB_OBJ    := $(HOST_C:%.c=$(BUILD)/obj/%.o) $(HOST_CXX:%.cpp=$(BUILD)/obj/%.o)
SANLIB_OBJ := $(HOST_C:%.c=$(BUILD)/san/%.o) $(HOST_CXX:%.cpp=$(BUILD)/san/%.o)
TSANLIB_OBJ := $(HOST_C:%.c=$(BUILD)/tsan/%.o) $(HOST_CXX:%.cpp=$(BUILD)/tsan/%.o)

# Tests: test_host_*.c are pure host code (also run under the sanitizers);
# test_cl_*.c drive kernels on an OpenCL device (PoCL in CI).
TESTS_HOST := $(wildcard tests/test_host_*.c)
TESTS_CL   := $(wildcard tests/test_cl_*.c)
TEST_BINS  := $(TESTS_HOST:tests/%.c=$(BUILD)/tests/%) $(TESTS_CL:tests/%.c=$(BUILD)/tests/%)
SAN_BINS   := $(TESTS_HOST:tests/%.c=$(BUILD)/san/tests/%)
TEST_COMMON_C := $(wildcard tests/common/*.c)

BENCH_SRCS := $(wildcard bench/bench_*.c)
BENCH_BINS := $(BENCH_SRCS:bench/%.c=$(BUILD)/bench/%)

DEPS_OK := $(BUILD)/.deps-ok

.PHONY: all test test-build run bench clean deps occupancy check-ub fuzz fuzz-build install uninstall
# keep the objects of test and bench programs (make would delete them as intermediates)
.SECONDARY:
all: $(BUILD)/render $(BUILD)/gjm

deps: $(DEPS_OK)
$(DEPS_OK): tools/install_deps.sh
	@bash tools/install_deps.sh
	@mkdir -p $(@D) && touch $@

$(BUILD)/obj/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/obj/%.o: %.cpp | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CXX) $(ALL_CXXFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/san/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(SAN) -O1 -MMD -MP -c $< -o $@
$(BUILD)/san/%.o: %.cpp | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CXX) $(ALL_CXXFLAGS) $(SAN) -O1 -MMD -MP -c $< -o $@

$(BUILD)/tsan/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(TSAN) -O1 -MMD -MP -c $< -o $@
$(BUILD)/tsan/%.o: %.cpp | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CXX) $(ALL_CXXFLAGS) $(TSAN) -O1 -MMD -MP -c $< -o $@

$(BUILD)/libgjpt.a: $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^
$(BUILD)/libgjpt_san.a: $(SANLIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

# the generated sources are tables (no code to instrument): their plain objects
$(BUILD)/libgjpt_tsan.a: $(TSANLIB_OBJ) $(BUILD)/obj/gen/spectral/cie_tables.o $(BUILD)/obj/gen/scene/optics_schemas.o \
                         $(BUILD)/obj/gen/spectral/metal_tables.o
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/render: $(BUILD)/obj/host/cli/main.o $(BUILD)/libgjpt.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(BUILD)/tsan/render: $(BUILD)/tsan/host/cli/main.o $(BUILD)/libgjpt_tsan.a
	$(CC) $(CFLAGS) $(TSAN) $^ $(LDLIBS) -o $@
$(BUILD)/gjm: $(BUILD)/obj/host/tools/gjm/main.o $(BUILD)/libgjpt.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

TEST_COMMON_OBJ := $(TEST_COMMON_C:%.c=$(BUILD)/obj/%.o)
TEST_COMMON_SAN := $(TEST_COMMON_C:%.c=$(BUILD)/san/%.o)
$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_COMMON_OBJ) $(BUILD)/libgjpt.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -lcmocka -o $@
$(BUILD)/san/tests/%: $(BUILD)/san/tests/%.o $(TEST_COMMON_SAN) $(BUILD)/libgjpt_san.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(SAN) $^ $(LDLIBS) -lcmocka -o $@

$(BUILD)/bench/%: $(BUILD)/obj/bench/%.o $(BUILD)/libgjpt.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

test-build: all $(TEST_BINS) $(SAN_BINS) $(BUILD)/tools/exr_means $(BUILD)/tools/exr_diff $(if $(TSAN_OK),$(BUILD)/tsan/render)

# The suite: every test binary (the kernel tests on every OpenCL implementation found, with
# Intel's CPU runtime installed into .venv by tools/install_opencl_runtimes.sh; CI sets
# GJPT_REQUIRE_SECOND_OPENCL=1 so that a failed install fails), the cross-implementation
# renders, then the host tests under the sanitizers. An OCL_ICD_VENDORS of the caller's is kept.
OPENCL_VENDORS := $(BUILD)/opencl-vendors
# The client tests: real Python clients (tools/install_python_clients.sh puts them in .venv;
# CI sets GJPT_REQUIRE_CLIENTS=1 so that a failed install fails) reading gjpt's output.
CLIENT_TESTS := $(sort $(wildcard tests/clients/test_*.py))
# End-to-end shell tests (exit 77: skipped, with the reason printed); tests/install_test.sh: make
# install into a temporary prefix, the installed render with the source tree hidden;
# tests/threads_test.sh: the render's threads under ThreadSanitizer (build/tsan/render).
SHELL_TESTS := tests/slurm_test.sh tests/load_test.sh tests/install_test.sh tests/threads_test.sh
# Every EXR the suite writes is kept here (emptied first) for tests/clients/test_every_exr_opens.py.
TEST_EXR_DIR := $(BUILD)/test-exr
test: test-build
	@bash tools/install_opencl_runtimes.sh $(BUILD) || { [ "$${GJPT_REQUIRE_SECOND_OPENCL:-0}" != 1 ] && \
	    echo "make test: no second OpenCL implementation; the kernel tests run on the system's only" >&2; }
	@bash tools/install_python_clients.sh || { [ "$${GJPT_REQUIRE_CLIENTS:-0}" != 1 ] && \
	    echo "make test: no Python clients; the client tests are skipped" >&2; }
	@if [ -z "$${OCL_ICD_VENDORS:-}" ] && [ -e $(OPENCL_VENDORS)/intel-cpu.icd ]; then \
	    export OCL_ICD_VENDORS=$(ROOT)/$(OPENCL_VENDORS); fi; \
	if [ -z "$${GJPT_TEST_EXR_DIR:-}" ]; then export GJPT_TEST_EXR_DIR=$(ROOT)/$(TEST_EXR_DIR); \
	    rm -rf $(TEST_EXR_DIR) && mkdir -p $(TEST_EXR_DIR); fi; \
	RENDER=$(BUILD)/render EXR_MEANS=$(BUILD)/tools/exr_means EXR_DIFF=$(BUILD)/tools/exr_diff BUILD=$(BUILD) \
	    bash tests/run_tests.sh $(TEST_BINS) $(SAN_BINS) $(SHELL_TESTS) $(CLIENT_TESTS)

# Installing. The installed programs are an install build: the same objects, but settings.c
# compiled without the source tree's path, so that they find their kernels and data only in
# <their folder>/../share/gjpt (or where GJPT_* say; docs/cli.md) and work with the source tree
# gone. share/gjpt is laid out as the subset of the source tree the programs read (kernels/,
# data/, tests/kernels/gjm_eval.cl for gjm), so GJPT_SOURCE_DIR may name either.
PREFIX  ?= /usr/local
DESTDIR ?=
DEST    := $(DESTDIR)$(PREFIX)
INSTALL_BUILD   := $(BUILD)/install
INSTALL_KERNELS := $(sort $(shell find kernels -type f \( -name '*.h' -o -name '*.cl' \)) tests/kernels/gjm_eval.cl)
INSTALL_DOCS    := README.md docs/cli.md
$(INSTALL_BUILD)/obj/host/core/settings.o: host/core/settings.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(filter-out -DGJPT_SOURCE_DIR=%,$(ALL_CFLAGS)) -DGJPT_SOURCE_DIR=\"\" -MMD -MP -c $< -o $@
# The objects named before the library: its settings.o is never taken (every symbol it defines
# is already defined).
$(INSTALL_BUILD)/render: $(BUILD)/obj/host/cli/main.o $(INSTALL_BUILD)/obj/host/core/settings.o $(BUILD)/libgjpt.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(INSTALL_BUILD)/gjm: $(BUILD)/obj/host/tools/gjm/main.o $(INSTALL_BUILD)/obj/host/core/settings.o $(BUILD)/libgjpt.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(INSTALL_BUILD)/render.1: $(BUILD)/render tools/make_manpage.sh
	bash tools/make_manpage.sh $(BUILD)/render >$@.tmp && mv $@.tmp $@
install: $(INSTALL_BUILD)/render $(INSTALL_BUILD)/gjm $(INSTALL_BUILD)/render.1 $(RGB2SPEC)
	install -d $(DEST)/bin $(DEST)/share/gjpt/data $(DEST)/share/doc/gjpt $(DEST)/share/man/man1
	install -m 755 $(INSTALL_BUILD)/render $(INSTALL_BUILD)/gjm $(DEST)/bin/
	rm -rf $(DEST)/share/gjpt/kernels $(DEST)/share/gjpt/tests
	@echo "install the kernels into $(DEST)/share/gjpt"; for f in $(INSTALL_KERNELS); do install -D -m 644 $$f $(DEST)/share/gjpt/$$f || exit 1; done
	install -m 644 $(RGB2SPEC) $(DEST)/share/gjpt/data/
	install -m 644 $(INSTALL_DOCS) $(DEST)/share/doc/gjpt/
	install -m 644 $(INSTALL_BUILD)/render.1 $(DEST)/share/man/man1/
uninstall:
	rm -f $(DEST)/bin/render $(DEST)/bin/gjm $(DEST)/share/man/man1/render.1
	rm -rf $(DEST)/share/gjpt $(DEST)/share/doc/gjpt

run: all
	@mkdir -p out
	$(BUILD)/render scenes/cornell_box.gltf -o out/cornell_box.exr --png out/cornell_box.png

bench: all $(BENCH_BINS)
	@bash bench/run_all.sh

# Static GPU registers, stack and occupancy of the stages, without a GPU (tools/occupancy.sh:
# clang-15 with libclc-15 and rocm-device-libs, NVIDIA's ptxas from the PyPI wheel
# nvidia-cuda-nvcc-cu12 in .venv); the JSON in build/occupancy.json. Not part of the tests.
occupancy:
	@mkdir -p $(BUILD)
	@bash tools/occupancy.sh kernels $(BUILD)/occupancy.json

# The kernels under Oclgrind's out-of-bounds, uninitialised-value and data-race checks: every
# render stage on each scene at 8x8 pixels, 1 spp, 64 slots, and gjm eval's kernels
# (tools/check_ub.sh, ~1 min; Debian oclgrind).
check-ub: all
	@bash tools/check_ub.sh $(BUILD)

# Fuzzing (tests/fuzz/, docs/fuzzing.md): libFuzzer targets over the scene load path, the
# environment-map EXR reader and gjm eval's case files, the host library built again by clang-15
# with ASan + UBSan and the fuzzer's coverage. `make fuzz` runs each target for FUZZ_SECONDS
# (default 30) from the seed corpus (tools/fuzz_corpus.py) and fails on any crash, leak or UB
# report; FUZZ_TARGETS picks targets, FUZZ_ARGS adds libFuzzer options.
FUZZ_CC      := clang-15
FUZZ_CXX     := clang++-15
FUZZ_FLAGS   := -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
                -fno-sanitize-recover=all
FUZZ_TARGETS ?= fuzz_gltf fuzz_env_exr fuzz_gjm_cases
FUZZ_SECONDS ?= 30
FUZZ_LIB_OBJ := $(HOST_C:%.c=$(BUILD)/fuzz/%.o) $(HOST_CXX:%.cpp=$(BUILD)/fuzz/%.o) \
                $(BUILD)/fuzz/gen/spectral/cie_tables.o $(BUILD)/fuzz/gen/spectral/metal_tables.o \
                $(BUILD)/fuzz/gen/scene/optics_schemas.o $(BUILD)/fuzz/tests/fuzz/fuzz_file.o
$(BUILD)/fuzz/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 $(WARN) $(DEFS) $(INCLUDES) $(OPENEXR_CFLAGS) $(FUZZ_FLAGS) -MMD -MP -c $< -o $@
# The SAH BVH build has no branch on the input's bytes worth guiding the fuzzer; with the
# comparison tracing it took a minute on one 300 KB sample model: sanitizers only, -O2.
$(BUILD)/fuzz/host/geometry/bvh.o: host/geometry/bvh.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 $(WARN) $(DEFS) $(INCLUDES) -g -O2 -fsanitize=address,undefined -fno-sanitize-recover=all \
	    -MMD -MP -c $< -o $@
$(BUILD)/fuzz/%.o: %.cpp | $(DEPS_OK)
	@mkdir -p $(@D)
	$(FUZZ_CXX) -std=c++17 $(WARN) $(DEFS) $(INCLUDES) $(FUZZ_FLAGS) -MMD -MP -c $< -o $@
$(BUILD)/fuzz/gen/%.o: $(BUILD)/gen/%.c
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=c11 $(WARN) $(DEFS) $(INCLUDES) $(FUZZ_FLAGS) -c $< -o $@
$(BUILD)/fuzz/bin/%: $(BUILD)/fuzz/tests/fuzz/%.o $(FUZZ_LIB_OBJ)
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer $^ $(LDLIBS) -o $@
fuzz-build: $(FUZZ_TARGETS:%=$(BUILD)/fuzz/bin/%) $(BUILD)/render $(RGB2SPEC)
fuzz: fuzz-build
	@python3 tools/fuzz_corpus.py $(BUILD)/fuzz/seeds $(BUILD)/render ../shared/scenes-external
	@bash tools/run_fuzz.sh $(BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# The CIE tables (host/spectral/spectrum.h) made from data/cie by tools/gen_cie_tables.py
# (python3; ~12 s: it also chooses the wavelength-sampling mixture's weights).
CIE_TABLES_C := $(BUILD)/gen/spectral/cie_tables.c
$(CIE_TABLES_C): tools/gen_cie_tables.py $(wildcard data/cie/*.csv) | $(DEPS_OK)
	@mkdir -p $(@D)
	python3 tools/gen_cie_tables.py data/cie >$@.tmp && mv $@.tmp $@
$(BUILD)/libgjpt.a: $(BUILD)/obj/gen/spectral/cie_tables.o
$(BUILD)/libgjpt_san.a: $(BUILD)/san/gen/spectral/cie_tables.o

# RGB -> spectrum uplift table (Jakob & Hanika 2019), made by the project's own
# optimiser (tools/rgb2spec_opt.c, ~10 s on 2 cores); read at run time by
# host/spectral/spectrum.c from <source dir>/data/rgb2spec_srgb.bin.
RGB2SPEC := data/rgb2spec_srgb.bin
$(BUILD)/tools/rgb2spec_opt: tools/rgb2spec_opt.c $(CIE_TABLES_C) host/spectral/spectrum.h | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) tools/rgb2spec_opt.c $(CIE_TABLES_C) -lm -lpthread -o $@
$(RGB2SPEC): $(BUILD)/tools/rgb2spec_opt
	@mkdir -p $(@D)
	$(BUILD)/tools/rgb2spec_opt $@ 64 2
all: $(RGB2SPEC)
test-build: $(RGB2SPEC)
$(BUILD)/tests/test_host_spectrum $(BUILD)/san/tests/test_host_spectrum: | $(RGB2SPEC)


# The glTF base's coat-albedo table (kernels/materials/coat_albedo_table.h, committed: it changes
# only with the coat's GGX model) made by tools/gen_coat_albedo.c (~7 s): `make coat-albedo-table`.
.PHONY: coat-albedo-table
coat-albedo-table:
	@mkdir -p $(BUILD)/tools
	$(CC) -std=c11 $(WARN) -D_DEFAULT_SOURCE -O2 tools/gen_coat_albedo.c -lm -o $(BUILD)/tools/gen_coat_albedo
	$(BUILD)/tools/gen_coat_albedo >kernels/materials/coat_albedo_table.h.tmp
	mv kernels/materials/coat_albedo_table.h.tmp kernels/materials/coat_albedo_table.h

# The rough glass albedo table of a volume's interface (kernels/materials/glass_albedo_table.h, committed)
# made by tools/gen_glass_albedo.c (~10 s): `make glass-albedo-table`.
.PHONY: glass-albedo-table
glass-albedo-table:
	@mkdir -p $(BUILD)/tools
	$(CC) -std=c11 $(WARN) -D_DEFAULT_SOURCE -O2 tools/gen_glass_albedo.c -lm -o $(BUILD)/tools/gen_glass_albedo
	$(BUILD)/tools/gen_glass_albedo >kernels/materials/glass_albedo_table.h.tmp
	mv kernels/materials/glass_albedo_table.h.tmp kernels/materials/glass_albedo_table.h

# The KHR_materials_sheen albedo table (kernels/materials/sheen_albedo_table.h, committed) made by
# tools/gen_sheen_albedo.c: `make sheen-albedo-table`.
.PHONY: sheen-albedo-table
sheen-albedo-table:
	@mkdir -p $(BUILD)/tools
	$(CC) -std=c11 $(WARN) -D_DEFAULT_SOURCE -O2 tools/gen_sheen_albedo.c -lm -o $(BUILD)/tools/gen_sheen_albedo
	$(BUILD)/tools/gen_sheen_albedo >kernels/materials/sheen_albedo_table.h.tmp
	mv kernels/materials/sheen_albedo_table.h.tmp kernels/materials/sheen_albedo_table.h

# tools/exr_diff: compares two EXR files value by value (tools/check_images.sh);
# tools/exr_means: their channel means within the noise (tests/cross_implementation.sh).
$(BUILD)/tools/exr_diff: $(BUILD)/obj/tools/exr_diff.o $(BUILD)/libgjpt.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(BUILD)/tools/exr_means: $(BUILD)/obj/tools/exr_means.o $(BUILD)/libgjpt.a
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@

# The project's extension schemas (docs/extensions/*.schema.json) embedded in the library as C
# strings, so that the renderer checks extension objects against them on load wherever it is
# installed (host/scene/optics_schema.h). Each line escaped by sed; no generator to build.
OPTICS_SCHEMAS   := $(sort $(wildcard docs/extensions/*.schema.json))
OPTICS_SCHEMAS_C := $(BUILD)/gen/scene/optics_schemas.c
$(OPTICS_SCHEMAS_C): $(OPTICS_SCHEMAS)
	@mkdir -p $(@D)
	@{ echo '/* Made by the Makefile from docs/extensions/<name>.schema.json: do not edit. */'; \
	  echo '#include "scene/optics_schema.h"'; echo 'const gj_embedded_schema gj_optics_schemas[] = {'; \
	  for f in $(OPTICS_SCHEMAS); do \
	    echo "{\"$$(basename $$f .schema.json)\","; sed -e 's/[\\"?]/\\&/g' -e 's/^/ "/' -e 's/$$/\\n"/' $$f; echo '},'; \
	  done; \
	  echo '};'; echo 'const size_t gj_optics_schema_count = $(words $(OPTICS_SCHEMAS));'; } >$@.tmp && mv $@.tmp $@
$(BUILD)/obj/gen/%.o: $(BUILD)/gen/%.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/san/gen/%.o: $(BUILD)/gen/%.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(SAN) -O1 -MMD -MP -c $< -o $@
$(BUILD)/libgjpt.a: $(BUILD)/obj/gen/scene/optics_schemas.o
$(BUILD)/libgjpt_san.a: $(BUILD)/san/gen/scene/optics_schemas.o

# The metal n, k tables (host/spectral/metals.h) made from data/ior/*.csv and data/ior/metals.tsv
# (the metals, their names and sources) by tools/gen_metal_tables.awk.
METAL_TABLES_C := $(BUILD)/gen/spectral/metal_tables.c
$(METAL_TABLES_C): tools/gen_metal_tables.awk data/ior/metals.tsv $(wildcard data/ior/*.csv)
	@mkdir -p $(@D)
	awk -v dir=data/ior -f tools/gen_metal_tables.awk data/ior/metals.tsv >$@.tmp && mv $@.tmp $@
$(BUILD)/libgjpt.a: $(BUILD)/obj/gen/spectral/metal_tables.o
$(BUILD)/libgjpt_san.a: $(BUILD)/san/gen/spectral/metal_tables.o
