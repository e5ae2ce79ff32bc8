#include "collada_check.h"

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <string_view>

namespace flypath::collada {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// One start tag: its name and attributes, and where it ends (past its '>').
struct Tag {
    std::string_view name;
    std::map<std::string_view, std::string_view, std::less<>> attributes;
    std::size_t end = 0;
    bool empty = false;  // <name ... />
};

// The start tag at `at` (text[at] == '<'); nullopt for a tag cut off by the end of the file.
std::optional<Tag> readTag(std::string_view text, std::size_t at) {
    Tag tag;
    std::size_t i = at + 1;
    const std::size_t nameStart = i;
    while (i < text.size() && !isSpace(text[i]) && text[i] != '>' && text[i] != '/') ++i;
    tag.name = text.substr(nameStart, i - nameStart);
    while (i < text.size()) {
        while (i < text.size() && isSpace(text[i])) ++i;
        if (i >= text.size()) return std::nullopt;
        if (text[i] == '>' || text[i] == '/') {
            const std::size_t close = text.find('>', i);
            if (close == std::string_view::npos) return std::nullopt;
            tag.end = close + 1;
            tag.empty = text[close - 1] == '/';
            return tag;
        }
        const std::size_t keyStart = i;
        while (i < text.size() && !isSpace(text[i]) && text[i] != '=' && text[i] != '>') ++i;
        const std::string_view key = text.substr(keyStart, i - keyStart);
        while (i < text.size() && isSpace(text[i])) ++i;
        if (i >= text.size() || text[i] != '=') continue;  // an attribute without a value
        ++i;
        while (i < text.size() && isSpace(text[i])) ++i;
        if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return std::nullopt;
        const std::size_t valueEnd = text.find(text[i], i + 1);
        if (valueEnd == std::string_view::npos) return std::nullopt;
        tag.attributes.emplace(key, text.substr(i + 1, valueEnd - i - 1));
        i = valueEnd + 1;
    }
    return std::nullopt;
}

// A whole number with optional surrounding blanks (an attribute as a valid file writes it).
std::optional<std::uint64_t> wholeNumber(std::string_view value) {
    std::size_t i = 0;
    while (i < value.size() && isSpace(value[i])) ++i;
    const std::size_t first = i;
    std::uint64_t number = 0;
    while (i < value.size() && value[i] >= '0' && value[i] <= '9' && i - first < 12) {
        number = 10 * number + std::uint64_t(value[i++] - '0');
    }
    if (i == first) return std::nullopt;
    while (i < value.size() && isSpace(value[i])) ++i;
    if (i != value.size()) return std::nullopt;
    return number;
}

std::string quoted(std::string_view value) { return "\"" + std::string(value) + "\""; }

struct Accessor {
    std::string_view source;  // without its '#'
    std::uint64_t count = 0, offset = 0, stride = 1, params = 0;
};

Error invalid(const std::string& fileLabel, const std::string& what) {
    return Error::badInput(fileLabel + ": " + what + ": not a valid COLLADA file");
}

}  // namespace

Status checkArrays(const std::vector<unsigned char>& bytes, const std::string& fileLabel) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    std::map<std::string_view, std::uint64_t, std::less<>> arrays;  // id -> count (the last wins)
    std::vector<Accessor> accessors;
    constexpr std::size_t kNone = SIZE_MAX;
    std::size_t openAccessor = kNone;  // index in `accessors` until its end tag
    for (std::size_t at = text.find('<'); at != std::string_view::npos; at = text.find('<', at)) {
        if (text.compare(at, 4, "<!--") == 0 || text.compare(at, 9, "<![CDATA[") == 0) {
            const bool comment = text[at + 1] == '!' && text.compare(at, 4, "<!--") == 0;
            const std::size_t close = text.find(comment ? "-->" : "]]>", at);
            if (close == std::string_view::npos) break;
            at = close + 3;
            continue;
        }
        if (text.compare(at, 11, "</accessor>") == 0) openAccessor = kNone;
        const std::optional<Tag> tag = readTag(text, at);
        if (!tag) break;  // cut off: Assimp's parser refuses it
        at = tag->end;
        auto attribute = [&](std::string_view key) -> std::optional<std::string_view> {
            const auto it = tag->attributes.find(key);
            if (it == tag->attributes.end()) return std::nullopt;
            return it->second;
        };
        auto number = [&](std::string_view key, std::uint64_t absent) -> Expected<std::uint64_t> {
            const std::optional<std::string_view> value = attribute(key);
            if (!value) return absent;
            if (const std::optional<std::uint64_t> n = wholeNumber(*value)) return *n;
            return invalid(fileLabel, "<" + std::string(tag->name) + "> has " + std::string(key) +
                                          " " + quoted(*value) + ", which is not a whole number");
        };
        if (tag->name == "float_array" || tag->name == "Name_array" || tag->name == "IDREF_array") {
            Expected<std::uint64_t> count = number("count", 0);
            if (!count) return count.error();
            arrays[attribute("id").value_or("")] = *count;
        } else if (tag->name == "accessor") {
            Accessor accessor;
            for (auto [key, field] : {std::pair{"count", &accessor.count},
                                      {"offset", &accessor.offset},
                                      {"stride", &accessor.stride}}) {
                Expected<std::uint64_t> value = number(key, *field);
                if (!value) return value.error();
                *field = *value;
            }
            const std::string_view source = attribute("source").value_or("");
            accessor.source = source.empty() ? source : source.substr(1);
            accessors.push_back(accessor);
            openAccessor = tag->empty ? kNone : accessors.size() - 1;
        } else if (tag->name == "param" && openAccessor != kNone) {
            ++accessors[openAccessor].params;
        }
    }
    for (const Accessor& accessor : accessors) {
        const auto array = arrays.find(accessor.source);
        if (array == arrays.end() || accessor.count == 0) continue;  // Assimp's to refuse
        // Each term is below 10^12 (wholeNumber), so only the product can overflow.
        const std::uint64_t steps = accessor.count - 1;
        const std::uint64_t reads =
            accessor.stride != 0 && steps > (UINT64_MAX / 2) / accessor.stride
                ? UINT64_MAX
                : accessor.offset + steps * accessor.stride +
                      std::max<std::uint64_t>(accessor.params, 1);
        if (reads > array->second) {
            return invalid(fileLabel, "an accessor reads " + std::to_string(reads) +
                                          " values of array " + quoted(accessor.source) +
                                          " (offset " + std::to_string(accessor.offset) + ", " +
                                          std::to_string(accessor.count) + " items of stride " +
                                          std::to_string(accessor.stride) + "), which holds " +
                                          std::to_string(array->second));
        }
    }
    return {};
}

}  // namespace flypath::collada
