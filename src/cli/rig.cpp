// huecap rig: look at a stereo rig (the paper's or a rig.json): its disparity-to-depth table
// (paper Table 5, eq. 10-11) and its parameters.
#include <cmath>
#include <Eigen/Geometry>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "huecap/error.hpp"
#include "huecap/io/size_text.hpp"
#include "huecap/io/units.hpp"
#include "huecap/stereo/calibrate.hpp"
#include "huecap/stereo/rig.hpp"
#include "huecap/stereo/triangulate.hpp"

namespace huecap::cli {

namespace {

struct RigChoice {
    bool paper = false;
    std::string file;
};

StereoRig chosen_rig(const RigChoice& c) {
    if (c.paper == !c.file.empty()) throw Error("give either --paper or --rig FILE");
    return c.paper ? StereoRig::paper() : load_rig(c.file);
}

std::string describe(const StereoRig& rig) {
    char line[512];
    if (rig.model() == StereoRig::Model::parallel) {
        const ParallelRigModel& m = rig.parallel_model();
        std::snprintf(line, sizeof line,
                      "parallel rig (paper fig. 9): b %g mm, f %g mm, sensor %g x %g mm, %d x %d px",
                      m.baseline_mm, m.focal_mm, m.sensor_width_mm, m.sensor_height_mm, m.width, m.height);
    } else {
        const CalibratedRigModel& m = rig.calibration();
        std::snprintf(line, sizeof line,
                      "calibrated rig: %d x %d px, baseline %.1f mm, rectified focal length %.1f px%s",
                      m.width, m.height, rig.baseline_m() * 1000, rig.focal_px(),
                      rig.disparity_sign() < 0 ? ", cameras swapped (right image is the left view)" : "");
    }
    return line;
}

void add_table(CLI::App& rig_cmd) {
    auto choice = std::make_shared<RigChoice>();
    auto range = std::make_shared<std::pair<int, int>>(30, 60);
    CLI::App* table = rig_cmd.add_subcommand(
        "table", "Print depth for each whole-pixel disparity (the paper's Table 5) and the depth\n"
                 "resolution per pixel of disparity (eq. 11: dz = z^2 / (K + z), K = (N/alpha) b f).");
    table->add_flag("--paper", choice->paper, "The paper's rig: 640x480, f 8 mm, 4.8 x 3.6 mm sensor, b 240 mm");
    table->add_option("--rig", choice->file, "A rig file (rig.json from huecap calibrate or huecap synth)");
    table->add_option("--from", range->first, "First disparity, px")->capture_default_str()->check(CLI::PositiveNumber);
    table->add_option("--to", range->second, "Last disparity, px")->capture_default_str()->check(CLI::PositiveNumber);
    table->callback([choice, range] {
        const StereoRig rig = chosen_rig(*choice);
        const auto rows = depth_table(rig, range->first, range->second);
        std::printf("%s\n", describe(rig).c_str());
        std::printf("K = focal length x baseline = %.6g px mm; z = K / D; eq. 11 step dz = z^2 / (K + z)\n\n",
                    rig.disparity_constant() * 1000);
        std::printf("%8s %10s %16s %16s\n", "D (px)", "z (mm)", "dz D->D+1 (mm)", "dz D-1->D (mm)");
        for (const DepthTableRow& r : rows)
            std::printf("%8d %10.0f %16.0f %16.0f\n", r.disparity_px, std::round(r.depth_m * 1000),
                        std::round(r.step_to_next_m * 1000), std::round(r.step_from_previous_m * 1000));
        const double z_far = rig.disparity_constant();  // D = 1 px
        std::printf("\nmeasurable up to %.0f mm (D = 1 px, eq. 10)\n", z_far * 1000);
    });
}

void add_show(CLI::App& rig_cmd) {
    auto choice = std::make_shared<RigChoice>();
    CLI::App* show = rig_cmd.add_subcommand("show", "Print a rig's parameters, pose and depth resolution at 2-10 m.");
    show->add_flag("--paper", choice->paper, "The paper's rig");
    show->add_option("--rig", choice->file, "A rig file");
    show->callback([choice] {
        const StereoRig rig = chosen_rig(*choice);
        std::printf("%s\n", describe(rig).c_str());
        if (rig.model() == StereoRig::Model::calibrated && std::isfinite(rig.calibration().rms_px))
            std::printf("calibration RMS %.3f px\n", rig.calibration().rms_px);
        const Eigen::Vector3d eye = rig.pose.translation, axis = rig.pose.rotation.col(2);
        std::printf("pose: rig centre at (%.3f, %.3f, %.3f) m, looking along (%.3f, %.3f, %.3f) (world, Y up)\n",
                    eye.x(), eye.y(), eye.z(), axis.x(), axis.y(), axis.z());
        std::printf("%8s %12s %20s\n", "z (m)", "D (px)", "dz per px (mm)");
        for (double z : {2.0, 4.0, 6.0, 8.0, 10.0})
            std::printf("%8.1f %12.2f %20.1f\n", z, rig.disparity_constant() / z, depth_resolution(rig, z) * 1000);
    });
}

struct PoseArgs {
    double height_m = 1.1;
    double tilt_deg = 0.0;
};

// The rig's centre `height` above the floor (world y = 0) at the origin, looking along -Z,
// pitched down by `tilt`.
RigPose pose_from(const PoseArgs& p) {
    const Eigen::Vector3d eye(0, p.height_m, 0);
    const double t = p.tilt_deg * M_PI / 180.0;
    return RigPose::looking_at(eye, eye + Eigen::Vector3d(0, -std::sin(t), -std::cos(t)));
}

void add_pose_options(CLI::App& cmd, PoseArgs& p) {
    cmd.add_option("--height", p.height_m, "Height of the rig above the floor (world y = 0), metres")->capture_default_str();
    cmd.add_option("--tilt", p.tilt_deg, "Downward pitch of the optical axes, degrees")->capture_default_str()
        ->check(CLI::Range(-80.0, 80.0));
}

void add_new(CLI::App& rig_cmd) {
    struct Args {
        bool paper = false;
        std::string baseline = "240mm", focal = "8mm", sensor = "4.8x3.6mm", size = "640x480", output;
        PoseArgs pose;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = rig_cmd.add_subcommand(
        "new", "Write a rig file for a parallel rig measured by hand (the paper's model, fig. 9).\n"
               "Example: huecap rig new --baseline 300mm --focal 6mm --sensor 6.4x4.8mm --size 1280x960 --height 1.2 -o rig.json");
    cmd->add_flag("--paper", a->paper, "The paper's rig (the defaults below)");
    cmd->add_option("--baseline", a->baseline, "Distance between the optical centres")->capture_default_str();
    cmd->add_option("--focal", a->focal, "Focal length of both lenses")->capture_default_str();
    cmd->add_option("--sensor", a->sensor, "Sensor width x height, mm")->capture_default_str();
    cmd->add_option("--size", a->size, "Image width x height, pixels")->capture_default_str();
    add_pose_options(*cmd, a->pose);
    cmd->add_option("-o,--output", a->output, "Rig file to write")->required();
    cmd->callback([a] {
        ParallelRigModel m;
        if (!a->paper) {
            m.baseline_mm = 1000.0 * parse_length_m(a->baseline, "--baseline");
            m.focal_mm = 1000.0 * parse_length_m(a->focal, "--focal");
            const SizeText sensor = parse_size(a->sensor, "--sensor", "4.8x3.6mm");
            const std::optional<double> per_unit = metres_per_unit(sensor.unit.empty() ? "mm" : sensor.unit);
            if (!per_unit) throw Error("--sensor '" + a->sensor + "': unknown unit '" + sensor.unit + "' (mm, cm, m)");
            m.sensor_width_mm = 1000.0 * sensor.width * *per_unit;
            m.sensor_height_mm = 1000.0 * sensor.height * *per_unit;
            parse_whole_size(a->size, "--size", "640x480 (whole pixels)", 65535, m.width, m.height);
        }
        const StereoRig rig = StereoRig::parallel(m, pose_from(a->pose));
        save_rig(rig, a->output);
        std::printf("%s\nwrote %s\n", describe(rig).c_str(), a->output.c_str());
    });
}

void add_pose(CLI::App& rig_cmd) {
    struct Args {
        std::string input, output;
        PoseArgs pose;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = rig_cmd.add_subcommand(
        "pose", "Place a rig in the world: its height above the floor and downward tilt (for example\n"
                "after huecap calibrate, whose rig sits at the origin).\n"
                "Example: huecap rig pose --rig rig.json --height 1.1 --tilt 4 -o rig.json");
    cmd->add_option("--rig", a->input, "Rig file to read")->required();
    add_pose_options(*cmd, a->pose);
    cmd->add_option("-o,--output", a->output, "Rig file to write (may be the same file)")->required();
    cmd->callback([a] {
        StereoRig rig = load_rig(a->input);
        rig.pose = pose_from(a->pose);
        save_rig(rig, a->output);
        std::printf("%s\nplaced %.3f m above the floor, tilted down %.1f degrees; wrote %s\n", describe(rig).c_str(),
                    a->pose.height_m, a->pose.tilt_deg, a->output.c_str());
    });
}

}  // namespace

void add_rig_command(CLI::App& app) {
    CLI::App* rig = app.add_subcommand(
        "rig", "Stereo rigs: depth table (paper Table 5), parameters, a hand-measured parallel rig, placing a rig.");
    rig->require_subcommand(1);
    add_table(*rig);
    add_show(*rig);
    add_new(*rig);
    add_pose(*rig);
}

}  // namespace huecap::cli
