recoil_sources += files('rc_model.c', 'rc_thermal.c', 'rc_mesherr.c')
