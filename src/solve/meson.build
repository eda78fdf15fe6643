recoil_sources += files('rc_model.c', 'rc_thermal.c', 'rc_thermal_breaks.c',
                        'rc_thermal_steady.c', 'rc_thermal_blanket.c', 'rc_mesherr.c')
