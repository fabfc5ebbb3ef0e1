# rsn: `make help` lists the targets. Every target creates .venv first if it is missing.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
export PATH := $(abspath $(BIN)):$(PATH)
STAMP := $(VENV)/.installed
PLOTS_TEMPLATE := .dvc/plots/offline.html

.DEFAULT_GOAL := help

help: ## List the targets
	@grep -E '^[a-z-]+:.*## ' $(MAKEFILE_LIST) | awk -F':.*## ' '{printf "  make %-15s %s\n", $$1, $$2}'

$(STAMP): pyproject.toml requirements.lock
	test -d $(VENV) || $(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q -c requirements.lock -e '.[dev]'
	$(BIN)/python -m rsn.pipeline.plots >/dev/null
	touch $(STAMP)

install: $(STAMP) ## Create .venv and install rsn with its pinned dependencies

repro: $(STAMP) ## Run the whole pipeline (dvc repro) on params.yaml
	dvc repro

smoke: $(STAMP) ## Run the pipeline on the smoke profile in a temporary copy (what CI does)
	bash .ci/smoke

test: $(STAMP) ## Run the default test suite (slow tests excluded)
	pytest -n 2

test-all: $(STAMP) ## Run every test, the slow ones too
	pytest -n 2 -m ''

test-workspace: $(STAMP) ## The slow one-rule test: a multirun of every stage leaves the workspace as it was
	pytest -m slow tests/test_workspace_safety.py

lint: $(STAMP) ## Check lint and formatting with ruff
	ruff check .
	ruff format --check .

format: $(STAMP) ## Apply ruff's fixes and formatting
	ruff check --fix .
	ruff format .

params: $(STAMP) ## Compose conf/ into params.yaml (what `dvc exp run -S` does)
	python -m rsn.pipeline.config

lock: $(STAMP) ## Re-freeze every installed version into requirements.lock
	pip freeze --exclude-editable > requirements.lock

bench: $(STAMP) ## Run the benchmarks in bench/
	python -m bench

plots: $(STAMP) ## Render every DVC plot into dvc_plots/index.html, offline
	test -f $(PLOTS_TEMPLATE) || python -m rsn.pipeline.plots
	dvc plots show

.PHONY: help install repro smoke test test-all test-workspace lint format params lock bench plots
