# tests/scene: unit tests of src/scene (one program each; references computed in the test)
scene_tests = {
  'scene' : files('test_scene.c'),
}
foreach name, src : scene_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach
