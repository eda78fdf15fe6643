# tests/mesherr: unit tests of src/mesherr (one program each; references computed in the test)
mesherr_tests = {
  'mesherr' : files('test_mesherr.c'),
}
foreach name, src : mesherr_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach
