# sgi - shape compression with spherical geometry images.
# `make help` lists the targets.

PREFIX ?= /usr/local
BUILD  ?= build
OBJ    := $(BUILD)/obj
LIB    := $(BUILD)/lib
BIN    := $(BUILD)/bin

# The user's tools and flags are honoured: CC, CXX, AR, CFLAGS, CXXFLAGS,
# CPPFLAGS, LDFLAGS (CFLAGS and CXXFLAGS hold the optimization; the
# language standard, warnings and include paths are the project's).
# -O3 for C: the encoder takes an eighth less time than at -O2 (bunny00 at
# 3 KB), the same streams (no flag here changes floating-point results).
CFLAGS   ?= -O3
CXXFLAGS ?= -O2
CLANG    ?= clang
PKG_CONFIG ?= pkg-config
WARN    := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wno-unused-parameter
SAN     ?=
LDLIBS_HOST := -lOpenMeshTools -lOpenMeshCore -lpng -lstdc++ -lm -lpthread

# What each part may include (docs/DESIGN.md has the map; tests/check_layers.sh
# refuses an include that crosses it):
#   decoder, firmware: include/ and their own folders only
#   encoder: include/, decoder/shared/ (what both sides share), its own folders
#   host library: include/, the encoder's API and mesh layer, itself
#   tools and tests: everything they need
INC_DEC  := -Iinclude
INC_ENC  := -Iinclude -Idecoder/shared -Iencoder -Iencoder/mesh -Iencoder/param -Iencoder/remesh
INC_HOST := -Iinclude -Ihost -Iencoder -Iencoder/mesh -Iencoder/param -Iencoder/remesh
INC_FW   := -Iinclude -Ifirmware_demo
INC_TOOL := $(INC_HOST) -Idecoder/shared -Itools/flash -Itools/usb_emu -Ifirmware_demo
INC_TEST := $(INC_TOOL) -I. -Idecoder/shared
HOST_STD := -std=c11 -D_POSIX_C_SOURCE=200809L

# ---- Debian packages the build and the tests need ------------------------
DEB_BUILD := build-essential pkg-config libopenmesh-dev libpng-dev libusb-1.0-0-dev \
             libumockdev-dev umockdev
DEB_TEST  := libcmocka-dev clang libclang-rt-14-dev gcc-arm-none-eabi libnewlib-arm-none-eabi \
             qemu-system-arm lld nodejs chromium fonts-liberation
DEB_BENCH := draco gnuplot-nox time meshlab xvfb xauth
DEB_ALL   := $(DEB_BUILD) $(DEB_TEST)

# ---- what this machine can build --------------------------------------------
# The decoder library needs a C compiler only; the tools need OpenMesh and
# libpng (and a C++ compiler), sgi-flash libusb, sgi-usb-emu umockdev.
# `make` builds what it can and names the packages of what it cannot.
have_pc = $(shell $(PKG_CONFIG) --exists $(1) 2>/dev/null && echo y)
HAVE_TOOLS := $(and $(call have_pc,openmesh),$(call have_pc,libpng),$(shell command -v $(CXX)))
HAVE_USB   := $(and $(HAVE_TOOLS),$(call have_pc,libusb-1.0))
HAVE_EMU   := $(and $(HAVE_TOOLS),$(call have_pc,umockdev-1.0))

DEC_SRC := $(wildcard decoder/*.c decoder/shared/*.c)
ENC_SRC := $(wildcard encoder/*.c encoder/param/*.c encoder/remesh/*.c)
MESH_SRC := $(wildcard encoder/mesh/*.cc)
HOST_SRC := $(wildcard host/*.c)
FW_SRC := $(filter-out firmware_demo/board_host.c,$(wildcard firmware_demo/*.c))
FW_HOST_SRC := $(FW_SRC) firmware_demo/board_host.c
DEC_OBJ := $(DEC_SRC:%.c=$(OBJ)/%.o)
ENC_OBJ := $(ENC_SRC:%.c=$(OBJ)/%.o) $(MESH_SRC:%.cc=$(OBJ)/%.o)
HOST_OBJ := $(HOST_SRC:%.c=$(OBJ)/%.o)
FW_OBJ := $(FW_HOST_SRC:%.c=$(OBJ)/%.o)

MESH_TOOLS := sgi-encode sgi-decode sgi-info sgi-shape sgi-creature sgi-compare sgi-metric sgi-decimate sgi-render sgi-view
TOOLS := $(MESH_TOOLS) sgi-flash sgi-usb-emu
TESTS := test_rc test_wavelet test_decoder test_parts test_codec test_mesh test_mesh_input test_param test_firmware test_metric test_cli test_creature

BUILT := $(LIB)/libsgidec.a \
         $(if $(HAVE_TOOLS),$(addprefix $(BIN)/,$(MESH_TOOLS))) \
         $(if $(HAVE_USB),$(BIN)/sgi-flash) $(if $(HAVE_EMU),$(BIN)/sgi-usb-emu)
NOT_BUILT := $(if $(HAVE_TOOLS),,"the tools (sgi-encode, sgi-decode, sgi-info, ...): libopenmesh-dev libpng-dev g++") \
             $(if $(HAVE_USB),,"sgi-flash: libusb-1.0-0-dev and the tools' packages") \
             $(if $(HAVE_EMU),,"sgi-usb-emu: libumockdev-dev umockdev and the tools' packages")

# keep the objects the pattern rules chain through
.SECONDARY:

.PHONY: all lib deps deps-bench demo device-demo test test-suites usb-test qemu-test check sanitize fuzz \
        fuzz-replay test-binaries arm bench bench-limbs bench-holes bench-scale bench-prefix creatures install clean help meshes mutate mutate-gen \
        demo-run layers need-check need-arm need-qemu need-fuzz need-bench web web-test need-web need-node \
        web-three view need-npm need-browser bench-web
all: $(BUILT)
	@for s in $(NOT_BUILT); do echo "make: not built, for want of packages (make deps): $$s" >&2; done
lib: $(LIB)/libsgidec.a

help:
	@echo "make           build what this machine can: libsgidec.a, and the tools when their packages are here"
	@echo "make lib       the decoder library alone (a C compiler is all it needs)"
	@echo "make install   PREFIX=/usr/local DESTDIR=: what was built, the headers, libsgidec.a, sgidec.pc"
	@echo "make deps      install the Debian packages the build and tests need (as root)"
	@echo "make demo      the main job: encode a default shape, decode it, report size and quality"
	@echo "make device-demo  the same stream flashed to the emulated USB device and decoded there"
	@echo "make test      install what the tests need and run every test (the suites below)"
	@echo "  make layers     no include crosses a layer (docs/DESIGN.md)"
	@echo "  make check      unit, codec, mesh and CLI tests, pinned decodes, generated tables, install"
	@echo "  make usb-test   sgi-flash against the emulated USB device (USB_MODES=host qemu)"
	@echo "  make sanitize   check and usb-test again under ASan and UBSan (build/asan)"
	@echo "  make arm        the decoder built for a Cortex-M4: no allocator, floats or libm; its size"
	@echo "  make qemu-test  the firmware and the decoder tests on an emulated Cortex-M4"
	@echo "  make web-test   the WebAssembly decoder under Node (bit for bit the native one's), the viewer in Chromium"
	@echo "  make fuzz-replay  both fuzz corpora replayed, then a short fuzz run of each"
	@echo "make web       the decoder for WebAssembly, its JavaScript modules and the viewer, in build/web/"
	@echo "make web-three the same with three.js beside the viewer (npm), for sgi-view"
	@echo "make view      the demo's bunny in the viewer: one page (sgi-view), opened from the disk"
	@echo "make fuzz      fuzz the decoder and the firmware (FUZZ_SECONDS=60)"
	@echo "make mutate    plant each bug of tests/mutations.txt and check a test catches it"
	@echo "make mutate-gen  the same for mutants a program writes (MUTGEN_SEED=1), docs/TESTING.md"
	@echo "make bench     benchmarks (BENCHMARKS.md; make deps-bench installs the peer's packages)"
	@echo "make bench-web the WebAssembly decoder in Node and Chromium against the native build"
	@echo "make bench-limbs  sgi against the peer on shapes with long limbs"
	@echo "make bench-holes  shapes with holes and of several parts: what sgi takes, their decodes, the peer"
	@echo "make bench-scale  the encoder's time and memory from 75K to 2.4M faces"
	@echo "make bench-prefix a viewer's cuts of a 12 KB stream against files of their sizes"
	@echo "make creatures the limbed test shapes (sgi-creature) into meshes/"
	@echo "make meshes    fetch the test meshes (Debian libcgal-demo) into meshes/"
	@echo "make clean     remove build/"

# Installs only what is missing; quiet when everything is there.
deps:
	@sh tools/debs.sh install $(DEB_ALL)
	@command -v npm >/dev/null || sh tools/debs.sh install npm
deps-bench: deps
	@sh tools/debs.sh install $(DEB_BENCH)
# the targets that need packages say which when one is missing
need-check:
	@sh tools/debs.sh need "make check" $(DEB_BUILD) libcmocka-dev
need-arm:
	@sh tools/debs.sh need "the Cortex-M4 build" gcc-arm-none-eabi libnewlib-arm-none-eabi
need-qemu: need-arm
	@sh tools/debs.sh need "make qemu-test" qemu-system-arm
need-fuzz:
	@sh tools/debs.sh need "the fuzzers" clang libclang-rt-14-dev
need-web:
	@sh tools/debs.sh need "the WebAssembly build" clang lld
need-node: need-web
	@sh tools/debs.sh need "make web-test" nodejs
need-npm: need-node
	@command -v npm >/dev/null || sh tools/debs.sh need "three.js and puppeteer-core" npm
need-browser: need-node
	@sh tools/debs.sh need "the browser tests" chromium fonts-liberation
need-bench:
	@sh tools/debs.sh need "make bench" $(DEB_BENCH)

# One compile rule for C and one for C++; each part brings its own flags
# (its include path above), and -MMD -MP lists the headers each object
# includes, so that touching a header rebuilds only what includes it.
$(OBJ)/decoder/%.o: PART_FLAGS = -std=c99 -Wpedantic $(INC_DEC)
$(OBJ)/encoder/%.o: PART_FLAGS = $(HOST_STD) $(INC_ENC)
$(OBJ)/host/%.o: PART_FLAGS = $(HOST_STD) $(INC_HOST)
$(OBJ)/firmware_demo/%.o: PART_FLAGS = $(HOST_STD) $(INC_FW)
$(OBJ)/tools/%.o: PART_FLAGS = $(HOST_STD) $(INC_TOOL) $(TOOL_CFLAGS)
$(OBJ)/tests/%.o: PART_FLAGS = $(HOST_STD) $(INC_TEST)
$(OBJ)/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(PART_FLAGS) $(WARN) $(CPPFLAGS) $(CFLAGS) $(SAN) -MMD -MP -c $< -o $@
# the mesh layer without assertions: in OpenMesh's headers each property
# access asserts a comparison of type names (encoder/mesh/pm.cc)
$(OBJ)/%.o: %.cc
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -DNDEBUG -Wall -Wextra -Wno-maybe-uninitialized -Iencoder/mesh $(CPPFLAGS) $(CXXFLAGS) \
	  $(SAN) -MMD -MP -c $< -o $@
-include $(wildcard $(OBJ)/*/*.d $(OBJ)/*/*/*.d $(OBJ)/*/*/*/*.d)

$(LIB)/libsgidec.a: $(DEC_OBJ)
$(LIB)/libsgienc.a: $(ENC_OBJ)
$(LIB)/libsgihost.a: $(HOST_OBJ)
# the firmware core built for the host: the USB emulator's device and its tests
$(LIB)/libsgifw.a: $(FW_OBJ)
$(LIB)/%.a:
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

HOST_LIBS := $(LIB)/libsgihost.a $(LIB)/libsgienc.a $(LIB)/libsgidec.a
# a program: its objects, the libraries, then EXTRA_LIBS and the host's
LINK = $(CC) $(LDFLAGS) $(SAN) $(filter %.o,$^) $(filter %.a,$^) $(EXTRA_LIBS) $(LDLIBS_HOST) -o $@

$(BIN)/sgi-%: $(OBJ)/tools/sgi_%.o $(HOST_LIBS)
	@mkdir -p $(@D)
	$(LINK)
# the program that computed include/sgi_step_table*.inc (run_tests.sh checks
# that it still computes them), and the decoder's benchmark
$(BIN)/gen_step_table $(BIN)/bench_decode: $(BIN)/%: $(OBJ)/tools/%.o $(HOST_LIBS)
	@mkdir -p $(@D)
	$(LINK)

# The device path: the libusb flashing tool and the umockdev USB device
# emulator, each in its folder.  pkg-config runs when the recipe does.
FLASH_OBJ := $(patsubst %.c,$(OBJ)/%.o,$(wildcard tools/flash/*.c))
EMU_OBJ   := $(patsubst %.c,$(OBJ)/%.o,$(wildcard tools/usb_emu/*.c))
$(FLASH_OBJ): TOOL_CFLAGS = $(shell $(PKG_CONFIG) --cflags libusb-1.0)
$(EMU_OBJ): TOOL_CFLAGS = $(shell $(PKG_CONFIG) --cflags umockdev-1.0)
$(BIN)/sgi-flash: EXTRA_LIBS = $(shell $(PKG_CONFIG) --libs libusb-1.0)
$(BIN)/sgi-usb-emu: EXTRA_LIBS = $(shell $(PKG_CONFIG) --libs umockdev-1.0) -lpthread
$(BIN)/sgi-flash: $(FLASH_OBJ) $(HOST_LIBS)
	@mkdir -p $(@D)
	$(LINK)
$(BIN)/sgi-usb-emu: $(EMU_OBJ) $(LIB)/libsgifw.a $(HOST_LIBS)
	@mkdir -p $(@D)
	$(LINK)

# ---- tests ----------------------------------------------------------------
$(BIN)/tests/%: EXTRA_LIBS = -lcmocka
$(BIN)/tests/%: $(OBJ)/tests/%.o $(OBJ)/tests/helpers.o $(LIB)/libsgifw.a $(HOST_LIBS)
	@mkdir -p $(@D)
	$(LINK)

check: need-check $(addprefix $(BIN)/tests/,$(TESTS)) $(addprefix $(BIN)/,$(TOOLS)) $(BIN)/gen_step_table | meshes
	@BIN=$(BIN) sh tests/run_tests.sh $(TESTS)

# The whole suite again under AddressSanitizer and UBSan, in its own tree,
# at -O2: a third less time than -O1 for the encodes (SANITIZED leaves a few
# checks of the encoder's choices to the default tree, tests/cli_tests.sh).
# (umockdev's preload library comes before the ASan runtime in the USB tests.)
sanitize: need-check
	@SKIP_INSTALL_TEST=1 SANITIZED=1 ASAN_OPTIONS=verify_asan_link_order=0 \
	  $(MAKE) --no-print-directory $(SAN_BUILD) USB_MODES=host check usb-test

# The decoder must build for a Cortex-M4 without allocator, floats or libm.
arm: need-arm
	@sh tests/check_arm.sh

FUZZ_SECONDS ?= 60
FUZZ_BIN := $(BUILD)/fuzz/fuzz_decoder
# without libFuzzer's comparison tracing: the bit-plane scan compares in its
# inner loop, and the tracing cost 80% of the time (5x the executions a
# second and more coverage in the same minute, README's fuzzing section)
$(FUZZ_BIN): tests/fuzz/fuzz_decoder.c $(DEC_SRC) $(wildcard include/*.h decoder/*.h decoder/shared/*.h) | need-fuzz
	@mkdir -p $(dir $@)
	$(CLANG) -g -O1 -std=c99 $(INC_DEC) -fsanitize=fuzzer,address,undefined \
	  -fno-sanitize-coverage=trace-cmp -fno-sanitize-recover=undefined $< $(DEC_SRC) -o $@
# The firmware's command handler: what a USB host sends is untrusted too.
FUZZ_FW_BIN := $(BUILD)/fuzz/fuzz_firmware
$(FUZZ_FW_BIN): tests/fuzz/fuzz_firmware.c $(FW_SRC) $(DEC_SRC) $(wildcard include/*.h decoder/*.h firmware_demo/*.h) | need-fuzz
	@mkdir -p $(dir $@)
	$(CLANG) -g -O1 -std=c99 $(INC_DEC) -Ifirmware_demo -fsanitize=fuzzer,address,undefined \
	  -fno-sanitize-recover=undefined $< $(FW_SRC) $(DEC_SRC) -o $@
fuzz: $(FUZZ_BIN) $(FUZZ_FW_BIN)
	@mkdir -p $(BUILD)/fuzz/corpus $(BUILD)/fuzz/corpus_fw
	$(FUZZ_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=4096 $(BUILD)/fuzz/corpus tests/fuzz/corpus
	$(FUZZ_FW_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=8192 $(BUILD)/fuzz/corpus_fw tests/fuzz/corpus_fw
# Replay the checked-in corpora, then fuzz briefly (bounded).
fuzz-replay: $(FUZZ_BIN) $(FUZZ_FW_BIN)
	$(FUZZ_BIN) -runs=0 tests/fuzz/corpus tests/fuzz/found
	$(FUZZ_FW_BIN) -runs=0 tests/fuzz/corpus_fw tests/fuzz/found_fw
	@mkdir -p $(BUILD)/fuzz/corpus $(BUILD)/fuzz/corpus_fw
	$(FUZZ_BIN) -max_total_time=20 -max_len=4096 -timeout=10 $(BUILD)/fuzz/corpus tests/fuzz/corpus
	$(FUZZ_FW_BIN) -max_total_time=15 -max_len=8192 -timeout=10 $(BUILD)/fuzz/corpus_fw tests/fuzz/corpus_fw

# The decoder in a web browser: its C source, unmodified, built for
# WebAssembly with clang alone (it calls no C library function; with
# SIMD128, for which its lifting has a path as for AVX2 on the host), beside
# web/sgi_web.c (its structs' layout for JavaScript) and the ES module that
# calls it on memory it lends (web/sgi.mjs).
WEB := $(BUILD)/web
WASM_EXPORTS := sgi_decoder_init sgi_decoder_feed sgi_decoder_feed_part sgi_decoder_finish \
                sgi_decoder_info sgi_read_header sgi_read_layer sgi_level_grid sgi_status_str sgi_image_checksum \
                sgi_web_layout sgi_web_positions sgi_web_triangles sgi_web_normals __heap_base
$(WEB)/sgi.wasm: $(DEC_SRC) web/sgi_web.c $(wildcard include/*.h include/*.inc decoder/*.h decoder/shared/*.h) | need-web
	@mkdir -p $(@D)
	$(CLANG) --target=wasm32 -O2 -std=c99 -ffreestanding -nostdlib -mbulk-memory -msimd128 $(WARN) $(INC_DEC) \
	  -Wl,--no-entry $(WASM_EXPORTS:%=-Wl,--export=%) $(DEC_SRC) web/sgi_web.c -o $@
WEB_FILES := sgi.mjs SGILoader.mjs viewer.html
$(WEB)/%: web/%
	@mkdir -p $(@D)
	cp $< $@
web: $(WEB)/sgi.wasm $(addprefix $(WEB)/,$(WEB_FILES))

# three.js and puppeteer-core from npm, at the versions of the lock file;
# three.js is laid out beside the viewer as its import map expects
NODE_MODULES := tests/web/node_modules/.package-lock.json
$(NODE_MODULES): tests/web/package.json tests/web/package-lock.json | need-npm
	cd tests/web && npm ci --no-audit --no-fund --loglevel=error
THREE := tests/web/node_modules/three
$(WEB)/three/three.module.js: $(NODE_MODULES)
	@mkdir -p $(WEB)/three/addons/controls
	cp $(THREE)/build/three.module.min.js $@
	cp $(THREE)/examples/jsm/controls/OrbitControls.js $(WEB)/three/addons/controls/
web-three: web $(WEB)/three/three.module.js

# the WebAssembly decoder under Node against the native one, then the
# viewer in headless Chromium
web-test: web-three need-browser $(addprefix $(BIN)/,sgi-decode sgi-render sgi-view)
	@sh tests/web_tests.sh $(WEB) $(BIN)

# the demo's bunny in the viewer: one page, opened from the disk
view: web-three $(BIN)/sgi-view
	@test -f $(DEMO).sgi || $(MAKE) --no-print-directory demo-run
	$(BIN)/sgi-view $(DEMO).sgi -o $(DEMO).html
	@if command -v xdg-open >/dev/null && [ -n "$${DISPLAY:-}$${WAYLAND_DISPLAY:-}" ]; then \
	  xdg-open $(DEMO).html; else echo "open file://$(abspath $(DEMO).html) in a browser"; fi

# sgi-flash against the umockdev USB device emulator: flashing, decoding, faults.
# both modes: the host build of the firmware behind the emulator, and the
# Cortex-M4 image in QEMU behind it (the sanitizer tree runs the first)
USB_MODES ?= host qemu
usb-test: need-check $(addprefix $(BIN)/,sgi-flash sgi-usb-emu sgi-encode sgi-decode sgi-info sgi-metric)
	@for m in $(USB_MODES); do USB_MODE=$$m sh tests/usb_tests.sh $(BIN) || exit 1; done

# The firmware on an emulated Cortex-M4, against the host decoder.
qemu-test: need-qemu $(addprefix $(BIN)/,$(TOOLS))
	@sh tests/qemu_tests.sh $(BIN)

# No include may cross the layers of docs/DESIGN.md.
layers:
	@sh tests/check_layers.sh

# the packages first, then the suites in a make that sees them
# make test builds the two trees first with both cores (the suites then
# run one at a time, as their timings and emulators want)
SAN_BUILD := BUILD=build/asan CFLAGS="-O2 -g" CXXFLAGS="-O2 -g" \
             SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
test-binaries: need-check $(addprefix $(BIN)/tests/,$(TESTS)) $(addprefix $(BIN)/,$(TOOLS)) $(BIN)/gen_step_table
test: deps
	@$(MAKE) --no-print-directory -j2 test-binaries
	@$(MAKE) --no-print-directory -j2 $(SAN_BUILD) test-binaries
	@$(MAKE) --no-print-directory test-suites
test-suites: layers check usb-test sanitize arm qemu-test web-test fuzz-replay
	@echo "make test: all suites passed"

# Plant every mutation of tests/mutations.txt in a scratch copy, one at a
# time, and fail if a suite does not catch one (not part of make test).
mutate: need-check $(addprefix $(BIN)/,$(TOOLS)) | meshes
	@sh tools/mutate.sh

# Mutants written by a program (tools/mutgen.pl: every source file of every
# part, sampled with the seed), each run against the suites of its part;
# fails on a survivor that tests/mutgen_triage.txt does not explain as an
# equivalent mutant (docs/TESTING.md has the last run's table).
MUTGEN_SEED ?= 1
mutate-gen: need-check $(addprefix $(BIN)/,$(TOOLS)) | meshes
	@mkdir -p $(BUILD)/mutgen
	@perl tools/mutgen.pl --seed $(MUTGEN_SEED) >$(BUILD)/mutgen/mutants.txt
	@MUTATE_LIST=$(BUILD)/mutgen/mutants.txt MUTATE_OUT=$(BUILD)/mutgen/run MUTATE_TIMEOUT=240 \
	  MUTATE_TRIAGE=tests/mutgen_triage.txt sh tools/mutate.sh

# ---- the main job -----------------------------------------------------------
# Encode the CGAL bunny into 3,000 bytes, decode it, report size and quality.
DEMO_MESH  ?= bunny00
DEMO_BYTES ?= 3000
DEMO := $(BUILD)/demo/$(DEMO_MESH)
# (it installs what it needs first, then runs in a make that sees it)
demo: deps
	@$(MAKE) --no-print-directory demo-run
demo-run: $(addprefix $(BIN)/,sgi-encode sgi-decode sgi-metric) | meshes
	@mkdir -p $(BUILD)/demo
	$(BIN)/sgi-encode meshes/$(DEMO_MESH).off -o $(DEMO).sgi --bytes $(DEMO_BYTES) --write-png $(DEMO).png
	$(BIN)/sgi-decode $(DEMO).sgi -o $(DEMO).ply
	@echo "$(DEMO).sgi: $$(wc -c < $(DEMO).sgi) bytes (budget $(DEMO_BYTES));" \
	  "$$($(BIN)/sgi-metric meshes/$(DEMO_MESH).off $(DEMO).ply)"

# The demo's stream through the device path, without hardware: flashed
# with sgi-flash to the emulated device (1 MiB of RAM: it decodes 257x257),
# decoded there, read back and measured against the mesh.
# the shipped firmware image with 1 MiB of RAM, for QEMU
FW_ELF := $(BUILD)/arm/fw-1048576.elf
$(FW_ELF): $(DEC_SRC) $(FW_SRC) $(wildcard include/*.h decoder/*.h firmware_demo/*.h firmware_demo/qemu/*) | need-arm
	@sh firmware_demo/qemu/arm_build.sh 1048576 $@

# the device is the Cortex-M4 image in QEMU when it builds and QEMU is
# there, else the host build of the firmware
device-demo: demo $(addprefix $(BIN)/,sgi-flash sgi-usb-emu)
	@rm -f $(DEMO)-flash.bin
	@if $(MAKE) --no-print-directory $(FW_ELF) && command -v qemu-system-arm >/dev/null; then \
	  dev="--qemu $(FW_ELF)"; echo "device: the Cortex-M4 firmware image in QEMU"; else \
	  dev="--ram 1048576"; echo "device: the host build of the firmware"; fi; \
	$(BIN)/sgi-usb-emu --flash $(DEMO)-flash.bin $$dev -- \
	  sh -c '$(BIN)/sgi-flash write $(DEMO).sgi && $(BIN)/sgi-flash decode -o $(DEMO)-device.ply'
	@echo "decoded on the device: $$($(BIN)/sgi-metric meshes/$(DEMO_MESH).off $(DEMO)-device.ply)"

# ---- benchmarks -------------------------------------------------------------
# the dense closed genus-0 meshes of the CGAL set (10K vertices and more),
# then two smaller ones
BENCH_MESHES ?= bunny00 armadillo diplodocus man fandisk_large bear bear_bis camel fandisk cow
bench: need-bench need-browser $(addprefix $(BIN)/,$(TOOLS)) $(BIN)/bench_decode web-three | meshes
	@sh tools/bench.sh $(BIN)
	@echo
	@echo "## The decoder in WebAssembly against the native build"
	@echo
	@sh tools/bench_web.sh $(BIN) $(WEB)
	@echo
	@echo "## Real meshes (make meshes) against Draco after decimation"
	@echo
	@sh tools/bench_meshes.sh $(BIN) meshes docs $(BENCH_MESHES)
	@echo
	@$(MAKE) --no-print-directory bench-limbs
	@$(MAKE) --no-print-directory bench-holes
	@$(MAKE) --no-print-directory bench-scale
	@$(MAKE) --no-print-directory bench-prefix

# Shapes with long limbs: CGAL's and sgi-creature's, the creatures of
# CREATURES_HELDOUT never tuned on and reported apart (each new creature
# costs the peer's search, about half an hour, once)
LIMB_MESHES ?= camel man homer armadillo diplodocus
CREATURES_TUNED ?= 1 2 3
CREATURES_HELDOUT ?= 101 102 103
CREATURES := $(patsubst %,meshes/creature-%.off,$(CREATURES_TUNED) $(CREATURES_HELDOUT))
meshes/creature-%.off: $(BIN)/sgi-creature | meshes
	$(BIN)/sgi-creature --seed $* -o $@
creatures: $(CREATURES)
bench-limbs: need-bench $(addprefix $(BIN)/,$(TOOLS)) $(CREATURES) | meshes
	@sh tools/bench_limbs.sh $(BIN) meshes docs $(LIMB_MESHES) $(CREATURES_TUNED:%=creature-%) \
	  -- $(CREATURES_HELDOUT:%=creature-%)

# the decoder in WebAssembly, in Node and Chromium, against the native build
bench-web: need-browser $(BIN)/bench_decode web-three
	@sh tools/bench_web.sh $(BIN) $(WEB)

# shapes with holes and of several parts (BENCHMARKS.md, "Holes and parts")
HOLE_PEERS ?= mannequin-devil ChineseDragon-10kv lion-head
bench-holes: need-bench $(addprefix $(BIN)/,$(TOOLS)) | meshes
	@sh tools/bench_holes.sh $(BIN) meshes $(HOLE_PEERS)

# the encoder's time and memory from 75K to 2.4M faces (about 3 minutes)
bench-scale: $(addprefix $(BIN)/,$(TOOLS)) | meshes
	@sh tools/bench_scale.sh $(BIN) meshes

# a viewer's cuts of a 12 KB stream against files of their sizes
PREFIX_MESHES ?= bunny00 camel bear man fandisk_large armadillo cow diplodocus fandisk homer bear_bis dino
bench-prefix: $(addprefix $(BIN)/,$(TOOLS)) | meshes
	@sh tools/bench_prefix.sh $(BIN) meshes $(PREFIX_MESHES)

# ---- test meshes (Debian package libcgal-demo) ------------------------------
# (downloaded with apt-get, not installed)
meshes:
	@sh tools/fetch_meshes.sh meshes

# ---- install ----------------------------------------------------------------
# what `make` built of the tools, the decoder's headers, library and pkg-config file
INSTALL_TOOLS = $(filter $(addprefix $(BIN)/,sgi-encode sgi-decode sgi-info sgi-flash),$(BUILT))
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/include/sgi $(DESTDIR)$(PREFIX)/lib/pkgconfig
	$(if $(INSTALL_TOOLS),install -m 755 $(INSTALL_TOOLS) $(DESTDIR)$(PREFIX)/bin)
	install -m 644 include/sgi_decoder.h include/sgi_format.h include/sgi_grid.h \
	  include/sgi_step_table.inc include/sgi_step_table_bfly.inc $(DESTDIR)$(PREFIX)/include/sgi
	install -m 644 $(LIB)/libsgidec.a $(DESTDIR)$(PREFIX)/lib
	sed -e 's|@PREFIX@|$(PREFIX)|' tools/sgidec.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/sgidec.pc
	@# the viewer's files, for sgi-view, when make web-three built them
	if [ -f $(WEB)/three/three.module.js ]; then install -d $(DESTDIR)$(PREFIX)/share/sgi/web && \
	  cp -r $(WEB)/sgi.wasm $(addprefix $(WEB)/,$(WEB_FILES)) $(WEB)/three $(DESTDIR)$(PREFIX)/share/sgi/web; fi

clean:
	rm -rf $(BUILD)
