#include "huecap/colour/marker_class_lut.hpp"

#include "huecap/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <thread>

namespace huecap {
namespace {

// The bound (max >> shift) + offset <= least_chroma[max] for every max, with the shift that
// rejects most at mid brightness.
MarkerClassLut::ChromaBound fit_chroma_bound(const std::array<int, 256>& least_chroma) {
    MarkerClassLut::ChromaBound best;
    int best_at_mid = -1;
    for (int shift = 1; shift <= 8; ++shift) {
        int offset = 255;
        for (int m = 0; m < 256; ++m)
            if (least_chroma[m] <= 255) offset = std::min(offset, least_chroma[m] - (m >> shift));
        if (offset < 0) continue;
        const int at_mid = (128 >> shift) + offset;
        if (at_mid > best_at_mid) {
            best_at_mid = at_mid;
            best = {shift, offset};
        }
    }
    return best;
}

}  // namespace

std::uint8_t MarkerClassLut::code_of(const DominantWavelength& hue) {
    if (!hue.has_hue()) return kNoWavelength;
    const double nm = std::clamp(hue.wavelength_nm, 380.0, 699.999);
    if (!hue.complementary) return static_cast<std::uint8_t>(1 + static_cast<int>((nm - 380.0) / 2.0));
    return static_cast<std::uint8_t>(1 + kDominantCodes + static_cast<int>((nm - 380.0) / 4.0));
}

double MarkerClassLut::code_centre_nm(std::uint8_t code, bool& complementary) {
    complementary = code > kDominantCodes;
    if (code == kNoWavelength || code > kDominantCodes + kComplementaryCodes) return std::nan("");
    if (!complementary) return 380.0 + 2.0 * (code - 1) + 1.0;
    return 380.0 + 4.0 * (code - 1 - kDominantCodes) + 2.0;
}

MarkerClassLut::MarkerClassLut(std::vector<MarkerColourClass> classes, const ColourModel& model,
                               bool with_wavelength_codes, unsigned threads)
    : classes_(std::move(classes)), model_(model), class_(std::size_t(1) << 24, kNoClass), class_of_code_(256, kNoClass) {
    validate_marker_colours(classes_);
    if (classes_.size() >= kMixedCell) throw Error("marker colours: at most 250 classes");
    if (with_wavelength_codes) code_.assign(std::size_t(1) << 24, kNoWavelength);
    const PixelColourAnalyser analyser(model_);

    // The paper's detector sees a hue wherever any class could: the loosest floors.
    double purity_floor = 1.0, luminance_floor = 1.0;
    for (const auto& c : classes_) {
        purity_floor = std::min(purity_floor, c.min_purity);
        luminance_floor = std::min(luminance_floor, c.min_luminance);
    }
    for (int code = 1; code <= kDominantCodes + kComplementaryCodes; ++code) {
        bool complementary = false;
        const double nm = code_centre_nm(static_cast<std::uint8_t>(code), complementary);
        for (size_t k = 0; k < classes_.size(); ++k)
            if (classes_[k].complementary == complementary && nm >= classes_[k].min_nm && nm <= classes_[k].max_nm)
                class_of_code_[code] = static_cast<std::uint8_t>(k);
    }

    // A wavelength code where a class accepts the colour, or where the hue lies in no class's
    // window and is saturated enough for the loosest class (a wrong hue the paper's histogram
    // should still see); not for a hue in a window that fails that class's floors.
    const auto code_sees_hue = [&](const PixelColour& c, int accepted_by) {
        if (accepted_by >= 0) return true;
        if (!(c.hue.purity >= purity_floor && c.luminance >= luminance_floor)) return false;
        const std::uint8_t cls = class_of_code_[code_of(c.hue)];
        return cls == kNoClass;
    };
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<int> min_chroma(threads, 256), min_code_chroma(threads, 256);
    // Per worker, per max(r, g, b): the least chroma of a marker triple and of a coded triple.
    std::vector<std::array<int, 256>> least(threads), least_code(threads);
    for (auto& a : least) a.fill(256);
    for (auto& a : least_code) a.fill(256);
    auto fill = [&](unsigned worker) {
        for (int r = static_cast<int>(worker); r < 256; r += static_cast<int>(threads)) {
            for (int g = 0; g < 256; ++g) {
                for (int b = 0; b < 256; ++b) {
                    const PixelColour c = analyser.analyse(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                                           static_cast<std::uint8_t>(b));
                    const std::uint32_t i = index(static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                                  static_cast<std::uint8_t>(b));
                    const int k = marker_class_of(classes_, c);
                    const int top = std::max({r, g, b});
                    const int chroma = top - std::min({r, g, b});
                    if (k >= 0) {
                        class_[i] = static_cast<std::uint8_t>(k);
                        min_chroma[worker] = std::min(min_chroma[worker], chroma);
                        least[worker][top] = std::min(least[worker][top], chroma);
                    }
                    if (!code_.empty() && code_sees_hue(c, k)) {
                        code_[i] = code_of(c.hue);
                        if (code_[i] != kNoWavelength) {
                            min_code_chroma[worker] = std::min(min_code_chroma[worker], chroma);
                            least_code[worker][top] = std::min(least_code[worker][top], chroma);
                        }
                    }
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 1; w < threads; ++w) pool.emplace_back(fill, w);
    fill(0);
    for (auto& t : pool) t.join();
    min_marker_chroma_ = *std::min_element(min_chroma.begin(), min_chroma.end());
    min_code_chroma_ = *std::min_element(min_code_chroma.begin(), min_code_chroma.end());
    for (unsigned w = 1; w < threads; ++w)
        for (int m = 0; m < 256; ++m) {
            least[0][m] = std::min(least[0][m], least[w][m]);
            least_code[0][m] = std::min(least_code[0][m], least_code[w][m]);
        }
    marker_bound_ = fit_chroma_bound(least[0]);

    coarse_.assign(std::size_t(1) << 15, kMixedCell);
    for (int cr = 0; cr < 32; ++cr)
        for (int cg = 0; cg < 32; ++cg)
            for (int cb = 0; cb < 32; ++cb) {
                const std::uint8_t first = class_[index(cr << 3, cg << 3, cb << 3)];
                bool uniform = true;
                for (int r = cr << 3; r < (cr + 1) << 3 && uniform; ++r)
                    for (int g = cg << 3; g < (cg + 1) << 3 && uniform; ++g) {
                        const std::uint8_t* row = &class_[index(r, g, 0)];
                        for (int b = cb << 3; b < (cb + 1) << 3; ++b)
                            if (row[b] != first) {
                                uniform = false;
                                break;
                            }
                    }
                if (uniform) coarse_[cb | cg << 5 | cr << 10] = first;
            }
    code_bound_ = fit_chroma_bound(least_code[0]);
    class_data_ = class_.data();
    code_data_ = code_.empty() ? nullptr : code_.data();
    build_mixed_blocks();
}

void MarkerClassLut::build_mixed_blocks() {
    mixed_cell_slot_.assign(coarse_.size(), 0);
    cell_blocks_.clear();
    mixed_blocks_.clear();
    std::uint16_t slot = 0;  // at most 2^15 cells
    for (std::uint32_t cell = 0; cell < coarse_.size(); ++cell) {
        if (coarse_[cell] != kMixedCell) continue;
        mixed_cell_slot_[cell] = slot++;
        const unsigned cb = cell & 31, cg = cell >> 5 & 31, cr = cell >> 10;
        for (unsigned sub = 0; sub < 8; ++sub) {
            const unsigned r0 = cr * 8 + (sub >> 2 & 1) * 4, g0 = cg * 8 + (sub >> 1 & 1) * 4, b0 = cb * 8 + (sub & 1) * 4;
            // The block's 16 rows of 4 blue values each lie together in the full table.
            std::array<std::uint8_t, 64> block;
            for (unsigned k = 0; k < 16; ++k)
                std::memcpy(&block[4 * k], class_data_ + ((r0 + (k >> 2)) << 16 | (g0 + (k & 3)) << 8 | b0), 4);
            std::uint64_t first = block[0] * 0x0101010101010101ull, differs = 0;
            for (unsigned k = 0; k < 8; ++k) {
                std::uint64_t eight;
                std::memcpy(&eight, &block[8 * k], 8);
                differs |= eight ^ first;
            }
            if (!differs) {
                cell_blocks_.push_back(block[0]);
            } else {
                cell_blocks_.push_back(kFirstBlock + static_cast<std::uint32_t>(mixed_blocks_.size() / 64));
                mixed_blocks_.insert(mixed_blocks_.end(), block.begin(), block.end());
            }
        }
    }
}

}  // namespace huecap
