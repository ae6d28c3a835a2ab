#pragma once
// The contract every huecap reader keeps on any input, checked by the fuzz targets: it returns
// a result or throws huecap::Error (a ParseError naming the file and place). Any other
// exception, a crash, undefined behaviour, a hang or an absurd allocation is a bug; the
// sanitizers and libFuzzer's -timeout / -rss_limit_mb / -malloc_limit_mb catch the last ones.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

#include "huecap/error.hpp"
#include "huecap/marker_sequence.hpp"

namespace huecap::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

[[noreturn]] inline void broken(const char* reader, const std::string& what) {
    std::fprintf(stderr, "huecap fuzz: %s broke its contract: %s\n", reader, what.c_str());
    std::abort();
}

// Runs `read`; a huecap::Error is an accepted outcome, any other exception aborts (so libFuzzer
// saves the input) with its type and message.
template <class Read>
void expect_result_or_error(const char* reader, Read&& read) {
    try {
        read();
    } catch (const Error&) {
        // the documented way to refuse a file
    } catch (const std::exception& e) {
        broken(reader, std::string("threw ") + typeid(e).name() + " (not huecap::Error): " + e.what());
    } catch (...) {
        broken(reader, "threw something that is not a std::exception");
    }
}

inline void require(bool ok, const char* reader, const char* what) {
    if (!ok) broken(reader, what);
}

// What every marker reader promises about a sequence it returns.
inline void check_markers(const MarkerSequence& m, const char* reader) {
    require(!m.names.empty() || m.positions.empty(), reader, "positions without marker names");
    require(m.names.empty() || m.positions.size() % m.names.size() == 0, reader,
            "positions are not whole frames of every marker");
    require(m.residuals.empty() || m.residuals.size() == m.positions.size(), reader,
            "residuals neither empty nor one per sample");
    require(std::isfinite(m.rate) && m.rate > 0, reader, "the rate is not a positive finite number");
    for (const auto& p : m.positions)
        require(p.allFinite() || (std::isnan(p.x()) && std::isnan(p.y()) && std::isnan(p.z())), reader,
                "a sample is partly missing (missing must be NaN in all three) or infinite");
}

}  // namespace huecap::fuzz
