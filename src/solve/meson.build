recoil_sources += files('rc_model.c')
