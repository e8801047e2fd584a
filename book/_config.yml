# Jupyter Book 1 configuration. Build from the repository root:
#   jupyter-book build . --config book/_config.yml --toc book/_toc.yml -W -n --keep-going
# (or `wormsym book`, which does this and prints where to open the result).
title: "wormsym: the two-piece worm, re-derived"
author: wormsym developers
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, .venv, build, "**.ipynb_checkpoints", tests, bench, wormsym, .pytest_cache, .hypothesis, .ruff_cache, "*.egg-info", README.md, .ci, .git]

execute:
  execute_notebooks: cache
  timeout: 600
  allow_errors: false
  stderr_output: error

parse:
  myst_enable_extensions: [dollarmath, amsmath, colon_fence]

html:
  favicon: book/favicon.svg
  use_repository_button: false
  use_issues_button: false
  home_page_in_navbar: true

latex:
  latex_documents:
    targetname: wormsym.tex
  use_jupyterbook_latex: false

sphinx:
  local_extensions:
    wormsym_sphinx: _ext
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx-mathjax-offline
  config:
    html_context:
      default_mode: light
    autodoc_typehints: none
    autodoc_member_order: bysource
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_param: false
    napoleon_use_rtype: false
    nb_output_stderr: error
    # the PDF (wormsym book --pdf): A4, 2 cm side margins; every line, table and formula
    # stays in the text block (tests/test_book.py::test_pdf_stays_in_the_text_block)
    latex_elements:
      papersize: a4paper
      pointsize: 10pt
      sphinxsetup: "hmargin={2cm,2cm}, vmargin={2.5cm,2.5cm}"
      # tables in a smaller font with columns at least 40 pt wide; identifiers break after
      # an underscore, inline code also after a colon; paragraphs may stretch to avoid
      # running into the margin
      preamble: |
        \usepackage{etoolbox}
        \AtBeginEnvironment{tabulary}{\footnotesize}
        \AtBeginEnvironment{longtable}{\footnotesize}
        \AtBeginEnvironment{tabular}{\footnotesize}
        \setlength{\tymin}{40pt}
        \setlength{\emergencystretch}{3em}
        \makeatletter
        \DeclareRobustCommand{\_}{\ifmmode\nfss@text{\textunderscore}\else\textunderscore\fi\allowbreak}
        \renewcommand*\sphinxbreaksafteractivelist{\do\.\do\,\do\;\do\?\do\!\do\/\do\:}
        \makeatother
        \AtBeginDocument{\ifdefined\pdfstringdefDisableCommands\pdfstringdefDisableCommands{\def\_{\textunderscore}}\fi}
      printindex: "\\footnotesize\\raggedright\\printindex"
    nb_render_markdown_format: myst
    suppress_warnings: ["mystnb.unknown_mime_type"]
    nitpick_ignore_regex:
      - ["py:.*", "(sympy|numpy|scipy|matplotlib|np|sp)\\..*"]
      - ["py:.*", "(optional|callable|array_like|float|int|str|bool|dict|tuple|list|sequence|number|rational)"]
      - ["py:.*", "(fractions|collections\\.abc|pathlib)\\..*"]
      - ["py:class", "None\\..*"]
      # names that docstrings reach through a re-export or that are plain data without a
      # doc comment (the targets exist under their defining module)
      - ["py:.*", "wormsym\\.(simulate\\.SimulationResult|paper\\.reproduce\\.PAPER|paper\\.second_problem)"]
