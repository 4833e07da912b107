// sim/scene/scene_loader.cpp — SceneError and load_scene(): the TOML scene format of sim/scenes/FORMAT.md.
//
// The file is parsed by toml++ into a tree that keeps every node's source position, then read table by table.
// Reading is strict: an unknown table or key, a value of the wrong type, out of range or not one of the
// allowed words is an error, never a silent default. Each error is a SceneError naming the scene file, the
// line of the offending node (of its table when a required key is missing; 0 when no line applies) and the
// field as a dotted path with array indices from 0 (`light[1].intensity`, `object[0].mesh.radius`).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "glint_sim/scene.hpp"

namespace glint::sim {

SceneError::SceneError(std::string file, int line, std::string field, const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + field + ": " + message),
      file_(std::move(file)),
      line_(line),
      field_(std::move(field)) {}

namespace detail {
// Defined in obj.cpp: load_obj() that also tells which faces bring normals (see there).
MeshData load_obj_faces(const std::string& path, bool use_normals, int& first_face_with_normals,
                        int& first_face_without_normals);
}  // namespace detail

namespace {

namespace fs = std::filesystem;
using Keys = std::initializer_list<std::string_view>;

// The renderer indexes vertices with 16 bits.
constexpr long long max_vertices = 65535;
constexpr long long max_triangles = 65535;

std::string num(double x) {
    if (x == std::floor(x) && std::fabs(x) < 1e15) return std::to_string(static_cast<long long>(x));
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

std::string num(long long x) { return std::to_string(x); }

int line_of(const toml::source_region& s) { return static_cast<int>(s.begin.line); }
int line_of(const toml::node& n) { return line_of(n.source()); }

std::string type_name(const toml::node& n) {
    switch (n.type()) {
        case toml::node_type::table:
            return "a table";
        case toml::node_type::array:
            return n.is_array_of_tables() ? "an array of tables" : "an array";
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
}

std::string listed(Keys words, std::string_view quote = "") {
    std::string out;
    for (const std::string_view w : words) {
        if (!out.empty()) out += ", ";
        out += quote;
        out += w;
        out += quote;
    }
    return out;
}

bool contains(Keys words, std::string_view w) { return std::find(words.begin(), words.end(), w) != words.end(); }

std::string vec(const Real3& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

double dot(const Real3& a, const Real3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Real3 cross(const Real3& a, const Real3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
bool is_zero(const Real3& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }
Real3 normalized(const Real3& v) {
    const double l = std::sqrt(dot(v, v));
    return {v[0] / l, v[1] / l, v[2] / l};
}

// A table being read and the path of its fields in messages.
struct Where {
    const toml::table& t;
    std::string path;
    int line;  // where the table starts, for missing keys

    std::string field(std::string_view key) const {
        return path.empty() ? std::string(key) : path + "." + std::string(key);
    }
    const toml::node* get(std::string_view key) const { return t.get(key); }
};

template <class E>
using Choices = std::initializer_list<std::pair<std::string_view, E>>;

class Reader {
public:
    Reader(std::string file, fs::path dir) : file_(std::move(file)), dir_(std::move(dir)) {}

    Scene read(const toml::table& root);

private:
    [[noreturn]] void fail(int line, const std::string& field, const std::string& message) const {
        throw SceneError(file_, line, field, message);
    }
    [[noreturn]] void fail(const toml::node& n, const std::string& field, const std::string& message) const {
        fail(line_of(n), field, message);
    }

    // Every key of w must be in `allowed`. A key in `elsewhere` is known but does not belong here (`why`).
    void keys(const Where& w, Keys allowed, const std::string& what, Keys elsewhere = {},
              const std::string& why = {}) const {
        const toml::key* worst = nullptr;
        for (auto&& [k, v] : w.t) {
            if (contains(allowed, k.str())) continue;
            const auto& at = k.source().begin;
            if (worst == nullptr || at.line < worst->source().begin.line ||
                (at.line == worst->source().begin.line && at.column < worst->source().begin.column))
                worst = &k;
        }
        if (worst == nullptr) return;
        const std::string_view k = worst->str();
        const std::string field = w.field(k);
        if (contains(elsewhere, k)) fail(line_of(worst->source()), field, "'" + std::string(k) + "' " + why);
        fail(line_of(worst->source()), field,
             "unknown key '" + std::string(k) + "' in " + what + " (expected one of: " + listed(allowed) + ")");
    }

    const toml::node& need(const Where& w, std::string_view key, const std::string& hint) const {
        const toml::node* n = w.get(key);
        if (n == nullptr) fail(w.line, w.field(key), "required key missing" + (hint.empty() ? "" : ": " + hint));
        return *n;
    }

    const toml::table& table(const toml::node& n, const std::string& field) const {
        const toml::table* t = n.as_table();
        if (t == nullptr) fail(n, field, "expected a table, got " + type_name(n));
        return *t;
    }

    std::vector<const toml::table*> tables(const toml::node* n, const std::string& name) const {
        std::vector<const toml::table*> out;
        if (n == nullptr) return out;
        if (n->is_table()) fail(*n, name, "write [[" + name + "]] (an array of tables), not [" + name + "]");
        const toml::array* a = n->as_array();
        if (a == nullptr) fail(*n, name, "expected an array of tables [[" + name + "]], got " + type_name(*n));
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::node& e = (*a)[i];
            if (!e.is_table()) fail(e, name + "[" + std::to_string(i) + "]", "expected a table, got " + type_name(e));
            out.push_back(e.as_table());
        }
        return out;
    }

    double number(const toml::node& n, const std::string& field) const {
        double v = 0;
        if (const auto* i = n.as_integer()) {
            v = static_cast<double>(i->get());
        } else if (const auto* f = n.as_floating_point()) {
            v = f->get();
        } else {
            fail(n, field, "expected a number, got " + type_name(n));
        }
        if (!std::isfinite(v)) fail(n, field, "must be a finite number, got " + num(v));
        return v;
    }

    long long integer(const toml::node& n, const std::string& field) const {
        const auto* i = n.as_integer();
        if (i == nullptr) {
            if (const auto* f = n.as_floating_point())
                fail(n, field,
                     "expected an integer, got the floating-point number " + num(f->get()) +
                         (f->get() == std::floor(f->get()) ? ".0" : ""));
            fail(n, field, "expected an integer, got " + type_name(n));
        }
        return static_cast<long long>(i->get());
    }

    std::string string(const toml::node& n, const std::string& field) const {
        const auto* s = n.as_string();
        if (s == nullptr) fail(n, field, "expected a string, got " + type_name(n));
        return s->get();
    }

    bool boolean(const toml::node& n, const std::string& field) const {
        const auto* b = n.as_boolean();
        if (b == nullptr) fail(n, field, "expected a boolean (true or false), got " + type_name(n));
        return b->get();
    }

    Real3 vec3(const toml::node& n, const std::string& field) const {
        const toml::array* a = n.as_array();
        if (a == nullptr) fail(n, field, "expected an array of 3 numbers, got " + type_name(n));
        if (a->size() != 3)
            fail(n, field, "expected an array of 3 numbers, got an array of " + std::to_string(a->size()));
        Real3 v{};
        for (std::size_t i = 0; i < 3; ++i) v[i] = number((*a)[i], field + "[" + std::to_string(i) + "]");
        return v;
    }

    template <class E>
    E choice(const toml::node& n, const std::string& field, Choices<E> options) const {
        const std::string s = string(n, field);
        std::string names;
        for (const auto& [word, value] : options) {
            if (word == s) return value;
            names += (names.empty() ? "\"" : ", \"") + std::string(word) + "\"";
        }
        fail(n, field, "unknown value \"" + s + "\" (expected one of " + names + ")");
    }

    // Optional values: the node if the key is present (out is then set), else nullptr (out keeps its default).
    const toml::node* opt_number(const Where& w, std::string_view key, double& out) const {
        const toml::node* n = w.get(key);
        if (n != nullptr) out = number(*n, w.field(key));
        return n;
    }
    const toml::node* opt_vec3(const Where& w, std::string_view key, Real3& out) const {
        const toml::node* n = w.get(key);
        if (n != nullptr) out = vec3(*n, w.field(key));
        return n;
    }
    void opt_bool(const Where& w, std::string_view key, bool& out) const {
        if (const toml::node* n = w.get(key)) out = boolean(*n, w.field(key));
    }

    // Range checks on a value an opt_*() call in the same argument list may have just set: v is a reference,
    // read only in here, after every argument was evaluated.
    void closed(const toml::node* n, const Where& w, std::string_view key, const double& v, double lo, double hi,
                std::string_view unit = "") const {
        if (n != nullptr && !(v >= lo && v <= hi))
            fail(*n, w.field(key),
                 "must be in [" + num(lo) + ", " + num(hi) + "]" + std::string(unit) + ", got " + num(v));
    }
    void channels(const toml::node* n, const Where& w, std::string_view key, const Real3& v, double lo,
                  double hi) const {
        if (n == nullptr) return;
        static constexpr const char* names[3] = {"r", "g", "b"};
        for (std::size_t i = 0; i < 3; ++i)
            if (!(v[i] >= lo && v[i] <= hi))
                fail(
                    *n, w.field(key),
                    "each channel must be in [" + num(lo) + ", " + num(hi) + "], but " + names[i] + " is " + num(v[i]));
    }
    void non_zero(const toml::node* n, const Where& w, std::string_view key, const Real3& v) const {
        if (n != nullptr && is_zero(v)) fail(*n, w.field(key), "must be a non-zero vector, got " + vec(v));
    }
    long long int_param(const Where& w, std::string_view key, long long fallback, long long lo, long long hi) const {
        const toml::node* n = w.get(key);
        if (n == nullptr) return fallback;
        const long long v = integer(*n, w.field(key));
        if (v < lo || v > hi) fail(*n, w.field(key), "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
        return v;
    }
    double positive_param(const Where& w, std::string_view key, double fallback) const {
        double v = fallback;
        if (const toml::node* n = opt_number(w, key, v); n != nullptr && !(v > 0))
            fail(*n, w.field(key), "must be > 0, got " + num(v));
        return v;
    }

    void image(const Where& w, Scene& s) const;
    void camera(const Where& w, Camera& c) const;
    LightDesc light(const Where& w) const;
    MaterialDesc material(const Where& w) const;
    ObjectDesc object(const Where& w, const std::vector<MaterialDesc>& materials) const;
    MeshData mesh(const Where& w, bool mesh_normals, const toml::node* normals_node,
                  const std::string& normals_field) const;
    void check_size(int line, const std::string& field, const std::string& what, long long vertices,
                    long long triangles) const {
        if (vertices > max_vertices)
            fail(line, field,
                 what + " has " + num(vertices) + " vertices; the renderer's 16-bit indices allow at most " +
                     num(max_vertices));
        if (triangles > max_triangles)
            fail(line, field,
                 what + " has " + num(triangles) + " triangles; the renderer's 16-bit indices allow at most " +
                     num(max_triangles));
    }

    std::string file_;
    fs::path dir_;
};

void Reader::image(const Where& w, Scene& s) const {
    keys(w, {"width", "height", "format", "background"}, "[image]");
    for (const std::string_view key : {std::string_view("width"), std::string_view("height")}) {
        const long long v = int_param(w, key, key == "width" ? s.width : s.height, 1, 4096);
        (key == "width" ? s.width : s.height) = static_cast<int>(v);
    }
    if (const toml::node* n = w.get("format"))
        s.format = choice<PixelFormat>(
            *n, w.field("format"),
            {{"rgb888", PixelFormat::rgb888}, {"rgb565", PixelFormat::rgb565}, {"grey8", PixelFormat::grey8}, {"grey4", PixelFormat::grey4}});
    channels(opt_vec3(w, "background", s.background), w, "background", s.background, 0, 1);
}

void Reader::camera(const Where& w, Camera& c) const {
    keys(w, {"position", "target", "up", "projection", "fov", "height", "near", "far"}, "[camera]");
    const toml::node* position = opt_vec3(w, "position", c.position);
    const toml::node* target = opt_vec3(w, "target", c.target);
    const toml::node* up = opt_vec3(w, "up", c.up);
    if (const toml::node* n = w.get("projection"))
        c.perspective = choice<bool>(*n, w.field("projection"), {{"perspective", true}, {"orthographic", false}});
    if (const toml::node* n = opt_number(w, "fov", c.fov_y); n != nullptr && !(c.fov_y > 0 && c.fov_y < 180))
        fail(*n, w.field("fov"), "must be in (0, 180) degrees, got " + num(c.fov_y));
    if (const toml::node* n = opt_number(w, "height", c.ortho_height); n != nullptr && !(c.ortho_height > 0))
        fail(*n, w.field("height"), "must be > 0, got " + num(c.ortho_height));
    const toml::node* near = opt_number(w, "near", c.near);
    const toml::node* far = opt_number(w, "far", c.far);
    if (near != nullptr && !(c.near > 0)) fail(*near, w.field("near"), "must be > 0, got " + num(c.near));
    if (!(c.near < c.far)) {
        const std::string msg = "near (" + num(c.near) + ") must be less than far (" + num(c.far) + ")";
        if (far != nullptr) fail(*far, w.field("far"), msg);
        fail(*near, w.field("near"), msg);
    }
    const Real3 view{c.target[0] - c.position[0], c.target[1] - c.position[1], c.target[2] - c.position[2]};
    if (is_zero(view)) {
        const toml::node* n = target != nullptr ? target : position;
        fail(*n, w.field(target != nullptr ? "target" : "position"),
             "the camera's target equals its position " + vec(c.position));
    }
    non_zero(up, w, "up", c.up);
    const Real3 side = cross(view, c.up);
    if (std::sqrt(dot(side, side)) <= 1e-12 * std::sqrt(dot(view, view)) * std::sqrt(dot(c.up, c.up))) {
        const toml::node* n = up != nullptr ? up : (target != nullptr ? target : position);
        const char* key = up != nullptr ? "up" : (target != nullptr ? "target" : "position");
        fail(*n, w.field(key), "up " + vec(c.up) + " is parallel to the view direction " + vec(view));
    }
}

LightDesc Reader::light(const Where& w) const {
    LightDesc l;
    const toml::node& type = need(w, "type", "type = \"directional\", \"point\" or \"spot\"");
    l.kind = choice<LightKind>(
        type, w.field("type"),
        {{"directional", LightKind::directional}, {"point", LightKind::point}, {"spot", LightKind::spot}});
    const Keys all = {"type", "intensity", "direction", "position", "axis", "cutoff", "falloff", "attenuation"};
    switch (l.kind) {
        case LightKind::directional:
            keys(w, {"type", "intensity", "direction"}, "a directional [[light]]", all,
                 "does not apply to a directional light (it has type, intensity, direction)");
            break;
        case LightKind::point:
            keys(w, {"type", "intensity", "position", "attenuation"}, "a point [[light]]", all,
                 "does not apply to a point light (it has type, intensity, position, attenuation)");
            break;
        case LightKind::spot:
            keys(w, {"type", "intensity", "position", "axis", "cutoff", "falloff", "attenuation"}, "a spot [[light]]",
                 all, "does not apply to a spot light (use axis for its direction)");
            break;
    }
    channels(opt_vec3(w, "intensity", l.intensity), w, "intensity", l.intensity, 0, 31);
    if (l.kind == LightKind::directional) {
        const toml::node& n = need(w, "direction", "the direction toward the light, e.g. direction = [0, 1, 1]");
        l.direction = vec3(n, w.field("direction"));
        non_zero(&n, w, "direction", l.direction);
        l.direction = normalized(l.direction);
        return l;
    }
    l.position = vec3(need(w, "position", "the light's position, e.g. position = [0, 2, 2]"), w.field("position"));
    if (const toml::node* n = w.get("attenuation")) {
        const Real3 abc = vec3(*n, w.field("attenuation"));
        static constexpr const char* names[3] = {"a", "b", "c"};
        for (std::size_t i = 0; i < 3; ++i)
            if (!(abc[i] >= 0 && abc[i] <= 65535))
                fail(*n, w.field("attenuation"),
                     std::string("each of a, b, c must be in [0, 65535], but ") + names[i] + " is " + num(abc[i]));
        l.a = abc[0];
        l.b = abc[1];
        l.c = abc[2];
    }
    if (l.kind == LightKind::spot) {
        const toml::node& n = need(w, "axis", "the beam's direction, e.g. axis = [0, -1, 0]");
        l.axis = vec3(n, w.field("axis"));
        non_zero(&n, w, "axis", l.axis);
        l.axis = normalized(l.axis);
        closed(opt_number(w, "cutoff", l.cutoff), w, "cutoff", l.cutoff, 0, 90, " degrees");
        if (const toml::node* f = opt_number(w, "falloff", l.falloff);
            f != nullptr && !(l.falloff == 0 || (l.falloff >= 1 && l.falloff <= 1e6)))
            fail(*f, w.field("falloff"), "must be 0 (no falloff) or in [1, 1e6], got " + num(l.falloff));
    }
    return l;
}

MaterialDesc Reader::material(const Where& w) const {
    keys(w, {"name", "ka", "kd", "ks", "n", "specular"}, "[[material]]");
    MaterialDesc m;
    const toml::node& name = need(w, "name", "every material has a unique name = \"...\"");
    m.name = string(name, w.field("name"));
    if (m.name.empty()) fail(name, w.field("name"), "must not be empty");
    channels(opt_vec3(w, "ka", m.ka), w, "ka", m.ka, 0, 1);
    channels(opt_vec3(w, "kd", m.kd), w, "kd", m.kd, 0, 1);
    channels(opt_vec3(w, "ks", m.ks), w, "ks", m.ks, 0, 1);
    closed(opt_number(w, "n", m.n), w, "n", m.n, 1, 1e6);
    if (const toml::node* n = w.get("specular"))
        m.blinn = choice<bool>(*n, w.field("specular"), {{"phong", false}, {"blinn-phong", true}});
    return m;
}

enum class NormalsChoice { angle, area, face, mesh };

ObjectDesc Reader::object(const Where& w, const std::vector<MaterialDesc>& materials) const {
    keys(w,
         {"name", "material", "mesh", "translate", "rotate", "scale", "shading", "normals", "crease", "cull_backfaces",
          "perspective_correct", "spin", "tilt"},
         "[[object]]");
    ObjectDesc o;
    o.name = w.path;
    if (const toml::node* n = w.get("name")) o.name = string(*n, w.field("name"));

    const toml::node& mat = need(w, "material", "material = \"<the name of a [[material]]>\"");
    const std::string wanted = string(mat, w.field("material"));
    const auto it =
        std::find_if(materials.begin(), materials.end(), [&](const MaterialDesc& m) { return m.name == wanted; });
    if (it == materials.end()) {
        std::string names;
        for (const MaterialDesc& m : materials) names += (names.empty() ? "\"" : ", \"") + m.name + "\"";
        fail(mat, w.field("material"),
             "no material named \"" + wanted + "\"" +
                 (names.empty() ? " (the scene defines no [[material]])" : " (defined: " + names + ")"));
    }
    o.material = static_cast<std::size_t>(it - materials.begin());

    opt_vec3(w, "translate", o.transform.translate);
    opt_vec3(w, "rotate", o.transform.rotate);
    if (const toml::node* n = w.get("scale")) {
        if (n->is_array()) {
            o.transform.scale = vec3(*n, w.field("scale"));
        } else {
            const double s = number(*n, w.field("scale"));
            o.transform.scale = {s, s, s};
        }
        const Real3& s = o.transform.scale;
        if (s[0] == 0 || s[1] == 0 || s[2] == 0)
            fail(*n, w.field("scale"), "must be non-zero (in every component), got " + vec(s));
    }
    if (const toml::node* n = w.get("shading"))
        o.shading =
            choice<Shading>(*n, w.field("shading"),
                            {{"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}});
    NormalsChoice normals = NormalsChoice::angle;
    const toml::node* normals_node = w.get("normals");
    if (normals_node != nullptr)
        normals = choice<NormalsChoice>(*normals_node, w.field("normals"),
                                        {{"angle", NormalsChoice::angle},
                                         {"area", NormalsChoice::area},
                                         {"face", NormalsChoice::face},
                                         {"mesh", NormalsChoice::mesh}});
    switch (normals) {
        case NormalsChoice::angle:
            o.normals = NormalMode::angle;
            break;
        case NormalsChoice::area:
            o.normals = NormalMode::area;
            break;
        case NormalsChoice::face:
            o.normals = NormalMode::face;
            break;
        case NormalsChoice::mesh:
            o.use_mesh_normals = true;
            break;
    }
    closed(opt_number(w, "crease", o.crease), w, "crease", o.crease, 0, 180, " degrees");
    opt_bool(w, "cull_backfaces", o.cull_backfaces);
    opt_bool(w, "perspective_correct", o.perspective_correct);
    opt_number(w, "spin", o.spin);
    opt_number(w, "tilt", o.tilt);

    const toml::node& m = need(w, "mesh", "mesh = { obj = \"file.obj\" } or mesh = { primitive = \"sphere\" }");
    const Where mw{table(m, w.field("mesh")), w.field("mesh"), line_of(m)};
    o.mesh = mesh(mw, o.use_mesh_normals, normals_node, w.field("normals"));
    return o;
}

MeshData Reader::mesh(const Where& w, bool mesh_normals, const toml::node* normals_node,
                      const std::string& normals_field) const {
    const toml::node* obj = w.get("obj");
    const toml::node* prim = w.get("primitive");
    if (obj != nullptr && prim != nullptr) fail(*prim, w.field("primitive"), "give either obj or primitive, not both");
    if (obj == nullptr && prim == nullptr)
        fail(w.line, w.field("obj"),
             "required key missing: a mesh needs obj = \"file.obj\" or primitive = \"sphere\", \"cube\", \"torus\", "
             "\"plane\" or \"teapot\"");

    // Keys of some kind of mesh, for "does not apply" rather than "unknown key".
    const Keys mesh_keys = {"obj",   "slices",     "stacks",         "radius",         "size",
                            "major", "minor",      "major_segments", "minor_segments", "width",
                            "depth", "segments_x", "segments_z",     "segments",       "patches"};
    if (obj != nullptr) {
        keys(w, {"obj"}, "an OBJ mesh", mesh_keys, "applies to primitives only, not to an OBJ mesh");
        const std::string field = w.field("obj");
        const std::string rel = string(*obj, field);
        if (rel.empty()) fail(*obj, field, "must name an OBJ file");
        fs::path p(rel);
        if (p.is_relative()) p = dir_ / p;
        const std::string path = p.lexically_normal().string();
        std::error_code ec;
        if (!fs::is_regular_file(p, ec))
            fail(*obj, field,
                 "cannot open OBJ file '" + path + "': " + (fs::exists(p, ec) ? "not a regular file" : "no such file"));
        int with = 0, without = 0;
        MeshData mesh;
        try {
            mesh = detail::load_obj_faces(path, mesh_normals, with, without);
        } catch (const SceneError& e) {
            fail(*obj, field, std::string("invalid OBJ file: ") + e.what());
        }
        if (mesh_normals && with == 0)
            fail(*normals_node, normals_field,
                 "normals = \"mesh\" but OBJ file '" + path +
                     "' has no normals (no face names a vn); use angle, area or face");
        if (mesh_normals && without != 0)
            fail(*normals_node, normals_field,
                 "normals = \"mesh\" but OBJ file '" + path + "' mixes faces with normals (line " +
                     std::to_string(with) + ") and without (line " + std::to_string(without) +
                     "); every face corner needs a normal");
        check_size(line_of(*obj), field, "OBJ file '" + path + "'", static_cast<long long>(mesh.positions.size()),
                   static_cast<long long>(mesh.triangles.size()));
        return mesh;
    }

    enum class Kind { sphere, cube, torus, plane, teapot };
    const std::string pfield = w.field("primitive");
    const Kind kind = choice<Kind>(*prim, pfield,
                                   {{"sphere", Kind::sphere},
                                    {"cube", Kind::cube},
                                    {"torus", Kind::torus},
                                    {"plane", Kind::plane},
                                    {"teapot", Kind::teapot}});
    const std::string name = string(*prim, pfield);
    const std::string why = "does not apply to a " + name + " primitive";
    const int line = line_of(*prim);
    MeshData mesh;
    switch (kind) {
        case Kind::sphere: {
            keys(w, {"primitive", "slices", "stacks", "radius"}, "a sphere mesh", mesh_keys, why);
            const long long slices = int_param(w, "slices", 32, 3, 65535);
            const long long stacks = int_param(w, "stacks", 32, 2, 65535);
            const double radius = positive_param(w, "radius", 1);
            check_size(line, pfield, "a sphere of " + num(slices) + " slices and " + num(stacks) + " stacks",
                       2 + (stacks - 1) * slices, 2 * slices * (stacks - 1));
            mesh = uv_sphere(static_cast<int>(slices), static_cast<int>(stacks), radius);
            break;
        }
        case Kind::cube:
            keys(w, {"primitive", "size"}, "a cube mesh", mesh_keys, why);
            mesh = cube(positive_param(w, "size", 1));
            break;
        case Kind::torus: {
            keys(w, {"primitive", "major", "minor", "major_segments", "minor_segments"}, "a torus mesh", mesh_keys,
                 why);
            const double major = positive_param(w, "major", 1);
            const double minor = positive_param(w, "minor", 0.25);
            if (!(minor < major)) {
                const toml::node* n = w.get("minor") != nullptr ? w.get("minor") : w.get("major");
                fail(*n, w.field(w.get("minor") != nullptr ? "minor" : "major"),
                     "minor (" + num(minor) + ") must be less than major (" + num(major) + ")");
            }
            const long long ms = int_param(w, "major_segments", 32, 3, 65535);
            const long long ns = int_param(w, "minor_segments", 16, 3, 65535);
            check_size(line, pfield, "a torus of " + num(ms) + " × " + num(ns) + " segments", ms * ns, 2 * ms * ns);
            mesh = torus(major, minor, static_cast<int>(ms), static_cast<int>(ns));
            break;
        }
        case Kind::plane: {
            keys(w, {"primitive", "width", "depth", "segments_x", "segments_z"}, "a plane mesh", mesh_keys, why);
            const double width = positive_param(w, "width", 2);
            const double depth = positive_param(w, "depth", 2);
            const long long sx = int_param(w, "segments_x", 1, 1, 65535);
            const long long sz = int_param(w, "segments_z", 1, 1, 65535);
            check_size(line, pfield, "a plane of " + num(sx) + " × " + num(sz) + " segments", (sx + 1) * (sz + 1),
                       2 * sx * sz);
            mesh = plane(width, depth, static_cast<int>(sx), static_cast<int>(sz));
            break;
        }
        case Kind::teapot: {
            keys(w, {"primitive", "segments", "patches"}, "a teapot mesh", mesh_keys, why);
            // 32 segments give Debian's teapot 65280 triangles, the most below the renderer's 16-bit limit.
            const long long segments = int_param(w, "segments", 8, 2, 32);
            std::string patches = teapot_patches_path;
            const toml::node* file = w.get("patches");
            if (file != nullptr) {
                const std::string rel = string(*file, w.field("patches"));
                if (rel.empty()) fail(*file, w.field("patches"), "must name a patch file");
                fs::path p(rel);
                if (p.is_relative()) p = dir_ / p;
                patches = p.lexically_normal().string();
            }
            try {
                mesh = teapot(static_cast<int>(segments), patches);
            } catch (const std::exception& e) {
                // A problem with the file belongs to the key that named it, if one did.
                if (file != nullptr) fail(*file, w.field("patches"), e.what());
                fail(*prim, pfield, e.what());
            }
            break;
        }
    }
    if (mesh_normals && mesh.normals.empty())
        fail(*normals_node, normals_field,
             "normals = \"mesh\" but the " + name + " primitive has no normals; use angle, area or face");
    check_size(line, pfield, "the " + name, static_cast<long long>(mesh.positions.size()),
               static_cast<long long>(mesh.triangles.size()));
    return mesh;
}

Scene Reader::read(const toml::table& root) {
    Scene s;
    s.source = file_;
    const Keys tops = {"image", "camera", "ambient", "light", "material", "object"};
    for (auto&& [k, v] : root) {
        if (contains(tops, k.str())) continue;
        const std::string key(k.str());
        const std::string what = v.is_table()             ? "unknown table [" + key + "]"
                                 : v.is_array_of_tables() ? "unknown table [[" + key + "]]"
                                                          : "unknown top-level key '" + key + "'";
        fail(line_of(k.source()), key,
             what + " (a scene has the tables [image], [camera], [ambient], [[light]], [[material]], [[object]])");
    }

    if (const toml::node* n = root.get("image")) image({table(*n, "image"), "image", line_of(*n)}, s);
    if (const toml::node* n = root.get("camera")) camera({table(*n, "camera"), "camera", line_of(*n)}, s.camera);
    if (const toml::node* n = root.get("ambient")) {
        if (!n->is_table())
            fail(*n, "ambient", "expected the table [ambient] with intensity = [r, g, b], got " + type_name(*n));
        const Where w{*n->as_table(), "ambient", line_of(*n)};
        keys(w, {"intensity"}, "[ambient]");
        channels(opt_vec3(w, "intensity", s.ambient), w, "intensity", s.ambient, 0, 31);
    }

    const auto lights = tables(root.get("light"), "light");
    for (std::size_t i = 0; i < lights.size(); ++i)
        s.lights.push_back(light({*lights[i], "light[" + std::to_string(i) + "]", line_of(*lights[i])}));

    const auto materials = tables(root.get("material"), "material");
    std::vector<int> material_lines;
    for (std::size_t i = 0; i < materials.size(); ++i) {
        const Where w{*materials[i], "material[" + std::to_string(i) + "]", line_of(*materials[i])};
        MaterialDesc m = material(w);
        for (std::size_t j = 0; j < s.materials.size(); ++j)
            if (s.materials[j].name == m.name)
                fail(*w.get("name"), w.field("name"),
                     "duplicate material name \"" + m.name + "\" (first defined at line " +
                         std::to_string(material_lines[j]) + ")");
        material_lines.push_back(line_of(*w.get("name")));
        s.materials.push_back(std::move(m));
    }

    const auto objects = tables(root.get("object"), "object");
    for (std::size_t i = 0; i < objects.size(); ++i)
        s.objects.push_back(
            object({*objects[i], "object[" + std::to_string(i) + "]", line_of(*objects[i])}, s.materials));
    if (s.objects.empty()) fail(0, "object", "the scene has no objects: add at least one [[object]]");
    return s;
}

// Best effort for a syntax error: the field being written on that line, from the table headers above it and
// the key on it ("image.width", "light[1]"), or "toml" when nothing fits.
std::string syntax_field(std::string_view text, int error_line) {
    auto trim = [](std::string_view v) {
        while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
        while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.remove_suffix(1);
        return v;
    };
    auto plain = [](std::string_view v) {
        return !v.empty() && std::all_of(v.begin(), v.end(), [](char c) {
            return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
                   c == '.';
        });
    };
    std::string table, key;
    std::map<std::string, int, std::less<>> arrays;
    int number = 0;
    std::size_t pos = 0;
    while (pos <= text.size() && number < error_line) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        const std::string_view line = trim(text.substr(pos, end - pos));
        ++number;
        if (line.substr(0, 2) == "[[") {
            const std::string_view name = trim(line.substr(
                2, line.find("]]") == std::string_view::npos ? std::string_view::npos : line.find("]]") - 2));
            if (plain(name)) {
                const int index = arrays[std::string(name)]++;
                table = std::string(name) + "[" + std::to_string(index) + "]";
            }
        } else if (line.substr(0, 1) == "[") {
            const std::string_view name = trim(
                line.substr(1, line.find(']') == std::string_view::npos ? std::string_view::npos : line.find(']') - 1));
            if (plain(name)) table = std::string(name);
        } else if (number == error_line) {
            const std::size_t eq = line.find('=');
            if (eq != std::string_view::npos && plain(trim(line.substr(0, eq))))
                key = std::string(trim(line.substr(0, eq)));
        }
        pos = end + 1;
    }
    if (!table.empty() && !key.empty()) return table + "." + key;
    if (!key.empty()) return key;
    if (!table.empty()) return table;
    return "toml";
}

}  // namespace

Scene load_scene(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw SceneError(path, 0, "file", "is a directory, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw SceneError(
            path, 0, "file",
            fs::exists(path, ec) ? "cannot open the scene file" : "no such file: the scene file does not exist");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw SceneError(path, 0, "file", "cannot read the scene file");

    toml::table root;
    try {
        root = toml::parse(text, path);
    } catch (const toml::parse_error& e) {
        const int line = line_of(e.source());
        throw SceneError(path, line, syntax_field(text, line),
                         "TOML syntax error at column " + std::to_string(e.source().begin.column) + ": " +
                             std::string(e.description()));
    }
    return Reader(path, fs::path(path).parent_path()).read(root);
}

}  // namespace glint::sim
