# Active Motion: `make demo` and `make test` work on a fresh machine (they create .venv first).
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
PINS := bpy==5.0.1 mujoco==4.0.1
DEV := matplotlib pytest

.PHONY: venv test test-versions test-real demo bench dist samples clean

venv: $(VENV)/.ready

# the repository root is the package `active_motion`: a link in site-packages makes `python -m active_motion`
# and the tests import it under its real name, from any folder
$(VENV)/.ready: Makefile
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install -q --upgrade pip
	$(PY) -m pip install -q $(PINS) $(DEV)
	ln -sfn "$(CURDIR)" "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/active_motion"
	touch $@

test: venv
	$(PY) -m pytest -q tests

# the Blender versions matrix: bpy 4.2.0 and 5.0.1 on Python 3.11, 5.3.1 on Python 3.13
test-versions: venv
	bash tools/test_versions.sh

# the extension in a real Blender (Debian's 4.3 in a chroot): installed from its zip, `blender -b -c`, the UI
test-real: venv
	bash tests/real/run.sh

demo: venv
	bash tools/demo.sh

samples: venv
	$(PY) sample_blends/make_samples.py

bench: venv
	$(PY) bench/run.py

dist: venv
	$(PY) tools/build_dist.py

clean:
	rm -rf out dist .pytest_cache
