#include "gltf_schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "gltf_validate.h"

namespace flypath::gltf {
namespace {

using nlohmann::json;

// The extensions whose data flypath decodes: a malformed one is an error, not a warning.
// What is wrong with a data: URI's payload (tinygltf would only repeat the whole URI, megabytes
// of it), or nothing for a good one or a URI that is not a data: URI.
std::optional<std::string> dataUriProblem(const std::string& uri) {
    if (uri.rfind("data:", 0) != 0) return std::nullopt;
    const std::size_t comma = uri.find(',');
    if (comma == std::string::npos) return "a data URI without the ',' that begins its data";
    if (comma < 7 || uri.compare(comma - 7, 7, ";base64") != 0) {
        return "a data URI that is not base64 (\"" +
               uri.substr(0, std::min<std::size_t>(comma, 60)) +
               "\"): only ;base64 data URIs are read";
    }
    auto isBase64 = [](unsigned char c) { return std::isalnum(c) || c == '+' || c == '/'; };
    std::size_t end = uri.size();
    while (end > comma + 1 && uri.size() - end < 2 && uri[end - 1] == '=') --end;
    for (std::size_t i = comma + 1; i < end; ++i) {
        const unsigned char c = static_cast<unsigned char>(uri[i]);
        if (!isBase64(c)) {
            std::ostringstream what;
            what << "the data URI's base64 has ";
            if (std::isprint(c)) {
                what << "'" << c << "'";
            } else {
                what << "byte " << int(c);
            }
            what << " at character " << i << " of " << uri.size()
                 << ", which is not base64 (A-Z, a-z, 0-9, + and /)";
            return what.str();
        }
    }
    if ((uri.size() - comma - 1) % 4 == 1) {
        return "the data URI's base64 is " + std::to_string(uri.size() - comma - 1) +
               " characters long, which no whole number of bytes encodes to (cut short?)";
    }
    return std::nullopt;
}

bool isDecodedExtension(const std::string& name) {
    return name == "KHR_draco_mesh_compression" || name == "EXT_meshopt_compression";
}

std::string kindOf(const json& value) {
    switch (value.type()) {
        case json::value_t::null:
            return "null";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::number_integer:
        case json::value_t::number_unsigned:
            return "an integer";
        case json::value_t::number_float:
            return "a number";
        case json::value_t::string:
            return "a string";
        case json::value_t::array:
            return "an array";
        case json::value_t::object:
            return "an object";
        default:
            return "not a JSON value";
    }
}

// An integer in the schema's sense: a JSON number with no fractional part (1.0 is an integer).
std::optional<std::int64_t> integerOf(const json& value) {
    if (value.is_number_integer()) {
        if (value.is_number_unsigned() &&
            value.get<std::uint64_t>() >
                static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
            return std::numeric_limits<std::int64_t>::max();
        }
        return value.get<std::int64_t>();
    }
    if (value.is_number_float()) {
        const double d = value.get<double>();
        if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e18) {
            return static_cast<std::int64_t>(d);
        }
    }
    return std::nullopt;
}

enum class Severity { Error, Warning };

// "accessors" -> "accessor", "meshes" -> "mesh".
std::string singular(const std::string& collection) {
    if (collection == "meshes") return "mesh";
    return collection.substr(0, collection.size() - 1);
}

// Thrown inside the checker to stop at the first error; caught in checkSchema.
struct SchemaError {
    std::string message;
};

class Checker {
public:
    Checker(json& document, const std::string& fileLabel, std::vector<std::string>& warnings)
        : root_(document), fileLabel_(fileLabel), warnings_(warnings) {}

    SchemaResult run() {
        if (!root_.is_object()) {
            throw SchemaError{"the glTF JSON is " + kindOf(root_) + ", not an object"};
        }
        checkAsset();
        checkExtensionLists();
        for (const char* key : {"accessors", "bufferViews", "buffers", "meshes", "nodes", "scenes"})
            checkCollection(key, Severity::Error);
        for (const char* key :
             {"materials", "textures", "images", "samplers", "animations", "cameras", "skins"})
            checkCollection(key, Severity::Warning);
        checkCommon(root_, "the glTF root", Severity::Error);
        countElements();
        checkIndex(root_, "scene", "the default", "scenes", Severity::Error);

        forEach("buffers", [&](json& e, const std::string& l) { checkBuffer(e, l); });
        forEach("bufferViews", [&](json& e, const std::string& l) { checkBufferView(e, l); });
        forEach("accessors", [&](json& e, const std::string& l) { checkAccessor(e, l); });
        forEach("meshes", [&](json& e, const std::string& l) { checkMesh(e, l); });
        forEach("nodes", [&](json& e, const std::string& l) { checkNode(e, l); });
        forEach("scenes", [&](json& e, const std::string& l) { checkScene(e, l); });
        forEach("materials", [&](json& e, const std::string& l) { checkMaterial(e, l); });
        forEach("textures", [&](json& e, const std::string& l) { checkTexture(e, l); });
        forEach("images", [&](json& e, const std::string& l) { checkImage(e, l); });
        forEach("samplers", [&](json& e, const std::string& l) { checkSampler(e, l); });
        return result_;
    }

private:
    // --- reporting -------------------------------------------------------------------------

    [[noreturn]] void error(const std::string& what) const { throw SchemaError{what}; }

    void warn(const std::string& what) { warnings_.push_back(fileLabel_ + ": " + what); }

    // Reports a problem with `object[key]` and, as a warning, removes the property.
    void problem(json& object, const std::string& key, const std::string& what, Severity severity,
                 const std::string& consequence = "ignored") {
        if (severity == Severity::Error) error(what);
        warn(what + "; " + consequence);
        object.erase(key);
        result_.modified = true;
    }

    // --- generic property checks (each returns whether the property is present and valid) ----

    // `object[key]`, or nullptr when it is absent (an error when `required`).
    json* property(json& object, const std::string& key, const std::string& label,
                   bool required) const {
        auto it = object.find(key);
        if (it != object.end()) return &*it;
        if (required) error(label + " has no " + key + " (a required property)");
        return nullptr;
    }

    // `object[key]` when it is an array; nullptr when it is absent or (reported) not an array.
    json* arrayProperty(json& object, const std::string& key, const std::string& label,
                        Severity severity) {
        json* value = property(object, key, label, false);
        if (value == nullptr || value->is_array()) return value;
        problem(object, key, label + " " + key + " is " + kindOf(*value) + ", not an array",
                severity);
        return nullptr;
    }

    // What is wrong with `value` as a number within [minimum, maximum]; nothing when it is one.
    static std::optional<std::string> numberProblem(const json& value,
                                                    std::optional<double> minimum,
                                                    std::optional<double> maximum) {
        if (!value.is_number()) return "is " + kindOf(value) + ", not a number";
        const double v = value.get<double>();
        if ((minimum && v < *minimum) || (maximum && v > *maximum)) {
            return "is " + json(v).dump() + ", outside its range";
        }
        return std::nullopt;
    }

    // What is wrong with `value` as an index of an element of `target`; nothing when it is one.
    std::optional<std::string> indexProblem(const json& value, const std::string& target) const {
        const std::optional<std::int64_t> v = integerOf(value);
        if (!v) return "is " + kindOf(value) + ", not an integer";
        if (*v < 0 || static_cast<std::uint64_t>(*v) >= count(target)) {
            return "refers to " + singular(target) + " " + std::to_string(*v) + ", but there are " +
                   std::to_string(count(target)) + " " + target;
        }
        return std::nullopt;
    }

    bool checkIntegerProperty(json& object, const std::string& key, const std::string& label,
                              bool required, std::int64_t minimum, Severity severity,
                              std::optional<std::int64_t> maximum = std::nullopt) {
        const json* it = property(object, key, label, required);
        if (it == nullptr) return false;
        const std::optional<std::int64_t> value = integerOf(*it);
        const std::string name = label + " " + key;
        if (!value) {
            problem(object, key, name + " is " + kindOf(*it) + ", not an integer", severity);
            return false;
        }
        if (*value < minimum || (maximum && *value > *maximum)) {
            problem(object, key,
                    name + " is " + std::to_string(*value) +
                        (maximum ? ", outside " + std::to_string(minimum) + ".." +
                                       std::to_string(*maximum)
                                 : ", less than the minimum " + std::to_string(minimum)),
                    severity);
            return false;
        }
        return true;
    }

    bool checkNumberProperty(json& object, const std::string& key, const std::string& label,
                             Severity severity, std::optional<double> minimum = std::nullopt,
                             std::optional<double> maximum = std::nullopt) {
        const json* it = property(object, key, label, false);
        if (it == nullptr) return false;
        if (const auto why = numberProblem(*it, minimum, maximum)) {
            problem(object, key, label + " " + key + " " + *why, severity);
            return false;
        }
        return true;
    }

    bool checkTypedProperty(json& object, const std::string& key, const std::string& label,
                            bool required, json::value_t type, const char* typeName,
                            Severity severity) {
        const json* it = property(object, key, label, required);
        if (it == nullptr) return false;
        if (it->type() != type) {
            problem(object, key, label + " " + key + " is " + kindOf(*it) + ", not " + typeName,
                    severity);
            return false;
        }
        return true;
    }

    bool checkString(json& object, const std::string& key, const std::string& label, bool required,
                     Severity severity) {
        return checkTypedProperty(object, key, label, required, json::value_t::string, "a string",
                                  severity);
    }
    bool checkBoolean(json& object, const std::string& key, const std::string& label,
                      Severity severity) {
        return checkTypedProperty(object, key, label, false, json::value_t::boolean, "a boolean",
                                  severity);
    }
    bool checkObject(json& object, const std::string& key, const std::string& label, bool required,
                     Severity severity) {
        return checkTypedProperty(object, key, label, required, json::value_t::object, "an object",
                                  severity);
    }

    bool checkEnumString(json& object, const std::string& key, const std::string& label,
                         bool required, std::initializer_list<const char*> allowed,
                         Severity severity) {
        if (!checkString(object, key, label, required, severity)) return false;
        const std::string value = object[key].get<std::string>();
        for (const char* a : allowed) {
            if (value == a) return true;
        }
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        problem(object, key, label + " " + key + " is \"" + value + "\", not one of " + list,
                severity);
        return false;
    }

    // An array of `length` numbers (any length when 0), each within [minimum, maximum].
    bool checkNumberArray(json& object, const std::string& key, const std::string& label,
                          std::size_t length, Severity severity,
                          std::optional<double> minimum = std::nullopt,
                          std::optional<double> maximum = std::nullopt) {
        const json* it = arrayProperty(object, key, label, severity);
        if (it == nullptr) return false;
        const std::string name = label + " " + key;
        if (length != 0 && it->size() != length) {
            problem(object, key,
                    name + " has " + std::to_string(it->size()) + " elements, not " +
                        std::to_string(length),
                    severity);
            return false;
        }
        for (std::size_t i = 0; i < it->size(); ++i) {
            if (const auto why = numberProblem((*it)[i], minimum, maximum)) {
                problem(object, key, name + " element " + std::to_string(i) + " " + *why, severity);
                return false;
            }
        }
        return true;
    }

    // An array of non-negative integers, optionally unique and each below `count`.
    bool checkIndexArray(json& object, const std::string& key, const std::string& label,
                         const std::string& target, Severity severity, bool unique) {
        const json* it = arrayProperty(object, key, label, severity);
        if (it == nullptr) return false;
        std::set<std::int64_t> seen;
        for (std::size_t i = 0; i < it->size(); ++i) {
            const std::string element = label + " " + key + " element " + std::to_string(i);
            if (const auto why = indexProblem((*it)[i], target)) {
                problem(object, key, element + " " + *why, severity);
                return false;
            }
            const std::int64_t v = *integerOf((*it)[i]);
            if (unique && !seen.insert(v).second) {
                problem(object, key, element + " repeats " + std::to_string(v), severity);
                return false;
            }
        }
        return true;
    }

    // `object[key]`, when present, refers to an element of `target` (INVALID_INDEX otherwise).
    bool checkIndex(json& object, const std::string& key, const std::string& label,
                    const std::string& target, Severity severity, bool required = false,
                    const std::string& consequence = "ignored") {
        const json* it = property(object, key, label, required);
        if (it == nullptr) return false;
        if (const auto why = indexProblem(*it, target)) {
            problem(object, key, label + " " + key + " " + *why, severity, consequence);
            return false;
        }
        return true;
    }

    // name, extensions and extras, which every glTF object may have.
    void checkCommon(json& object, const std::string& label, Severity severity) {
        checkString(object, "name", label, false, Severity::Warning);
        auto it = object.find("extensions");
        if (it == object.end()) return;
        if (!it->is_object()) {
            problem(object, "extensions",
                    label + " extensions is " + kindOf(*it) + ", not an object", severity);
            return;
        }
        for (auto ext = it->begin(); ext != it->end();) {
            if (ext->is_object()) {
                ++ext;
                continue;
            }
            const std::string what =
                label + " extension " + ext.key() + " is " + kindOf(*ext) + ", not an object";
            // Only the extensions flypath decodes are needed; any other can be left out.
            if (isDecodedExtension(ext.key())) error(what);
            warn(what + "; ignored");
            ext = it->erase(ext);
            result_.modified = true;
        }
    }

    // The extension object `name` of `object`, when present (checkCommon made it an object).
    json* extension(json& object, const char* name) {
        auto it = object.find("extensions");
        if (it == object.end() || !it->is_object()) return nullptr;
        auto ext = it->find(name);
        return ext == it->end() ? nullptr : &*ext;
    }

    // --- the document ------------------------------------------------------------------------

    void checkAsset() {
        auto it = root_.find("asset");
        if (it == root_.end()) error("has no asset (a required property)");
        if (!it->is_object()) error("asset is " + kindOf(*it) + ", not an object");
        checkString(*it, "version", "asset", true, Severity::Error);
        checkString(*it, "minVersion", "asset", false, Severity::Warning);
        checkString(*it, "generator", "asset", false, Severity::Warning);
        checkString(*it, "copyright", "asset", false, Severity::Warning);
        checkCommon(*it, "asset", Severity::Warning);
    }

    void checkExtensionLists() {
        std::set<std::string> used;
        for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
            auto it = root_.find(key);
            if (it == root_.end()) continue;
            if (!it->is_array()) error(std::string(key) + " is " + kindOf(*it) + ", not an array");
            std::set<std::string> seen;
            for (std::size_t i = 0; i < it->size(); ++i) {
                const json& v = (*it)[i];
                if (!v.is_string()) {
                    error(std::string(key) + " element " + std::to_string(i) + " is " + kindOf(v) +
                          ", not a string");
                }
                const std::string name = v.get<std::string>();
                if (!seen.insert(name).second) {
                    warn(std::string(key) + " lists " + name + " twice");
                }
                if (std::string(key) == "extensionsUsed") {
                    used.insert(name);
                    if (!isSupportedRequiredExtension(name)) {
                        warn("uses extension " + name + ", which flypath ignores");
                    }
                } else if (!used.count(name)) {
                    warn("extensionsRequired lists " + name +
                         ", which extensionsUsed does not (it should)");
                }
            }
        }
    }

    void checkCollection(const char* key, Severity severity) {
        auto it = root_.find(key);
        if (it == root_.end()) return;
        if (!it->is_array()) {
            problem(root_, key, std::string(key) + " is " + kindOf(*it) + ", not an array",
                    severity);
            return;
        }
        for (std::size_t i = 0; i < it->size(); ++i) {
            json& element = (*it)[i];
            if (element.is_object()) continue;
            const std::string what = std::string(key) + " element " + std::to_string(i) + " is " +
                                     kindOf(element) + ", not an object";
            if (severity == Severity::Error) error(what);
            // Keep the indices of the later elements: an empty object stands in.
            warn(what + "; ignored");
            element = json::object();
            result_.modified = true;
        }
    }

    void countElements() {
        for (const char* key : {"accessors", "bufferViews", "buffers", "meshes", "nodes", "scenes",
                                "materials", "textures", "images", "samplers"}) {
            auto it = root_.find(key);
            counts_[key] = it != root_.end() && it->is_array() ? it->size() : 0;
        }
    }

    std::uint64_t count(const std::string& key) const {
        auto it = counts_.find(key);
        return it == counts_.end() ? 0 : it->second;
    }

    template <class F>
    void forEach(const char* key, F check) {
        auto it = root_.find(key);
        if (it == root_.end()) return;
        // "accessors" -> "accessor", "bufferViews" -> "bufferView", "meshes" -> "mesh".
        const std::string name = singular(key);
        for (std::size_t i = 0; i < it->size(); ++i)
            check((*it)[i], name + " " + std::to_string(i));
    }

    // --- geometry: errors ---------------------------------------------------------------------

    void checkBuffer(json& buffer, const std::string& label) {
        checkCommon(buffer, label, Severity::Error);
        if (checkString(buffer, "uri", label, false, Severity::Error)) {
            if (auto broken = dataUriProblem(buffer["uri"].get<std::string>())) {
                error(label + " uri: " + *broken);
            }
        }
        checkIntegerProperty(buffer, "byteLength", label, true, 1, Severity::Error);
        if (json* meshopt = extension(buffer, "EXT_meshopt_compression")) {
            checkBoolean(*meshopt, "fallback", label + " EXT_meshopt_compression", Severity::Error);
        }
    }

    void checkBufferView(json& view, const std::string& label) {
        checkCommon(view, label, Severity::Error);
        checkIndex(view, "buffer", label, "buffers", Severity::Error, true);
        checkIntegerProperty(view, "byteOffset", label, false, 0, Severity::Error);
        checkIntegerProperty(view, "byteLength", label, true, 1, Severity::Error);
        checkIntegerProperty(view, "byteStride", label, false, 4, Severity::Error, 252);
        if (view.contains("target")) {
            auto it = view.find("target");
            const std::optional<std::int64_t> target = integerOf(*it);
            if (!target || (*target != 34962 && *target != 34963)) {
                problem(view, "target", label + " target is " + it->dump() + ", not 34962 or 34963",
                        Severity::Warning);
            }
        }
        if (json* meshopt = extension(view, "EXT_meshopt_compression")) {
            const std::string l = label + " EXT_meshopt_compression";
            checkIndex(*meshopt, "buffer", l, "buffers", Severity::Error, true);
            checkIntegerProperty(*meshopt, "byteOffset", l, false, 0, Severity::Error);
            checkIntegerProperty(*meshopt, "byteLength", l, true, 1, Severity::Error);
            checkIntegerProperty(*meshopt, "byteStride", l, true, 1, Severity::Error);
            checkIntegerProperty(*meshopt, "count", l, true, 1, Severity::Error);
            checkEnumString(*meshopt, "mode", l, true, {"ATTRIBUTES", "TRIANGLES", "INDICES"},
                            Severity::Error);
            checkEnumString(*meshopt, "filter", l, false,
                            {"NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL"}, Severity::Error);
        }
    }

    void checkAccessor(json& accessor, const std::string& label) {
        checkCommon(accessor, label, Severity::Error);
        checkIndex(accessor, "bufferView", label, "bufferViews", Severity::Error);
        checkIntegerProperty(accessor, "byteOffset", label, false, 0, Severity::Error);
        checkIntegerProperty(accessor, "componentType", label, true,
                             std::numeric_limits<std::int64_t>::min(), Severity::Error);
        checkBoolean(accessor, "normalized", label, Severity::Error);
        checkIntegerProperty(accessor, "count", label, true, 1, Severity::Error);
        checkEnumString(accessor, "type", label, true,
                        {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"},
                        Severity::Error);
        checkNumberArray(accessor, "min", label, 0, Severity::Warning);
        checkNumberArray(accessor, "max", label, 0, Severity::Warning);
        checkObject(accessor, "sparse", label, false, Severity::Error);
    }

    void checkMesh(json& mesh, const std::string& label) {
        checkCommon(mesh, label, Severity::Error);
        checkNumberArray(mesh, "weights", label, 0, Severity::Warning);
        auto it = mesh.find("primitives");
        if (it == mesh.end()) error(label + " has no primitives (a required property)");
        if (!it->is_array()) error(label + " primitives is " + kindOf(*it) + ", not an array");
        if (it->empty()) error(label + " has an empty primitives array");
        for (std::size_t p = 0; p < it->size(); ++p) {
            json& primitive = (*it)[p];
            const std::string where = label + " primitive " + std::to_string(p);
            if (!primitive.is_object())
                error(where + " is " + kindOf(primitive) + ", not an object");
            checkPrimitive(primitive, where);
        }
    }

    void checkAttributeMap(json& owner, const std::string& key, const std::string& label,
                           bool required, const std::string& target) {
        auto it = owner.find(key);
        if (it == owner.end()) {
            if (required) error(label + " has no " + key + " (a required property)");
            return;
        }
        if (!it->is_object()) error(label + " " + key + " is " + kindOf(*it) + ", not an object");
        for (auto a = it->begin(); a != it->end(); ++a) {
            const std::optional<std::int64_t> v = integerOf(*a);
            const std::string name = label + " " + key + " " + a.key();
            if (!v) error(name + " is " + kindOf(*a) + ", not an integer");
            if (*v < 0) error(name + " is " + std::to_string(*v) + ", not an index");
            if (!target.empty() && static_cast<std::uint64_t>(*v) >= count(target)) {
                error(name + " refers to " + singular(target) + " " + std::to_string(*v) +
                      ", but there are " + std::to_string(count(target)) + " " + target);
            }
        }
    }

    void checkPrimitive(json& primitive, const std::string& label) {
        checkCommon(primitive, label, Severity::Error);
        checkAttributeMap(primitive, "attributes", label, true, "accessors");
        checkIndex(primitive, "indices", label, "accessors", Severity::Error);
        checkIndex(primitive, "material", label, "materials", Severity::Warning, false,
                   "using the default material");
        checkIntegerProperty(primitive, "mode", label, false, 0, Severity::Error, 6);
        if (auto it = primitive.find("targets"); it != primitive.end()) {
            bool valid = it->is_array();
            for (std::size_t t = 0; valid && t < it->size(); ++t) {
                valid = (*it)[t].is_object();
                for (auto a = valid ? (*it)[t].begin() : (*it)[t].end(); a != (*it)[t].end(); ++a) {
                    const std::optional<std::int64_t> v = integerOf(*a);
                    valid = valid && v && *v >= 0 &&
                            static_cast<std::uint64_t>(*v) < count("accessors");
                }
            }
            if (!valid) {
                problem(primitive, "targets",
                        label +
                            " targets is not an array of attribute objects with accessor "
                            "indices",
                        Severity::Warning, "morph targets ignored");
            }
        }
        if (json* draco = extension(primitive, "KHR_draco_mesh_compression")) {
            const std::string l = label + " KHR_draco_mesh_compression";
            checkIndex(*draco, "bufferView", l, "bufferViews", Severity::Error, true);
            checkAttributeMap(*draco, "attributes", l, true, "");
        }
    }

    void checkNode(json& node, const std::string& label) {
        checkCommon(node, label, Severity::Error);
        checkIndexArray(node, "children", label, "nodes", Severity::Error, true);
        checkIndex(node, "mesh", label, "meshes", Severity::Error);
        for (const char* key : {"camera", "skin"}) {
            auto it = node.find(key);
            if (it != node.end() && !(integerOf(*it) && *integerOf(*it) >= 0)) {
                problem(node, key, label + " " + key + " is " + it->dump() + ", not an index",
                        Severity::Warning);
            }
        }
        checkNumberArray(node, "matrix", label, 16, Severity::Error);
        checkNumberArray(node, "translation", label, 3, Severity::Error);
        checkNumberArray(node, "rotation", label, 4, Severity::Error, -1.0, 1.0);
        checkNumberArray(node, "scale", label, 3, Severity::Error);
        checkNumberArray(node, "weights", label, 0, Severity::Warning);
    }

    void checkScene(json& scene, const std::string& label) {
        checkCommon(scene, label, Severity::Error);
        checkIndexArray(scene, "nodes", label, "nodes", Severity::Error, true);
    }

    // --- materials and textures: warnings --------------------------------------------------------

    // A textureInfo (or normalTextureInfo, occlusionTextureInfo): without a valid index the
    // whole texture reference is dropped.
    // `label` names the material: "material 0 baseColorTexture", as the material warnings do.
    void checkTextureInfo(json& owner, const std::string& key, const std::string& label) {
        auto it = owner.find(key);
        if (it == owner.end()) return;
        const std::string name = label + " " + key;
        if (!it->is_object()) {
            problem(owner, key, name + " is " + kindOf(*it) + ", not an object", Severity::Warning,
                    "using no texture");
            return;
        }
        json& info = *it;
        auto index = info.find("index");
        if (index == info.end()) {
            problem(owner, key, name + " has no index (a required property)", Severity::Warning,
                    "using no texture");
            return;
        }
        const std::optional<std::int64_t> v = integerOf(*index);
        if (!v) {
            problem(owner, key, name + " index is " + kindOf(*index) + ", not an integer",
                    Severity::Warning, "using no texture");
            return;
        }
        if (*v < 0 || static_cast<std::uint64_t>(*v) >= count("textures")) {
            problem(owner, key,
                    name + " refers to texture " + std::to_string(*v) + ", but there are " +
                        std::to_string(count("textures")) + " textures",
                    Severity::Warning, "using no texture");
            return;
        }
        if (info.contains("texCoord") &&
            !(integerOf(info["texCoord"]) && *integerOf(info["texCoord"]) >= 0)) {
            problem(
                owner, key,
                name + " texCoord is " + info["texCoord"].dump() + ", not a non-negative integer",
                Severity::Warning, "using no texture");
            return;
        }
        checkNumberProperty(info, "scale", name, Severity::Warning);
        checkNumberProperty(info, "strength", name, Severity::Warning, 0.0, 1.0);
        checkCommon(info, name, Severity::Warning);
        if (json* transform = extension(info, "KHR_texture_transform")) {
            const std::string l = name + " KHR_texture_transform";
            checkNumberArray(*transform, "offset", l, 2, Severity::Warning);
            checkNumberProperty(*transform, "rotation", l, Severity::Warning);
            checkNumberArray(*transform, "scale", l, 2, Severity::Warning);
            checkIntegerProperty(*transform, "texCoord", l, false, 0, Severity::Warning);
        }
    }

    void checkMaterial(json& material, const std::string& label) {
        checkCommon(material, label, Severity::Warning);
        if (checkObject(material, "pbrMetallicRoughness", label, false, Severity::Warning)) {
            json& pbr = material["pbrMetallicRoughness"];
            const std::string l = label + " pbrMetallicRoughness";
            checkCommon(pbr, l, Severity::Warning);
            checkNumberArray(pbr, "baseColorFactor", l, 4, Severity::Warning, 0.0, 1.0);
            checkTextureInfo(pbr, "baseColorTexture", label);
            checkNumberProperty(pbr, "metallicFactor", l, Severity::Warning, 0.0, 1.0);
            checkNumberProperty(pbr, "roughnessFactor", l, Severity::Warning, 0.0, 1.0);
            checkTextureInfo(pbr, "metallicRoughnessTexture", label);
        }
        checkTextureInfo(material, "normalTexture", label);
        checkTextureInfo(material, "occlusionTexture", label);
        checkTextureInfo(material, "emissiveTexture", label);
        checkNumberArray(material, "emissiveFactor", label, 3, Severity::Warning, 0.0, 1.0);
        checkEnumString(material, "alphaMode", label, false, {"OPAQUE", "MASK", "BLEND"},
                        Severity::Warning);
        checkNumberProperty(material, "alphaCutoff", label, Severity::Warning, 0.0);
        checkBoolean(material, "doubleSided", label, Severity::Warning);
    }

    void checkTexture(json& texture, const std::string& label) {
        checkCommon(texture, label, Severity::Warning);
        checkIndex(texture, "sampler", label, "samplers", Severity::Warning);
        checkIndex(texture, "source", label, "images", Severity::Warning, false,
                   "the texture has no image");
        for (const char* name : {"EXT_texture_webp", "EXT_texture_avif"}) {
            if (json* coded = extension(texture, name)) {
                checkIndex(*coded, "source", label + " " + name, "images", Severity::Warning, false,
                           "the texture reads its plain source");
            }
        }
    }

    void checkImage(json& image, const std::string& label) {
        checkCommon(image, label, Severity::Warning);
        const bool uri = checkString(image, "uri", label, false, Severity::Warning);
        const bool view = checkIndex(image, "bufferView", label, "bufferViews", Severity::Warning);
        checkEnumString(image, "mimeType", label, false,
                        {"image/jpeg", "image/png", "image/webp", "image/avif"}, Severity::Warning);
        if (uri) {
            // tinygltf decodes data URIs of the image types glTF 2.0 began with only.
            std::string& text = image["uri"].get_ref<std::string&>();
            for (const char* prefix : {"data:image/webp;base64,", "data:image/avif;base64,"}) {
                if (text.rfind(prefix, 0) == 0) {
                    text.replace(0, std::strlen(prefix), "data:application/octet-stream;base64,");
                    result_.modified = true;
                }
            }
        }
        std::optional<std::string> broken;
        if (uri) {
            if (auto problem = dataUriProblem(image["uri"].get<std::string>())) {
                broken = label + " uri: " + *problem;
            }
        }
        if (uri && view) broken = label + " has both a uri and a bufferView";
        if (!uri && !view) broken = label + " has neither a uri nor a bufferView";
        if (view && !image.contains("mimeType"))
            broken = label + " has a bufferView but no mimeType";
        if (broken) {
            // tinygltf refuses the whole file for an image without a source; an image no texture
            // can read stands in (its URI is one the loader never opens).
            warn(*broken + "; using no texture from it");
            image = json{{"uri", kUnusableImageUri}};
            result_.modified = true;
        }
    }

    void checkSampler(json& sampler, const std::string& label) {
        checkCommon(sampler, label, Severity::Warning);
        auto checkEnum = [&](const char* key, std::initializer_list<std::int64_t> allowed) {
            auto it = sampler.find(key);
            if (it == sampler.end()) return;
            const std::optional<std::int64_t> v = integerOf(*it);
            for (std::int64_t a : allowed) {
                if (v && *v == a) return;
            }
            problem(sampler, key, label + " " + key + " is " + it->dump() + ", not a valid value",
                    Severity::Warning);
        };
        checkEnum("magFilter", {9728, 9729});
        checkEnum("minFilter", {9728, 9729, 9984, 9985, 9986, 9987});
        checkEnum("wrapS", {33071, 33648, 10497});
        checkEnum("wrapT", {33071, 33648, 10497});
    }

    json& root_;
    const std::string& fileLabel_;
    std::vector<std::string>& warnings_;
    std::map<std::string, std::uint64_t> counts_;
    SchemaResult result_;
};

}  // namespace

Expected<SchemaResult> checkSchema(nlohmann::json& document, const std::string& fileLabel,
                                   std::vector<std::string>& warnings) {
    try {
        return Checker(document, fileLabel, warnings).run();
    } catch (const SchemaError& e) {
        return Error::badInput(fileLabel + ": " + e.message);
    }
}

}  // namespace flypath::gltf
