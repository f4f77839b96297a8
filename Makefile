# Two entry points for readers and developers: `make book` and `make test`; and `make lab` for working on the exercises.
# Each creates .venv and installs requirements.txt (pinned) the first time, or when the pins change.
PYTHON ?= python3.11
VENV := .venv
STAMP := $(VENV)/.installed
export PYVISTA_OFF_SCREEN := true
export VTK_DEFAULT_OPENGL_WINDOW := vtkEGLRenderWindow
export MPLBACKEND := Agg

.PHONY: book test lab venv clean

$(STAMP): requirements.txt pyproject.toml
	test -x $(VENV)/bin/python || $(PYTHON) -m venv $(VENV)
	$(VENV)/bin/python -m pip install --quiet --upgrade pip
	$(VENV)/bin/python -m pip install --quiet -r requirements.txt
	touch $(STAMP)

venv: $(STAMP)

book: $(STAMP)
	$(VENV)/bin/python scripts/build_book.py . -W -n --keep-going
	@echo "The book is in _build/html; open _build/html/index.html"

test: $(STAMP)
	$(VENV)/bin/python -m pytest

# JupyterLab on the exercise notebooks (http://localhost:8888/lab/tree/exercises; Ctrl-C twice to stop). It serves
# the whole repository, so that the notebooks' links to the built book (../_build/html/book/...) stay inside what
# it serves; the book is built first when it is missing.
LAB_ROOT := .
lab: $(STAMP) _build/html/index.html
	$(VENV)/bin/jupyter lab --ServerApp.root_dir=$(LAB_ROOT) --LabApp.default_url=/lab/tree/exercises \
	    $(if $(filter 0,$(shell id -u)),--allow-root,)

_build/html/index.html: | $(STAMP)
	$(MAKE) book

clean:
	rm -rf _build
