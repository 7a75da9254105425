// Our side of the h5py check (check_h5py.py): writes a series of known frames through the
// recorder, dumps the frames a file should hold as raw little-endian arrays for the script
// to compare with, or records until it is killed.
//
//   ramanbench_series_tool write OUT.h5 FRAMES PIXELS
//   ramanbench_series_tool expect OUT_PREFIX FRAMES PIXELS   -> PREFIX.counts.f64 .raw.u16 .seq.u64 .t.f64 .x.f64
//   ramanbench_series_tool stream OUT.h5 PIXELS              (prints "written N" after each block)
//   ramanbench_series_tool resume OUT.h5 TOTAL PIXELS        (continues OUT up to TOTAL frames;
//                                                            prints "continued after N frames, M rows cut")
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "ramanbench/core/series/series_recorder.hpp"
#include "series_support.hpp"

using namespace ramanbench::core::series;
using ramanbench::core::series::test::known_frame;
using ramanbench::core::series::test::known_metadata;

namespace {

template <class T>
bool dump(const std::string& path, const std::vector<T>& v) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  return static_cast<bool>(out);
}

int usage() {
  std::fprintf(
      stderr,
      "usage: ramanbench_series_tool write OUT FRAMES PIXELS | expect PREFIX FRAMES PIXELS | stream OUT PIXELS\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) return usage();
  const std::string mode = argv[1];
  const std::filesystem::path out = argv[2];
  if (mode == "expect" && argc == 5) {
    const auto frames = std::strtoull(argv[3], nullptr, 10);
    const auto pixels = std::strtoull(argv[4], nullptr, 10);
    std::vector<double> counts, t, x = known_metadata(pixels).x;
    std::vector<std::uint16_t> raw;
    std::vector<std::uint64_t> seq;
    for (std::uint64_t s = 0; s < frames; ++s) {
      const auto f = known_frame(s, pixels);
      counts.insert(counts.end(), f.counts.begin(), f.counts.end());
      raw.insert(raw.end(), f.raw.begin(), f.raw.end());
      seq.push_back(f.seq);
      t.push_back(f.t_s);
    }
    const std::string p = out.string();
    return dump(p + ".counts.f64", counts) && dump(p + ".raw.u16", raw) && dump(p + ".seq.u64", seq) &&
                   dump(p + ".t.f64", t) && dump(p + ".x.f64", x)
               ? 0
               : 1;
  }
  const bool stream = mode == "stream" && argc == 4;
  const bool resume = mode == "resume" && argc == 5;
  if (!stream && !resume && !(mode == "write" && argc == 5)) return usage();
  const auto frames = stream ? 0 : std::strtoull(argv[3], nullptr, 10);
  const auto pixels = std::strtoull(argv[stream ? 3 : 4], nullptr, 10);
  auto format = series_format_from_path(out);
  if (!format) {
    std::fprintf(stderr, "%s\n", format.error().what().c_str());
    return 1;
  }
  auto w = open_series_writer(*format, out, known_metadata(pixels), {.block_frames = 16, .resume = resume});
  if (!w) {
    std::fprintf(stderr, "%s\n", w.error().what().c_str());
    return 1;
  }
  const std::uint64_t first = (*w)->next_sequence();
  if (const auto& c = (*w)->continuation())
    std::printf("continued after %llu frames, %llu rows cut\n", static_cast<unsigned long long>(c->frames),
                static_cast<unsigned long long>(c->rows_cut));
  SeriesRecorder rec(std::move(*w), pixels, {.ring_capacity = 1u << 16});
  rec.start();
  std::uint64_t reported = 0;
  for (std::uint64_t s = first; stream || s < frames; ++s) {
    auto r = rec.push(known_frame(s, pixels).view());
    if (!r || *r == PushOutcome::dropped) {
      std::fprintf(stderr, "frame %llu: %s\n", static_cast<unsigned long long>(s),
                   r ? "dropped" : r.error().what().c_str());
      return 1;
    }
    if (stream) {
      if (const auto n = rec.stats().frames_written; n != reported) {
        reported = n;
        std::printf("written %llu\n", static_cast<unsigned long long>(n));
        std::fflush(stdout);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(100));  // a fast device's exposure
    }
  }
  auto done = rec.finish();
  if (!done) {
    std::fprintf(stderr, "%s\n", done.error().what().c_str());
    return 1;
  }
  std::printf("written %llu\n", static_cast<unsigned long long>(done->frames_written));
  return 0;
}
