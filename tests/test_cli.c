/* test_cli - the tools' helpers: outputs that appear whole or not at all,
 * streams read by their head, option values, the progress printer, the
 * shaded picture of a geometry image. */
#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "cli.h"
#include "gim.h"
#include "helpers.h"
#include "progress.h"

/* the names in a folder, but . and .., joined by spaces */
static void listing(const char *dir, char *out, size_t len)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    out[0] = 0;
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            snprintf(out + strlen(out), len - strlen(out), "%s ", e->d_name);
    closedir(d);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[4096];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

/* An output is whole at its path or not there: written beside it, renamed
 * when closed whole; a failed one leaves nothing and the old file as it
 * was; deferred outputs appear only at the commit, all together. */
static void outputs_whole_or_not_at_all(void **state)
{
    (void)state;
    char dir[1024], a[1100], b[1100], names[4096], err[512];
    snprintf(dir, sizeof dir, "%s", th_tmp("out"));
    assert_int_equal(mkdir(dir, 0755), 0);
    snprintf(a, sizeof a, "%s/a.txt", dir);
    snprintf(b, sizeof b, "%s/b.txt", dir);
    FILE *f = cli_create(a, err, sizeof err);
    assert_non_null(f);
    fputs("first", f);
    listing(dir, names, sizeof names);
    assert_null(strstr(names, "a.txt ")); /* not at its path while being written */
    assert_non_null(strstr(names, ".a.txt."));
    assert_int_equal(cli_close_written(f, 1, a, err, sizeof err), 0);
    listing(dir, names, sizeof names);
    assert_string_equal(names, "a.txt ");
    assert_string_equal(slurp(a), "first");
    /* a failed write: the old file stays, nothing else is left */
    f = cli_create(a, err, sizeof err);
    fputs("second", f);
    assert_int_equal(cli_close_written(f, 0, a, err, sizeof err), -1);
    assert_non_null(strstr(err, "write failed"));
    listing(dir, names, sizeof names);
    assert_string_equal(names, "a.txt ");
    assert_string_equal(slurp(a), "first");
    /* the mode a new file gets under the umask */
    struct stat st;
    assert_int_equal(stat(a, &st), 0);
    mode_t mask = umask(0);
    umask(mask);
    assert_int_equal(st.st_mode & 0777, 0666 & ~mask);
    /* deferred: both appear at the commit, not before */
    cli_defer_outputs();
    f = cli_create(a, err, sizeof err);
    fputs("third", f);
    assert_int_equal(cli_close_written(f, 1, a, err, sizeof err), 0);
    f = cli_create(b, err, sizeof err);
    fputs("other", f);
    assert_int_equal(cli_close_written(f, 1, b, err, sizeof err), 0);
    assert_string_equal(slurp(a), "first");
    assert_null(slurp(b));
    assert_int_equal(cli_commit_outputs(err, sizeof err), 0);
    assert_string_equal(slurp(a), "third");
    assert_string_equal(slurp(b), "other");
    listing(dir, names, sizeof names);
    assert_true(!strcmp(names, "a.txt b.txt ") || !strcmp(names, "b.txt a.txt "));
    /* paths that cannot be written, said before any work */
    char nowhere[1100];
    snprintf(nowhere, sizeof nowhere, "%s/none/x.txt", dir);
    assert_int_equal(cli_check_output(nowhere, err, sizeof err), -1);
    assert_non_null(strstr(err, "does not exist"));
    assert_null(cli_create(nowhere, err, sizeof err));
    assert_int_equal(cli_check_output(dir, err, sizeof err), -1);
    assert_non_null(strstr(err, "is a directory"));
    assert_int_equal(cli_check_output(a, err, sizeof err), 0);
    assert_int_equal(cli_check_output("plain-name-here.txt", err, sizeof err), 0);
    remove(a);
    remove(b);
}

/* A stream is read by its head: a whole one as it is, a prefix as far as
 * it goes, a longer file one byte past its end, and a file that is not
 * one refused at its first bytes. */
static void streams_read_by_their_head(void **state)
{
    (void)state;
    size_t len, got;
    uint8_t *s = th_encode_shape(GIM_BLOB, 33, 1500, 0, &len);
    char path[1024], err[512];
    snprintf(path, sizeof path, "%s", th_tmp("s.sgi"));
    size_t cuts[] = {1, 3, 20, len / 2, len};
    for (size_t i = 0; i < sizeof cuts / sizeof cuts[0]; i++) {
        FILE *f = fopen(path, "wb");
        fwrite(s, 1, cuts[i], f);
        fclose(f);
        uint8_t *r = cli_read_stream(path, &got, err, sizeof err);
        if (!r)
            fail_msg("a %zu-byte prefix: %s", cuts[i], err);
        assert_int_equal(got, cuts[i]);
        assert_memory_equal(r, s, got);
        free(r);
    }
    FILE *f = fopen(path, "wb");
    fwrite(s, 1, len, f);
    for (int i = 0; i < 100000; i++)
        fputc(i, f);
    fclose(f);
    uint8_t *r = cli_read_stream(path, &got, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(got, len + 1);
    sgi_info info;
    assert_int_equal(cli_check_stream(r, got, &info, err, sizeof err), -1);
    assert_non_null(strstr(err, "trailing bytes"));
    free(r);
    s[0] = 'X';
    f = fopen(path, "wb");
    fwrite(s, 1, len, f);
    fclose(f);
    assert_null(cli_read_stream(path, &got, err, sizeof err));
    assert_non_null(strstr(err, "bad magic"));
    assert_null(cli_read_stream(th_tmp("missing.sgi"), &got, err, sizeof err));
    assert_non_null(strstr(err, "No such file"));
    free(s);
}

static void option_values(void **state)
{
    (void)state;
    assert_int_equal(cli_parse_count("0", 10), 0);
    assert_int_equal(cli_parse_count("10", 10), 10);
    assert_int_equal(cli_parse_count("11", 10), -1);
    assert_int_equal(cli_parse_count("-1", 10), -1);
    assert_int_equal(cli_parse_count("", 10), -1);
    assert_int_equal(cli_parse_count(NULL, 10), -1);
    assert_int_equal(cli_parse_count("5x", 10), -1);
    assert_int_equal(cli_parse_count("99999999999999999999", 1L << 40), -1);
    assert_string_equal(cli_ext("a/b.PLY"), "PLY");
    assert_string_equal(cli_ext("a.d/b"), "");
    assert_string_equal(cli_ext("b"), "");
    const char *first = NULL, *second = NULL;
    assert_int_equal(cli_two_paths("x", &first, &second), 1);
    assert_int_equal(cli_two_paths("-o", &first, &second), 0);
    assert_int_equal(cli_two_paths("y", &first, &second), 1);
    assert_int_equal(cli_two_paths("z", &first, &second), 0);
    assert_string_equal(first, "x");
    assert_string_equal(second, "y");
}

/* stderr into a file while fn runs; its text */
static const char *captured(void (*fn)(int tty))
{
    static char buf[8192];
    fflush(stderr);
    int saved = dup(2);
    FILE *f = tmpfile();
    dup2(fileno(f), 2);
    fn(-1);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    rewind(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

static int tty_mode;
static void count_to_200(int unused)
{
    (void)unused;
    progress p;
    progress_start(&p, "work", "items", 0);
    p.tty = tty_mode;
    for (uint64_t i = 0; i <= 200; i++)
        progress_show(&p, i, 200);
}

static int count_of(const char *s, const char *what)
{
    int n = 0;
    for (const char *p = s; (p = strstr(p, what)); p++)
        n++;
    return n;
}

/* On a terminal, the bar redrawn once per percent, ending its line; in a
 * log, a line at 0, 25, 50, 75 and 100 %. */
static void progress_lines(void **state)
{
    (void)state;
    tty_mode = 1;
    const char *t = captured(count_to_200);
    assert_int_equal(count_of(t, "\r"), 101);
    assert_non_null(strstr(t, "\rwork [###############...............]  50% 100/200 items"));
    assert_int_equal(count_of(t, "\n"), 1);
    assert_int_equal(t[strlen(t) - 1], '\n');
    tty_mode = 0;
    t = captured(count_to_200);
    assert_string_equal(t, "work: 0% (0 of 200 items)\nwork: 25% (50 of 200 items)\nwork: 50% (100 of 200 items)\n"
                           "work: 75% (150 of 200 items)\nwork: 100% (200 of 200 items)\n");
}

/* The shaded picture: one pixel a sample; where the normal is known (the
 * sphere's poles, along z) the colour is the two lights' at that normal. */
static void picture_of_an_image(void **state)
{
    (void)state;
    gim g = th_shape(GIM_SPHERE, 65);
    char path[1024], err[512];
    snprintf(path, sizeof path, "%s", th_tmp("g.png"));
    assert_int_equal(gim_write_png(path, &g, err, sizeof err), 0);
    assert_int_equal(cli_commit_outputs(err, sizeof err), 0); /* deferred since the first test */
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    assert_true(png_image_begin_read_from_file(&im, path));
    assert_int_equal(im.width, 65);
    assert_int_equal(im.height, 65);
    im.format = PNG_FORMAT_RGB;
    unsigned char *px = malloc(PNG_IMAGE_SIZE(im));
    assert_true(png_image_finish_read(&im, NULL, px, 0, NULL));
    /* the centre sample is the +z pole: the normal along z, lit by L_z = 0.64
     * (warm if it points along +z, cool if its sign is the other) */
    const unsigned char *c = px + 3 * (32 * 65 + 32);
    double warm[3] = {0.08 + 0.92 * 0.64, 0.08 + 0.75 * 0.64, 0.08 + 0.45 * 0.64},
           cool[3] = {0.08 + 0.35 * 0.64, 0.08 + 0.55 * 0.64, 0.08 + 0.9 * 0.64};
    int is_warm = 1, is_cool = 1;
    for (int k = 0; k < 3; k++) {
        is_warm &= fabs(c[k] - 255 * warm[k]) <= 2;
        is_cool &= fabs(c[k] - 255 * cool[k]) <= 2;
    }
    if (!is_warm && !is_cool)
        fail_msg("centre pixel %d %d %d", c[0], c[1], c[2]);
    /* and nearly every pixel lit by one light or the other (the ambient
     * alone is 20 20 20: only where the normal is across the lights) */
    int lit = 0;
    for (int i = 0; i < 65 * 65; i++)
        lit += px[3 * i] + px[3 * i + 1] + px[3 * i + 2] > 3 * 20 + 30;
    assert_true(lit > 65 * 65 * 9 / 10);
    free(px);
    gim_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(outputs_whole_or_not_at_all),
        cmocka_unit_test(streams_read_by_their_head),
        cmocka_unit_test(option_values),
        cmocka_unit_test(progress_lines),
        cmocka_unit_test(picture_of_an_image),
    };
    return cmocka_run_group_tests_name("cli helpers", tests, NULL, NULL);
}
