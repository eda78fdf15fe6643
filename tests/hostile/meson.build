# tests/hostile: hostile input files and environments (issue 14), each a
# regression test of one finding; in the release suite and under ASan+UBSan.
hostile_python = find_program('/usr/bin/python3')
test('hostile-plot-labels', hostile_python, args : [files('plot_labels.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-trace-file', hostile_python, args : [files('trace_file.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-outfiles', hostile_python, args : [files('outfiles.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-xml-entities', hostile_python, args : [files('xml_entities.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 120)
test('hostile-stdout-full', hostile_python, args : [files('stdout_full.py'), recoil_exe,
  files('../scenes/analytic-areas.xml'), files('../../validation/force/plate.xml'),
  files('../../validation/thermal/cube-cooling.xml')],
  suite : ['hostile', 'sanitize'], timeout : 300)
