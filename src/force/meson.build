recoil_sources += files('rc_force.c')
