# RUTH Workbench: set-up, the main job and the tests.
# `make run` and `make test` each set up everything first (idempotent).

PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.setup-stamp
OUT    ?= out

# Debian 12 packages the project needs at run time and in its tests.
APT_PACKAGES := festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts festlex-cmu \
                python3-venv python3-pip libsndfile1 ca-certificates \
                libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri \
                libx11-6 libdbus-1-3 libfontconfig1 libfreetype6 libglib2.0-0 libxkbcommon0 \
                xvfb xauth libxcb-cursor0 libxcb-icccm4 libxcb-image0 libxcb-keysyms1 \
                libxcb-render-util0 libxcb-render0 libxcb-shape0 libxcb-util1 libxcb-xkb1 \
                libxkbcommon-x11-0 libpulse0 libva-drm2 libva2 pulseaudio pulseaudio-utils
# QtMultimedia (6.12) loads libpipewire at start and warns when it is missing, and a Qt warning
# fails the workbench's tests.
APT_PACKAGES += libpipewire-0.3-0
# The web export's test plays the page in headless Chromium.
APT_PACKAGES += chromium
# ruth-workbench --install-desktop: the MIME and desktop databases, and their checker.
APT_PACKAGES += shared-mime-info desktop-file-utils
# ruth live and the workbench play sound through PortAudio where there is no PulseAudio.
APT_PACKAGES += libportaudio2
# The fit check's calibration benchmark (benchmarks/align_fit.py) reads its recordings.
APT_PACKAGES += pocketsphinx-testdata
# A real Italian speaker for the test of Praat's aligner on real speech
# (tests/align/test_align_real_italian.py; benchmarks/align_languages.py reads it too).
APT_PACKAGES += asterisk-core-sounds-it asterisk-core-sounds-it-wav

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: setup apt-packages node-tools run test check-types lint-layers bench clean fuzz

setup: apt-packages $(STAMP) node-tools

# npm packages (tools/node: Khronos' glTF validator for the tests, three.js for `ruth export
# web`), pinned by package-lock.json; Node.js and npm from Debian where the machine has none.
NODE_STAMP := tools/node/node_modules/.setup-stamp
node-tools: $(NODE_STAMP)

$(NODE_STAMP): tools/node/package.json tools/node/package-lock.json
	@command -v npm >/dev/null 2>&1 || { echo "Installing Debian packages: nodejs npm"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends nodejs npm; }
	cd tools/node && npm ci --no-audit --no-fund
	@touch $(NODE_STAMP)

apt-packages:
	@missing=""; for p in $(APT_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "Installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(STAMP): pyproject.toml constraints.txt
	@[ -x $(BIN)/python ] || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -c constraints.txt -e '.[gui,test]'
	$(BIN)/ruth-workbench --install-desktop >/dev/null
	@touch $(STAMP)

# The main job: Figure 6 into out/, then the workbench on it. With no display it says how
# to run the workbench under Xvfb and takes a screenshot there instead (never waits);
# so it does where CI is set (a CI job must not wait for a window to be closed).
run: setup
	$(BIN)/ruth synth examples/figure6.ruth -o $(OUT)
	$(BIN)/ruth render $(OUT)/schedule.json -o $(OUT)/figure6.mp4
	$(BIN)/ruth still $(OUT)/schedule.json --at 1.9 -o $(OUT)/figure6-brows-raised.png
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ] && [ -z "$$CI" ]; then \
	  echo "Opening the workbench on examples/figure6.ruth (close its window to finish)"; \
	  $(BIN)/ruth-workbench examples/figure6.ruth; \
	else \
	  echo "No workbench window here: there is no display (DISPLAY and WAYLAND_DISPLAY are"; \
	  echo "not set), or CI is set. To run it on a virtual X server:"; \
	  echo "    xvfb-run -a $(BIN)/ruth-workbench examples/figure6.ruth"; \
	  if command -v xvfb-run >/dev/null 2>&1; then \
	    echo "Taking a screenshot of it under Xvfb instead: $(OUT)/workbench.png"; \
	    timeout 300 xvfb-run -a $(BIN)/ruth-workbench --screenshot $(OUT)/workbench.png \
	      --at 1.9 examples/figure6.ruth \
	      || echo "warning: the workbench screenshot failed (exit $$?); the files above are made"; \
	  else \
	    echo "(xvfb-run is missing: make setup installs it)"; \
	  fi; \
	fi

test: setup
	$(BIN)/python -m pytest -q
	$(BIN)/python -m mypy
	$(BIN)/lint-imports

# benchmarks/speed.py prints issue 14's table (it runs run.py, render.py and workbench.py);
# `make bench SPEED_ARGS=--quick` for fewer repetitions.
SPEED_ARGS ?=
bench: setup
	$(BIN)/python benchmarks/speed.py $(SPEED_ARGS)
	$(BIN)/python benchmarks/align.py
	$(BIN)/python benchmarks/live.py
	$(BIN)/python benchmarks/corpus.py

# Hostile inputs (docs/hardening.md): FUZZ_N mutated files of each of seven kinds through the
# commands' entry points, then the hand-made attacks (entity bomb, XXE, paths, batch kill, ...).
FUZZ_N ?= 10000
fuzz: setup
	$(BIN)/python tests/fuzz/fuzzing.py --n $(FUZZ_N) --keep $(OUT)/fuzz-failures
	$(BIN)/python -m pytest -q tests/fuzz

clean:
	rm -rf $(VENV) $(OUT) .mypy_cache .pytest_cache .hypothesis tools/node/node_modules
