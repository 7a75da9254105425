// The camera path through real OpenCV I/O: simulated frames written as PNG into a temporary
// folder and read back through cv::VideoCapture's image-sequence backend via camera-file://
// URIs and open_spectrometer, the stored dark frames of a calibration file, the calibration
// file's errors, and bad files (corrupt image, missing pattern, wrong size).
#include <gtest/gtest.h>

#include <fstream>

#include "camera_test_support.hpp"
#include "ramanbench/instruments/camera_discovery.hpp"
#include "ramanbench/instruments/spectrometer.hpp"
#include "ramanbench/base/atomic_file.hpp"
#include "ramanbench/test_support.hpp"

using namespace ramanbench;
using namespace ramanbench::instruments;
using namespace ramanbench::camera_test;

namespace {

struct Frames {
  test::TempDir dir;
  std::vector<CameraImage> lit, dark;
  CameraCalibration calibration;
  SimCameraTruth truth;
};

// N lit frames raman_000.png ..., N dark frames dark_000.png ..., and camera.toml.
std::unique_ptr<Frames> write_frames(int n, bool with_dark) {
  auto f = std::make_unique<Frames>();
  bool on = true;
  SimCameraScene scene;
  scene.sample = *find_sample("polystyrene");
  scene.laser = laser(&on);
  SimCameraSource src(SimCameraOptics{}, scene, 11);
  for (int k = 0; k < n; ++k) {
    f->lit.push_back(src.render(20.0));
    char name[32];
    std::snprintf(name, sizeof name, "raman_%03d.png", k);
    EXPECT_TRUE(write_camera_image(f->dir / name, f->lit.back()));
  }
  f->truth = src.truth(20.0, 25);
  on = false;
  for (int k = 0; with_dark && k < n; ++k) {
    f->dark.push_back(src.render(20.0));
    char name[32];
    std::snprintf(name, sizeof name, "dark_%03d.png", k);
    EXPECT_TRUE(write_camera_image(f->dir / name, f->dark.back()));
  }
  on = true;
  f->calibration = src.matching_calibration(25);
  f->calibration.exposure_us = 20000;
  f->calibration.excitation_nm = 785;
  if (with_dark) {
    f->calibration.dark_frames = "dark_%03d.png";  // relative to the calibration file
    f->calibration.dark_frame_count = n;
  }
  EXPECT_TRUE(write_file_atomic(f->dir / "camera.toml", format_camera_calibration(f->calibration)));
  return f;
}

std::string file_uri(const Frames& f, const std::string& pattern = "raman_%03d.png") {
  return "camera-file://" + (f.dir / pattern).string() + "?calibration=" + (f.dir / "camera.toml").string();
}

}  // namespace

TEST(CameraFile, ImageSequenceThroughVideoCaptureGivesTheInMemoryBandSums) {
  auto f = write_frames(6, false);
  auto dev = open_spectrometer(file_uri(*f));
  ASSERT_TRUE(dev) << dev.error().what();
  auto& s = **dev;
  EXPECT_EQ(s.pixel_count(), 1280u);
  EXPECT_EQ(s.wavelength_coeffs(), f->calibration.wavelength_coeffs);
  // The first frame was read at open (the size); averaging the next 5 gives frames 1..5.
  ASSERT_TRUE(s.set_averaging(5));
  auto a = s.acquire();
  ASSERT_TRUE(a) << a.error().what();
  std::vector<double> expected(1280, 0.0);
  for (int k = 1; k <= 5; ++k) {
    auto b = extract_band(f->lit[static_cast<std::size_t>(k)], f->calibration);
    ASSERT_TRUE(b);
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] += b->sum[i] / 5;
  }
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_NEAR(a->counts[i], expected[i], 1e-9) << "column " << i;
  // The sequence loops like a live camera: frame 0 comes next.
  ASSERT_TRUE(s.set_averaging(1));
  auto again = s.acquire();
  ASSERT_TRUE(again) << again.error().what();
  auto b0 = extract_band(f->lit[0], f->calibration);
  for (std::size_t i = 0; i < 1280; i += 97) EXPECT_NEAR(again->counts[i], b0->sum[i], 1e-9);
  // Files have a fixed exposure: a request is recorded, the achieved value stays.
  ASSERT_TRUE(s.set_integration(Microseconds(50000)));
  EXPECT_EQ(s.integration(), Microseconds(20000));
  auto sp = to_spectrum(s, *again, "polystyrene");
  EXPECT_EQ(sp.meta.extra.at("exposure_achieved_us"), "20000");
  EXPECT_EQ(sp.meta.extra.at("camera_backend"), "CV_IMAGES");
  EXPECT_NE(sp.meta.extra.at("camera_source").find("raman_%03d.png"), std::string::npos);
}

TEST(CameraFile, StoredDarkFramesFromTheCalibrationAreSubtracted) {
  auto f = write_frames(8, true);
  auto dev = open_spectrometer(file_uri(*f));
  ASSERT_TRUE(dev) << dev.error().what();
  auto& s = **dev;
  ASSERT_TRUE(s.set_averaging(7));
  auto a = s.acquire();
  ASSERT_TRUE(a) << a.error().what();
  auto dark = average_band(f->dark, f->calibration);
  ASSERT_TRUE(dark);
  // Exactly the in-memory frames 1..7 minus the in-memory dark (PNG is lossless) ...
  std::vector<double> expected(1280, 0.0);
  for (int k = 1; k <= 7; ++k) {
    auto b = extract_band(f->lit[static_cast<std::size_t>(k)], f->calibration);
    ASSERT_TRUE(b);
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] += b->sum[i] / 7;
  }
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_NEAR(a->counts[i], expected[i] - (*dark)[i], 1e-9) << i;
  // ... and the rendered truth within the noise: per frame about 6 linear counts on the bands
  // (shot + read over 25 rows), so about 2.3 for 7 frames and 2.3 for the 8-frame dark.
  std::vector<double> err;
  for (std::size_t i = 0; i < 1280; ++i) err.push_back(a->counts[i] - f->truth.band_sum[i]);
  std::printf("file sequence: error vs truth %.3f linear counts RMS (7 frames, 8-frame dark)\n", rms(err));
  EXPECT_LT(rms(err), 4.5);
  ASSERT_FALSE(a->processing.empty());
  EXPECT_EQ(a->processing.back(), "dark subtracted (stored, mean of 8 frames)");
}

TEST(CameraFile, VideoFileThroughVideoCaptureGivesTheInMemoryBandSums) {
  auto f = write_frames(5, false);
  const auto video = f->dir / "raman.avi";
  auto w = write_camera_video(video, f->lit);
  if (!w && w.error().code == Errc::unsupported) RAMANBENCH_MISSING("a video encoder in OpenCV: " << w.error().message);
  ASSERT_TRUE(w) << w.error().what();
  auto dev = open_spectrometer("camera-file://" + video.string() + "?calibration=" + (f->dir / "camera.toml").string() +
                               "&loop=0");
  ASSERT_TRUE(dev) << dev.error().what();
  ASSERT_TRUE((*dev)->set_averaging(4));
  auto a = (*dev)->acquire();
  ASSERT_TRUE(a) << a.error().what();
  std::vector<double> expected(1280, 0.0);
  for (int k = 1; k <= 4; ++k) {
    auto b = extract_band(f->lit[static_cast<std::size_t>(k)], f->calibration);
    ASSERT_TRUE(b);
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] += b->sum[i] / 4;
  }
  // FFV1 is lossless; the decoder's BGR of a grey frame has the same luma.
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_NEAR(a->counts[i], expected[i], 1e-6) << "column " << i;
  auto end = (*dev)->acquire();
  ASSERT_FALSE(end);
  EXPECT_NE(end.error().message.find("no more frames after 5"), std::string::npos) << end.error().message;
}

TEST(CameraFile, MissingPatternIsAClearError) {
  auto f = write_frames(1, false);
  auto dev = open_spectrometer(file_uri(*f, "nothing_%03d.png"));
  ASSERT_FALSE(dev);
  EXPECT_EQ(dev.error().code, Errc::not_found);
  EXPECT_NE(dev.error().message.find("no file matches the pattern"), std::string::npos) << dev.error().message;
  auto missing_file = open_spectrometer(file_uri(*f, "nothing.png"));
  ASSERT_FALSE(missing_file);
  EXPECT_NE(missing_file.error().message.find("no such file"), std::string::npos) << missing_file.error().message;
  auto no_cal = open_spectrometer("camera-file://" + (f->dir / "raman_%03d.png").string());
  ASSERT_FALSE(no_cal);
  EXPECT_NE(no_cal.error().message.find("missing ?calibration=FILE"), std::string::npos);
  auto bad_key = open_spectrometer(file_uri(*f) + "&exposure=3");
  ASSERT_FALSE(bad_key);
  EXPECT_NE(bad_key.error().message.find("unknown key 'exposure'"), std::string::npos) << bad_key.error().message;
}

TEST(CameraFile, CorruptImageIsAClearError) {
  auto f = write_frames(3, false);
  {
    std::ofstream(f->dir / "raman_001.png", std::ios::binary | std::ios::trunc) << "\x89PNG\r\n\x1a\nthis is not a png";
  }
  auto dev = open_spectrometer(file_uri(*f) + "&loop=0");
  ASSERT_TRUE(dev) << dev.error().what();  // frame 0 is fine
  auto a = (*dev)->acquire();
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("raman_001.png"), std::string::npos) << a.error().message;
  EXPECT_NE(a.error().message.find("cannot be decoded"), std::string::npos) << a.error().message;

  // A single corrupt still is refused at open, naming the file.
  auto still = open_spectrometer(file_uri(*f, "raman_001.png"));
  ASSERT_FALSE(still);
  EXPECT_NE(still.error().message.find("raman_001.png: cannot decode image"), std::string::npos)
      << still.error().message;
}

TEST(CameraFile, EndOfSequenceWithoutLoopIsAnError) {
  auto f = write_frames(2, false);
  auto dev = open_spectrometer(file_uri(*f) + "&loop=0");
  ASSERT_TRUE(dev) << dev.error().what();
  ASSERT_TRUE((*dev)->acquire());
  auto end = (*dev)->acquire();
  ASSERT_FALSE(end);
  EXPECT_NE(end.error().message.find("no more frames after 2"), std::string::npos) << end.error().message;
}

TEST(CameraFile, FramesOfTheWrongSizeNameExpectedAndGot) {
  auto f = write_frames(2, false);
  auto cal = f->calibration;
  cal.width = 1920;
  cal.height = 1080;
  ASSERT_TRUE(write_file_atomic(f->dir / "camera.toml", format_camera_calibration(cal)));
  auto dev = open_spectrometer(file_uri(*f));
  ASSERT_FALSE(dev);
  EXPECT_NE(dev.error().message.find("frame is 1280x240, calibration expects 1920x1080"), std::string::npos)
      << dev.error().message;
  // A sequence whose frames change size midway.
  ASSERT_TRUE(write_file_atomic(f->dir / "camera.toml", format_camera_calibration(f->calibration)));
  ASSERT_TRUE(write_camera_image(f->dir / "raman_001.png", CameraImage::blank(640, 240)));
  auto mixed = open_spectrometer(file_uri(*f));
  ASSERT_TRUE(mixed) << mixed.error().what();
  auto a = (*mixed)->acquire();
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("frame is 640x240, expected 1280x240"), std::string::npos) << a.error().message;
}

TEST(CameraFile, SixteenBitAndColourFramesAreRead) {
  test::TempDir dir;
  SimCameraSource src(SimCameraOptics{}, SimCameraScene{}, 3);
  auto im = src.render(20.0);
  CameraImage colour = CameraImage::blank(im.width, im.height, 3, 8);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) colour.at(x, y, c) = im.at(x, y);
  ASSERT_TRUE(write_camera_image(dir / "colour.png", colour));
  auto back = read_camera_image(dir / "colour.png");
  ASSERT_TRUE(back) << back.error().what();
  EXPECT_EQ(back->channels, 3);
  auto luma = to_luma(*back);
  ASSERT_TRUE(luma);
  EXPECT_EQ(luma->samples, im.samples);  // grey BGR -> the same luma
  CameraImage deep = CameraImage::blank(64, 8, 1, 16);
  for (std::size_t i = 0; i < deep.samples.size(); ++i) deep.samples[i] = static_cast<std::uint16_t>(i * 97);
  ASSERT_TRUE(write_camera_image(dir / "deep.png", deep));
  auto d = read_camera_image(dir / "deep.png");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->bit_depth, 16);
  EXPECT_EQ(d->samples, deep.samples);
}

TEST(CameraCalibrationFile, ReadsBackWhatWasWritten) {
  CameraCalibration c;
  c.name = "bench camera";
  c.device = "/dev/video2";
  c.width = 1280;
  c.height = 720;
  c.exposure_us = 12300;
  c.gain = 2;
  c.flip_horizontal = true;
  c.band.rows = 31;
  c.band.centre_row_coeffs = {360.5, 0.004, -2.5e-6};
  c.band.line_tilt = 0.05;
  c.band.line_smile = 0.001;
  c.wavelength_coeffs = {781.25, 0.1875, -1.0e-5, 1e-9};
  c.excitation_nm = 785;
  c.response_gamma = 2.2;
  const auto text = format_camera_calibration(c);
  auto r = parse_camera_calibration(text, "cal.toml");
  ASSERT_TRUE(r) << r.error().what() << "\n" << text;
  EXPECT_EQ(r->name, c.name);
  EXPECT_EQ(r->device, c.device);
  EXPECT_EQ(r->width, 1280);
  EXPECT_EQ(r->exposure_us, c.exposure_us);
  EXPECT_TRUE(r->flip_horizontal);
  EXPECT_EQ(r->band.rows, 31);
  EXPECT_EQ(r->band.centre_row_coeffs, c.band.centre_row_coeffs);
  EXPECT_EQ(r->band.line_tilt, 0.05);
  EXPECT_EQ(r->wavelength_coeffs, c.wavelength_coeffs);
  EXPECT_EQ(r->response_gamma, 2.2);
}

TEST(CameraCalibrationFile, ErrorsNameFileLineAndKey) {
  const std::string good = "[band]\nrows = 25\nfirst_row = 100\n[wavelength]\ncoeffs = [792.0, 0.19]\n";
  ASSERT_TRUE(parse_camera_calibration(good, "cam.toml"));
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"[band]\nrows = 25\nfirst_row = 100\nfist_row = 3\n[wavelength]\ncoeffs = [792.0, 0.19]\n",
       "cam.toml:4: key 'band.fist_row': unknown key"},
      {"[band]\nrows = 0\nfirst_row = 100\n[wavelength]\ncoeffs = [792.0, 0.19]\n",
       "cam.toml:2: key 'band.rows': must be 1 ... 4096"},
      {"[band]\nrows = 25\n[wavelength]\ncoeffs = [792.0, 0.19]\n", "needs first_row"},
      {"[band]\nrows = 25\nfirst_row = 1\n[wavelength]\ncoeffs = [792.0]\n",
       "cam.toml:5: key 'wavelength.coeffs': coeffs needs 2"},
      {"[band]\nrows = 25\nfirst_row = 1\n", "missing [wavelength]"},
      {"[device]\nwidth = \"wide\"\n" + good, "cam.toml:2: key 'device.width'"},
      {"[response]\ngamma = 9\n" + good, "cam.toml:2: key 'response.gamma': must be 0.2 ... 5"},
      {good + "[dark]\ncount = 3\n", "dark.frames"},
  };
  for (const auto& c : cases) {
    auto r = parse_camera_calibration(c.text, "cam.toml");
    ASSERT_FALSE(r) << c.text;
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << r.error().message;
  }
  auto missing = load_camera_calibration("/nonexistent/cam.toml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/cam.toml"), std::string::npos);
}

TEST(CameraCalibrationFile, TheShippedExampleParses) {
  auto c = load_camera_calibration(assets_dir() / "devices/camera-example.toml");
  ASSERT_TRUE(c) << c.error().what();
  EXPECT_EQ(c->device, "/dev/video0");
  EXPECT_GE(c->wavelength_coeffs.size(), 2u);
}

TEST(CameraDiscovery, ListsVideoNodesWithTheirSysfsNames) {
  test::TempDir root;
  std::filesystem::create_directories(root / "dev");
  std::filesystem::create_directories(root / "sys/class/video4linux/video3");
  std::ofstream(root / "dev/video3") << "";  // a plain file: not a V4L2 node
  std::ofstream(root / "dev/videoX") << "";  // not videoN
  std::ofstream(root / "dev/video") << "";
  std::ofstream(root / "sys/class/video4linux/video3/name") << "HD USB Camera\n";
  auto list = discover_cameras(root / "dev", root / "sys");
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].kind, "camera");
  EXPECT_EQ(list[0].uri, "camera://" + (root / "dev/video3").string());
  EXPECT_EQ(list[0].name, "HD USB Camera");
  EXPECT_NE(list[0].detail.find("not a V4L2 device"), std::string::npos) << list[0].detail;
  EXPECT_TRUE(discover_cameras(root / "nothing", root / "sys").empty());
}
