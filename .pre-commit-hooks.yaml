# pre-commit hooks provided by fsmlang (https://pre-commit.com).
# Use them from another repository's .pre-commit-config.yaml:
#   - repo: https://github.com/fsmlang/fsmlang
#     rev: v0.1.0
#     hooks:
#       - id: fsmlang-check
#       - id: fsmlang-fmt
- id: fsmlang-check
  name: fsmlang check
  description: Verify FSP specifications (deadlock, safety, progress, LTL) with fsmlang.
  entry: fsmlang check
  language: python
  files: \.(fsp|lts)$
  require_serial: false
- id: fsmlang-fmt
  name: fsmlang fmt
  description: Rewrite FSP specifications in fsmlang's canonical layout.
  entry: fsmlang fmt
  language: python
  files: \.(fsp|lts)$
