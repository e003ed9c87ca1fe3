# Jupyter Book v1 configuration (jupyter-book >= 1, < 2: Sphinx + myst-nb)
title: "ueejam: energy-efficient UAV trajectories under jamming"
author: the ueejam developers
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md, test-artifacts, table1-out, .github, .pytest_cache,
                   .hypothesis, tests, ueejam, "*.egg-info"]

execute:
  # Notebooks run in the build and are cached by jupyter-cache: a notebook runs again only
  # when its code changes (clear the cache with `jupyter-book clean --all .`).
  execute_notebooks: cache
  # the slowest notebook, Figure 5 at full size, takes under 2 minutes on 2 cores
  timeout: 1800
  allow_errors: false
  # run each notebook in a temporary directory, so the files it writes stay out of the tree
  run_in_temp: true
  stderr_output: remove-warn
  exclude_patterns: []

html:
  use_issues_button: false
  use_repository_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true
  favicon: book/_static/favicon.svg  # the browser asks for none at /favicon.ico (a 404 in the console)

latex:
  # the PDF (jupyter-book build . --builder pdflatex): xelatex, for the Unicode in notebook outputs
  latex_engine: xelatex
  use_jupyterbook_latex: false  # Sphinx's own LaTeX (jupyterBook.cls needs bbm from the 500 MB texlive-fonts-extra)
  latex_documents:
    targetname: ueejam.tex

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  thebe: false

parse:
  myst_enable_extensions:
    - dollarmath
    - amsmath
    - colon_fence
    - deflist

sphinx:
  local_extensions:
    offline_mathjax: book/_ext  # MathJax from the book itself, not a CDN
    page_assets: book/_ext  # each script once (a clean console), the book's stylesheet book/_static/ueejam.css
    bench_results: book/_ext  # the notebooks read the benchmarks' records of benchmarks/results/ ($UEEJAM_BENCH_RESULTS)
    parallel_execution: book/_ext  # the stale notebooks run side by side (jupyter-cache's executor), then myst-nb reads them
    student_edition: book/_ext  # UEEJAM_STUDENT_EDITION=1: the book without solutions (README, "Student edition")
  extra_extensions:
    - sphinx.ext.autodoc  # the API reference, from the numpy-style docstrings
    - sphinx.ext.napoleon
    - sphinx_exercise  # exercises with hidden solutions (gated solution-start/-end for code)
    - sphinx_proof  # Lemma 1 and its proof
  config:
    html_context:
      default_mode: auto  # light or dark as the reader's system says (no "invalid theme mode" on a first visit)
    autodoc_member_order: bysource
    autodoc_typehints: description
    napoleon_google_docstring: false
    napoleon_numpy_docstring: true
    napoleon_use_ivar: true  # a class's Attributes section as fields, not a second description of each
    nitpick_ignore_regex:  # types named in docstrings outside ueejam (numpy, cvxpy, "optional", ...)
      - [py:class, "(?!ueejam\\.).*"]
    # Markdown outputs (booktools.Shown's PDF form of each HTML table, which LaTeX takes) parsed as MyST:
    # pipe tables and table directives, which CommonMark (myst-nb's default here) does not have
    nb_render_markdown_format: myst
    nb_ipywidgets_js: {}  # the static book shows figures, not live widgets: load no widget JS
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    html_show_copyright: false
    latex_use_xindy: false  # the index with makeindex (no xindy package needed)
    suppress_warnings: ["mystnb.unknown_mime_type"]
