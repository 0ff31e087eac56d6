// mesh_head.hh - a mesh file's head checked before it is read (C++ only).
#ifndef SGI_MESH_HEAD_HH
#define SGI_MESH_HEAD_HH

#include <cstdint>
#include <string>

namespace sgi_head {

struct head {
    long long vertices = -1, faces = -1; // as declared; -1: the format declares none
    bool rewritten = false; // a text OFF with comments, or its counts on the keyword line: read `text`
    std::string text;                    // the file without its comments
};

// Checks the counts a file of format `ext` (off, ply, stl, obj) declares
// against its `size` in bytes, and a text OFF's lines against its header.
// False with the reason in `why`.
bool check(const char *path, const std::string &ext, long size, head &h, std::string &why);

} // namespace sgi_head

#endif
