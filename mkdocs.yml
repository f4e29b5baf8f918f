# The docs site: `make docs` builds it into site/ with warnings as errors (a broken link, anchor or reference fails).
site_name: egoagent
site_description: Egocentric planning for embodied agents (Liu, Palacios, Muise; NeurIPS 2023)
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - toc.follow
    - content.code.copy
  palette:
    scheme: default

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
  not_found: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details

hooks:
  - scripts/mkdocs_hooks.py

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            show_if_no_docstring: false
            heading_level: 2

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The method: method.md
  - Environments: environments.md
  - Perception modes: perception.md
  - Planners: planners.md
  - Language: language.md
  - Evaluation and the cluster: evaluation.md
  - Configuration: configuration.md
  - Results:
      - Overview: results.md
      - Learned perception: results-learned.md
      - Language: results-language.md
      - Evaluation runs: results-eval.md
  - Reliability: reliability.md
  - Internals: internals.md
  - API reference: api.md
