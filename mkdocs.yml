# The documentation book (docs/). tests/test_docs.py builds it with
# `mkdocs build --strict`, which fails on a broken internal link or anchor;
# `.venv/bin/mkdocs serve` previews it. The Python API chapter needs the
# `awe` package installed (scripts/setup.sh does it).
site_name: awe-altitude
site_description: Altitude control of airborne wind energy turbines in co-simulation
docs_dir: docs
site_dir: target/docs-site
theme:
  name: mkdocs
  navigation_depth: 3
markdown_extensions:
  - tables
  - fenced_code
  - toc:
      permalink: true
plugins:
  - search
  # The Python API chapter (docs/api.md) from the package's docstrings:
  # the pure-Python modules by static analysis, the package
  # itself by inspection of the installed module (docs/api.md asks for it),
  # because its core is a native extension whose documentation exists only
  # at run time.
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          options:
            docstring_style: numpy
            extensions:
              - docs/hooks/griffe_builtin_docs.py:DropBuiltinDocstrings
            show_source: false
            show_root_heading: false
            heading_level: 3
            members_order: source
            # Public names only; constants (upper case) would show the
            # built-in type's docstring under inspection.
            filters: ["!^_", "!^[A-Z][A-Z0-9_]+$"]
            show_if_no_docstring: false
            docstring_options:
              ignore_init_summary: true
exclude_docs: |
  hooks/
  requirements.txt
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Overview: index.md
  - User guide:
      - The study and its report: guide/study.md
      - Wind records and formats: guide/records.md
      - Honest evaluation: guide/evaluation.md
      - Convex planners: guide/convex.md
      - The FMU in importers: guide/fmu.md
      - Grid co-simulation: guide/grid.md
      - The Python package: guide/python.md
      - Sweeps on Dask: guide/sweeps.md
      - Any airborne system (power tables): guide/power.md
      - The export limit: guide/export-limit.md
  - The method:
      - Method specification: method.md
      - From equations to code: method-code.md
  - CLI reference: cli.md
  - Python API: api.md
  - Limits and failure behaviour: limits.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md
  - How to contribute: contributing.md
