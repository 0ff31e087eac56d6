// mesh_head.cc - what a mesh file declares, checked before anything is
// allocated for it: the counts of an OFF or PLY header, and of a binary
// STL, against the bytes the file has; a text OFF is checked line by line
// against its header (vertices, faces, nothing after) and its comments
// taken out, so that OpenMesh's reader sees what it expects.
#include "mesh_head.hh"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace sgi_head {

namespace {

const long kMaxCount = INT_MAX / 4; // the arrays index 3 ints a face in an int

std::string num(long long v) { return std::to_string(v); }

// the next line of `s` from `*pos`, without its end
bool next_line(const std::string &s, size_t *pos, std::string *line)
{
    if (*pos >= s.size())
        return false;
    size_t e = s.find('\n', *pos);
    if (e == std::string::npos)
        e = s.size();
    *line = s.substr(*pos, e - *pos);
    *pos = e + 1;
    if (!line->empty() && line->back() == '\r')
        line->pop_back();
    return true;
}

// a line's content before any '#', and whether it has any
std::string content(const std::string &line, bool *comment)
{
    size_t h = line.find('#');
    *comment = h != std::string::npos;
    std::string c = *comment ? line.substr(0, h) : line;
    size_t a = c.find_first_not_of(" \t"), b = c.find_last_not_of(" \t");
    return a == std::string::npos ? "" : c.substr(a, b - a + 1);
}

// the whitespace-separated words of a line
std::vector<std::string> words(const std::string &c)
{
    std::vector<std::string> w;
    std::istringstream in(c);
    for (std::string t; in >> t;)
        w.push_back(t);
    return w;
}

// a whole decimal integer, or false
bool integer(const std::string &t, long long *v)
{
    if (t.empty())
        return false;
    char *end;
    errno = 0;
    *v = std::strtoll(t.c_str(), &end, 10);
    return !*end && !errno;
}

// The keyword line of an OFF file: [ST][C][N][4][n]OFF, maybe BINARY, maybe
// followed by the counts.  True when the file starts with one.
bool off_keyword(const std::string &first, bool *binary, std::string *rest)
{
    std::vector<std::string> w = words(first);
    if (w.empty())
        return false;
    const std::string &k = w[0];
    if (k.size() < 3 || k.compare(k.size() - 3, 3, "OFF") != 0)
        return false;
    for (size_t i = 0; i + 3 < k.size(); i++)
        if (!std::strchr("STCN4n", k[i]))
            return false;
    *binary = w.size() > 1 && w[1] == "BINARY";
    rest->clear();
    for (size_t i = *binary ? 2 : 1; i < w.size(); i++)
        *rest += (rest->empty() ? "" : " ") + w[i];
    return true;
}

// the words of one line, as pointers into the text: at most `max`, the
// count returned (more than max when there are more); stops at '#'
int split(const char *p, const char *e, const char **w, const char **we, int max, bool *comment)
{
    int n = 0;
    *comment = false;
    while (p < e) {
        while (p < e && (*p == ' ' || *p == '\t' || *p == '\r'))
            p++;
        if (p == e)
            break;
        if (*p == '#') {
            *comment = true;
            break;
        }
        const char *b = p;
        while (p < e && *p != ' ' && *p != '\t' && *p != '\r' && *p != '#')
            p++;
        if (n < max)
            w[n] = b, we[n] = p;
        n++;
    }
    return n;
}

bool int_word(const char *b, const char *e, long long *v)
{
    char *end;
    errno = 0;
    *v = std::strtoll(b, &end, 10);
    return b < e && end == e && !errno;
}

bool number_word(const char *b, const char *e)
{
    char *end;
    std::strtod(b, &end);
    return b < e && end == e;
}

// A text OFF, line by line: the counts, each vertex line three numbers or
// more, each face line a corner count of 3 or more and that many vertex
// indices in range, nothing but blank lines and comments after the faces.
// A file with comments is given to the reader without them.
bool check_off_text(const std::string &s, size_t pos, const std::string &counts_on_keyword,
                    long size, head &h, std::string &why)
{
    enum { MAXW = 64 };
    const char *w[MAXW], *we[MAXW];
    const char *p = s.data() + pos, *end = s.data() + s.size();
    bool comment, any_comment = false, face_extras = false;
    long lineno = 1;
    long long nv = -1, nf = -1, ne = 0, v = 0, f = 0;
    std::string counts = counts_on_keyword;
    auto word = [&](int i) { return std::string(w[i], we[i]); };
    auto line_text = [&](const char *b, const char *e) { return std::string(b, std::min(e, b + 60)); };
    if (!counts.empty()) {
        int n = split(counts.data(), counts.data() + counts.size(), w, we, MAXW, &comment);
        if (n < 2 || !int_word(w[0], we[0], &nv) || !int_word(w[1], we[1], &nf) || (n > 2 && !int_word(w[2], we[2], &ne))) {
            why = "the OFF header's counts are not '<vertices> <faces> <edges>' ('" + counts + "')";
            return false;
        }
    }
    auto check_counts = [&]() {
        if (nv < 0 || nf < 0 || ne < 0) {
            why = "the OFF header declares a negative count (" + num(nv) + " vertices, " + num(nf) + " faces)";
            return false;
        }
        // a vertex line is at least "0 0 0\n", a face line "3 0 1 2\n"
        if (nv > kMaxCount || nf > kMaxCount || 6 * nv + 8 * nf > size) {
            why = "the OFF header declares " + num(nv) + " vertices and " + num(nf) + " faces, which need " +
                  num(6 * nv + 8 * nf) + " bytes or more; the file has " + num(size);
            return false;
        }
        return true;
    };
    if (nv >= 0 && !check_counts())
        return false;
    while (p < end) {
        const char *b = p, *e = (const char *)std::memchr(p, '\n', (size_t)(end - p));
        if (!e)
            e = end;
        p = e + 1;
        lineno++;
        int n = split(b, e, w, we, MAXW, &comment);
        any_comment |= comment;
        if (n == 0)
            continue;
        if (nv < 0) {
            if (n < 2 || !int_word(w[0], we[0], &nv) || !int_word(w[1], we[1], &nf) ||
                (n > 2 && !int_word(w[2], we[2], &ne))) {
                why = "the OFF header's counts are not '<vertices> <faces> <edges>' (line " + num(lineno) + ": '" +
                      line_text(b, e) + "')";
                return false;
            }
            if (!check_counts())
                return false;
        } else if (v < nv) {
            if (n < 3) {
                why = "line " + num(lineno) + " should be vertex " + num(v) + " (three coordinates), not '" +
                      line_text(b, e) + "'";
                return false;
            }
            for (int i = 0; i < 3; i++)
                if (!number_word(w[i], we[i])) {
                    why = "vertex " + num(v) + " has the coordinate '" + word(i) + "' (line " + num(lineno) +
                          "): coordinates must be numbers";
                    return false;
                }
            v++;
        } else if (f < nf) {
            long long k, idx;
            if (!int_word(w[0], we[0], &k) || k < 3 || n < k + 1) {
                why = "line " + num(lineno) + " should be face " + num(f) +
                      " (a corner count of 3 or more, then as many vertex indices), not '" + line_text(b, e) + "'";
                return false;
            }
            for (long long i = 1; i <= k; i++)
                if (i >= MAXW || !int_word(w[i], we[i], &idx) || idx < 0 || idx >= nv) {
                    why = "face " + num(f) + " (line " + num(lineno) + ") refers to vertex '" +
                          (i < MAXW ? word((int)i) : std::string("?")) + "'; the header declares " + num(nv) +
                          " vertices (0 to " + num(nv - 1) + ")";
                    return false;
                }
            face_extras |= n > k + 1;
            f++;
        } else {
            why = "line " + num(lineno) + " comes after the " + num(nv) + " vertices and " + num(nf) +
                  " faces the OFF header declares: the file holds more than its header says";
            return false;
        }
    }
    if (nv < 0) {
        why = "the OFF file ends before its counts";
        return false;
    }
    if (v < nv || f < nf) {
        why = "the OFF header declares " + num(nv) + " vertices and " + num(nf) + " faces; the file holds " + num(v) +
              " and " + num(f);
        return false;
    }
    h.vertices = nv;
    h.faces = nf;
    if (!any_comment && !face_extras && counts_on_keyword.empty())
        return true;
    // again, as OpenMesh reads it: a plain OFF keyword, the counts on a line
    // of their own, each vertex its three coordinates and each face its
    // corners, without comments, colours or normals (which it cannot read
    // after a face's corners, and which the codec does not keep)
    std::string t = "OFF\n" + num(nv) + " " + num(nf) + " " + num(ne) + "\n";
    p = s.data() + pos;
    bool counted = counts_on_keyword.empty();
    v = f = 0;
    while (p < end) {
        const char *b = p, *e = (const char *)std::memchr(p, '\n', (size_t)(end - p));
        if (!e)
            e = end;
        p = e + 1;
        int n = split(b, e, w, we, MAXW, &comment);
        if (n == 0)
            continue;
        if (counted) { // the counts line itself is written above
            counted = false;
            continue;
        }
        long long k = 3;
        if (v++ >= nv)
            int_word(w[0], we[0], &k), k++;
        t.append(w[0], (size_t)(we[k - 1] - w[0]));
        t += '\n';
    }
    h.rewritten = true;
    h.text = std::move(t);
    return true;
}

// The size in bytes of a PLY scalar type, 0 if unknown.
int ply_type_size(const std::string &t)
{
    static const struct {
        const char *name;
        int bytes;
    } types[] = {{"char", 1},   {"uchar", 1},  {"int8", 1},   {"uint8", 1},   {"short", 2},
                 {"ushort", 2}, {"int16", 2},  {"uint16", 2}, {"int", 4},     {"uint", 4},
                 {"float", 4},  {"int32", 4},  {"uint32", 4}, {"float32", 4}, {"double", 8},
                 {"float64", 8}};
    for (auto &ty : types)
        if (t == ty.name)
            return ty.bytes;
    return 0;
}

// A PLY header: its format, each element's count and the least bytes one
// element takes (binary: its scalars and list counts; text: two characters
// a property), checked against the file's size.
bool check_ply(const std::string &s, long size, head &h, std::string &why)
{
    size_t end = s.find("end_header");
    if (end == std::string::npos) {
        why = "the PLY header has no end_header line within its first " + num((long long)s.size()) + " bytes";
        return false;
    }
    size_t pos = 0;
    std::string line;
    bool binary = false;
    long long need = 0, count = -1, per = 0;
    std::string element;
    auto close_element = [&]() {
        need += count * per;
        if (element == "vertex")
            h.vertices = count;
        if (element == "face")
            h.faces = count;
    };
    while (pos <= end && next_line(s, &pos, &line)) {
        std::vector<std::string> w = words(line);
        if (w.empty())
            continue;
        if (w[0] == "format") {
            binary = w.size() > 1 && w[1] != "ascii";
        } else if (w[0] == "element") {
            if (count >= 0)
                close_element();
            if (w.size() < 3 || !integer(w[2], &count) || count < 0 || count > kMaxCount) {
                why = "the PLY header's line '" + line + "' does not declare a count from 0 to " + num(kMaxCount);
                return false;
            }
            element = w[1];
            per = 0;
        } else if (w[0] == "property" && count >= 0) {
            if (!binary)
                per += 2;
            else if (w.size() > 1 && w[1] == "list")
                per += w.size() > 2 ? ply_type_size(w[2]) : 1;
            else
                per += w.size() > 1 ? ply_type_size(w[1]) : 1;
        }
    }
    if (count >= 0)
        close_element();
    long long body = size - (long long)(s.find('\n', end) + 1);
    if (need > body) {
        why = "the PLY header declares " + num(h.vertices < 0 ? 0 : h.vertices) + " vertices and " +
              num(h.faces < 0 ? 0 : h.faces) + " faces, which need " + num(need) + " bytes or more after it; the file has " +
              num(body);
        return false;
    }
    return true;
}

// A binary STL: 80 bytes, a triangle count, 50 bytes a triangle.
bool check_stl(const std::string &s, long size, head &h, std::string &why)
{
    bool text = s.compare(0, 5, "solid") == 0 && s.find("facet") != std::string::npos;
    if (text || size < 84)
        return true; // a text STL declares no count
    uint32_t n = (uint8_t)s[80] | (uint8_t)s[81] << 8 | (uint8_t)s[82] << 16 | (uint32_t)(uint8_t)s[83] << 24;
    if (84 + 50 * (long long)n != size) {
        why = "a binary STL of " + num(n) + " triangles has " + num(84 + 50 * (long long)n) + " bytes; the file has " +
              num(size);
        return false;
    }
    h.faces = n;
    return true;
}

} // namespace

bool check(const char *path, const std::string &ext, long size, head &h, std::string &why)
{
    h = head();
    // a text OFF is read whole (its lines are checked); the other formats'
    // heads are in their first bytes
    bool off = ext == "off";
    std::ifstream in(path, std::ios::binary);
    std::string s;
    if (off) {
        std::ostringstream all;
        all << in.rdbuf();
        s = all.str();
    } else {
        s.resize(65536);
        in.read(&s[0], (std::streamsize)s.size());
        s.resize((size_t)in.gcount());
    }
    if (ext == "ply")
        return check_ply(s, size, h, why);
    if (ext == "stl")
        return check_stl(s, size, h, why);
    if (!off)
        return true;
    size_t pos = 0;
    std::string first, rest;
    bool binary = false, comment;
    while (first.empty() && next_line(s, &pos, &first))
        first = content(first, &comment);
    if (!off_keyword(first, &binary, &rest)) {
        why = "not an OFF file: it starts with '" + first.substr(0, 40) + "', not OFF";
        return false;
    }
    if (binary) { // the counts are three 32-bit integers after the keyword
        size_t at = s.find("BINARY") + 6;
        while (at < s.size() && std::isspace((unsigned char)s[at]))
            at++;
        if (s.size() < at + 12) {
            why = "a binary OFF too short for its counts";
            return false;
        }
        auto be32 = [&](size_t p) {
            return (int32_t)((uint32_t)(uint8_t)s[p] << 24 | (uint8_t)s[p + 1] << 16 | (uint8_t)s[p + 2] << 8 |
                             (uint8_t)s[p + 3]);
        };
        long long nv = be32(at), nf = be32(at + 4);
        if (nv < 0 || nf < 0 || nv > kMaxCount || nf > kMaxCount || 12 * nv + 16 * nf > size) {
            why = "the binary OFF header declares " + num(nv) + " vertices and " + num(nf) + " faces; the file has " +
                  num(size) + " bytes";
            return false;
        }
        h.vertices = nv;
        h.faces = nf;
        return true;
    }
    return check_off_text(s, pos, rest, size, h, why);
}

} // namespace sgi_head
