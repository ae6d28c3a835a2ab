// Point names and kinds in a C3D file: labels spread over POINT:LABELS, LABELS2 ..., subject
// prefixes, and the model outputs (angles, forces, segment axes ...) stored as points.
#include "c3d_labels.hpp"
#include "text_scan.hpp"

#include <algorithm>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace huecap::c3d {

namespace {

std::vector<std::string> all_labels(const ParameterSection& parameters) {
    // Indexed first (the first of a repeated name counts, as in ParameterSection::find): a file
    // may hold LABELS2 ... LABELS50000, and a lookup per part took minutes.
    std::unordered_map<std::string, const Parameter*> parts;
    for (const Parameter& p : parameters.parameters)
        if (io_detail::equals_nocase(p.group, "POINT") && io_detail::starts_with_nocase(p.name, "LABELS"))
            parts.emplace(p.name, &p);
    std::vector<std::string> labels;
    for (int part = 1;; ++part) {
        const auto it = parts.find(part == 1 ? "LABELS" : "LABELS" + std::to_string(part));
        if (it == parts.end()) break;
        labels.insert(labels.end(), it->second->strings.begin(), it->second->strings.end());
    }
    return labels;
}

// SUBJECTS:LABEL_PREFIXES, looked up by length: a file may list thousands of prefixes for
// thousands of labels, and comparing every pair took minutes.
class Prefixes {
public:
    explicit Prefixes(const std::vector<std::string>& prefixes) {
        for (const std::string& p : prefixes)
            if (!p.empty() && names_.insert(p).second) lengths_.insert(p.size());
    }
    // Without the longest listed prefix that is shorter than the label.
    std::string strip(const std::string& label) const {
        for (auto it = lengths_.rbegin(); it != lengths_.rend(); ++it)
            if (*it < label.size() && names_.count(label.substr(0, *it))) return label.substr(*it);
        return label;
    }

private:
    std::unordered_set<std::string> names_;
    std::set<std::size_t> lengths_;
};

// Names listed by the parameters that classify points as model outputs.
std::unordered_set<std::string> listed_non_markers(const ParameterSection& parameters, const Prefixes& prefixes) {
    std::set<std::string> lists = {"ANGLES", "FORCES", "MOMENTS", "POWERS", "SCALARS", "REACTIONS"};
    if (const Parameter* groups = parameters.find("POINT", "TYPE_GROUPS"))
        for (const std::string& s : groups->strings) lists.insert(io_detail::upper(s));
    // One pass over the parameters (TYPE_GROUPS may name thousands of lists); the first of a
    // repeated name counts, as in ParameterSection::find.
    std::set<std::string> seen;
    std::unordered_set<std::string> names;
    for (const Parameter& parameter : parameters.parameters) {
        const std::string& list = parameter.name;  // upper case
        if (!io_detail::equals_nocase(parameter.group, "POINT") || !lists.count(list) || !seen.insert(list).second)
            continue;
        if (parameter.type != -1 || list == "LABELS" || list == "DESCRIPTIONS" || list == "UNITS") continue;
        for (const std::string& s : parameter.strings) {
            if (s.empty()) continue;
            names.insert(s);
            names.insert(prefixes.strip(s));
        }
    }
    return names;
}

// Vicon model outputs that no list names: segment axes (a full quartet STEM + O/A/L/P, e.g.
// PELO PELA PELL PELP) and centre-of-mass points.
std::vector<bool> segment_or_mass_points(const std::vector<std::string>& names) {
    const std::unordered_set<std::string> present(names.begin(), names.end());
    std::vector<bool> result(names.size(), false);
    for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string& n = names[i];
        if (io_detail::starts_with_nocase(n, "CentreOfMass") || io_detail::starts_with_nocase(n, "CenterOfMass")) {
            result[i] = true;
            continue;
        }
        if (n.size() != 4 || std::string("OALP").find(n[3]) == std::string::npos) continue;
        const std::string stem = n.substr(0, 3);
        result[i] = present.count(stem + 'O') && present.count(stem + 'A') && present.count(stem + 'L') &&
                    present.count(stem + 'P');
    }
    return result;
}

bool all_unique(const std::vector<std::string>& names) {
    std::unordered_set<std::string> seen;
    for (const std::string& n : names)
        if (!seen.insert(n).second) return false;
    return true;
}

// Returns how many names were renamed.
std::size_t make_unique(std::vector<std::string>& names) {
    std::size_t renamed = 0;
    std::unordered_set<std::string> taken(names.begin(), names.end());
    std::unordered_set<std::string> seen;
    std::unordered_map<std::string, int> next_suffix;
    for (std::string& n : names) {
        if (seen.insert(n).second) continue;
        int& k = next_suffix.try_emplace(n, 2).first->second;
        std::string candidate;
        while (taken.count(candidate = n + "_" + std::to_string(k))) ++k;
        taken.insert(candidate);
        seen.insert(candidate);
        n = candidate;
        ++renamed;
    }
    return renamed;
}

}  // namespace

PointSelection select_points(const ParameterSection& parameters, std::size_t used,
                             const MarkerReadOptions& options) {
    std::vector<std::string> raw = all_labels(parameters);
    raw.resize(std::min(raw.size(), used));
    PointSelection selection;
    std::size_t unlabelled = 0;
    for (std::size_t i = 0; i < used; ++i) {
        if (i >= raw.size()) raw.emplace_back();
        if (raw[i].empty()) {
            raw[i] = "unlabelled_" + std::to_string(i + 1);
            ++unlabelled;
        }
    }
    if (unlabelled > 0)
        selection.notes.push_back(std::to_string(unlabelled) + " of " + std::to_string(used) +
                                  " points have no POINT:LABELS entry; named unlabelled_N");
    const Parameter* listed_prefixes = parameters.find("SUBJECTS", "LABEL_PREFIXES");
    const Prefixes prefixes(listed_prefixes ? listed_prefixes->strings : std::vector<std::string>());
    std::vector<std::string> stripped;
    stripped.reserve(raw.size());
    for (const std::string& label : raw) stripped.push_back(prefixes.strip(label));

    std::vector<bool> model_point(raw.size(), false);
    if (!options.keep_non_markers) {
        const auto listed = listed_non_markers(parameters, prefixes);
        const auto segments = segment_or_mass_points(stripped);
        for (std::size_t i = 0; i < raw.size(); ++i)
            model_point[i] = listed.count(raw[i]) || listed.count(stripped[i]) || segments[i];
    }
    std::vector<std::string> kept_raw, kept_stripped;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (model_point[i]) {
            ++selection.skipped;
            continue;
        }
        selection.points.push_back(i);
        kept_raw.push_back(raw[i]);
        kept_stripped.push_back(stripped[i]);
    }
    // Two subjects with the same marker set: their prefixes are what tells them apart.
    const bool strip = options.strip_prefixes && kept_stripped != kept_raw;
    if (strip && !all_unique(kept_stripped))
        selection.notes.push_back("subject prefixes kept: without them two markers would share a name");
    selection.names = strip && all_unique(kept_stripped) ? kept_stripped : kept_raw;
    if (const std::size_t renamed = make_unique(selection.names))
        selection.notes.push_back(std::to_string(renamed) + " repeated labels renamed NAME_2, NAME_3 ...");
    return selection;
}

}  // namespace huecap::c3d
