# lucerna: the two commands of the README, and their parts.
#   make demo   the showcase: a window if there is a display, else ./showcase.png (HEADLESS=1 forces it)
#   make test   formatting, lints, every test (validation on) on Vulkan and again on OpenGL,
#               sync validation, 20 back-to-back rounds of windowed examples, soak, dependent crate,
#               shader hot reload (feature hot-reload), the UI (feature ui), physics (feature
#               physics), no GL crates without the opengl feature
# Each installs the Debian packages it needs first (scripts/install-deps.sh).

CARGO ?= cargo
SYNC_VALIDATION := VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT
# A one-off build (CI, a fresh clone) gains nothing from incremental caches: they were ~0.9 GiB per
# feature set. Set CARGO_INCREMENTAL=1 to keep them.
export CARGO_INCREMENTAL ?= 0

.PHONY: demo test deps toolchain fmt clippy doc unit gl hot-reload ui physics showcase no-gl-deps sync windowed soak dependent bench pictures hostile fuzz

deps:
	@bash scripts/install-deps.sh

toolchain:
	@$(CARGO) fmt --version >/dev/null 2>&1 || rustup component add rustfmt
	@$(CARGO) clippy --version >/dev/null 2>&1 || rustup component add clippy

demo: deps
	@if [ -n "$(HEADLESS)" ] || [ -z "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
		$(CARGO) run --release --features ui,physics --example showcase -- --headless --frames 60 --out showcase.png; \
	else \
		$(CARGO) run --release --features ui,physics --example showcase; \
	fi

test: deps toolchain fmt clippy doc unit gl hot-reload ui physics showcase no-gl-deps sync windowed soak dependent
	@echo "make test: all passed"

fmt:
	$(CARGO) fmt --all --check
	cd tests/dependent && $(CARGO) fmt --check

clippy:
	$(CARGO) clippy --workspace --all-targets -- -D warnings
	$(CARGO) clippy --workspace --all-targets --features opengl,hot-reload,ui,physics -- -D warnings

# API docs build without broken links.
doc:
	RUSTDOCFLAGS="-D warnings" $(CARGO) doc --no-deps -p lucerna -p lucerna-build --features lucerna/opengl,lucerna/hot-reload,lucerna/ui,lucerna/physics

# Every test with validation on, the windowed one under a private Xvfb when DISPLAY is unset.
unit:
	LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) test --workspace

# Every test again on the OpenGL backend (GL debug output on: any error or warning fails), against
# the same reference images; Vulkan-only tests are reported as ignored (they ran in `unit`).
# (The CLI tests run the example binaries: each pass builds them with its own features first.)
gl:
	$(CARGO) build --examples --features opengl
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) test --features opengl --tests

# Shader hot reload (feature hot-reload): edits of a shader file in a headless run, on both backends.
hot-reload:
	LUCERNA_VALIDATION=1 $(CARGO) test --features hot-reload --test hot_reload
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 $(CARGO) test --features hot-reload,opengl --test hot_reload

# The egui integration (feature ui): its unit tests, the UI tests on both backends, and the
# inspector in a window (egui-winit's input path) for 60 frames on each.
ui:
	LUCERNA_VALIDATION=1 $(CARGO) test --features ui --lib --test ui
	LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) run --features ui --example inspector -- --frames 60
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 $(CARGO) test --features ui,opengl --test ui
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) run --features ui,opengl --example inspector -- --frames 60

# Rigid-body physics (feature physics): determinism, resting, colliders against their meshes, ray
# casts, on both backends.
physics:
	LUCERNA_VALIDATION=1 $(CARGO) test --features physics --test physics
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 $(CARGO) test --features physics,opengl --test physics

# The showcase (features ui and physics): its reference, determinism and contents on both
# backends, and 5 frames in a window on each.
showcase:
	LUCERNA_VALIDATION=1 $(CARGO) test --features ui,physics --test showcase
	LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) run --features ui,physics --example showcase -- --frames 5
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 $(CARGO) test --features ui,physics,opengl --test showcase
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh $(CARGO) run --features ui,physics,opengl --example showcase -- --frames 5

# Without the feature, not one GL crate is in the build.
no-gl-deps:
	@if $(CARGO) tree -p lucerna -e normal,build --prefix none | grep -E '^(glow|glutin|khronos-egl|glutin_[a-z]+) '; then \
		echo "GL crates in a build without the opengl feature" >&2; exit 1; \
	else echo "no-gl-deps: no GL crates without --features opengl"; fi

# The GPU tests again with synchronization validation.
sync:
	$(CARGO) build --examples
	VK_LAYER_ENABLES=$(SYNC_VALIDATION) LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 \
		bash scripts/with-display.sh $(CARGO) test --tests

# Every example's windowed run, back to back, 20 rounds in a row under one Xvfb: the X server
# must never refuse a client between two windows (scripts/with-display.sh: -noreset).
windowed:
	$(CARGO) build --examples
	LUCERNA_WINDOWED_ROUNDS=20 LUCERNA_VALIDATION=1 LUCERNA_REQUIRE_DISPLAY=1 bash scripts/with-display.sh \
		$(CARGO) test --test cli examples_run_windowed_and_close_after_their_frames -- --nocapture

soak:
	LUCERNA_VALIDATION=1 $(CARGO) test --release --test soak -- --ignored --nocapture
	LUCERNA_BACKEND=gl LUCERNA_VALIDATION=1 $(CARGO) test --release --features opengl --test soak -- --ignored --nocapture

# A crate depending on lucerna builds with plain `cargo build` and renders headless.
dependent:
	cd tests/dependent && CARGO_TARGET_DIR=$(CURDIR)/target LUCERNA_VALIDATION=1 $(CARGO) run

bench: deps
	$(CARGO) run --release --features opengl --example bench -- --scene triangle --frames 2000
	$(CARGO) run --release --example bench -- --scene text-10k --frames 300
	$(CARGO) run --release --features ui,physics --example bench -- --scene showcase --frames 300
	$(CARGO) run --release --features opengl --example bench -- --scene cubes-1k --frames 120
	$(CARGO) run --release --features opengl --example bench -- --scene cubes-10k --frames 60
	$(CARGO) run --release --example bench -- --scene model --frames 300
	$(CARGO) run --release --features opengl --example bench -- --scene terrain-256 --frames 60
	$(CARGO) run --release --features opengl --example bench -- --scene sphere-100k --frames 120
	$(CARGO) run --release --features opengl --example bench -- --scene shadows --frames 120
	$(CARGO) run --release --example bench -- --scene obj-load
	$(CARGO) run --release --example bench -- --scene noise
	$(CARGO) run --release --example bench -- --scene procedural

# The pictures in examples/README.md and the README, rendered by the engine itself.
pictures: deps
	$(CARGO) run --release --example cube -- --headless --frames 30 --size 400x300 --out examples/pictures/cube.png
	$(CARGO) run --release --example triangle -- --headless --size 400x300 --out examples/pictures/triangle.png
	$(CARGO) run --release --example triangle_raw -- --size 400x300 --out examples/pictures/triangle_raw.png
	$(CARGO) run --release --features ui,physics --example showcase -- --headless --frames 60 --size 800x450 --out examples/pictures/showcase.png
	$(CARGO) run --release --example meshes -- --headless --frames 60 --size 400x300 --out examples/pictures/meshes.png
	$(CARGO) run --release --example viewer -- tests/data/obj/spot/spot_triangulated.obj --texture tests/data/obj/spot/spot_texture.png --headless --size 400x300 --out examples/pictures/viewer.png
	$(CARGO) run --release --example text -- --headless --size 480x200 --out examples/pictures/text.png
	$(CARGO) run --release --example shadows -- --headless --frames 60 --size 400x300 --out examples/pictures/shadows.png
	printf 'frame 1 click left 200 150\n' > target/picking-click.txt && $(CARGO) run --release --example picking -- --headless --frames 3 --size 400x300 --input target/picking-click.txt --out examples/pictures/picking.png
	$(CARGO) run --release --example debug_draw -- --headless --frames 2 --size 400x300 --out examples/pictures/debug_draw.png
	$(CARGO) run --release --features ui --example inspector -- --headless --frames 30 --size 640x400 --out examples/pictures/inspector.png
	$(CARGO) run --release --features physics --example physics -- --headless --frames 300 --size 400x300 --out examples/pictures/physics.png
	for e in terrain voxels caves; do $(CARGO) run --release --example $$e -- --headless --size 400x300 --out examples/pictures/$$e.png; done

# Untrusted model files, tried as a hostile user would (issue 29): 44 cases through the release
# viewer, each within 10 s and 2 GiB with a picture or a named error. Not part of `make test`
# (minutes, and 100 GiB sparse files on the disk while it runs).
hostile: deps
	$(CARGO) build --release --example viewer
	python3 scripts/hostile_files.py

# Coverage-guided fuzzing (nightly cargo-fuzz; not part of `make test`): FUZZ_SECONDS per target,
# FUZZ_TARGETS to pick some. Seeds from tests/data and ../shared/testdata; the corpora grow in
# target/fuzz/corpus, findings land in fuzz/artifacts/TARGET/ (each becomes a file under
# tests/data/fuzz/ that tests/fuzz_regressions.rs replays in `make test`). -malloc_limit_mb is
# four times the targets' decoded-byte budget: a larger allocation is a budget that did not hold.
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?= obj gltf image input_script font_layout
fuzz: deps
	@rustup toolchain list | grep -q '^nightly' || { echo "make fuzz needs the nightly toolchain: rustup toolchain install nightly" >&2; exit 1; }
	@command -v cargo-fuzz >/dev/null || $(CARGO) install cargo-fuzz
	bash scripts/fuzz-seeds.sh target/fuzz/seeds
	for t in $(FUZZ_TARGETS); do \
		mkdir -p target/fuzz/corpus/$$t && \
		$(CARGO) +nightly fuzz run -O -a $$t target/fuzz/corpus/$$t target/fuzz/seeds/$$t -- \
			-max_total_time=$(FUZZ_SECONDS) -rss_limit_mb=2048 -malloc_limit_mb=256 -timeout=10 -print_final_stats=1 || exit 1; \
	done
