# The documentation book (docs/). Built by scripts/test.sh with
# `.venv/bin/mkdocs build --strict --site-dir target/docs-site`, which fails
# on a broken internal link or anchor; `mkdocs serve` previews it.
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
exclude_docs: |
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
  - The method:
      - Method specification: method.md
      - From equations to code: method-code.md
  - CLI reference: cli.md
  - Limits and failure behaviour: limits.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md
  - How to contribute: contributing.md
