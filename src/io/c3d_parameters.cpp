// The C3D parameter section: a chain of group and parameter records, each pointing to the next.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include "huecap/io/c3d.hpp"
#include "text_scan.hpp"

namespace huecap::c3d {

namespace {

std::string trim_right(std::string_view s) {
    std::size_t n = s.size();
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\0')) --n;
    return std::string(s.substr(0, n));
}

void decode_values(const Bytes& bytes, std::size_t at, Processor processor, Parameter& p) {
    const std::size_t count = p.element_count();
    const unsigned char* data = bytes.at(at);
    if (p.type == -1) {
        const std::size_t width = p.dims.empty() ? 1 : static_cast<std::size_t>(p.dims[0]);
        const std::size_t columns = width == 0 ? 0 : count / width;
        const auto chars = std::string_view(reinterpret_cast<const char*>(data), count);
        p.strings.reserve(columns);
        for (std::size_t i = 0; i < columns; ++i)
            p.strings.push_back(trim_right(chars.substr(i * width, width)));
        return;
    }
    p.numbers.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
        if (p.type == 1) p.numbers.push_back(data[i]);
        else if (p.type == 2) p.numbers.push_back(decode_i16(data + 2 * i, processor));
        else p.numbers.push_back(decode_f32(data + 4 * i, processor));
    }
}

}  // namespace

std::size_t Parameter::element_count() const {
    std::size_t n = 1;
    for (int d : dims) n *= static_cast<std::size_t>(d);
    return n;
}

long long Parameter::count_value(long long fallback) const {
    // A float (or fuzzed) value outside any sensible count is no count at all.
    if (numbers.empty() || !(std::fabs(numbers.front()) < 4.3e9)) return fallback;
    auto v = static_cast<long long>(numbers.front());
    if (type == 2 && v < 0) v += 65536;
    return v;
}

const Parameter* ParameterSection::find(std::string_view group, std::string_view name) const {
    for (const Parameter& p : parameters)
        if (io_detail::equals_nocase(p.group, group) && io_detail::equals_nocase(p.name, name)) return &p;
    return nullptr;
}

Processor read_processor(const Bytes& bytes, std::size_t section_start) {
    const std::uint8_t type = bytes.u8(section_start + 3, "the processor type byte of the parameter section");
    if (type < 84 || type > 86)
        bytes.fail(section_start + 3, "expected processor type 84 (Intel), 85 (DEC) or 86 (MIPS), found " +
                                          std::to_string(type));
    return static_cast<Processor>(type);
}

ParameterSection parse_parameters(const Bytes& bytes, std::size_t start, std::size_t end) {
    ParameterSection section;
    section.start = start;
    section.processor = read_processor(bytes, start);
    section.block_count = bytes.u8(start + 2, "the parameter block count");
    end = std::min(end, bytes.size());
    const Processor proc = section.processor;

    std::map<int, std::string> group_names;
    std::vector<int> group_ids;  // per parameter, resolved once all groups are known
    std::size_t p = start + 4;
    while (p + 2 <= end) {
        const int name_length = std::abs(static_cast<int>(bytes.i8(p, "a name length")));
        const int id = bytes.i8(p + 1, "a group id");
        if (name_length == 0) break;  // the section's end marker
        if (id == 0) bytes.fail(p + 1, "expected a group id (negative) or a parameter's group id (positive), found 0");
        const std::size_t pointer_at = p + 2 + static_cast<std::size_t>(name_length);
        if (pointer_at + 2 > end)
            bytes.fail(p, "record name of " + std::to_string(name_length) +
                              " characters runs past the parameter section's end at byte " + std::to_string(end));
        const std::string name = io_detail::upper(bytes.text(p + 2, static_cast<std::size_t>(name_length), "a name"));
        const int pointer = bytes.i16(pointer_at, proc, "the pointer to the next record");
        if (pointer < 0)
            bytes.fail(pointer_at, "expected a forward pointer to the next record after " + name + ", found " +
                                       std::to_string(pointer));
        const bool last = pointer == 0;
        const std::size_t next = pointer_at + static_cast<std::size_t>(pointer);
        if (!last && next > end)
            bytes.fail(pointer_at, "the pointer after " + name + " leads to byte " + std::to_string(next) +
                                       ", past the parameter section's end at byte " + std::to_string(end));
        const std::size_t limit = last ? end : next;
        std::size_t q = pointer_at + 2;  // the record's body

        auto read_description = [&](std::size_t at) {
            if (at >= limit) {
                section.repairs.push_back("byte " + std::to_string(at) + ": " + name +
                                          " has no description-length byte before the next record; read as empty");
                return std::string();
            }
            const std::size_t length = bytes.u8(at, "a description length");
            // A length that overruns the next record is a writer's mistake: keep what fits.
            const std::size_t fits = std::min(length, limit - at - 1);
            if (fits < length)
                section.repairs.push_back("byte " + std::to_string(at) + ": the description of " + name + " claims " +
                                          std::to_string(length) + " bytes but only " + std::to_string(fits) +
                                          " fit before the next record; kept those");
            return std::string(bytes.text(at + 1, fits, "a description"));
        };

        if (id < 0) {
            group_names.emplace(-id, name);
            (void)read_description(q);
        } else {
            Parameter param;
            param.name = name;
            param.offset = p;
            if (q + 2 > limit) bytes.fail(q, "expected the type and dimension count of parameter " + name);
            param.type = bytes.i8(q, "a parameter type");
            if (param.type != -1 && param.type != 1 && param.type != 2 && param.type != 4)
                bytes.fail(q, "expected parameter type -1, 1, 2 or 4 for " + name + ", found " +
                                  std::to_string(param.type));
            const std::size_t ndims = bytes.u8(q + 1, "a dimension count");
            if (ndims > 7)
                bytes.fail(q + 1, "expected at most 7 dimensions for " + name + ", found " + std::to_string(ndims));
            q += 2;
            if (q + ndims > limit) bytes.fail(q, "the dimensions of parameter " + name + " overrun the record");
            for (std::size_t d = 0; d < ndims; ++d) param.dims.push_back(bytes.u8(q + d, "a dimension"));
            q += ndims;
            const std::size_t size = param.element_count() * static_cast<std::size_t>(std::abs(param.type));
            if (q + size > limit)
                bytes.fail(q, "parameter " + name + " needs " + std::to_string(size) + " bytes of data, only " +
                                  std::to_string(limit - q) + " remain before the next record");
            decode_values(bytes, q, proc, param);
            param.description = read_description(q + size);
            section.parameters.push_back(std::move(param));
            group_ids.push_back(id);
        }
        if (last) break;
        p = next;
    }
    for (std::size_t i = 0; i < section.parameters.size(); ++i) {
        const auto it = group_names.find(group_ids[i]);
        section.parameters[i].group =
            it != group_names.end() ? it->second : "GROUP" + std::to_string(group_ids[i]);
    }
    return section;
}

}  // namespace huecap::c3d
