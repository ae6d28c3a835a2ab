#include "huecap/solve/marker_names.hpp"

#include <algorithm>
#include <cctype>

#include "huecap/solve/marker_set.hpp"

namespace huecap {

namespace {

bool is_separator(char c) { return c == ' ' || c == '_' || c == '.' || c == '-' || c == '/' || c == '\t'; }

// Latin-1 letters as UTF-8 (two bytes, lead 0xC3) to their ASCII base letter; other non-ASCII
// bytes are dropped.
std::string fold_accents(const std::string& s) {
    static const char* const base = "AAAAAAACEEEEIIIIDNOOOOOxOUUUUYTsaaaaaaaceeeeiiiidnooooo/ouuuuyty";
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            out.push_back(s[i]);
        } else if (c == 0xC3 && i + 1 < s.size()) {
            const auto next = static_cast<unsigned char>(s[++i]);
            if (next >= 0x80 && next <= 0xBF) out.push_back(base[next - 0x80]);
        }
    }
    return out;
}

// 'l', 'r' or 0.
char side_of(const std::string& word) {
    static const char* const left[] = {"l", "left", "gauche", "links", "izq", "izquierda", "sinistra", "sx"};
    static const char* const right[] = {"r", "right", "droite", "droit", "rechts", "der", "derecha", "destra", "dx"};
    for (const char* w : left)
        if (word == w) return 'l';
    for (const char* w : right)
        if (word == w) return 'r';
    return 0;
}

}  // namespace

std::string marker_name_key(const std::string& label) {
    const std::string s = fold_accents(strip_subject_prefix(label));
    std::vector<std::string> words;
    std::string word;
    auto flush = [&] {
        if (!word.empty()) words.push_back(word);
        word.clear();
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char c = s[i];
        if (is_separator(c)) {
            flush();
            continue;
        }
        if (!std::isalnum(static_cast<unsigned char>(c))) continue;
        // "KneeLeft" -> Knee Left; "LKNE" stays whole.
        // "KNELeft" -> KNE Left.
        const auto up = [&](std::size_t k) { return std::isupper(static_cast<unsigned char>(s[k])) != 0; };
        const auto low = [&](std::size_t k) { return std::islower(static_cast<unsigned char>(s[k])) != 0; };
        if (i > 0 && up(i) && (low(i - 1) || (up(i - 1) && i + 1 < s.size() && low(i + 1)))) flush();
        word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    }
    flush();
    char side = 0;
    std::string rest;
    for (const auto& w : words) {
        const char sd = words.size() > 1 ? side_of(w) : 0;
        if (sd && !side) {
            side = sd;
            continue;
        }
        rest += w;
    }
    return side ? std::string(1, side) + rest : rest;
}

std::vector<std::string> marker_name_keys(const std::vector<std::string>& labels) {
    // The prefix all labelled names share, cut back to its last '_' or ':'.
    std::string common;
    bool first = true;
    int labelled = 0;
    for (const auto& l : labels) {
        if (is_unlabelled(l)) continue;
        ++labelled;
        if (first) {
            common = l, first = false;
            continue;
        }
        std::size_t n = 0;
        while (n < common.size() && n < l.size() && common[n] == l[n]) ++n;
        common.resize(n);
    }
    const auto cut = common.find_last_of("_:");
    std::size_t prefix = labelled >= 2 && cut != std::string::npos ? cut + 1 : 0;
    // "L_" shared by a one-sided study is a side, not a subject.
    std::string shared = common.substr(0, prefix);
    std::transform(shared.begin(), shared.end(), shared.begin(), [](unsigned char c) { return std::tolower(c); });
    while (!shared.empty() && (shared.back() == '_' || shared.back() == ':')) shared.pop_back();
    if (side_of(shared)) prefix = 0;
    std::vector<std::string> keys;
    keys.reserve(labels.size());
    for (const auto& l : labels) keys.push_back(is_unlabelled(l) ? std::string() : marker_name_key(l.substr(prefix)));
    return keys;
}

}  // namespace huecap
