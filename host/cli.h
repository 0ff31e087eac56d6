/* cli.h - small helpers shared by the command-line tools. */
#ifndef SGI_CLI_H
#define SGI_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sgi_decoder.h"

/* exit codes every tool uses */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

/* Non-zero when both paths name one existing file. */
int cli_same_file(const char *a, const char *b);

/* Non-zero (after saying so on stderr, as `tool`) when writing `out`
 * would overwrite the input `in`. */
int cli_refuse_overwrite(const char *tool, const char *in, const char *out);

/* Read an sgi stream: its header first, then no more than the header
 * declares and one byte (to show trailing bytes), so that a huge or
 * endless file is refused at its head.  A file shorter than its header
 * says is returned as it is (a prefix).  NULL with a message in err. */
uint8_t *cli_read_stream(const char *path, size_t *len, char *err, size_t errlen);

/* Outputs.  cli_create opens a temporary file beside `path` (NULL with a
 * message in err); cli_close_written closes it, `ok` saying whether every
 * write succeeded, and renames it onto `path` (0), or removes it (-1 with
 * a message).  Until the rename, an existing file at `path` stays as it
 * was; an exit or a fatal signal before it removes the temporary file; a
 * file size limit fails the write rather than killing the tool. */
FILE *cli_create(const char *path, char *err, size_t errlen);
int cli_close_written(FILE *f, int ok, const char *path, char *err, size_t errlen);

/* From now on, outputs closed whole wait for cli_commit_outputs, which
 * renames them all onto their paths: a tool with several outputs leaves
 * none of them when it fails. 0, or -1 with a message. */
void cli_defer_outputs(void);
int cli_commit_outputs(char *err, size_t errlen);

/* Keep freed memory in the heap rather than giving it back to the kernel
 * (glibc; elsewhere nothing): a tool that allocates and frees image-sized
 * buffers hundreds of times then pays their page faults once, not each
 * time (sgi-encode on bunny00 at 3 KB: 9.8 -> 8.7 s, 1.0 -> 0.2 s of
 * system time, 8 MB more peak memory). */
void cli_keep_heap(void);

/* 0 when `path` can be written (its directory exists and is writable, it
 * is not a directory), before any work; -1 with a message in err. */
int cli_check_output(const char *path, char *err, size_t errlen);

/* Write a whole file; -1 with a message in err. */
int cli_write_file(const char *path, const uint8_t *data, size_t len, char *err, size_t errlen);

/* For tools taking two paths: stores a non-option argument in the first
 * free one of *first, *second; returns 0 when it is an option or both
 * are taken (the caller then reports a usage error). */
int cli_two_paths(const char *arg, const char **first, const char **second);

/* After the options of a tool that takes IN and OUT: 0 when both are
 * given and OUT is not IN; otherwise the usage (a path missing) or the
 * refusal on stderr, and CLI_USAGE to exit with. */
int cli_need_in_out(const char *tool, const char *in, const char *out, void (*usage)(FILE *f));

/* Parse a non-negative integer option value; -1 when it is not one. */
long cli_parse_count(const char *s, long max);

/* The extension of a path, without the dot ("" if none). */
const char *cli_ext(const char *path);

/* A whole, intact stream: header, length and CRC-32 of each of its parts,
 * in order, and nothing after the last; *info the first part's header.
 * 0, or -1 with the reason in err. */
int cli_check_stream(const uint8_t *s, size_t len, sgi_info *info, char *err, size_t errlen);

#endif
