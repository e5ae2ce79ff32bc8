#include "obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string_view>

#include "mesh_placement.h"
#include "polygon_triangulation.h"

namespace flypath::obj {
namespace {

// Assimp's name for the material of faces no `usemtl` (or an unknown one) gives: the loader
// takes it for flypath's default (assimp::isStandInMaterial).
constexpr const char* kDefaultMaterial = "DefaultMaterial";
// What an MTL material without Kd shows, as Assimp reads it.
constexpr float kDefaultDiffuse = 0.6f;

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// One line's words, read left to right.
class Words {
public:
    explicit Words(std::string_view line) : line_(line) {}

    std::string_view next() {
        while (at_ < line_.size() && isBlank(line_[at_])) ++at_;
        const std::size_t begin = at_;
        while (at_ < line_.size() && !isBlank(line_[at_])) ++at_;
        return line_.substr(begin, at_ - begin);
    }
    // The rest of the line, blanks trimmed (a file name may hold spaces).
    std::string_view rest() {
        while (at_ < line_.size() && isBlank(line_[at_])) ++at_;
        std::size_t end = line_.size();
        while (end > at_ && isBlank(line_[end - 1])) --end;
        return line_.substr(at_, end - at_);
    }

private:
    std::string_view line_;
    std::size_t at_ = 0;
};

// A decimal number (a leading '+' allowed, as OBJ writers emit it; "nan" and "inf" too, for the
// placement to name); nullopt otherwise.
std::optional<double> number(std::string_view word) {
    if (!word.empty() && word[0] == '+') word.remove_prefix(1);
    double value = 0.0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
    return value;
}

// The numbers of a line after its keyword; a word that is no number ends them.
int numbers(Words& words, double* out, int most) {
    int n = 0;
    while (n < most) {
        const std::optional<double> value = number(words.next());
        if (!value) break;
        out[n++] = *value;
    }
    return n;
}

// The materials of the libraries an OBJ names.
class Libraries {
public:
    Libraries(const files::Sandbox& sandbox, std::uint64_t maxFileBytes,
              assimp::ImportedScene& scene)
        : sandbox_(sandbox), maxFileBytes_(maxFileBytes), scene_(scene) {}

    // Reads library `name`, or "<stem>.mtl" when it cannot be read; each attempt is recorded in
    // scene.opened for the loader's warnings.
    void load(const std::string& name, const std::string& stem) {
        if (read(name)) return;
        const std::string fallback = stem + ".mtl";
        if (fallback != name) read(fallback);
    }

    // The index in scene.materials of the material `name`, or of the default material.
    std::uint32_t index(const std::string& name) {
        const auto it = byName_.find(name);
        if (it != byName_.end()) return it->second;
        return defaultMaterial();
    }

    std::uint32_t defaultMaterial() {
        if (!default_) {
            default_ = std::uint32_t(scene_.materials.size());
            scene_.materials.push_back({kDefaultMaterial, glm::vec4(kDefaultDiffuse), {}, {}});
        }
        return *default_;
    }

private:
    bool read(const std::string& name) {
        std::vector<unsigned char> bytes;
        std::optional<std::string> refusal = sandbox_.refusal(name);
        if (!refusal) refusal = files::readWholeFile(sandbox_.resolve(name), maxFileBytes_, bytes);
        scene_.opened.push_back({name, refusal.value_or("")});
        if (refusal) return false;
        parse(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
        return true;
    }

    void parse(std::string_view text) {
        assimp::ImportedMaterial* material = nullptr;
        for (std::size_t begin = 0; begin < text.size();) {
            std::size_t end = text.find('\n', begin);
            if (end == std::string_view::npos) end = text.size();
            Words words(text.substr(begin, end - begin));
            begin = end + 1;
            const std::string_view keyword = words.next();
            if (keyword == "newmtl") {
                const std::string name(words.rest());
                byName_[name] = std::uint32_t(scene_.materials.size());
                scene_.materials.push_back(
                    {name,
                     glm::vec4(kDefaultDiffuse, kDefaultDiffuse, kDefaultDiffuse, 1.0f),
                     {},
                     {}});
                material = &scene_.materials.back();
                continue;
            }
            if (material == nullptr) continue;  // statements before the first newmtl
            double v[3] = {0.0, 0.0, 0.0};
            if (keyword == "Kd" && numbers(words, v, 3) == 3) {
                material->diffuse = glm::vec4(float(v[0]), float(v[1]), float(v[2]), 1.0f);
            } else if (keyword == "d" && numbers(words, v, 1) == 1) {
                material->opacity = float(v[0]);
            } else if (keyword == "Tr" && numbers(words, v, 1) == 1) {
                material->opacity = float(1.0 - v[0]);
            } else if (keyword == "map_Kd") {
                if (std::optional<std::string> file = textureName(words)) {
                    material->diffuseTexture = *file;
                }
            }
        }
    }

    // The file of a texture statement, past its options (-o 1 1 1, -clamp on, ...).
    static std::optional<std::string> textureName(Words& words) {
        static const std::map<std::string_view, int> kArguments = {
            {"-blendu", 1}, {"-blendv", 1},  {"-bm", 1},   {"-boost", 1}, {"-cc", 1},
            {"-clamp", 1},  {"-imfchan", 1}, {"-mm", 2},   {"-o", 3},     {"-s", 3},
            {"-t", 3},      {"-texres", 1},  {"-type", 1},
        };
        for (;;) {
            Words probe = words;
            const std::string_view word = probe.next();
            const auto option = kArguments.find(word);
            if (option == kArguments.end()) break;
            words = probe;
            // -o, -s and -t take one to three numbers.
            for (int k = 0; k < option->second; ++k) {
                Words after = words;
                const std::string_view argument = after.next();
                if (argument.empty() || (k > 0 && option->second == 3 && !number(argument))) break;
                words = after;
            }
        }
        const std::string_view name = words.rest();
        if (name.empty()) return std::nullopt;
        return std::string(name);
    }

    const files::Sandbox& sandbox_;
    std::uint64_t maxFileBytes_;
    assimp::ImportedScene& scene_;
    std::map<std::string, std::uint32_t> byName_;
    std::optional<std::uint32_t> default_;
};

struct Corner {
    std::uint32_t position = 0;
    std::uint32_t uv = 0;      // 0: none
    std::uint32_t normal = 0;  // 0: none
};

// The meshes of a file as its faces are read: a mesh per material, a vertex per distinct
// (position, texture coordinate, normal) a mesh's corners name.
class Reader {
public:
    Reader(const std::string& fileLabel, const GltfLoadOptions& options,
           assimp::ImportedScene& scene, Libraries& libraries)
        : fileLabel_(fileLabel), options_(options), scene_(scene), libraries_(libraries) {}

    // Room for what the file's lines declare, so that the arrays never grow by copying.
    void reserve(std::string_view text) {
        std::size_t v = 0, vt = 0, vn = 0, f = 0;
        for (std::size_t at = 0; at + 1 < text.size();) {
            if (text[at] == 'v') {
                const char next = text[at + 1];
                v += next == ' ' || next == '\t';
                vt += next == 't';
                vn += next == 'n';
            } else if (text[at] == 'f') {
                ++f;
            }
            const std::size_t end = text.find('\n', at);
            if (end == std::string_view::npos) break;
            at = end + 1;
        }
        positions_.reserve(v);
        uvs_.reserve(vt);
        normals_.reserve(vn);
        made_.reserve(v);
        chain_.reserve(v + v / 8);
        faces_reserve_ = 2 * f;
    }

    Status line(std::string_view text, std::size_t lineNumber, const std::string& stem) {
        Words words(text);
        const std::string_view keyword = words.next();
        if (keyword.empty() || keyword[0] == '#') return {};
        double v[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        if (keyword == "v") {
            const int n = numbers(words, v, 6);
            positions_.push_back({v[0], v[1], v[2]});
            if (n >= 6) {
                colors_.resize(positions_.size() - 1, glm::vec4(1.0f));
                colors_.push_back({float(v[3]), float(v[4]), float(v[5]), 1.0f});
            }
        } else if (keyword == "vt") {
            numbers(words, v, 2);
            uvs_.push_back({float(v[0]), float(1.0 - v[1])});
        } else if (keyword == "vn") {
            numbers(words, v, 3);
            normals_.push_back({float(v[0]), float(v[1]), float(v[2])});
        } else if (keyword == "f") {
            return face(words, lineNumber);
        } else if (keyword == "l" || keyword == "p") {
            ++linesAndPoints_;
        } else if (keyword == "usemtl") {
            material_ = libraries_.index(std::string(words.rest()));
        } else if (keyword == "mtllib") {
            libraries_.load(std::string(words.rest()), stem);
        }
        return {};
    }

    // The centre of the positions' bounds on a coarse grid (mesh::gridCentre), taken off them in
    // double before they become float; zero near the origin.
    glm::dvec3 shift() const {
        glm::dvec3 min(INFINITY), max(-INFINITY);
        for (const glm::dvec3& p : positions_) {
            if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
            min = glm::min(min, p);
            max = glm::max(max, p);
        }
        return min.x <= max.x ? mesh::gridCentre(min, max) : glm::dvec3(0.0);
    }

    Status finish(const glm::dvec3& shift) {
        if (faces_ == 0 && linesAndPoints_ > 0) {
            // Points and lines only: a mesh of no triangles, which the loader reports.
            scene_.meshes.emplace_back().hasTriangles = false;
            scene_.nodes.emplace_back().meshes = {0};
            scene_.nodes.back().transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
            return {};
        }
        if (faces_ == 0) {
            if (!positions_.empty()) {
                return fail("has " + std::to_string(positions_.size()) +
                            " vertices but no faces (f lines): a point cloud? flypath renders "
                            "triangles only");
            }
            return fail("has no vertices and no faces (v and f lines): there is nothing to render");
        }
        for (Mesh& mesh : meshes_) {
            assimp::ImportedMesh& out = scene_.meshes.emplace_back();
            out.hasTriangles = true;
            out.material = mesh.material;
            out.triangles = std::move(mesh.triangles);
            const std::size_t n = mesh.corners.size();
            out.positions.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                out.positions[i] = glm::vec3(positions_[mesh.corners[i].position - 1] - shift);
            }
            if (mesh.allNormals) {
                out.normals.resize(n);
                for (std::size_t i = 0; i < n; ++i) {
                    out.normals[i] = normals_[mesh.corners[i].normal - 1];
                }
            }
            if (mesh.anyUv) {
                out.uvs.assign(n, glm::vec2(0.0f, 1.0f));
                for (std::size_t i = 0; i < n; ++i) {
                    if (mesh.corners[i].uv) out.uvs[i] = uvs_[mesh.corners[i].uv - 1];
                }
            }
            if (!colors_.empty()) {
                colors_.resize(positions_.size(), glm::vec4(1.0f));
                out.colors.resize(n);
                for (std::size_t i = 0; i < n; ++i) {
                    out.colors[i] = colors_[mesh.corners[i].position - 1];
                }
            }
        }
        assimp::ImportedNode& root = scene_.nodes.emplace_back();
        root.transform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        for (std::uint32_t m = 0; m < scene_.meshes.size(); ++m) root.meshes.push_back(m);
        return {};
    }

private:
    struct Mesh {
        std::uint32_t material = 0;
        std::vector<Corner> corners;  // a mesh vertex's (position, uv, normal)
        std::vector<glm::uvec3> triangles;
        bool allNormals = true;
        bool anyUv = false;
    };
    // Per file position, the vertices made of it, chained: next_[vertex] (in all meshes).
    struct Made {
        std::uint32_t mesh;
        std::uint32_t vertex;
        std::uint32_t next;
    };
    static constexpr std::uint32_t kNone = ~std::uint32_t{0};

    Error fail(const std::string& what) const { return Error::badInput(fileLabel_ + ": " + what); }

    // A corner's index (1-based, or negative: from the end) as a 1-based index, 0 when absent;
    // nullopt when it names no item.
    static std::optional<std::uint32_t> resolve(std::string_view text, std::size_t count) {
        if (text.empty()) return 0u;
        long long index = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
        if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
        const long long resolved = index < 0 ? (long long)(count) + 1 + index : index;
        if (index == 0 || resolved < 1 || resolved > (long long)(count)) return std::nullopt;
        return std::uint32_t(resolved);
    }

    Status face(Words& words, std::size_t lineNumber) {
        corners_.clear();
        for (std::string_view word = words.next(); !word.empty(); word = words.next()) {
            const std::size_t slash = word.find('/');
            const std::string_view position = word.substr(0, slash);
            std::string_view uv, normal;
            if (slash != std::string_view::npos) {
                const std::string_view tail = word.substr(slash + 1);
                const std::size_t second = tail.find('/');
                uv = tail.substr(0, second);
                if (second != std::string_view::npos) normal = tail.substr(second + 1);
            }
            // The message's start, made only for an error.
            auto at = [&] {
                return "is not a valid OBJ file: line " + std::to_string(lineNumber) +
                       ": face corner \"" + std::string(word.substr(0, 40));
            };
            long long written = 0;
            const bool isNumber =
                !position.empty() &&
                std::from_chars(position.data(), position.data() + position.size(), written).ptr ==
                    position.data() + position.size();
            if (!isNumber) return fail(at() + "\" is not a vertex number");
            const std::optional<std::uint32_t> p = resolve(position, positions_.size());
            if (!p || *p == 0) {
                const std::size_t n = positions_.size();
                return fail(at() + "\" names vertex " + std::to_string(written) + ", but " +
                            std::to_string(n) + (n == 1 ? " vertex comes" : " vertices come") +
                            " before it");
            }
            const std::optional<std::uint32_t> t = resolve(uv, uvs_.size());
            const std::optional<std::uint32_t> n = resolve(normal, normals_.size());
            if (!t || !n) {
                return fail(at() + "\" names a texture coordinate or normal that comes after it");
            }
            corners_.push_back({*p, *t, *n});
        }
        if (corners_.size() < 3) {
            ++linesAndPoints_;
            return {};
        }
        ++faces_;
        Mesh& mesh = meshFor(material_);
        vertices_.clear();
        for (const Corner& corner : corners_) vertices_.push_back(vertexOf(mesh, corner));
        if (corners_.size() == 3) {
            mesh.triangles.emplace_back(vertices_[0], vertices_[1], vertices_[2]);
        } else {
            points_.clear();
            for (const Corner& corner : corners_)
                points_.push_back(positions_[corner.position - 1]);
            local_.clear();
            polygon::triangulate(points_.data(), points_.size(), local_);
            for (const glm::uvec3& t : local_) {
                mesh.triangles.emplace_back(vertices_[t.x], vertices_[t.y], vertices_[t.z]);
            }
        }
        triangles_ += corners_.size() - 2;
        if (triangles_ > options_.maxTriangles) {
            return fail("has more triangles than the limit maxTriangles (" +
                        std::to_string(options_.maxTriangles) + ")");
        }
        return {};
    }

    Mesh& meshFor(std::optional<std::uint32_t> material) {
        const std::uint32_t index = material ? *material : libraries_.defaultMaterial();
        for (std::uint32_t m = 0; m < meshes_.size(); ++m) {
            if (meshes_[m].material == index) return meshes_[m];
        }
        meshes_.push_back({});
        meshes_.back().material = index;
        if (meshes_.size() == 1) {  // most files have one material: room for all of it
            meshes_.back().triangles.reserve(faces_reserve_);
            meshes_.back().corners.reserve(positions_.capacity());
        }
        return meshes_.back();
    }

    std::uint32_t vertexOf(Mesh& mesh, const Corner& corner) {
        if (made_.size() < positions_.size()) made_.resize(positions_.size(), kNone);
        const auto meshIndex = std::uint32_t(&mesh - meshes_.data());
        for (std::uint32_t k = made_[corner.position - 1]; k != kNone; k = chain_[k].next) {
            const Made& made = chain_[k];
            if (made.mesh != meshIndex) continue;
            const Corner& existing = mesh.corners[made.vertex];
            if (existing.uv == corner.uv && existing.normal == corner.normal) return made.vertex;
        }
        const auto vertex = std::uint32_t(mesh.corners.size());
        mesh.corners.push_back(corner);
        mesh.allNormals = mesh.allNormals && corner.normal != 0;
        mesh.anyUv = mesh.anyUv || corner.uv != 0;
        chain_.push_back({meshIndex, vertex, made_[corner.position - 1]});
        made_[corner.position - 1] = std::uint32_t(chain_.size() - 1);
        return vertex;
    }

    const std::string& fileLabel_;
    const GltfLoadOptions& options_;
    assimp::ImportedScene& scene_;
    Libraries& libraries_;
    std::vector<glm::dvec3> positions_;  // as the file holds them (to be shifted)
    std::vector<glm::vec3> normals_;
    std::vector<glm::vec2> uvs_;
    std::vector<glm::vec4> colors_;
    std::optional<std::uint32_t> material_;
    std::vector<Mesh> meshes_;
    std::vector<std::uint32_t> made_;  // per position, the head of its chain in chain_
    std::vector<Made> chain_;
    std::vector<Corner> corners_;
    // The face being read: its mesh vertices, corner positions and triangles among its corners.
    std::vector<std::uint32_t> vertices_;
    std::vector<glm::vec3> points_;
    std::vector<glm::uvec3> local_;
    std::uint64_t faces_ = 0, triangles_ = 0, linesAndPoints_ = 0;
    std::size_t faces_reserve_ = 0;  // triangles to reserve for the first mesh
};

}  // namespace

Expected<assimp::ImportedScene> read(const std::vector<unsigned char>& bytes,
                                     const std::string& fileLabel, const std::string& stem,
                                     const files::Sandbox& sandbox, const GltfLoadOptions& options,
                                     glm::dvec3& shift) {
    assimp::ImportedScene scene;
    scene.loaded = true;
    Libraries libraries(sandbox, options.maxFileBytes, scene);
    Reader reader(fileLabel, options, scene, libraries);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    reader.reserve(text);
    std::size_t lineNumber = 1;
    // A UTF-8 byte order mark is no part of the first keyword.
    std::size_t begin = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string_view::npos) end = text.size();
        if (Status status = reader.line(text.substr(begin, end - begin), lineNumber, stem);
            !status) {
            return status.error();
        }
        begin = end + 1;
        ++lineNumber;
    }
    shift = reader.shift();
    if (Status status = reader.finish(shift); !status) return status.error();
    return scene;
}

}  // namespace flypath::obj
