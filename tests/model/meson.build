# tests/model: unit tests of src/model (one program each; references computed in the test)
model_tests = {
  'model_force' : files('test_model_force.c'),
}
foreach name, src : model_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach
