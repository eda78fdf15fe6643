# tests/lint: checks on the text of the tree.
# fences: scripts/check-fences on src/ (also run at configure and build time);
# fences-refuse: it refuses a planted violation of each kind, with FILE:LINE.
test('fences', python, args : [check_fences, meson.project_source_root()], suite : ['lint'])
test('fences-refuse', python,
  args : [files('fences_refuse.py'), check_fences, meson.project_source_root()],
  suite : ['lint'], timeout : 120)
