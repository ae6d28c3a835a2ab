#pragma once
// Per-pixel classification as one memory read: a table over every 8-bit RGB triple (2^24
// entries, 16 MB) giving the marker class, built once per colour model and class set. For the
// paper's detector a second table gives a coarse wavelength code per triple.
//
// Building one takes about a second; cached_marker_class_lut() (marker_class_lut_cache.hpp) keeps
// each on disk, so a capture builds it once per colour file.
//
// The index is the pixel's three bytes in OpenCV's BGR order read as a little-endian number:
// index = b | g << 8 | r << 16.
#include <cstdint>
#include <memory>
#include <vector>

#include "huecap/colour/marker_colour_class.hpp"

namespace huecap {

class MarkerClassLut {
public:
    static constexpr std::uint8_t kNoClass = 255;
    // Wavelength codes: 1..160 dominant 380..700 nm in 2 nm bins, 161..240 complementary
    // 380..700 nm in 4 nm bins; 0 no hue: below the purity or luminance floor of every class, or
    // a hue whose code falls in a class's window that the class's own floors reject.
    static constexpr std::uint8_t kNoWavelength = 0;
    static constexpr int kDominantCodes = 160;
    static constexpr int kComplementaryCodes = 80;

    // `threads` 0: all hardware threads.
    MarkerClassLut(std::vector<MarkerColourClass> classes, const ColourModel& model = {},
                   bool with_wavelength_codes = false, unsigned threads = 0);

    static std::uint32_t index(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        return std::uint32_t(b) | std::uint32_t(g) << 8 | std::uint32_t(r) << 16;
    }
    std::uint8_t class_of(std::uint8_t r, std::uint8_t g, std::uint8_t b) const { return class_data_[index(r, g, b)]; }
    const std::uint8_t* class_table() const { return class_data_; }

    // A 32 KB table over 8 x 8 x 8 cells of RGB (5 bits per channel) that answers for the whole
    // cell where all 512 triples share one class and says kMixedCell where they do not. Image
    // colours far from every class boundary (skin, grey, most of a marker) are then classified
    // from a table that stays in the first-level cache; only boundary cells read the full table.
    static constexpr std::uint8_t kMixedCell = 254;
    static std::uint32_t coarse_index(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        return std::uint32_t(b >> 3) | std::uint32_t(g >> 3) << 5 | std::uint32_t(r >> 3) << 10;
    }
    const std::uint8_t* coarse_class_table() const { return coarse_.data(); }
    // class_of(r, g, b) from the coarse table, and in a mixed cell from its 4 x 4 x 4 block: a
    // copy of the full table's values kept where they share one class or, for the mixed blocks
    // (about 1.3 MB for the shipped colours), packed 64 bytes each, so a marker's anti-aliased
    // edge is classified from memory that stays in the second-level cache, not from 16 MB.
    std::uint8_t fast_class_of(std::uint8_t r, std::uint8_t g, std::uint8_t b) const {
        const std::uint32_t cell = coarse_index(r, g, b);
        const std::uint8_t c = coarse_[cell];
        if (c != kMixedCell) return c;
        const std::uint32_t sub = (r >> 2 & 1u) << 2 | (g >> 2 & 1u) << 1 | (b >> 2 & 1u);
        const std::uint32_t block = cell_blocks_[std::size_t(mixed_cell_slot_[cell]) * 8 + sub];
        if (block < kFirstBlock) return static_cast<std::uint8_t>(block);
        return mixed_blocks_[std::size_t(block - kFirstBlock) * 64 + ((r & 3u) << 4 | (g & 3u) << 2 | (b & 3u))];
    }

    bool has_wavelength_codes() const { return code_data_ != nullptr; }
    std::uint8_t wavelength_code(std::uint8_t r, std::uint8_t g, std::uint8_t b) const { return code_data_[index(r, g, b)]; }
    const std::uint8_t* wavelength_table() const { return code_data_; }
    // Class whose window holds the centre of a wavelength code's bin (the paper's detector judges
    // the mode of a neighbourhood by it), or kNoClass.
    std::uint8_t class_of_code(std::uint8_t code) const { return class_of_code_[code]; }
    static std::uint8_t code_of(const DominantWavelength& hue);
    static double code_centre_nm(std::uint8_t code, bool& complementary);

    // The smallest max(r, g, b) - min(r, g, b) of any triple that belongs to a class: a pixel
    // below it cannot be a marker, which lets the detector skip neutral image areas without
    // reading the table.
    int min_marker_chroma() const { return min_marker_chroma_; }
    // The same bound for a non-zero wavelength code.
    int min_code_chroma() const { return min_code_chroma_; }

    // A tighter bound that grows with brightness (saturated colours need more chroma when
    // bright): every marker triple has chroma >= (max >> shift) + offset, max = max(r, g, b).
    struct ChromaBound {
        int shift = 8;
        int offset = 0;
        bool admits(int max_channel, int chroma) const { return chroma >= (max_channel >> shift) + offset; }
    };
    const ChromaBound& marker_chroma_bound() const { return marker_bound_; }
    const ChromaBound& code_chroma_bound() const { return code_bound_; }

    const std::vector<MarkerColourClass>& classes() const { return classes_; }
    const ColourModel& model() const { return model_; }

    // The tables may live in a cache file mapped into memory: a copy would point into it.
    MarkerClassLut(const MarkerClassLut&) = delete;
    MarkerClassLut& operator=(const MarkerClassLut&) = delete;

private:
    friend struct MarkerClassLutStore;  // reads and writes the cached tables (marker_class_lut_cache.cpp)
    MarkerClassLut() = default;

    std::vector<MarkerColourClass> classes_;
    ColourModel model_;
    // The two 2^24 tables: built into these vectors, or read from a cache file mapped into
    // memory (kept mapped by mapping_, never copied); class_data_ and code_data_ say where.
    std::vector<std::uint8_t> class_;
    std::vector<std::uint8_t> code_;
    const std::uint8_t* class_data_ = nullptr;
    const std::uint8_t* code_data_ = nullptr;  // null without wavelength codes
    std::shared_ptr<const void> mapping_;
    std::vector<std::uint8_t> coarse_;
    // fast_class_of's blocks, made from class_data_ and coarse_ (build_mixed_blocks): per mixed
    // cell its slot, per slot its 8 blocks (a class below kFirstBlock, else kFirstBlock + the
    // index of its 64 bytes in mixed_blocks_).
    static constexpr std::uint32_t kFirstBlock = 256;
    void build_mixed_blocks();
    std::vector<std::uint16_t> mixed_cell_slot_;
    std::vector<std::uint32_t> cell_blocks_;
    std::vector<std::uint8_t> mixed_blocks_;
    std::vector<std::uint8_t> class_of_code_;
    int min_marker_chroma_ = 0;
    int min_code_chroma_ = 0;
    ChromaBound marker_bound_, code_bound_;
};

}  // namespace huecap
