# ridelib workbook. `make report` and `make test` are all a new user needs.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.stamp-environment

.PHONY: report test lab notebooks summary lint bench clean distclean

# The venv is rebuilt whenever environment.txt or pyproject.toml is newer than the stamp.
$(STAMP): environment.txt pyproject.toml
	@echo "== creating $(VENV) from environment.txt"
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -r environment.txt
	$(BIN)/python -m ipykernel install --sys-prefix --name python3 --display-name "Python 3 (ridelib)" >/dev/null
	touch $(STAMP)

$(VENV): $(STAMP)

report: $(STAMP)
	$(BIN)/python -m ridelib report --out reports

summary: $(STAMP)
	$(BIN)/python -m ridelib summary --out reports/summary.json

lint: $(STAMP)
	$(BIN)/ruff check .

test: $(STAMP) lint
	$(BIN)/python -m pytest tests
	$(BIN)/python -m pytest --nbval-lax --nbval-current-env --nbval-cell-timeout=600 -p no:cacheprovider notebooks

# Re-execute every notebook in place, top to bottom, before committing it.
notebooks: $(STAMP)
	$(BIN)/python -m ridelib execute

lab: $(STAMP)
	$(BIN)/jupyter lab notebooks

bench: $(STAMP)
	$(BIN)/python benchmarks/run_all.py

clean:
	rm -rf reports .pytest_cache .ruff_cache
	find . -name __pycache__ -type d -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)
