# hugtot: two commands for a newcomer (`make demo`, `make test`); the rest are for developers.
PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
# byte-stable generation and reproducible hypothesis/pytest order
export PYTHONHASHSEED := 0

.PHONY: demo test derive check-generated audit bench clean venv

$(STAMP): pyproject.toml setup.py src/hugtot/_build_cffi.py generated/c/hugtot.c generated/c/hugtot.h \
		src/hugtot/csrc/hugtot_sim.c src/hugtot/csrc/hugtot_sim.h
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e '.[test,plot,verify]'
	touch $@

venv: $(STAMP)

## demo: the paper's 0 -> 40 m dive with the paper vehicle, its Simulations 1 and 2, Simulation 2 with real
## actuators (the online controller), a 200-run campaign over the envelope, the audit, the figures
demo: $(STAMP)
	$(VENV)/bin/hugtot plan --from 0 --to 40
	$(VENV)/bin/hugtot plan --from 0 --to 40 --method paper
	$(VENV)/bin/hugtot simulate --from 0 --to 40
	$(VENV)/bin/hugtot simulate --from 0 --to 40 --disturbance '0.2*sin(2*t/pi)'
	$(VENV)/bin/hugtot simulate --from 0 --to 40 --disturbance '0.2*sin(2*t/pi)' --actuators limited
	$(VENV)/bin/hugtot campaign --from 0 --to 40 --runs 200 --seed 1 --workers 0 --plot build/campaign
	$(PY) -m derivations audit --out build/audit/derivations.tex --pdf
	$(VENV)/bin/hugtot figures build/figures

## test: the whole suite (derivations, drift check, generated C under sanitizers, planner)
test: $(STAMP)
	$(PY) -m pytest

## derive: regenerate generated/ from derivations/ and templates/
derive: $(STAMP)
	$(PY) -m derivations derive

## check-generated: fail with a diff when generated/ does not match the derivations
check-generated: $(STAMP)
	$(PY) -m derivations derive --check

## audit: build/audit/derivations.pdf, the audit of every derivation, the paper case and the errata (pdflatex;
## where it is missing, the .tex only, and a note saying how to get it)
audit: $(STAMP)
	$(PY) -m derivations audit --out build/audit/derivations.tex --pdf

## bench: speed of the planners, the controller step and a campaign run against simulate (a script, not a test)
bench: $(STAMP)
	$(PY) scripts/bench.py

clean:
	rm -rf build .pytest_cache .hypothesis src/hugtot/_cbackend*.so
