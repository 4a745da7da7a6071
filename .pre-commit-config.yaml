# pip install -e ".[dev]" && pre-commit install   # then every commit runs these checks.
# The hooks use the project's own environment (language: system), so they run offline and with
# the same ruff and mypy as CI (.ci/run runs the same three commands).
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: ruff format --force-exclude --check
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy (the package; configuration in pyproject.toml)
        entry: mypy secr_env
        language: system
        pass_filenames: false
        types: [python]
