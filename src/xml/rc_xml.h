/*
 * rc_xml.h -- the XML stage: the one module that uses libxml2 (rc_xml.c is
 * the only file that includes it; scripts/check-fences refuses any other).
 * The readers of scene files (src/scene/rc_scene.c) and study files
 * (src/study/rc_study_file.c) see documents and nodes only as the opaque
 * handles below, walked with the accessors (first child, next sibling,
 * name, attributes, line), so neither stage needs libxml2's headers.
 *
 * Handles: an rc_xml_doc is owned by whoever rc_xml_parse / rc_xml_read
 * gave it to (free with rc_xml_doc_free); an rc_xml_node is owned by its
 * document and valid while the document lives.  The walk visits every child
 * node, elements or not (text, comments): rc_xml_is(node, NULL) tells the
 * elements.
 *
 * A reader goes through the same passes for every document, each reporting
 * the first problem as RC_ERR_INPUT with FILE:LINE:
 *   1. rc_xml_read / rc_xml_parse: the text (not empty, not over INT32_MAX
 *      bytes, no NUL byte), then well-formedness by libxml2 with the network
 *      off and entities not expanded; libxml2's first error (not warning)
 *      becomes the message, at the line libxml2 gives (1 when it gives none);
 *   2. rc_xml_check: the root element's name, then every element's
 *      attributes against the attribute table derived from the embedded
 *      RELAX NG schema itself (unknown element, unknown attribute with the
 *      allowed ones, enumerated value with the allowed ones, missing required
 *      attribute), which is more specific than RELAX NG's "failed to validate
 *      attributes";
 *   3. rc_xml_check, last: RELAX NG validation against the same schema
 *      (structure), libxml2's first message at its line.
 * Pass 4 (values) is the reader's own.
 *
 * rc_xml_schema holds the parsed schema text (which owns every string of the
 * table), the table (one entry per element name; an element name defined
 * twice gets the union of the attributes, required only where every
 * definition requires it; RELAX NG then checks each context exactly) and the
 * compiled RELAX NG.  It is immutable after rc_xml_schema_create and may
 * check any number of documents.  The readers take theirs from
 * rc_xml_schema_shared, which compiles each embedded schema once per
 * process (compiling the scene schema costs more than reading a small
 * scene).  Global state: libxml2's structured-error hook, set and restored
 * around each parse; the table of shared schemas; and a lock that makes the
 * RELAX NG validations of pass 3 run one at a time, so that documents
 * checked from several threads never share a schema's libxml2 structures
 * at once.
 *
 * Lines: libxml2 numbers an element by the line that ends its start tag;
 * rc_xml_line gives that number and the messages of pass 2 carry it; those
 * of passes 1 and 3 carry the line libxml2 reports with its error.
 */
#ifndef RC_XML_H
#define RC_XML_H

#include <stddef.h>

#include "../core/rc_error.h"

/* A parsed document and one node of its tree (opaque; see above). */
typedef struct rc_xml_doc rc_xml_doc;
typedef struct rc_xml_node rc_xml_node;

/* ------------------------------------------------------------------ */
/* small helpers                                                        */

/* A malloc'd copy of the NUL-terminated s (caller frees); NULL when the
 * allocation fails. */
char *rc_xml_strdup(const char *s);

/* The line libxml2 gives `node` (see above); 0 for a NULL node. */
long rc_xml_line(const rc_xml_node *node);

/* The element's (or other node's) name, owned by the tree. */
const char *rc_xml_name(const rc_xml_node *node);

/* 1 when `node` is an element named `name` (any element when name is NULL),
 * 0 otherwise (text, comments, other names). */
int rc_xml_is(const rc_xml_node *node, const char *name);

/* The root element of `doc`; NULL when it has none. */
const rc_xml_node *rc_xml_root(rc_xml_doc *doc);

/* The first child node of `node` (any kind), NULL when it has none. */
const rc_xml_node *rc_xml_first(const rc_xml_node *node);

/* The next sibling node of `node` (any kind), NULL after the last. */
const rc_xml_node *rc_xml_next(const rc_xml_node *node);

/* Free a document from rc_xml_parse / rc_xml_read (no-op for NULL). */
void rc_xml_doc_free(rc_xml_doc *doc);

/* The libxml2 version this module was built against, e.g. "2.9.14". */
const char *rc_xml_version(void);

/* 1 when element `node` has the attribute `name` (even empty), else 0. */
int rc_xml_has_attr(const rc_xml_node *node, const char *name);

/* Attribute `name` of element `node` as a malloc'd string (caller frees),
 * entity references resolved; NULL when the attribute is absent or the
 * allocation fails. */
char *rc_xml_attr_dup(const rc_xml_node *node, const char *name);

/* The same with the two NULLs told apart: *out = the copy (caller frees)
 * or NULL when the attribute is absent (RC_OK); RC_ERR_NOMEM (with the
 * size) when the copy cannot be allocated. */
RC_NODISCARD rc_status rc_xml_attr_copy(const rc_xml_node *node, const char *name, char **out,
                                        rc_error *err);

/* Attribute `name` of element `node` as its text node's content, owned by
 * the tree (valid while the document lives): "" for an empty value, NULL
 * when the attribute is absent. */
const char *rc_xml_attr_text(const rc_xml_node *node, const char *name);

/* The path of a file named `rel` in the document at path `of`: rel itself
 * when it is absolute or `of` has no folder, else of's folder (up to its
 * last '/') followed by rel.  malloc'd (caller frees); NULL when the
 * allocation fails. */
char *rc_xml_path_beside(const char *of, const char *rel);

/* ------------------------------------------------------------------ */
/* pass 1: parsing                                                      */

/* Parse the `size` bytes at `text` (need not be NUL-terminated) as the
 * document `path` (the name messages carry) into *doc (caller frees with
 * rc_xml_doc_free).  Fails with RC_ERR_INPUT for an empty text (line 1, "empty
 * file: expected an XML document"), one over INT32_MAX bytes (line 0, "file
 * too large"), one with a NUL byte (line 1, "not a text file") and for
 * libxml2's first error (its message and line; line 1 and "not a well-formed
 * XML document" when libxml2 reports none); RC_ERR_NOMEM when the parser
 * cannot be allocated.  On failure *doc is NULL. */
RC_NODISCARD rc_status rc_xml_parse(rc_xml_doc **doc, const char *path, const char *text,
                                    size_t size, rc_error *err);

/* rc_xml_parse of the file `path` (read with rc_read_file, whose errors it
 * passes on: RC_ERR_INPUT naming a missing file or a directory, RC_ERR_IO
 * otherwise), or, when mem is not NULL, of the mem_size bytes at mem named
 * `path` (no file is read). */
RC_NODISCARD rc_status rc_xml_read(rc_xml_doc **doc, const char *path, const char *mem,
                                   size_t mem_size, rc_error *err);

/* ------------------------------------------------------------------ */
/* passes 2 and 3: the embedded schema                                  */

typedef struct rc_xml_schema rc_xml_schema;

/* Parse the RELAX NG text `rng` (NUL-terminated; the caller keeps it alive
 * while the schema lives), build its attribute table and compile it.  `what`
 * names the kind of document in messages ("scene": "embedded scene schema
 * does not parse", "document does not match the scene schema") and the
 * schema's own name ("scene.rng"); it is not copied.  Failure (a broken
 * embedded schema, a bug in recoil): RC_ERR_INTERNAL, or RC_ERR_NOMEM; *out
 * is NULL then. */
RC_NODISCARD rc_status rc_xml_schema_create(rc_xml_schema **out, const char *rng, const char *what,
                                            rc_error *err);

/* Free the schema and set *schema to NULL (no-op for NULL or *schema NULL). */
void rc_xml_schema_destroy(rc_xml_schema **schema);

/* The schema of the embedded text `rng` compiled once per process: the
 * first call for a given rng (the same pointer) creates it with
 * rc_xml_schema_create, later calls return that one; it lives until the
 * process exits (never freed; reachable, so not a leak).  A failed creation
 * is not kept: its error is returned, and the next call tries again.  At
 * most RC_XML_SHARED_MAX distinct texts (more: RC_ERR_INTERNAL).  Safe to
 * call from several threads (a lock guards the table). */
#define RC_XML_SHARED_MAX 4
RC_NODISCARD rc_status rc_xml_schema_shared(const rc_xml_schema **out, const char *rng,
                                            const char *what, rc_error *err);

/* Passes 2 and 3 of the document `doc` read from `file`: its root must be
 * <root_name> ("root element is <X>, expected <root_name>" at the root's
 * line), every element's attributes must match the table (messages as in the
 * file comment: "unknown element <x> in <parent>", "unknown attribute 'a' on
 * <e> (allowed: b, c)", "a=\"v\" on <e>: expected x|y", "<e> needs the
 * attribute 'a'", at the element's line), then the document must be valid
 * RELAX NG (libxml2's first message at its line, else line 1 and "document
 * does not match the WHAT schema").  All RC_ERR_INPUT; RC_ERR_NOMEM when a
 * validation context cannot be allocated.  The document is not changed. */
RC_NODISCARD rc_status rc_xml_check(const rc_xml_schema *schema, rc_xml_doc *doc,
                                    const char *root_name, const char *file, rc_error *err);

#endif /* RC_XML_H */
