// Input frames and parameters from the probe of issue 25, replayed through the `handflow` binary:
// a truncated JPEG or PNG in an image folder, a cut video, depth frames of the wrong type or size
// are counted and named in the run summary (--strict: exit 1); depth and a mask of different
// sizes in one node are an error naming both ports; parameters that contradict each other are
// validation errors at their file:line:col (exit 2) before anything runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "tests/hostile/hostile_support.hpp"

namespace {

namespace fs = std::filesystem;
using hf::test::contains;
using hf::test::Hostile;
using hf::test::Result;

const std::string kLack =
    std::string(HANDFLOW_SOURCE_DIR) + "/graphs/lack2014_hand_pose.headless.yaml";
const std::string kScreen = std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe.yaml";
const std::string kSeedChain =
    std::string(HANDFLOW_SOURCE_DIR) + "/graphs/egocentric_swipe.seed_chain.yaml";

cv::Mat test_image(int i, cv::Size size = {64, 48}) {
  cv::Mat m(size, CV_8UC3, cv::Scalar(20 * i, 100, 200 - 20 * i));
  cv::circle(m, {10 + 5 * i, 20}, 6, cv::Scalar(255, 255, 255), -1);
  return m;
}

void truncate_file(const fs::path& p, double keep) {
  fs::resize_file(p, static_cast<uintmax_t>(fs::file_size(p) * keep));
}

// Every image of the folder `glob` is written by the image writer; its files count the frames.
std::string frames_graph(const std::string& uri) {
  return "graph: frames\n"
         "nodes:\n"
         "  - id: camera\n"
         "    type: video_source\n"
         "    params: { uri: \"" +
         uri +
         "\" }\n"
         "  - id: frames\n"
         "    type: image_writer\n"
         "    inputs: { image: camera.image }\n"
         "    params: { path: \"f/%02d.png\" }\n";
}

size_t files_in(const fs::path& dir) {
  if (!fs::exists(dir)) return 0;
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST_F(Hostile, CorruptImagesInAFolderAreCountedAndStrictMakesThemErrors) {
  fs::create_directories(dir_ / "in");
  for (int i = 0; i < 6; ++i) {
    const std::string ext = i % 2 ? ".png" : ".jpg";
    ASSERT_TRUE(
        cv::imwrite((dir_ / "in" / ("img" + std::to_string(i) + ext)).string(), test_image(i)));
  }
  // Before: the cut JPEG decoded in part (grey rows) with only libjpeg's "Premature end of JPEG
  // file"; the cut PNG stopped the run with exit 1.
  truncate_file(dir_ / "in" / "img2.jpg", 0.6);
  truncate_file(dir_ / "in" / "img3.png", 0.5);
  std::ofstream(dir_ / "in" / "img4.jpg", std::ios::trunc) << "not an image";
  write("g.yaml", frames_graph((dir_ / "in" / "*").string()));
  const auto before = outside("o");
  const Result r = run("run g.yaml --out o");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(files_in(dir_ / "o" / "f"), 3u) << "the three whole images are the frames";
  EXPECT_TRUE(contains(r.out,
                       "handflow: warning: node 'camera' (video_source) met 3 corrupt inputs "
                       "(--strict makes them errors): image '" +
                           (dir_ / "in" / "img2.jpg").string() +
                           "': truncated JPEG (no end-of-image marker); image '" +
                           (dir_ / "in" / "img3.png").string() +
                           "': truncated PNG (no IEND chunk at the end); image '" +
                           (dir_ / "in" / "img4.jpg").string() + "': cannot be decoded"))
      << r.out;
  EXPECT_FALSE(contains(r.out, "Premature end of JPEG file")) << r.out;
  EXPECT_EQ(outside("o"), before);

  const Result strict = run("run g.yaml --out s --strict");
  EXPECT_EQ(strict.code, 1) << strict.out;
  EXPECT_TRUE(contains(strict.out,
                       "node 'camera' (video_source) failed on frame 2: corrupt input (--strict): "
                       "image '" +
                           (dir_ / "in" / "img2.jpg").string() + "': truncated JPEG"))
      << strict.out;
  EXPECT_EQ(files_in(dir_ / "s" / "f"), 2u) << "frames before the corrupt one are kept";

  // bench takes --strict too, and reports the count in its table and JSON.
  const Result bench = run("bench g.yaml --frames 3 --warmup 0 --out b --json b.json");
  EXPECT_EQ(bench.code, 0) << bench.out;
  EXPECT_TRUE(contains(bench.out, "node 'camera' (video_source) met 3 corrupt inputs"))
      << bench.out;
  EXPECT_TRUE(
      contains(hf::test::sh("cat " + (dir_ / "b.json").string()).out, "\"corrupt_inputs\": 3"));
  EXPECT_EQ(run("bench g.yaml --frames 3 --warmup 0 --out b --strict").code, 1);
}

TEST_F(Hostile, ACutVideoIsReportedWithTheFramesItLacks) {
  const fs::path video = dir_ / "clip.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {64, 48});
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 40; ++i) w.write(test_image(i % 8));
  }
  write("g.yaml", frames_graph(video.string()));
  const Result whole = run("run g.yaml --out w");
  ASSERT_EQ(whole.code, 0) << whole.out;
  EXPECT_EQ(files_in(dir_ / "w" / "f"), 40u);
  EXPECT_FALSE(contains(whole.out, "corrupt")) << whole.out;

  // Before: a cut file gave exit 0 and "N frames" as if it were the whole video.
  truncate_file(video, 0.5);
  const Result r = run("run g.yaml --out o");
  EXPECT_EQ(r.code, 0) << r.out;
  const size_t got = files_in(dir_ / "o" / "f");
  EXPECT_LT(got, 40u);
  EXPECT_TRUE(contains(r.out,
                       "handflow: warning: node 'camera' (video_source) met 1 corrupt input "
                       "(--strict makes them errors): video '" +
                           video.string() + "': ended after " + std::to_string(got) +
                           " of its 40 frames (truncated, or frames that did not decode)"))
      << r.out;
  const Result strict = run("run g.yaml --out s --strict");
  EXPECT_EQ(strict.code, 1) << strict.out;
  EXPECT_TRUE(contains(strict.out, "corrupt input (--strict): video '" + video.string()))
      << strict.out;
}

TEST_F(Hostile, DepthFramesOfTheWrongTypeOrSizeAreCounted) {
  fs::create_directories(dir_ / "depth");
  for (int i = 0; i < 6; ++i) {
    cv::Mat d(48, 64, CV_16UC1, cv::Scalar(4000 + 100 * i));
    if (i == 2) d = cv::Mat(48, 64, CV_8UC1, cv::Scalar(40));     // 8-bit
    if (i == 3) d = cv::Mat(24, 32, CV_16UC1, cv::Scalar(4000));  // another size
    ASSERT_TRUE(cv::imwrite((dir_ / "depth" / (std::to_string(i) + ".png")).string(), d));
  }
  truncate_file(dir_ / "depth" / "4.png", 0.5);
  write("g.yaml",
        "graph: depth\nnodes:\n"
        "  - { id: camera, type: depth_png_source, params: { dir: depth } }\n"
        "  - { id: frames, type: image_writer, inputs: { image: camera.depth },"
        " params: { path: \"f/%02d.png\" } }\n");
  const Result r = run("run g.yaml --out o");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(files_in(dir_ / "o" / "f"), 3u);
  const std::string d = (dir_ / "depth").string();
  EXPECT_TRUE(contains(r.out, "node 'camera' (depth_png_source) met 3 corrupt inputs")) << r.out;
  EXPECT_TRUE(contains(r.out, "depth frame 'depth/2.png': not a 16-bit depth PNG (64x48 CV_8UC1)"))
      << r.out;
  EXPECT_TRUE(
      contains(r.out, "depth frame 'depth/3.png': is 32x24 CV_16UC1, the first frame 64x48"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "depth frame 'depth/4.png': truncated PNG")) << r.out;
  EXPECT_EQ(run("run g.yaml --out s --strict").code, 1);
}

// Before: depth of another size than the hand mask gave no pose, and lack_fingertips read the
// mask at the depth's coordinates.
TEST_F(Hostile, DepthAndMaskOfDifferentSizesAreAnErrorNamingBothPorts) {
  fs::create_directories(dir_ / "small");
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(cv::imwrite((dir_ / "small" / (std::to_string(i) + ".png")).string(),
                            cv::Mat(24, 32, CV_16UC1, cv::Scalar(600))));
  std::ifstream in(kLack);
  std::string g((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string palm = "inputs: { segment: morph.segment, depth: camera.depth }";
  ASSERT_TRUE(contains(g, palm));
  g.replace(g.find(palm), palm.size(), "inputs: { segment: morph.segment, depth: small.depth }");
  g += "  - { id: small, type: depth_png_source, params: { dir: small } }\n";
  write("g.yaml", g);
  const Result r = run("run g.yaml --frames 3 --out o");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "node 'palm' (lack_palm_center) failed on frame ")) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "input 'depth' is 32x24 CV_16UC1 but input 'segment' mask is 640x480 CV_"
                       "8UC1: they are read pixel for pixel together"))
      << r.out;
}

// Before: these passed `validate` and failed at open with exit 1 and no location (or ran).
TEST_F(Hostile, ContradictingParametersAreValidationErrorsWithTheirLocation) {
  struct Case {
    std::string graph, set, message;
  };
  const std::vector<Case> cases = {
      {kSeedChain, "edges.low=200",
       "parameter 'low' of node 'edges' (canny_edges) must not exceed 'high' (150)"},
      {kSeedChain, "edges.aperture=4",
       "parameter 'aperture' of node 'edges' (canny_edges) must be odd, got 4"},
      {kSeedChain, "edges.blur_ksize=4",
       "parameter 'blur_ksize' of node 'edges' (canny_edges) must be odd (0 or 1: none), got 4"},
      {kSeedChain, "skin.cb_min=140",
       "parameter 'cb_min' of node 'skin' (skin_mask) must not exceed 'cb_max' (127), got 140"},
      {kSeedChain, "refined.ksize=4",
       "parameter 'ksize' of node 'refined' (harris_refine) must be odd, got 4"},
      {kScreen, "segments.canny_low=50",
       "parameter 'canny_low' of node 'segments' (line_segments) must not exceed 'canny_high' "
       "(40)"},
      {kScreen, "refined.min_aspect=3",
       "parameter 'min_aspect' of node 'refined' (display_quad) must not exceed 'max_aspect'"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.set);
    const Result v = run("validate " + c.graph + " --set " + c.set);
    EXPECT_EQ(v.code, 2) << v.out;
    EXPECT_TRUE(contains(v.out, "--set " + c.set + ": " + c.message)) << v.out;
    const Result r = run("run " + c.graph + " --out o --set " + c.set);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / "o")) << "nothing may run";
  }
  // In a graph file: the value's file:line:col.
  write("g.yaml",
        "graph: video\nnodes:\n"
        "  - { id: src, type: test_source, params: { frames: 3 } }\n"
        "  - id: video\n"
        "    type: video_writer\n"
        "    inputs: { image: src.image }\n"
        "    params: { path: v.mp4, codec: \"VP80\" }\n");
  Result r = run("validate g.yaml");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_TRUE(contains(r.out,
                       "g.yaml:7:35: parameter 'codec' of node 'video' (video_writer) "
                       "cannot be written into a .mp4 file (VP80 does not go in .mp4 "
                       ".mov), got \"VP80\""))
      << r.out;
  for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
           {"video.codec=MJ", "must be a FOURCC of 4 printable characters"},
           {"video.codec=ABCD", "is no codec this build can write; known: MJPG, XVID"},
           {"video.path=v.txt",
            "parameter 'path' of node 'video' (video_writer) must end in "
            ".avi, .mp4, .mkv, .mov or .webm"}}) {
    SCOPED_TRACE(set);
    r = run("validate g.yaml --set " + set);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(contains(r.out, "--set " + set + ": ")) << r.out;
    EXPECT_TRUE(contains(r.out, message)) << r.out;
  }
  EXPECT_EQ(run("validate g.yaml --set video.codec=mp4v").code, 0);
  EXPECT_EQ(run("validate g.yaml --set video.codec=MJPG --set video.path=v.avi").code, 0);

  // The Lack graph's pairs and the finger model's list length.
  for (const auto& [set, message] : std::vector<std::pair<std::string, std::string>>{
           {"locate.min_depth_mm=3000",
            "parameter 'min_depth_mm' of node 'locate' (lack_hand_locate) must not exceed "
            "'max_depth_mm'"},
           {"angles.phalanx_mm=[30,20]",
            "parameter 'phalanx_mm' of node 'angles' (lack_depth_angles) expected 15 values"}}) {
    SCOPED_TRACE(set);
    r = run("validate " + kLack + " --set " + set);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_TRUE(contains(r.out, message)) << r.out;
  }
}

}  // namespace
