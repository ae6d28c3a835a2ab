#include "huecap/colour/marker_colour_class.hpp"

#include "huecap/error.hpp"

namespace huecap {

bool MarkerColourClass::accepts(const PixelColour& c) const {
    return c.hue.has_hue() && c.hue.complementary == complementary && c.hue.wavelength_nm >= min_nm &&
           c.hue.wavelength_nm <= max_nm && c.hue.purity >= min_purity && c.luminance >= min_luminance;
}

int marker_class_of(const std::vector<MarkerColourClass>& classes, const PixelColour& colour) {
    for (size_t i = 0; i < classes.size(); ++i)
        if (classes[i].accepts(colour)) return static_cast<int>(i);
    return -1;
}

void validate_marker_colours(const std::vector<MarkerColourClass>& classes) {
    if (classes.empty()) throw Error("marker colours: no classes");
    if (classes.size() > 250) throw Error("marker colours: at most 250 classes");
    for (size_t i = 0; i < classes.size(); ++i) {
        const auto& c = classes[i];
        const std::string who = "marker colour '" + c.name + "'";
        if (c.name.empty()) throw Error("marker colour " + std::to_string(i) + ": empty name");
        if (!(c.min_nm >= 380.0 && c.max_nm <= 780.0 && c.min_nm < c.max_nm))
            throw Error(who + ": wavelength window must lie in 380..780 nm with min < max");
        if (!(c.min_purity >= 0.0 && c.min_purity <= 1.0)) throw Error(who + ": min purity must be in 0..1");
        if (!(c.min_luminance >= 0.0 && c.min_luminance <= 1.0)) throw Error(who + ": min luminance must be in 0..1");
        for (size_t j = 0; j < i; ++j) {
            const auto& o = classes[j];
            if (o.name == c.name) throw Error(who + ": defined twice");
            if (o.complementary == c.complementary && c.min_nm <= o.max_nm && o.min_nm <= c.max_nm)
                throw Error(who + ": wavelength window overlaps '" + o.name + "'");
        }
    }
}

}  // namespace huecap
