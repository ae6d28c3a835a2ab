// huecap calibrate: a stereo rig file from chessboard image pairs.
#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "huecap/error.hpp"
#include "huecap/image_files.hpp"
#include "huecap/stereo/calibrate.hpp"
#include "huecap/stereo/frame_source.hpp"

namespace huecap::cli {

namespace {

struct CalibrateArgs {
    std::string left, right, board = "9x6", square, output;
};

cv::Mat read_grey(const std::filesystem::path& file) { return read_image(file, ImageRead::grey); }

void run(const CalibrateArgs& a) {
    const ChessboardSpec board = parse_board(a.board, a.square);
    const auto left = list_images(a.left), right = list_images(a.right);
    if (left.size() != right.size())
        throw Error(std::to_string(left.size()) + " left images (" + a.left + ") but " +
                    std::to_string(right.size()) + " right images (" + a.right + "): pairs are made by order");
    std::vector<BoardPair> pairs;
    std::vector<std::string> names;
    int width = 0, height = 0;
    std::fprintf(stderr, "looking for a %dx%d board in %zu pairs\n", board.columns, board.rows, left.size());
    for (std::size_t i = 0; i < left.size(); ++i) {
        const cv::Mat l = read_grey(left[i]), r = read_grey(right[i]);
        if (l.size() != r.size())
            throw Error(left[i].string() + " and " + right[i].string() + " differ in size");
        if (width == 0) {
            width = l.cols;
            height = l.rows;
        } else if (l.cols != width || l.rows != height) {
            throw Error(left[i].string() + " is " + std::to_string(l.cols) + "x" + std::to_string(l.rows) +
                        ", the first pair was " + std::to_string(width) + "x" + std::to_string(height));
        }
        const auto cl = find_chessboard(l, board), cr = find_chessboard(r, board);
        const std::string name = left[i].filename().string() + " + " + right[i].filename().string();
        if (cl && cr) {
            pairs.push_back({*cl, *cr});
            names.push_back(name);
            std::fprintf(stderr, "  [%zu/%zu] %s: board found\n", i + 1, left.size(), name.c_str());
        } else {
            std::fprintf(stderr, "  [%zu/%zu] %s: board not found in the %s image, pair rejected\n", i + 1,
                         left.size(), name.c_str(), !cl && !cr ? "left and right" : !cl ? "left" : "right");
        }
    }
    const StereoCalibration cal = calibrate_stereo(pairs, width, height, board);
    std::vector<double> sorted = cal.pair_rms_px;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];
    std::printf("per-pair reprojection error (RMS over both views):\n");
    for (std::size_t i = 0; i < names.size() && i < cal.pair_rms_px.size(); ++i)
        std::printf("  %-28s %.3f px%s\n", names[i].c_str(), cal.pair_rms_px[i],
                    cal.pair_rms_px[i] > 2.5 * median ? "  (high: check this pair's corners)" : "");
    const CalibratedRigModel& m = cal.model;
    std::printf("pairs used: %zu of %zu\n", pairs.size(), left.size());
    std::printf("RMS reprojection error: stereo %.3f px (left alone %.3f, right alone %.3f)\n", m.rms_px,
                cal.left_rms_px, cal.right_rms_px);
    std::printf("left:  fx %.1f fy %.1f cx %.1f cy %.1f px\n", m.left.K(0, 0), m.left.K(1, 1), m.left.K(0, 2), m.left.K(1, 2));
    std::printf("right: fx %.1f fy %.1f cx %.1f cy %.1f px\n", m.right.K(0, 0), m.right.K(1, 1), m.right.K(0, 2), m.right.K(1, 2));
    std::printf("baseline %.1f mm (%.2f squares)\n", m.T.norm() * 1000, m.T.norm() / board.square_m);
    const StereoRig rig = StereoRig::calibrated(m);
    save_rig(rig, a.output);
    std::printf("wrote %s\n", a.output.c_str());
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
    auto args = std::make_shared<CalibrateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "calibrate",
        "Calibrate a stereo rig from chessboard image pairs (left and right taken at the same time,\n"
        "paired by file order) and write rig.json for huecap capture.\n"
        "Example: huecap calibrate --left 'calib/left*.jpg' --right 'calib/right*.jpg' --board 9x6 --square 25mm -o rig.json");
    cmd->add_option("--left", args->left, "Left images: a folder or a quoted glob")->required();
    cmd->add_option("--right", args->right, "Right images: a folder or a quoted glob")->required();
    cmd->add_option("--board", args->board, "Inner corners, COLUMNSxROWS")->capture_default_str();
    cmd->add_option("--square", args->square, "Square size with unit: 25mm, 2.5cm, 0.025m")->required();
    cmd->add_option("-o,--output", args->output, "Rig file to write (rig.json)")->required();
    cmd->callback([args] { run(*args); });
}

}  // namespace huecap::cli
