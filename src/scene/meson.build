scene_schema_c = custom_target('scene_schema',
  input : 'scene.rng',
  output : 'rc_scene_schema.c',
  command : [python, files('../../scripts/embed-text.py'), 'rc_scene_schema_rng', '@INPUT@', '@OUTPUT@'])
# rc_xml.c: the libxml2 plumbing shared by the scene and study readers
recoil_sources += files('rc_scene.c', 'rc_target.c', 'rc_xml.c', 'rc_names.c') + [scene_schema_c]
# sensitivity-study files (rc_study_file.h) and their embedded schema
study_schema_c = custom_target('study_schema',
  input : 'study.rng',
  output : 'rc_study_schema.c',
  command : [python, files('../../scripts/embed-text.py'), 'rc_study_schema_rng', '@INPUT@', '@OUTPUT@'])
recoil_sources += files('rc_study_file.c') + [study_schema_c]
