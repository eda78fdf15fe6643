# tests/force: the force, torque and energy books (src/force/rc_force.h)
# against Eq. 9 and closed-body references, and the workspace's results.
force_tests = {
  'force_books' : files('test_force.c'),
}
foreach name, src : force_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, suite : ['unit', 'sanitize'], timeout : 300)
endforeach
