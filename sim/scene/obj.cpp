// sim/scene/obj.cpp — Wavefront OBJ meshes: load_obj().
//
// tinyobjloader (float build) reads the file. It is lenient where a scene loader must not be (a coordinate
// that is not a number reads as 0, an index out of range is a warning without its line, a face of fewer than
// three vertices is skipped), so the text is first checked here, line by line, and every problem is reported
// with its line. What is kept:
//   - positions (`v`, single precision as tinyobjloader reads them), faces (`f`; polygons of n > 3 corners become
//     the fan (0, i, i+1), i = 1 .. n−2), and per-corner normals (`vn` via `v//n` or `v/t/n`).
//   - Comments run from # to the end of the line.
//   - Texture coordinates are checked but dropped; lines, points, groups, smoothing groups and materials are
//     ignored (`mtllib` files are not read; tinyobjloader never sees those lines).
//   - Normals: they are kept only if every corner of every face names one. A position used with different
//     normals by different corners is split into one vertex per (position, normal) pair, so that normals are
//     per vertex; a position always used with the same normal stays one vertex. Without normals (or when any
//     corner lacks one) the mesh has no normals and vertices are the positions.
//   - Positions no face uses are dropped; the others keep their order in the file (split vertices: ordered by
//     position, then by normal index).
// Errors are SceneError{obj file, line (0 for the file as a whole), the OBJ statement (`v`, `vn`, `vt`, `f`) or
// `file`, message}.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <tiny_obj_loader.h>

#include "glint_sim/scene.hpp"

namespace glint::sim {

namespace detail {
// Also declared in scene_loader.cpp, which needs to know whether the faces bring normals. use_normals = false
// ignores them (the positions stay unsplit). first_face_with_normals / first_face_without_normals receive the
// line of the first face whose corners all name a normal / of the first face with a corner that does not (0
// when there is none).
MeshData load_obj_faces(const std::string& path, bool use_normals, int& first_face_with_normals,
                        int& first_face_without_normals);
}  // namespace detail

namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& field, const std::string& message) {
    throw SceneError(path, line, field, message);
}

// Blanks as tinyobjloader's IS_SPACE knows them: a vertical tab or form feed is part of a token there, so a
// "vn\v1 0 0" it does not read as a normal must not count as one here either.
bool is_blank(char c) { return c == ' ' || c == '\t'; }

// The whitespace-separated tokens of a line, up to a `#` comment.
std::vector<std::string_view> tokens_of(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_blank(line[i])) ++i;
        if (i >= line.size() || line[i] == '#') break;
        std::size_t j = i;
        while (j < line.size() && !is_blank(line[j])) ++j;
        out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

std::string_view without_plus(std::string_view t) {
    if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
    return t;
}

bool parse_real(std::string_view t, double& out) {
    t = without_plus(t);
    const char* end = t.data() + t.size();
    const auto r = std::from_chars(t.data(), end, out);
    return r.ec == std::errc{} && r.ptr == end && std::isfinite(out);
}

bool parse_index(std::string_view t, long long& out) {
    t = without_plus(t);
    const char* end = t.data() + t.size();
    const auto r = std::from_chars(t.data(), end, out);
    return r.ec == std::errc{} && r.ptr == end;
}

std::string quoted(std::string_view t) { return "'" + std::string(t) + "'"; }

struct FaceInfo {
    int line;
    bool all_normals;
};

// An absolute (positive) index that refers past the elements read so far: legal if the file defines them later.
struct ForwardIndex {
    int line;
    long long index;
};

// Per kind of indexed element: 0 = v, 1 = vt, 2 = vn.
constexpr const char* element_names[3] = {"vertex", "texture coordinate", "normal"};
constexpr const char* element_counts[3] = {"vertices (v)", "texture coordinates (vt)", "normals (vn)"};

// Checks the text line by line; what tinyobjloader would read silently wrong is an error here.
class Checker {
public:
    explicit Checker(std::string path) : path_(std::move(path)) {}

    // Checks one line; true if it is a statement that is kept (v, vt, vn, f).
    bool line(int number, std::string_view text) {
        const auto t = tokens_of(text);
        if (t.empty()) return false;
        const std::string_view kw = t[0];
        if (kw == "v") {
            numbers(number, t, 3, 7, "v", "a vertex needs 3 coordinates x y z (optionally w, or r g b)");
            ++count_[0];
        } else if (kw == "vn") {
            numbers(number, t, 3, 3, "vn", "a normal needs 3 coordinates x y z");
            ++count_[2];
        } else if (kw == "vt") {
            numbers(number, t, 1, 3, "vt", "a texture coordinate needs 1 to 3 numbers u [v [w]]");
            ++count_[1];
        } else if (kw == "f") {
            face(number, t);
        } else {
            return false;
        }
        return true;
    }

    // Indices that referred forward must be in range once the whole file is read.
    void finish() const {
        for (int k = 0; k < 3; ++k) {
            for (const ForwardIndex& f : forward_[k]) {
                if (f.index > count_[k])
                    fail(path_, f.line, "f",
                         std::string(element_names[k]) + " index " + std::to_string(f.index) +
                             " is out of range: the file has " + std::to_string(count_[k]) + " " + element_counts[k]);
            }
        }
    }

    const std::vector<FaceInfo>& faces() const { return faces_; }

private:
    void numbers(int number, const std::vector<std::string_view>& t, std::size_t lo, std::size_t hi, const char* kw,
                 const char* need) const {
        const std::size_t n = t.size() - 1;
        if (n < lo || n > hi) fail(path_, number, kw, std::string(need) + ", got " + std::to_string(n) + " value(s)");
        for (std::size_t i = 1; i < t.size(); ++i) {
            double x = 0;
            if (!parse_real(t[i], x)) fail(path_, number, kw, quoted(t[i]) + " is not a finite number");
            // tinyobjloader stores single precision: a larger magnitude would become infinite there.
            if (std::fabs(x) > static_cast<double>(std::numeric_limits<float>::max()))
                fail(path_, number, kw, quoted(t[i]) + " is out of range: OBJ numbers are read in single precision");
        }
    }

    // k: 0 = v, 1 = vt, 2 = vn.
    void index(int number, std::string_view corner, std::string_view part, int k) {
        long long i = 0;
        if (!parse_index(part, i))
            fail(path_, number, "f", "corner " + quoted(corner) + ": " + quoted(part) + " is not an integer index");
        if (i == 0)
            fail(path_, number, "f", "corner " + quoted(corner) + ": index 0 is invalid (OBJ indices start at 1)");
        if (i < 0) {
            if (count_[k] + i < 0)
                fail(path_, number, "f",
                     std::string("corner ") + quoted(corner) + ": relative " + element_names[k] + " index " +
                         std::to_string(i) + " is out of range: " + std::to_string(count_[k]) + " " +
                         element_counts[k] + " precede it");
        } else if (i > count_[k]) {
            if (i > std::numeric_limits<int>::max())
                fail(path_, number, "f",
                     std::string(element_names[k]) + " index " + std::to_string(i) + " is out of range");
            forward_[k].push_back({number, i});
        }
    }

    void face(int number, const std::vector<std::string_view>& t) {
        const std::size_t corners = t.size() - 1;
        if (corners < 3)
            fail(path_, number, "f", "a face needs at least 3 vertices, this one has " + std::to_string(corners));
        if (corners > 255)
            fail(path_, number, "f", "a face may have at most 255 vertices, this one has " + std::to_string(corners));
        bool all_normals = true;
        for (std::size_t c = 1; c < t.size(); ++c) {
            const std::string_view corner = t[c];
            // v, v/t, v/t/n or v//n
            std::string_view parts[3];
            std::size_t n = 0, start = 0;
            for (std::size_t i = 0; i <= corner.size(); ++i) {
                if (i == corner.size() || corner[i] == '/') {
                    if (n == 3) fail(path_, number, "f", "corner " + quoted(corner) + " has more than 3 parts (v/t/n)");
                    parts[n++] = corner.substr(start, i - start);
                    start = i + 1;
                }
            }
            if (parts[0].empty() || (n == 2 && parts[1].empty()) || (n == 3 && parts[2].empty()))
                fail(path_, number, "f", "corner " + quoted(corner) + " is malformed (expected v, v/t, v/t/n or v//n)");
            index(number, corner, parts[0], 0);
            if (n >= 2 && !parts[1].empty()) index(number, corner, parts[1], 1);
            if (n == 3) index(number, corner, parts[2], 2);
            all_normals = all_normals && n == 3;
        }
        faces_.push_back({number, all_normals});
    }

    std::string path_;
    long long count_[3] = {0, 0, 0};  // v, vt, vn read so far
    std::vector<ForwardIndex> forward_[3];
    std::vector<FaceInfo> faces_;
};

// Lines end at \n, \r\n or a lone \r, as tinyobjloader reads them.
template <class F>
void for_each_line(std::string_view text, F&& f) {
    int number = 0;
    std::size_t i = 0;
    while (i < text.size()) {
        std::size_t j = i;
        while (j < text.size() && text[j] != '\n' && text[j] != '\r') ++j;
        f(++number, text.substr(i, j - i));
        if (j < text.size() && text[j] == '\r' && j + 1 < text.size() && text[j + 1] == '\n') ++j;
        i = j + 1;
    }
}

// The line tinyobjloader names in an error ("... line 12.)"), or 0.
int line_in(const std::string& message) {
    const std::size_t at = message.rfind("line ");
    if (at == std::string::npos) return 0;
    int line = 0;
    const char* begin = message.data() + at + 5;
    const auto r = std::from_chars(begin, message.data() + message.size(), line);
    return r.ec == std::errc{} ? line : 0;
}

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '.')) s.pop_back();
    return s;
}

}  // namespace

namespace detail {

MeshData load_obj_faces(const std::string& path, bool use_normals, int& first_face_with_normals,
                        int& first_face_without_normals) {
    first_face_with_normals = first_face_without_normals = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::error_code ec;
        fail(path, 0, "file",
             std::string("cannot open the OBJ file: ") +
                 (std::filesystem::exists(path, ec) ? "not readable" : "no such file"));
    }
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(path, 0, "file", "cannot read the OBJ file");

    // tinyobjloader reads only the statements kept (v, vt, vn, f), checked and without their comments (it only
    // knows whole-line comments); every other line reaches it empty, so its other parsers (skin weights `vw`,
    // materials, groups, lines, points) never see the file's bytes — `vw` with a huge joint id is undefined
    // behaviour there — and line numbers stay the file's.
    Checker check(path);
    std::string kept;
    kept.reserve(text.size());
    for_each_line(text, [&](int number, std::string_view line) {
        if (check.line(number, line)) kept.append(line.substr(0, line.find('#')));
        kept.push_back('\n');
    });
    check.finish();
    const std::vector<FaceInfo>& faces = check.faces();
    if (faces.empty()) fail(path, 0, "f", "the OBJ file has no faces, so no triangles");
    for (const FaceInfo& f : faces) {
        int& first = f.all_normals ? first_face_with_normals : first_face_without_normals;
        if (first == 0) first = f.line;
    }

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    std::istringstream stream(kept);
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, nullptr, /*triangulate=*/false,
                          /*default_vcols_fallback=*/false)) {
        fail(path, line_in(err), "file", "tinyobjloader: " + trimmed(err));
    }

    // Faces in file order (shapes follow the file, faces within a shape too).
    struct Corner {
        int v, vn;
    };
    std::vector<std::vector<Corner>> polys;
    polys.reserve(faces.size());
    for (const tinyobj::shape_t& s : shapes) {
        std::size_t offset = 0;
        for (const unsigned char count : s.mesh.num_face_vertices) {
            if (offset + count > s.mesh.indices.size()) fail(path, 0, "f", "tinyobjloader returned inconsistent faces");
            std::vector<Corner> poly;
            for (std::size_t k = 0; k < count; ++k) {
                const tinyobj::index_t& ix = s.mesh.indices[offset + k];
                poly.push_back({ix.vertex_index, ix.normal_index});
            }
            offset += count;
            polys.push_back(std::move(poly));
        }
    }
    if (polys.size() != faces.size())
        fail(path, 0, "f",
             "tinyobjloader read " + std::to_string(polys.size()) + " faces where the file has " +
                 std::to_string(faces.size()));

    const bool split = use_normals && first_face_without_normals == 0;
    const std::size_t positions = attrib.vertices.size() / 3, normals = attrib.normals.size() / 3;
    // Vertex keys: the position index, and the normal index when normals are kept.
    auto key = [&](const Corner& c, int line) -> std::uint64_t {
        if (c.v < 0 || static_cast<std::size_t>(c.v) >= positions) fail(path, line, "f", "vertex index out of range");
        std::uint64_t k = std::uint64_t{static_cast<std::uint32_t>(c.v)} << 32;
        if (split) {
            if (c.vn < 0 || static_cast<std::size_t>(c.vn) >= normals)
                fail(path, line, "f", "normal index out of range");
            k |= static_cast<std::uint32_t>(c.vn);
        }
        return k;
    };
    std::vector<std::uint64_t> keys;
    for (std::size_t f = 0; f < polys.size(); ++f)
        for (const Corner& c : polys[f]) keys.push_back(key(c, faces[f].line));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    if (keys.size() > std::numeric_limits<std::uint32_t>::max()) fail(path, 0, "v", "too many vertices");

    MeshData mesh;
    mesh.positions.reserve(keys.size());
    for (const std::uint64_t k : keys) {
        const std::size_t v = static_cast<std::size_t>(k >> 32);
        mesh.positions.push_back({static_cast<double>(attrib.vertices[3 * v]),
                                  static_cast<double>(attrib.vertices[3 * v + 1]),
                                  static_cast<double>(attrib.vertices[3 * v + 2])});
        if (split) {
            const std::size_t n = static_cast<std::size_t>(k & 0xFFFFFFFFu);
            mesh.normals.push_back({static_cast<double>(attrib.normals[3 * n]),
                                    static_cast<double>(attrib.normals[3 * n + 1]),
                                    static_cast<double>(attrib.normals[3 * n + 2])});
        }
    }
    auto vertex = [&](const Corner& c, int line) {
        const auto it = std::lower_bound(keys.begin(), keys.end(), key(c, line));
        return static_cast<std::uint32_t>(it - keys.begin());
    };
    for (std::size_t f = 0; f < polys.size(); ++f) {
        const std::vector<Corner>& p = polys[f];
        for (std::size_t i = 1; i + 1 < p.size(); ++i)
            mesh.triangles.push_back(
                {vertex(p[0], faces[f].line), vertex(p[i], faces[f].line), vertex(p[i + 1], faces[f].line)});
    }
    return mesh;
}

}  // namespace detail

MeshData load_obj(const std::string& path) {
    int with = 0, without = 0;
    return detail::load_obj_faces(path, true, with, without);
}

}  // namespace glint::sim
