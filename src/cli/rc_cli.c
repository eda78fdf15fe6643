/*
 * rc_cli.c -- option parsing and help text for the subcommands (rc_cli.h).
 */
#include "rc_cli.h"
#include "../core/rc_num.h"

#include "../scene/rc_target.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* geometry/cassini.xml, embedded at build time (scripts/embed-text.py) */
extern const char rc_builtin_cassini_xml[];

static rc_status parse_value(const rc_cli_option *o, const char *cmd, const char *text,
                             rc_error *err) {
  char *end = NULL;
  errno = 0;
  switch (o->kind) {
  case RC_CLI_STRING:
    *(const char **)o->value = text;
    return RC_OK;
  case RC_CLI_SIZE: {
    if (text[0] == '-') {
      break;
    }
    unsigned long long v = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE) {
      break;
    }
    *(size_t *)o->value = (size_t)v;
    return RC_OK;
  }
  case RC_CLI_U64: {
    if (text[0] == '-') {
      break;
    }
    unsigned long long v = strtoull(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE) {
      break;
    }
    *(uint64_t *)o->value = (uint64_t)v;
    return RC_OK;
  }
  case RC_CLI_INT: {
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || v > 2147483647L || v < -2147483647L) {
      break;
    }
    *(int *)o->value = (int)v;
    return RC_OK;
  }
  case RC_CLI_DOUBLE: {
    double v = rc_strtod(text, &end);
    if (end == text || *end != '\0' || !isfinite(v) || errno == ERANGE) {
      break;
    }
    *(double *)o->value = v;
    return RC_OK;
  }
  case RC_CLI_LIST: {
    rc_cli_list *l = o->value;
    if (l->n >= RC_CLI_LIST_MAX) {
      return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "%s: more than %d --%s options", cmd,
                          RC_CLI_LIST_MAX, o->name);
    }
    l->items[l->n++] = text;
    return RC_OK;
  }
  case RC_CLI_FLAG:
    break;
  }
  return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "%s: invalid value '%s' for --%s (%s)", cmd, text,
                      o->name, o->help);
}

rc_status rc_cli_parse(int argc, char **argv, const rc_cli_option *opts, size_t nopts, char **pos,
                       size_t maxpos, size_t *npos, int *help, rc_error *err) {
  const char *cmd = argv[0];
  *npos = 0;
  *help = 0;
  int only_pos = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!only_pos && strcmp(a, "--") == 0) {
      only_pos = 1;
      continue;
    }
    if (only_pos || a[0] != '-' || a[1] == '\0') {
      if (*npos >= maxpos) {
        return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "%s: unexpected argument '%s'", cmd, a);
      }
      pos[(*npos)++] = argv[i];
      continue;
    }
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      *help = 1;
      return RC_OK;
    }
    if (a[1] != '-') {
      return rc_error_set(err, RC_ERR_USAGE, NULL, 0,
                          "%s: unknown option '%s' (options start with --; see recoil %s --help)",
                          cmd, a, cmd);
    }
    const char *name = a + 2, *eq = strchr(name, '=');
    size_t len = eq ? (size_t)(eq - name) : strlen(name);
    const rc_cli_option *o = NULL;
    for (size_t k = 0; k < nopts; k++) {
      if (strlen(opts[k].name) == len && strncmp(opts[k].name, name, len) == 0) {
        o = &opts[k];
      }
    }
    if (o == NULL) {
      return rc_error_set(err, RC_ERR_USAGE, NULL, 0,
                          "%s: unknown option '--%.*s' (see recoil %s --help)", cmd, (int)len, name,
                          cmd);
    }
    if (o->kind == RC_CLI_FLAG) {
      if (eq) {
        return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "%s: --%s takes no value", cmd, o->name);
      }
      *(int *)o->value = 1;
      continue;
    }
    const char *text = eq ? eq + 1 : NULL;
    if (text == NULL) {
      if (i + 1 >= argc) {
        return rc_error_set(err, RC_ERR_USAGE, NULL, 0, "%s: --%s needs a value (%s)", cmd, o->name,
                            o->arg ? o->arg : "VALUE");
      }
      text = argv[++i];
    }
    rc_status st = parse_value(o, cmd, text, err);
    if (st != RC_OK) {
      return st;
    }
  }
  return RC_OK;
}

rc_status rc_cli_parse_scene(int argc, char **argv, const rc_cli_option *opts, size_t nopts,
                             const char **scene, int *help, rc_error *err) {
  char *pos[1];
  size_t npos = 0;
  *scene = NULL;
  rc_status st = rc_cli_parse(argc, argv, opts, nopts, pos, 1, &npos, help, err);
  if (st != RC_OK) {
    return st;
  }
  if (*help) {
    const rc_cli_command *cmd = rc_cli_find(argv[0]);
    if (cmd) {
      rc_cli_print_help(cmd, opts, nopts);
    }
    return RC_OK;
  }
  *scene = npos == 1 ? pos[0] : NULL;
  return RC_OK;
}

void rc_cli_scene_options_default(rc_cli_scene_options *so) {
  memset(so, 0, sizeof *so);
  so->mesh_scale = 1.0;
}

rc_status rc_cli_read_scene(rc_scene **out, const char *path, const rc_cli_scene_options *so,
                            rc_error *err) {
  rc_status status = RC_OK;
  rc_scene *s = NULL;
  *out = NULL;
  if (so && !(so->max_edge >= 0.0 && so->mesh_scale > 0.0)) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "--max-edge must be > 0 and --mesh-scale > 0 (got %g, %g)",
            so->max_edge, so->mesh_scale);
  }
  if (path) {
    RC_TRY(rc_scene_read(&s, path, err));
  } else {
    RC_TRY(rc_scene_read_memory(&s, RC_CLI_BUILTIN_SCENE, rc_builtin_cassini_xml,
                                strlen(rc_builtin_cassini_xml), err));
  }
  if (so) {
    for (size_t p = 0; p < s->nparts; p++) {
      for (size_t k = 0; k < s->parts[p].nprims; k++) {
        rc_primitive *pr = &s->parts[p].prims[k];
        if (so->max_edge > 0.0) {
          pr->max_edge = so->max_edge;
        }
        pr->max_edge *= so->mesh_scale;
      }
    }
    RC_TRY(rc_target_assign_list(s, so->set.items, so->set.n, err));
  }
  *out = s;
  s = NULL;
cleanup:
  rc_scene_destroy(&s);
  return status;
}

void rc_cli_print_help(const rc_cli_command *cmd, const rc_cli_option *opts, size_t nopts) {
  printf("usage: recoil %s %s\n\n%s\n\n%s\n\noptions:\n", cmd->name, cmd->usage, cmd->summary,
         cmd->description);
  for (size_t k = 0; k < nopts; k++) {
    char left[64];
    snprintf(left, sizeof left, "--%s%s%s", opts[k].name, opts[k].arg ? " " : "",
             opts[k].arg ? opts[k].arg : "");
    printf("  %-24s %s\n", left, opts[k].help);
  }
  printf("  %-24s %s\n", "--help", "print this help and exit");
}

int rc_cli_report(const rc_error *err) {
  char line[RC_ERROR_FILE_MAX + RC_ERROR_MSG_MAX + 32];
  rc_error_format(line, sizeof line, err);
  fprintf(stderr, "%s\n", line);
  return rc_status_exit_code(err->status);
}
