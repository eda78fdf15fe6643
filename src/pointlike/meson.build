# src/pointlike: the pointlike source method (owned by the pointlike work)
recoil_sources += files('rc_plfast.c', 'rc_plquad.c', 'rc_pointlike.c')
# paper mode: the seed paper's coefficient formulas (rc_paper.h)
recoil_sources += files('rc_paper.c')
