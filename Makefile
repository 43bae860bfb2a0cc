# ridelib workbook. `make report` and `make test` are all a new user needs.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.stamp-environment

.PHONY: report test lab notebooks summary lint bench clean distclean FORCE

# The venv is rebuilt whenever environment.txt or pyproject.toml is newer than the stamp, and
# when it was made for another checkout: a .venv copied or moved with its checkout keeps the
# old path in ridelib's editable install (direct_url.json), in the #! line of its scripts and
# in its Jupyter kernel spec, and would run the old checkout's code.
VENV_MADE_FOR := $(sort $(shell \
  sed -n 's|.*"url": *"file://\([^"]*\)".*|\1|p' \
    $(VENV)/lib/python3*/site-packages/ridelib-*.dist-info/direct_url.json 2>/dev/null </dev/null; \
  echo; \
  sed -n '1s|^\#!\(.*\)/$(BIN)/python[0-9.]*$$|\1|p' $(BIN)/pip 2>/dev/null </dev/null; \
  sed -n 's|^ *"\(.*\)/$(BIN)/python", *$$|\1|p' \
    $(VENV)/share/jupyter/kernels/python3/kernel.json 2>/dev/null </dev/null))
ifneq ($(wildcard $(STAMP)),)
ifneq ($(VENV_MADE_FOR),$(CURDIR))
$(info == $(VENV) was made for $(or $(filter-out $(CURDIR),$(VENV_MADE_FOR)),another checkout \
  (it records none)), not for $(CURDIR): rebuilding it)
$(STAMP): FORCE
endif
endif

$(STAMP): environment.txt pyproject.toml
	@echo "== creating $(VENV) from environment.txt"
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (ridelib)" >/dev/null
	touch $(STAMP)

$(VENV): $(STAMP)

# The car the report and the summary are of: a car folder (`make report CAR=my_car`).
CAR ?= data/cars/paper

# The report's notebooks run under the BLAS perturbation of make test (below; the build's own
# summary and frames keep the machine's kernel): make test then compares the report's runs of
# them with the stored outputs, and nbval need not run them again.
report: $(STAMP)
	$(BIN)/python -m ridelib report --car $(CAR) --out reports --notebook-blas $(PERTURBED_KERNEL)

summary: $(STAMP)
	$(BIN)/python -m ridelib summary --car $(CAR) --out reports/summary.json

lint: $(STAMP)
	$(BIN)/ruff check .

# nbval re-executes the notebooks under another BLAS kernel than the machine's own, which
# executed the committed outputs (`make notebooks`): the numbers nbval compares must read the
# same under another round-off, as on a user's or a new CI machine's CPU. OpenBLAS (numpy's
# and scipy's) takes the kernel from OPENBLAS_CORETYPE; tests/test_notebooks.py checks that
# it does. Prescott (SSE3) and ARMV8 are the generic kernels no current CPU picks by itself.
PERTURBED_KERNEL := $(if $(filter aarch64 arm64,$(shell uname -m)),ARMV8,Prescott)
BLAS_PERTURBATION := OPENBLAS_CORETYPE=$(PERTURBED_KERNEL)

# make test's workers (pytest-xdist): one per core; `make test PYTEST_WORKERS=0` runs in one
# process. The tests are spread one by one (worksteal: the long ones do not queue behind each
# other); a notebook's cells stay together on one worker and one kernel (loadscope, as nbval
# requires).
PYTEST_WORKERS ?= auto

# The notebooks' compared outputs (nbval --nbval-lax: the cells marked NBVAL_CHECK_OUTPUT)
# are checked against a fresh run under the perturbation: the report's run of each notebook
# when `make report` just made a current one (ridelib.report.recheck, nbval's rules), nbval's
# own run for the others (all of them on a clean clone without a report).
NBVAL := $(BLAS_PERTURBATION) $(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist loadscope --nbval-lax --nbval-current-env --nbval-cell-timeout=600 -p no:cacheprovider

test: $(STAMP) lint
	$(BIN)/python -m pytest -n $(PYTEST_WORKERS) --dist worksteal tests
	@left="$$($(BLAS_PERTURBATION) $(BIN)/python -m ridelib recheck --report reports)" \
	  || exit 1; \
	if [ -n "$$left" ]; then echo "$(NBVAL) $$left"; $(NBVAL) $$left; fi

# Re-execute every notebook in place, top to bottom, before committing it.
notebooks: $(STAMP)
	$(BIN)/python -m ridelib execute

# Extra options for `make lab`, e.g. LAB_ARGS="--no-browser --port 8899 --ip 127.0.0.1".
# As root (a container, CI) JupyterLab refuses to start without --allow-root: it is added.
LAB_ARGS ?=
LAB_AS_ROOT := $(if $(filter 0,$(shell id -u 2>/dev/null)),--allow-root)

lab: $(STAMP)
	$(BIN)/jupyter lab notebooks $(LAB_AS_ROOT) $(LAB_ARGS)

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf reports .pytest_cache .ruff_cache .cache
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)

FORCE:
