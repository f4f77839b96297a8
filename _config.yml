# Jupyter Book 1.x configuration (the book's sources are under book/).
title: "camtheory: camera projection models"
author: camtheory
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, .venv, book/_generated, book/_notebooks, book/_ext, .pytest_cache, .hypothesis, scripts, "**/.pytest_cache", "**.ipynb_checkpoints", README.md, CONTRIBUTING.md, exercises, tests, benchmarks]

execute:
  # Every page runs fresh on every clean build: a cell that raises fails the build (with -W).
  execute_notebooks: force
  timeout: 600
  allow_errors: false
  exclude_patterns: []

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist
    - substitution

bibtex_bibfiles:
  - book/references.bib

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  home_page_in_navbar: true
  # A favicon of the book's own (served from _static), so no browser asks for /favicon.ico and gets a 404.
  favicon: book/_static/favicon.svg

sphinx:
  local_extensions:
    camtheory_sphinx: book/_ext
    interactive_views: book/_ext
    equation_numbers: book/_ext
    chapter_notebooks: book/_ext
    exercise_downloads: book/_ext
  extra_extensions:
    - sphinx-mathjax-offline
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    # "[source]" links from the API reference to the highlighted code of each function (pages under _modules/).
    - sphinx.ext.viewcode
    - sphinx_exercise
    - sphinx_design
  config:
    # No network at build or read time: no intersphinx, MathJax served from _static/mathjax.
    intersphinx_mapping: {}
    html_show_copyright: false
    # A member re-exported by another module (camtheory.invariants.fit_conic from conics) gets no "[source]"
    # link of its own: following it, viewcode would give every backlink of the defining module's page the
    # anchor prefix of whichever module it met first (frames' [docs] links pointed at camtheory.camera.*).
    viewcode_follow_imported_members: false
    # Interactive 3-D views (self-contained vtk.js pages) are written to book/_generated/interactive while
    # the chapters execute (book/_ext/interactive_views.py names that folder to the kernels, and fails the
    # build when a page's iframe has no view).
    html_extra_path: [book/_generated]
    suppress_warnings: ["mystnb.unknown_mime_type"]
    nb_execution_show_tb: true
    nb_execution_raise_on_error: true
    autodoc_member_order: bysource
    autodoc_typehints: none
    # numpydoc type phrases ("array_like, shape (N, 3)") are prose, not cross-reference targets.
    napoleon_preprocess_types: false
    nitpick_ignore_regex: [["py:class", ".*"], ["py:func", "camtheory\\._.*"]]
    # Attributes sections become :ivar: fields, so they do not duplicate the properties autodoc documents.
    napoleon_use_ivar: true
    nb_render_markdown_format: myst
    # One print, one output box (stdout and stderr chunks are merged).
    nb_merge_streams: true
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    mathjax3_config:
      tex:
        tags: ams
