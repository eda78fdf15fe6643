# src/thermal: conduction network and the SUNDIALS (KINSOL, CVODE) layer
recoil_sources += files('rc_conduct.c', 'rc_sundials.c')
