/*
 * rc_study_impl.h -- what the study driver's files share (rc_study.c, the
 * run; rc_study_ckpt.c, checkpoints; rc_study_summary.c, statistics); not
 * part of the study's interface.
 */
#ifndef RC_STUDY_IMPL_H
#define RC_STUDY_IMPL_H

#include "rc_study.h"

/* Replace err's message by "prefix: message" (err keeps its file and line). */
void rc_study__prefix_error(rc_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Write a checkpoint of b with the done flags `flags` (ndone of them set):
 * b's own, or a snapshot of a running block (rc_study_ckpt.c). */
RC_NODISCARD rc_status rc_study__save(const rc_study_block *b, const unsigned char *flags,
                                      uint64_t ndone, const rc_study_problem *p,
                                      const rc_study_options *opt, const char *path, rc_error *err);

#endif /* RC_STUDY_IMPL_H */
