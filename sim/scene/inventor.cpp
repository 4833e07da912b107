// sim/scene/inventor.cpp — read_inventor_patches(): the Bézier patches of a binary Open Inventor 2.1 file.
//
// Read for one purpose, the Utah teapot as Debian's package inventor-data ships it, so only the subset such a
// file uses is understood, and everything outside it is an error rather than skipped: a binary Inventor file
// cannot be skipped through safely anyway, because a field's size depends on its type, which the file does
// not state. The layout, all integers and floats 32-bit big-endian, every item 4-byte aligned:
//
//   file   := "#Inventor V2.1 binary" ... "\n"  node*
//   node   := string(type)  u32(node flags)  u32(field count)  field*  [u32(child count) node*]
//   field  := string(name)  value  u32(field flags)
//   string := u32(length)  bytes  zeros up to a multiple of 4
//
// The child count and children are present when node flags has bit 1 set (a group). Field flags must be 0
// (set flags mark ignored or connected fields, which a patch file has no use for). Nodes read:
//   Separator     a group, no fields; saves and restores the current coordinates around its children.
//   Info          string (SFString): ignored text (the teapot's names its creator and its public-domain status).
//   Coordinate3   point (MFVec3f): becomes the current coordinates.
//   NurbsSurface  numUControlPoints, numVControlPoints (SFInt32), uKnotVector, vKnotVector (MFFloat): a patch
//                 of the first numU × numV current coordinates, as Inventor draws it. Only single bicubic
//                 Bézier spans are accepted (4 × 4 points, knots [a a a a b b b b], a < b): over such a knot
//                 vector the B-spline basis is the cubic Bernstein basis, whatever a and b are.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "inventor.hpp"

namespace glint::sim::detail {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view binary_header = "#Inventor V2.1 binary";
constexpr int max_depth = 64;  // nesting of Separators; far beyond any patch file, short of the stack's limit

class Reader {
public:
    Reader(const std::string& path, std::string_view data) : path_(path), data_(data) {}

    std::vector<BezierPatch> read() {
        header();
        std::vector<Real3> coordinates;
        while (pos_ < data_.size()) node(coordinates, 0);
        if (patches_.empty()) fail(pos_, "the file has no NurbsSurface: no patches to read");
        return std::move(patches_);
    }

private:
    [[noreturn]] void fail(std::size_t at, const std::string& message) const {
        throw std::runtime_error(path_ + ": byte " + std::to_string(at) + ": " + message);
    }

    void header() {
        const std::size_t eol = data_.find('\n');
        const std::string_view first = data_.substr(0, std::min<std::size_t>(eol, 80));  // npos: all, up to 80
        if (!first.starts_with(binary_header)) {
            if (first.starts_with("#Inventor"))
                fail(0, "'" + std::string(first) + "': only the binary format of Open Inventor 2.1 is read");
            fail(0, "not an Open Inventor 2.1 binary file (it does not start with '" + std::string(binary_header) +
                        "')");
        }
        if (eol == std::string_view::npos) fail(data_.size(), "the header line has no end (no newline)");
        pos_ = eol + 1;
    }

    std::uint32_t u32(const std::string& what) {
        if (data_.size() - pos_ < 4)
            fail(pos_, "the file ends inside " + what + " (it has " + std::to_string(data_.size()) + " bytes)");
        std::uint32_t v = 0;
        for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data_[pos_++]);
        return v;
    }

    double f32(const std::string& what) {
        const std::size_t at = pos_;
        const float f = std::bit_cast<float>(u32(what));
        if (!std::isfinite(f)) fail(at, what + " is not a finite number");
        return static_cast<double>(f);  // exact: every float is a double
    }

    std::string str(const std::string& what) {
        const std::size_t at = pos_;
        const std::uint32_t n = u32(what);
        const std::size_t padded = (static_cast<std::size_t>(n) + 3) / 4 * 4;
        if (data_.size() - pos_ < padded)
            fail(at, what + " of " + std::to_string(n) + " bytes runs past the end of the file");
        std::string s(data_.substr(pos_, n));
        pos_ += padded;
        return s;
    }

    // The count of a multiple-value field whose values take `bytes_each`, checked against what is left.
    std::size_t count(const std::string& what, std::size_t bytes_each) {
        const std::size_t at = pos_;
        const std::size_t n = u32("the count of " + what);
        if (n > (data_.size() - pos_) / bytes_each)
            fail(at, what + " claims " + std::to_string(n) + " values, more than the rest of the file holds");
        return n;
    }

    std::vector<double> floats(const std::string& what) {
        const std::size_t n = count(what, 4);
        std::vector<double> v;
        v.reserve(n);
        for (std::size_t i = 0; i < n; ++i) v.push_back(f32(what + "[" + std::to_string(i) + "]"));
        return v;
    }

    std::vector<Real3> vec3s(const std::string& what) {
        const std::size_t n = count(what, 12);
        std::vector<Real3> v(n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < 3; ++k) v[i][k] = f32(what + "[" + std::to_string(i) + "]");
        return v;
    }

    void node(std::vector<Real3>& coordinates, int depth) {
        const std::size_t at = pos_;
        const std::string type = str("a node's type name");
        if (type != "Separator" && type != "Info" && type != "Coordinate3" && type != "NurbsSurface")
            fail(at, "node type '" + type +
                         "' is not read (only Separator, Info, Coordinate3 and NurbsSurface: the nodes of a file of "
                         "Bézier patches)");
        const std::size_t flags_at = pos_;
        const std::uint32_t flags = u32("the flags of node " + type);
        const bool group = (flags & 2u) != 0;
        if ((flags & ~2u) != 0) fail(flags_at, "node " + type + " has unknown flags " + std::to_string(flags));
        if (group != (type == "Separator"))
            fail(flags_at, group ? "node " + type + " is marked as a group: only a Separator has children here"
                                 : "the Separator is not marked as a group");
        const std::size_t nfields = u32("the field count of node " + type);

        std::optional<std::int32_t> nu, nv;
        std::optional<std::vector<double>> uknots, vknots;
        for (std::size_t i = 0; i < nfields; ++i) {
            const std::size_t field_at = pos_;
            const std::string name = str("a field name of node " + type);
            const std::string what = type + "." + name;
            if (type == "Info" && name == "string") {
                str(what);
            } else if (type == "Coordinate3" && name == "point") {
                coordinates = vec3s(what);
            } else if (type == "NurbsSurface" && (name == "numUControlPoints" || name == "numVControlPoints")) {
                (name[3] == 'U' ? nu : nv) = static_cast<std::int32_t>(u32(what));
            } else if (type == "NurbsSurface" && (name == "uKnotVector" || name == "vKnotVector")) {
                (name[0] == 'u' ? uknots : vknots) = floats(what);
            } else {
                fail(field_at, "field '" + name + "' of node " + type + " is not read");
            }
            const std::size_t field_flags_at = pos_;
            if (u32("the flags of " + what) != 0)
                fail(field_flags_at, what + " has field flags set (an ignored or connected field)");
        }
        if (type == "NurbsSurface") patch(at, coordinates, nu, nv, uknots, vknots);

        if (!group) return;
        if (depth + 1 > max_depth) fail(at, "Separators nested deeper than " + std::to_string(max_depth));
        const std::size_t children = u32("the child count of a Separator");
        const std::vector<Real3> saved = coordinates;  // a Separator's children leave the state after it alone
        for (std::size_t i = 0; i < children; ++i) node(coordinates, depth + 1);
        coordinates = saved;
    }

    void patch(std::size_t at, const std::vector<Real3>& coordinates, std::optional<std::int32_t> nu,
               std::optional<std::int32_t> nv, const std::optional<std::vector<double>>& uknots,
               const std::optional<std::vector<double>>& vknots) {
        const std::string which = "NurbsSurface #" + std::to_string(patches_.size() + 1);
        if (!nu || !nv || !uknots || !vknots)
            fail(at, which + " lacks one of numUControlPoints, numVControlPoints, uKnotVector, vKnotVector");
        if (*nu != 4 || *nv != 4)
            fail(at, which + " has " + std::to_string(*nu) + " × " + std::to_string(*nv) +
                         " control points: only bicubic Bézier patches (4 × 4) are read");
        for (const auto* k : {&*uknots, &*vknots}) {
            const char* name = k == &*uknots ? "uKnotVector" : "vKnotVector";
            const std::vector<double>& t = *k;
            if (t.size() != 8 || t[0] != t[3] || t[4] != t[7] || t[1] != t[0] || t[2] != t[0] || t[5] != t[4] ||
                t[6] != t[4] || !(t[0] < t[4]))
                fail(at, which + ": " + name +
                             " is not a single Bézier span [a a a a b b b b] with a < b: only bicubic Bézier "
                             "patches are read");
        }
        if (coordinates.size() < 16)
            fail(at, which + " needs 16 control points, but the current Coordinate3 has " +
                         std::to_string(coordinates.size()));
        BezierPatch p{};
        for (std::size_t i = 0; i < 16; ++i) p[i] = coordinates[i];
        patches_.push_back(p);
    }

    const std::string& path_;
    std::string_view data_;
    std::size_t pos_ = 0;
    std::vector<BezierPatch> patches_;
};

}  // namespace

std::vector<BezierPatch> read_inventor_patches(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a directory, not a patch file");
    // Like an OBJ file (scene_loader.cpp): a device or a pipe (/dev/zero, /dev/stdin) would be read forever.
    if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
        throw std::runtime_error(path + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + (fs::exists(path, ec) ? ": cannot open the file" : ": no such file"));
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error(path + ": cannot read the file");
    return Reader(path, data).read();
}

}  // namespace glint::sim::detail
