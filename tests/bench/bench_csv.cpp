// Pose CSV parsing throughput: a simulated 1 kHz log with labels, written
// by write_pose_csv (17 significant digits, the files the apps read), held
// in memory and parsed by parse_pose_csv. Bytes are the text's size.
#include <benchmark/benchmark.h>

#include <sstream>

#include "contactid/io/pose_io.hpp"
#include "contactid/sim/simulate.hpp"
#include "peak_memory.hpp"

namespace contactid {
namespace {

const std::string& csv_text() {
  static const std::string text = [] {
    sim::SimConfig c;
    c.position_noise = 5e-5;
    c.orientation_noise = 0.05 * sim::kDeg;
    c.rate = 1000.0;
    c.insertions = 16;  // ~150k samples, ~30 MB of CSV
    std::ostringstream out;
    io::write_pose_csv(out, sim::simulate(c).trajectory);
    return out.str();
  }();
  return text;
}

void BM_ParsePoseCsv(benchmark::State& st) {
  const std::string& text = csv_text();
  std::size_t samples = 0;
  for (auto _ : st) {
    Trajectory t = io::parse_pose_csv(text, "bench.csv");
    samples = t.samples.size();
    benchmark::DoNotOptimize(t.samples.data());
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(text.size()));
  st.counters["samples"] = static_cast<double>(samples);
  st.counters["MB"] = static_cast<double>(text.size()) / 1e6;
  st.counters["peak_rss_MB"] = bench::peak_rss_megabytes();
}
BENCHMARK(BM_ParsePoseCsv)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactid
