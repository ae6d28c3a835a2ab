#include "huecap/io/bvh.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <vector>

#include "huecap/atomic_file.hpp"
#include "huecap/error.hpp"
#include "text_scan.hpp"

namespace huecap {

using namespace io_detail;

namespace {

bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string describe(std::string_view token) {
    return token.empty() ? std::string("the end of the file") : excerpt(token);
}

// Whitespace-separated words with '{' and '}' as words of their own, and line numbers.
class BvhTokens {
public:
    BvhTokens(std::string_view text, const std::string& file)
        : p_(text.data()), end_(text.data() + text.size()), file_(file) {}

    // The next word, empty at the end of the file.
    std::string_view next() {
        skip_space();
        token_line_ = line_;
        if (p_ == end_) return {};
        const char* b = p_;
        if (*p_ == '{' || *p_ == '}') return {p_++, 1};
        while (p_ != end_ && !is_ws(*p_) && *p_ != '{' && *p_ != '}') ++p_;
        return {b, static_cast<std::size_t>(p_ - b)};
    }
    // The rest of the current line, up to a '{' (a joint name may hold spaces).
    std::string_view rest_of_line() {
        while (p_ != end_ && (*p_ == ' ' || *p_ == '\t')) ++p_;
        token_line_ = line_;
        const char* b = p_;
        while (p_ != end_ && *p_ != '\n' && *p_ != '{') ++p_;
        return trim(std::string_view(b, static_cast<std::size_t>(p_ - b)));
    }
    // Moves to the start of the next line (after the current word's line).
    void skip_to_next_line() {
        while (p_ != end_ && *p_ != '\n') ++p_;
        if (p_ != end_) {
            ++p_;
            ++line_;
        }
    }
    ParseError error(const std::string& what) const { return ParseError(file_, at_line(token_line_), what); }
    long line() const { return token_line_; }

    double number(const std::string& what) {
        const std::string_view t = next();
        double v;
        if (!parse_double(t, v) || !std::isfinite(v)) throw error("expected " + what + ", found " + describe(t));
        return v;
    }
    void expect(std::string_view word, const std::string& context) {
        const std::string_view t = next();
        if (!equals_nocase(t, word)) throw error("expected '" + std::string(word) + "' " + context + ", found " + describe(t));
    }
    // The text left after the current position (the motion lines).
    std::string_view remaining() const { return {p_, static_cast<std::size_t>(end_ - p_)}; }
    long current_line() const { return line_; }

private:
    void skip_space() {
        while (p_ != end_ && is_ws(*p_)) {
            if (*p_ == '\n') ++line_;
            ++p_;
        }
    }
    const char* p_;
    const char* end_;
    const std::string& file_;
    long line_ = 1;
    long token_line_ = 1;
};

bool parse_channel(std::string_view t, Channel& c) {
    static const Channel all[] = {Channel::Xposition, Channel::Yposition, Channel::Zposition,
                                  Channel::Xrotation, Channel::Yrotation, Channel::Zrotation};
    for (Channel k : all)
        if (equals_nocase(t, channel_name(k))) {
            c = k;
            return true;
        }
    return false;
}

Eigen::Vector3d read_offset(BvhTokens& tok, double scale, const std::string& owner) {
    Eigen::Vector3d o;
    for (int k = 0; k < 3; ++k) o[k] = tok.number("three OFFSET numbers for " + owner) * scale;
    return o;
}

void read_channels(BvhTokens& tok, Joint& joint) {
    const double n = tok.number("the channel count after CHANNELS (joint " + joint.name + ")");
    if (n != std::floor(n) || n < 0 || n > 6)
        throw tok.error("expected a channel count from 0 to 6 for joint " + joint.name + ", found " +
                        std::to_string(n));
    const int count = static_cast<int>(n);
    joint.channels.clear();
    bool seen[6] = {false, false, false, false, false, false};
    for (int i = 0; i < count; ++i) {
        const std::string_view t = tok.next();
        Channel c;
        if (!parse_channel(t, c))
            throw tok.error("expected " + std::to_string(count) +
                            " channel names (Xposition ... Zrotation) for joint " + joint.name + ", found " +
                            describe(t));
        if (seen[static_cast<int>(c)]) throw tok.error("channel " + std::string(t) + " repeats for joint " + joint.name);
        seen[static_cast<int>(c)] = true;
        joint.channels.push_back(c);
    }
}

struct OpenJoint {
    int joint;
    long line;
};

// HIERARCHY ... up to the root's closing brace; iterative, so deep nesting cannot overflow.
Skeleton parse_hierarchy(BvhTokens& tok, double scale) {
    Skeleton skel;
    tok.expect("HIERARCHY", "at the start of a BVH file");
    tok.expect("ROOT", "after HIERARCHY");

    std::set<std::string> names;
    std::vector<OpenJoint> open;
    auto start_joint = [&](int parent) {
        std::string name(tok.rest_of_line());
        if (name.empty()) throw tok.error("expected a joint name after ROOT/JOINT");
        // Every message about the joint quotes its name, and each OFFSET or CHANNELS line
        // builds one: a name of a megabyte made reading quadratic.
        constexpr std::size_t kMaxName = 1024;
        if (name.size() > kMaxName)
            throw tok.error("expected a joint name of at most " + std::to_string(kMaxName) + " characters, found " +
                            std::to_string(name.size()) + ": " + excerpt(name));
        if (!names.insert(name).second) throw tok.error("joint name " + excerpt(name) + " repeats");
        Joint j;
        j.name = name;
        j.parent = parent;
        skel.joints.push_back(std::move(j));
        tok.expect("{", "after joint " + name);
        open.push_back({skel.joint_count() - 1, tok.line()});
    };
    start_joint(kNoParent);
    while (!open.empty()) {
        const std::string_view t = tok.next();
        const int current = open.back().joint;
        const std::string& name = skel.joints[current].name;
        if (t == "}") {
            open.pop_back();
        } else if (equals_nocase(t, "OFFSET")) {
            skel.joints[current].offset = read_offset(tok, scale, "joint " + name);
        } else if (equals_nocase(t, "CHANNELS")) {
            read_channels(tok, skel.joints[current]);
        } else if (equals_nocase(t, "JOINT")) {
            start_joint(current);
        } else if (equals_nocase(t, "End")) {
            const std::string_view site = tok.next();
            if (!equals_nocase(site, "Site")) throw tok.error("expected 'End Site', found 'End " + std::string(site) + "'");
            if (skel.joints[current].end_site)
                throw tok.error("joint " + name + " has a second End Site (huecap keeps one per joint)");
            tok.expect("{", "after End Site of joint " + name);
            tok.expect("OFFSET", "in the End Site of joint " + name);
            skel.joints[current].end_site = read_offset(tok, scale, "the End Site of joint " + name);
            tok.expect("}", "to close the End Site of joint " + name);
        } else if (t.empty() || equals_nocase(t, "MOTION") || equals_nocase(t, "ROOT")) {
            throw tok.error("found " + describe(t) + " but joint " + name + " (opened line " +
                            std::to_string(open.back().line) + ") is not closed: expected '}'");
        } else {
            throw tok.error("expected OFFSET, CHANNELS, JOINT, End Site or '}' in joint " + name + ", found " +
                            excerpt(t));
        }
    }
    skel.validate();
    return skel;
}

// "15000", "2.9e+100": a count for a message, without a cast that overflows.
std::string shortest_text(double value) {
    char text[32];
    const auto r = std::to_chars(text, text + sizeof text, value);
    return std::string(text, r.ptr);
}

// Decimals printed in a number's text ("0.0083333" -> 7).
int decimals(std::string_view text) {
    const std::size_t dot = text.find('.');
    if (dot == std::string_view::npos) return 0;
    std::size_t n = 0;
    for (std::size_t i = dot + 1; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i) ++n;
    return static_cast<int>(n);
}

double rate_from_frame_time(double frame_time, std::string_view text) {
    const double rate = 1.0 / frame_time;
    const double whole = std::round(rate);
    const int d = decimals(text);
    // Also within 0.2%: a frame time printed with few digits matches too many rates.
    if (whole > 0 && d > 0 && std::abs(rate - whole) <= 2e-3 * whole &&
        text.find_first_of("eE") == std::string_view::npos) {
        const double step = std::pow(10.0, d);
        if (std::round(step / whole) == std::round(frame_time * step)) return whole;
    }
    return rate;
}

// One motion line: exactly `count` numbers into `values`.
void parse_motion_line(std::string_view line, std::size_t count, double* values, const std::string& file,
                       long line_no, int frame, int frames) {
    const char* p = line.data();
    const char* end = p + line.size();
    std::size_t n = 0;
    while (true) {
        while (p != end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f')) ++p;
        if (p == end) break;
        if (n == count) {
            throw ParseError(file, at_line(line_no),
                             "frame " + std::to_string(frame + 1) + ": expected " + std::to_string(count) +
                                 " channel values, found more");
        }
        const char* b = p;
        if (*p == '+') ++p;
        double v;
        const auto r = parse_decimal(p, end, v);
        const char* stop = r.ptr;
        if (r.ec != std::errc() || (stop != end && !is_ws(*stop)) || !std::isfinite(v)) {
            const char* e = b;
            while (e != end && !is_ws(*e)) ++e;
            throw ParseError(file, at_line(line_no),
                             "frame " + std::to_string(frame + 1) + ", value " + std::to_string(n + 1) +
                                 ": expected a number, found " + excerpt(std::string_view(b, static_cast<std::size_t>(e - b))));
        }
        values[n++] = v;
        p = stop;
    }
    if (n != count)
        throw ParseError(file, at_line(line_no),
                         "frame " + std::to_string(frame + 1) + " of " + std::to_string(frames) + ": expected " +
                             std::to_string(count) + " channel values, found " + std::to_string(n));
}

// q * (c, s * e_axis): the product with a rotation about one axis, written out (half the
// multiplications of a general product; this is the inner loop of reading motion).
Eigen::Quaterniond times_axis_rotation(const Eigen::Quaterniond& q, int axis, double c, double s) {
    const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
    switch (axis) {
        case 0: return {c * w - s * x, c * x + s * w, c * y + s * z, c * z - s * y};
        case 1: return {c * w - s * y, c * x - s * z, c * y + s * w, c * z + s * x};
        default: return {c * w - s * z, c * x + s * y, c * y - s * x, c * z + s * w};
    }
}

// A joint's local translation in one frame: its offset, each position channel replacing its
// component. `values` are the joint's own channel values.
Eigen::Vector3d frame_translation(const Joint& joint, const double* values, double scale) {
    Eigen::Vector3d t = joint.offset;
    for (std::size_t c = 0; c < joint.channels.size(); ++c)
        if (!is_rotation(joint.channels[c])) t[static_cast<int>(channel_axis(joint.channels[c]))] = values[c] * scale;
    return t;
}

// Channel values of one frame -> local translations and rotations.
void apply_frame(const Skeleton& skel, const double* values, double scale, Eigen::Vector3d* translations,
                 Eigen::Quaterniond* rotations) {
    std::size_t k = 0;
    for (int j = 0; j < skel.joint_count(); ++j) {
        const Joint& joint = skel.joints[j];
        translations[j] = frame_translation(joint, values + k, scale);
        Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
        for (Channel c : joint.channels) {
            const double v = values[k++];
            if (is_rotation(c)) {
                const double half = v * (M_PI / 360.0);
                q = times_axis_rotation(q, static_cast<int>(channel_axis(c)), std::cos(half), std::sin(half));
            }
        }
        rotations[j] = q;  // a product of unit quaternions: unit to rounding
    }
}

// Position channels that hold one value over the whole take are the joint's offset (Bandai-Namco
// files give every joint 6 channels and repeat the offsets there); those that vary make the
// joint a free one.
void mark_translating_joints(Clip& clip) {
    if (clip.frame_count() == 0) return;
    for (int j = 0; j < clip.joint_count(); ++j) {
        Joint& joint = clip.skeleton.joints[j];
        if (!joint.has_position_channels()) continue;
        const Eigen::Vector3d file_offset = joint.offset;
        joint.offset = clip.translation(0, j);  // the rest when the channels hold still
        joint.translates = translation_leaves_rest(clip, j);
        if (joint.translates) joint.offset = file_offset;
    }
}

}  // namespace

Skeleton parse_bvh_skeleton(std::string_view text, const std::string& file, const BvhReadOptions& options) {
    if (!(options.scale > 0) || !std::isfinite(options.scale))
        throw Error("BVH scale must be a positive number of metres per file unit");
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
    BvhTokens tok(text, file);
    return parse_hierarchy(tok, options.scale);
}

Skeleton read_bvh_skeleton(const std::filesystem::path& path, const BvhReadOptions& options) {
    return parse_bvh_skeleton(read_file(path), path.string(), options);
}

namespace {

// The hierarchy and the MOTION section, every check of the format made: `start(skeleton, rate,
// frames)` once the header is read, then `frame(index, values)` for each motion line (the
// channel values in hierarchy order, file units).
template <class Start, class Frame>
void scan_bvh(std::string_view text, const std::string& file, const BvhReadOptions& options, Start start,
              Frame frame_values) {
    if (!(options.scale > 0) || !std::isfinite(options.scale))
        throw Error("BVH scale must be a positive number of metres per file unit");
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
    BvhTokens tok(text, file);
    Skeleton skeleton = parse_hierarchy(tok, options.scale);

    tok.expect("MOTION", "after the hierarchy");
    tok.expect("Frames:", "after MOTION");
    const double frames_value = tok.number("the frame count after 'Frames:'");
    const ParseError frames_error = tok.error("expected a whole, non-negative frame count after 'Frames:'");
    const long frames_line = tok.line();
    tok.expect("Frame", "after the frame count ('Frame Time:')");
    tok.expect("Time:", "after 'Frame'");
    const std::string_view time_text = tok.next();
    double frame_time;
    // A frame time so small that its rate overflows (1e-320) is as unusable as zero.
    if (!parse_double(time_text, frame_time) || !std::isfinite(frame_time) || !(frame_time > 0) ||
        !std::isfinite(1.0 / frame_time))
        throw tok.error("expected a positive 'Frame Time:' in seconds, found " + describe(time_text));
    const double rate = rate_from_frame_time(frame_time, time_text);

    std::size_t channels = 0;
    for (const Joint& j : skeleton.joints) channels += j.channels.size();
    if (frames_value != std::floor(frames_value) || frames_value < 0) throw frames_error;
    // Every value takes at least two bytes (a digit and a separator): refuse counts the rest of
    // the file cannot hold before allocating for them.
    const double room = static_cast<double>(tok.remaining().size()) / (2.0 * static_cast<double>(std::max<std::size_t>(channels, 1)));
    if (frames_value > room + 1)
        throw ParseError(file, at_line(frames_line),
                         "'Frames: " + shortest_text(frames_value) + "' but only " +
                             std::to_string(tok.remaining().size()) +
                             " bytes of motion follow (truncated file or wrong count)");
    const int frames = static_cast<int>(frames_value);
    if (frames > 0 && channels == 0) throw tok.error("the hierarchy has no channels to animate");
    // A clip stores every joint in every frame, animated or not: a few channels driving
    // thousands of channel-less joints would make a small file fill the memory. Real files
    // spend far more than a byte of text per joint and frame.
    const double joint_frames = frames_value * static_cast<double>(skeleton.joints.size());
    if (joint_frames > static_cast<double>(text.size()))
        throw ParseError(file, at_line(frames_line),
                         "'Frames: " + std::to_string(frames) + "' of " + std::to_string(skeleton.joint_count()) +
                             " joints is more joint poses than the file's " + std::to_string(text.size()) +
                             " bytes describe (wrong count, or joints without channels by the thousand)");

    tok.skip_to_next_line();
    LineCursor lines(tok.remaining());
    const long first_line = tok.current_line();
    start(std::move(skeleton), rate, frames);
    std::vector<double> values(channels);
    std::string_view line;
    int frame = 0;
    while (frame < frames) {
        if (!lines.next(line))
            throw ParseError(file, at_line(first_line + lines.line_number()),
                             "file ends after " + std::to_string(frame) + " of " + std::to_string(frames) +
                                 " frames (truncated file or wrong 'Frames:' count)");
        if (is_blank(line)) continue;
        parse_motion_line(line, channels, values.data(), file, first_line + lines.line_number() - 1, frame, frames);
        frame_values(frame, values.data());
        ++frame;
    }
    while (lines.next(line))
        if (!is_blank(line))
            throw ParseError(file, at_line(first_line + lines.line_number() - 1),
                             "more motion lines than 'Frames: " + std::to_string(frames) + "' says");
}

}  // namespace

Clip parse_bvh(std::string_view text, const std::string& file, const BvhReadOptions& options) {
    Clip clip;
    scan_bvh(
        text, file, options,
        [&](Skeleton skeleton, double rate, int frames) {
            clip.skeleton = std::move(skeleton);
            clip.rate = rate;
            clip.resize(frames);
        },
        [&](int frame, const double* values) {
            const std::size_t at = static_cast<std::size_t>(frame) * clip.skeleton.joints.size();
            apply_frame(clip.skeleton, values, options.scale, clip.translations.data() + at, clip.rotations.data() + at);
        });
    mark_translating_joints(clip);
    return clip;
}

MotionSummary parse_bvh_summary(std::string_view text, const std::string& file, const BvhReadOptions& options) {
    // Only joints with position channels need their values: the frame-0 translation and whether
    // a frame leaves it (or the file's offset) decide what mark_translating_joints decides.
    struct Moving {
        int joint;
        std::size_t first_value;
        Eigen::Vector3d first = Eigen::Vector3d::Zero();
        bool leaves_first = false, leaves_offset = false;
    };
    MotionSummary out;
    std::vector<Moving> moving;
    scan_bvh(
        text, file, options,
        [&](Skeleton skeleton, double rate, int frames) {
            out.skeleton = std::move(skeleton);
            out.rate = rate;
            out.frames = frames;
            std::size_t k = 0;
            for (int j = 0; j < out.skeleton.joint_count(); ++j) {
                if (out.skeleton.joints[j].has_position_channels()) moving.push_back({j, k});
                k += out.skeleton.joints[j].channels.size();
            }
        },
        [&](int frame, const double* values) {
            for (Moving& m : moving) {
                const Joint& joint = out.skeleton.joints[m.joint];
                const Eigen::Vector3d t = frame_translation(joint, values + m.first_value, options.scale);
                if (frame == 0) m.first = t;
                m.leaves_first = m.leaves_first || leaves_rest(m.first, t);
                m.leaves_offset = m.leaves_offset || leaves_rest(joint.offset, t);
            }
        });
    if (out.frames == 0) return out;
    for (const Moving& m : moving) {
        Joint& joint = out.skeleton.joints[m.joint];
        joint.translates = m.leaves_first;
        if (!joint.translates) joint.offset = m.first;  // the rest when the channels hold still
        if (joint.translates && m.leaves_offset) out.translating_joints.push_back(joint.name);
    }
    return out;
}

Clip read_bvh(const std::filesystem::path& path, const BvhReadOptions& options) {
    return parse_bvh(read_file(path), path.string(), options);
}

MotionSummary read_bvh_summary(const std::filesystem::path& path, const BvhReadOptions& options) {
    return parse_bvh_summary(read_file(path), path.string(), options);
}

}  // namespace huecap
