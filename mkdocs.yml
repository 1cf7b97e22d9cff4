# The documentation site: `mkdocs build --strict` (run by .ci/checks) fails on any
# warning: a broken link, a missing anchor or page, an unresolved API reference.
site_name: regrasp
site_description: Dynamic regrasping with a Rust real-time core and MuJoCo experiments.
docs_dir: docs
# The griffe extension of the API pages, not a page.
exclude_docs: |
  /_ext/
strict: true
theme:
  name: mkdocs
  navigation_depth: 3

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

nav:
  - Home: index.md
  - Architecture: architecture.md
  - Experiments, campaigns and configs: campaigns.md
  - Strategies:
      - In-hand regrasping: strategies/inhand.md
      - In-hand with an ordinary camera: strategies/inhand-estimator.md
      - Throw and catch: strategies/throwcatch.md
      - High-speed scooping: strategies/scoop.md
      - What decides the scoop's trends: scoop-trends.md
      - Four-finger regrasp: strategies/fourfinger.md
      - Disk spin: strategies/spin.md
  - Results: results.md
  - Robustness to the plant: robustness.md
  - Environments: environments.md
  - Runs as datasets: datasets.md
  - Adding a strategy: adding-a-strategy.md
  - Running on a cluster: cluster.md
  - The real-time loop: realtime.md
  - The controller on the wall clock: realtime-host.md
  - Sensor and timing faults: faults.md
  - Bad inputs: bad-inputs.md
  - Measuring: measuring.md
  # The API pages: one line per page here, one `::: module` per module in the page.
  - API:
      - api/index.md
      - regrasp: api/regrasp.md
      - Core: api/core.md
      - Experiments: api/experiments.md
      - Environments: api/envs.md
      - Campaigns: api/campaign.md
      - Datasets and export: api/datasets.md
      - Sensors: api/sensors.md
      - Kinematics: api/kinematics.md
      - Real-time loop: api/rtloop.md

markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code

plugins:
  - search
  - autorefs:
      link_titles: false
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # The Python modules are read statically from the source (griffe); the compiled
          # regrasp._native alone is imported and inspected, when it is built, with its
          # stub's signatures (_native.pyi) merged in; without a build, the stub alone.
          paths: [python]
          options:
            # The docstrings' reST roles as cross-references (docs/_ext/rest_roles.py).
            extensions:
              - docs/_ext/rest_roles.py:RestRoles
            # No docstring section syntax warns on this code base with sphinx (google does).
            docstring_style: sphinx
            # Private and dunder names (a stub's __doc__ and __module__, __version__) left out.
            filters: ["!^_"]
            merge_init_into_class: true
            show_source: false
            show_if_no_docstring: true
            show_signature_annotations: true
            separate_signature: true
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            heading_level: 2
