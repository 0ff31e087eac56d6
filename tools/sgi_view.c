/* sgi-view - one web page that shows a stream: the viewer (web/viewer.html)
 * with the stream, the WebAssembly decoder, its modules and three.js inside
 * it, so that it opens from the disk in any browser, with no server.
 *
 * A page opened from file:// may not fetch its modules, so each one is put
 * in as a data: URL: three.js through the page's import map (its modules
 * import it by name), and the viewer's two relative imports (./SGILoader.mjs
 * in the page, ./sgi.mjs in the loader) by their text, which a data: URL
 * cannot resolve. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: sgi-view IN.sgi -o OUT.html [--web DIR]\n"
               "Writes one self-contained web page that draws the stream as it decodes it\n"
               "(orbit with the mouse, choose a level); open it in any browser.\n"
               "  --web DIR  the viewer's files (make web-three builds them): sgi.wasm,\n"
               "             sgi.mjs, SGILoader.mjs, viewer.html, three/; default $SGI_WEB,\n"
               "             else ../web or ../share/sgi/web beside this program\n"
               "exit status: 0 ok, 1 failure (a bad stream, a viewer file missing), 2 usage error\n");
}

typedef struct {
    char *p;
    size_t n;
} text;

static int load(const char *dir, const char *name, text *t, char *err, size_t errlen)
{
    char path[PATH_MAX];
    if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path) {
        snprintf(err, errlen, "--web: the path is too long");
        return -1;
    }
    FILE *f = fopen(path, "rb");
    long n = -1;
    if (f && fseek(f, 0, SEEK_END) == 0)
        n = ftell(f);
    t->p = f && n >= 0 && fseek(f, 0, SEEK_SET) == 0 ? malloc((size_t)n + 1) : NULL;
    t->n = t->p ? fread(t->p, 1, (size_t)n, f) : 0;
    int ok = t->p && t->n == (size_t)n;
    if (f)
        fclose(f);
    if (!ok) {
        free(t->p);
        t->p = NULL;
        snprintf(err, errlen, "%s: cannot read it (make web-three builds the viewer's files)", path);
        return -1;
    }
    t->p[t->n] = 0;
    return 0;
}

/* "data:TYPE;base64,..." of n bytes */
static char *data_url(const char *type, const void *bytes, size_t n)
{
    static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const unsigned char *s = bytes;
    size_t head = strlen(type) + 13;
    char *out = malloc(head + 4 * ((n + 2) / 3) + 1), *o;
    if (!out)
        return NULL;
    o = out + sprintf(out, "data:%s;base64,", type);
    for (size_t i = 0; i < n; i += 3) {
        unsigned v = (unsigned)s[i] << 16 | (i + 1 < n ? s[i + 1] : 0) << 8 | (i + 2 < n ? s[i + 2] : 0);
        *o++ = b64[v >> 18 & 63];
        *o++ = b64[v >> 12 & 63];
        *o++ = i + 1 < n ? b64[v >> 6 & 63] : '=';
        *o++ = i + 2 < n ? b64[v & 63] : '=';
    }
    *o = 0;
    return out;
}

/* t with its first `what` replaced by `with`; -1 with a message if absent */
static int replace(text *t, const char *what, const char *with, const char *name, char *err, size_t errlen)
{
    char *at = strstr(t->p, what);
    if (!at) {
        snprintf(err, errlen, "%s: no %s in it (not this version's viewer?)", name, what);
        return -1;
    }
    size_t a = (size_t)(at - t->p), lw = strlen(what), lr = strlen(with);
    char *p = malloc(t->n - lw + lr + 1);
    if (!p) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(p, t->p, a);
    memcpy(p + a, with, lr);
    memcpy(p + a + lr, at + lw, t->n - a - lw + 1);
    free(t->p);
    t->p = p;
    t->n += lr - lw;
    return 0;
}

/* "'data:text/javascript;base64,...'" of a module's text */
static char *module_literal(const text *m)
{
    char *u = data_url("text/javascript", m->p, m->n), *q = u ? malloc(strlen(u) + 3) : NULL;
    if (q)
        sprintf(q, "'%s'", u);
    free(u);
    return q;
}

/* the directory of the viewer's files: --web, $SGI_WEB, or beside us */
static const char *web_dir(const char *given, char *buf, size_t len)
{
    if (given)
        return given;
    if (getenv("SGI_WEB"))
        return getenv("SGI_WEB");
    char exe[PATH_MAX - 32]; /* room for the suffixes below */
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return "build/web";
    exe[n] = 0;
    char *slash = strrchr(exe, '/');
    if (slash)
        *slash = 0;
    snprintf(buf, len, "%s/../web/viewer.html", exe);
    if (access(buf, R_OK) == 0) {
        snprintf(buf, len, "%s/../web", exe);
        return buf;
    }
    snprintf(buf, len, "%s/../share/sgi/web", exe);
    return buf;
}

enum { WASM, SGI_MJS, LOADER, PAGE, THREE, ORBIT, NFILES };
static const char *const files[NFILES] = {"sgi.wasm", "sgi.mjs", "SGILoader.mjs", "viewer.html",
                                          "three/three.module.js", "three/addons/controls/OrbitControls.js"};

/* the page: the viewer with every file it loads inside it */
static int build_page(text f[NFILES], const char *name, const uint8_t *s, size_t len, char *err, size_t errlen)
{
    char *sgi = module_literal(&f[SGI_MJS]);
    int bad = !sgi || replace(&f[LOADER], "'./sgi.mjs'", sgi, files[LOADER], err, errlen);
    free(sgi);
    char *loader = bad ? NULL : module_literal(&f[LOADER]);
    bad = bad || !loader || replace(&f[PAGE], "'./SGILoader.mjs'", loader, files[PAGE], err, errlen);
    free(loader);
    char *three = data_url("text/javascript", f[THREE].p, f[THREE].n);
    char *orbit = data_url("text/javascript", f[ORBIT].p, f[ORBIT].n);
    char *wasm = data_url("application/wasm", f[WASM].p, f[WASM].n);
    char *stream = data_url("application/octet-stream", s, len);
    size_t n = (three ? strlen(three) : 0) + (orbit ? strlen(orbit) : 0) + strlen(name) * 6 + 256;
    char *map = malloc(n), *body = malloc(n + (wasm ? strlen(wasm) : 0) + (stream ? strlen(stream) : 0));
    bad = bad || !three || !orbit || !wasm || !stream || !map || !body;
    if (!bad) {
        sprintf(map, "<script type=\"importmap\">\n{ \"imports\": { \"three\": \"%s\",\n"
                     "  \"three/addons/controls/OrbitControls.js\": \"%s\" } }\n</script>",
                three, orbit);
        /* the name, HTML-escaped, for the status line */
        char esc[PATH_MAX * 6], *e = esc;
        for (const char *c = name; *c && e < esc + sizeof esc - 7; c++)
            e += *c == '&' ? sprintf(e, "&amp;") : *c == '"' ? sprintf(e, "&quot;") : *c == '<' ? sprintf(e, "&lt;")
                 : *c == '>' ? sprintf(e, "&gt;") : sprintf(e, "%c", *c);
        *e = 0;
        sprintf(body, "<body data-name=\"%s\" data-wasm=\"%s\" data-src=\"%s\">", esc, wasm, stream);
    }
    char *a = bad ? NULL : strstr(f[PAGE].p, "<script type=\"importmap\">");
    char *b = a ? strstr(a, "</script>") : NULL;
    if (!bad && !b)
        snprintf(err, errlen, "%s: no import map in it (not this version's viewer?)", files[PAGE]);
    if (b) {
        /* the map replaced, then the body's tag given the data */
        *a = 0;
        text t = {NULL, 0};
        size_t total = strlen(f[PAGE].p) + strlen(map) + strlen(b + 9) + 1;
        t.p = malloc(total);
        if (t.p) {
            t.n = (size_t)sprintf(t.p, "%s%s%s", f[PAGE].p, map, b + 9);
            free(f[PAGE].p);
            f[PAGE] = t;
            bad = replace(&f[PAGE], "<body>", body, files[PAGE], err, errlen);
        } else {
            bad = 1;
        }
    } else {
        bad = 1;
    }
    if (bad && !err[0])
        snprintf(err, errlen, "out of memory");
    free(three), free(orbit), free(wasm), free(stream), free(map), free(body);
    return bad ? -1 : 0;
}

int main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *web = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return CLI_OK;
        } else if (!strcmp(argv[i], "-o") && i + 1 < argc) {
            out = argv[++i];
        } else if (!strcmp(argv[i], "--web") && i + 1 < argc) {
            web = argv[++i];
        } else if (argv[i][0] == '-' || in) {
            usage(stderr);
            return CLI_USAGE;
        } else {
            in = argv[i];
        }
    }
    int bad = cli_need_in_out("sgi-view", in, out, usage);
    if (bad)
        return bad;
    char err[PATH_MAX + 256] = "", dirbuf[PATH_MAX];
    if (cli_check_output(out, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-view: %s\n", err);
        return CLI_FAIL;
    }
    size_t len;
    sgi_info info;
    uint8_t *s = cli_read_stream(in, &len, err, sizeof err);
    if (!s || cli_check_stream(s, len, &info, err, sizeof err) < 0) {
        fprintf(stderr, "sgi-view: %s%s%s\n", s ? in : "", s ? ": " : "", err);
        free(s);
        return CLI_FAIL;
    }
    const char *dir = web_dir(web, dirbuf, sizeof dirbuf);
    text f[NFILES] = {{NULL, 0}};
    int rc = 0;
    for (int k = 0; k < NFILES && rc == 0; k++)
        rc = load(dir, files[k], &f[k], err, sizeof err);
    const char *base = strrchr(in, '/');
    if (rc == 0)
        rc = build_page(f, base ? base + 1 : in, s, len, err, sizeof err);
    if (rc == 0)
        rc = cli_write_file(out, (const uint8_t *)f[PAGE].p, f[PAGE].n, err, sizeof err);
    for (int k = 0; k < NFILES; k++)
        free(f[k].p);
    free(s);
    if (rc < 0) {
        fprintf(stderr, "sgi-view: %s\n", err);
        return CLI_FAIL;
    }
    printf("%s: %zu bytes, the %zu-byte stream %s inside\n", out, f[PAGE].n, len, in);
    return CLI_OK;
}
