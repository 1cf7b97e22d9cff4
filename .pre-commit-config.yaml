# pre-commit install   (then these run on every commit; CI runs the same checks in .ci/checks)
# Local hooks: they use the tools of the active environment (pip install -e ".[test]").
repos:
  - repo: local
    hooks:
      - id: cargo-fmt
        name: cargo fmt
        entry: cargo fmt --all --check
        language: system
        types: [rust]
        pass_filenames: false
      - id: cargo-clippy
        name: cargo clippy
        entry: cargo clippy --workspace --all-targets --locked -- -D warnings
        language: system
        types: [rust]
        pass_filenames: false
      - id: ruff-check
        name: ruff check
        entry: ruff check
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format --check
        language: system
        types: [python]
      - id: mypy
        name: mypy (strict)
        entry: mypy
        language: system
        types: [python]
        pass_filenames: false
      - id: mkdocs
        name: mkdocs build --strict
        entry: bash -c 'site=$(mktemp -d) && mkdocs build --strict --quiet --site-dir "$site"; status=$?; rm -rf "$site"; exit $status'
        language: system
        files: ^(docs/|python/|mkdocs\.yml$)
        pass_filenames: false
