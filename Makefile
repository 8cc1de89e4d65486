# stickslip -- the two commands a newcomer needs: `make test` and `make paper`.
PYTHON ?= python3
VENV   ?= .venv
BIN    := $(VENV)/bin
CORES  ?= all
STAMP  := $(VENV)/.installed

.PHONY: test paper venv benchmark lint clean clean-cache archive figures-from-archive trade-study \
        study

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

venv: $(STAMP)

# Numba's on-disk cache does not track edits to functions called from other
# modules; clearing it before the suite keeps a stale kernel from hiding a change.
test: $(STAMP) clean-cache
	$(BIN)/python -m pytest -q

paper: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/default

archive: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/default archive

figures-from-archive: $(STAMP)
	@test -n "$(ARCHIVE)" || { echo "usage: make figures-from-archive ARCHIVE=results/archive/....tar.gz"; exit 2; }
	$(BIN)/stickslip figures-from-archive "$(ARCHIVE)" --out results/figures-from-archive

benchmark: $(STAMP)
	$(BIN)/python benchmarks/bench_solver.py --report benchmarks/REPORT-solver.md

lint: $(STAMP)
	$(BIN)/snakemake --lint
	$(BIN)/snakefmt --check Snakefile workflow/rules

clean-cache:
	find src -name '*.nbi' -delete -o -name '*.nbc' -delete
	rm -rf .numba_cache src/stickslip/__pycache__/numba

clean:
	rm -rf results/data results/figures results/tables results/logs results/benchmarks .snakemake

# Your own study: any config (e.g. config/examples/response_cube.yaml), archive included.
study: $(STAMP)
	@test -n "$(CONFIG)" || { echo "usage: make study CONFIG=config/examples/response_cube.yaml"; exit 2; }
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/default --configfile "$(CONFIG)"
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/default --configfile "$(CONFIG)" archive

trade-study: $(STAMP)
	$(BIN)/snakemake --cores $(CORES) --profile workflow/profiles/default --configfile config/trade_study.yaml

# On demand, not in CI: small deliberate code changes, each must make the tests fail.
.PHONY: mutation-check
mutation-check: $(STAMP)
	$(BIN)/python benchmarks/mutation_check.py --report benchmarks/REPORT-mutation.md
