# pre-commit hooks: the checks .ci/run makes, on the files of a commit.
#   pip install pre-commit && pre-commit install
# Every hook runs the tools of the active environment (pip install -e ".[test,lint]"), so
# pre-commit and CI use the same versions.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: ruff check --force-exclude
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format --check --force-exclude
        language: system
        types: [python]
      - id: lint-imports
        name: import-linter (the layer contracts)
        entry: lint-imports
        language: system
        pass_filenames: false
        types: [python]
      - id: mypy-cslearn
        name: mypy --strict cslearn
        entry: mypy --strict cslearn
        language: system
        pass_filenames: false
        files: ^cslearn/
      - id: mypy-hero-sim
        name: mypy hero_sim
        entry: mypy --ignore-missing-imports --check-untyped-defs hero_sim
        language: system
        pass_filenames: false
        files: ^hero_sim/
