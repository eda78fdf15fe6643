# tests/compare: unit tests of src/compare (references computed in the test)
compare_tests = {
  'compare' : files('test_compare.c'),
}
foreach name, src : compare_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach
