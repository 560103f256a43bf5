# The manual: `mkdocs build --strict` (Debian's mkdocs; .ci/run builds it, so a broken link
# or a page missing from the navigation fails CI).
site_name: smc — sliding-mode controller design
docs_dir: docs
site_dir: build/site
strict: true
theme:
  name: mkdocs
nav:
  - Overview: index.md
  - Getting started: getting-started.md
  - Concepts: concepts.md
  - Commands: commands.md
  - Configuration reference: configuration.md
  - Component reference: reference/components.md
  - Plant plugins: plugins.md
  - The shipped plants: plants.md
  - Tuning: tuning.md
  - Comparing variants: compare.md
  - Monte Carlo: montecarlo.md
  - Running on a cluster: cluster.md
  - Python and the study API: python.md
  - Notebooks:
      - The paper's example 2: notebooks/paper_example2.md
      - A tuning and its validation: notebooks/tuning.md
      - Monte Carlo: notebooks/montecarlo.md
      - A plant in Python: notebooks/python_plant.md
      - Flying on what the sensors measure: notebooks/output_feedback.md
  - Generated C: codegen.md
  - Paper reproduction: reproduction.md
  - Benchmarks: benchmarks.md
  - "The CARE: doubling and Schur": care-methods.md
  - Simulation speed: simulation-speed.md
  - Contributing: contributing.md
