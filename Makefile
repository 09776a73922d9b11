# The two commands of the contract: `make demo` and `make test`.
# Both create .venv when it is missing and install what they need into it.

PYTHON ?= python3
VENV   ?= .venv
PY     := $(VENV)/bin/python
OUT    ?= report

.PHONY: demo test lint typecheck pytest bench clean

$(PY):
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip

$(VENV)/.installed: $(PY) pyproject.toml
	$(PY) -m pip install --quiet -e .
	touch $@

$(VENV)/.installed-test: $(PY) pyproject.toml
	$(PY) -m pip install --quiet -e '.[test]'
	touch $@ $(VENV)/.installed

# The main job: the HTML report of every analysis on the embedded reference vehicles.
demo: $(VENV)/.installed
	$(VENV)/bin/flexdyn report --out $(OUT)
	$(PY) examples/blending_demo.py --out $(OUT)/blending_demo.png

lint: $(VENV)/.installed-test
	$(VENV)/bin/ruff check src tests benchmarks examples

typecheck: $(VENV)/.installed-test
	$(VENV)/bin/mypy

pytest: $(VENV)/.installed-test
	$(VENV)/bin/pytest

# Lint, type check, then the suite (doctests included). pytest's exit code,
# including 5 for "no tests collected", is passed through untouched.
test: lint typecheck pytest

bench: $(VENV)/.installed-test
	for f in benchmarks/bench_*.py; do $(PY) $$f || exit 1; done

clean:
	rm -rf $(VENV) $(OUT) .pytest_cache .mypy_cache .ruff_cache
