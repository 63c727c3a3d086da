#include <spanshade_raster/error.hpp>
#include <spanshade_raster/shade_frame.hpp>

#include <algorithm>
#include <thread>

namespace spanshade::raster {

ShadedFrame shade_frame(const Frame& frame, const Shader& shader, int threads) {
  ShadedFrame out;
  const std::size_t w = static_cast<std::size_t>(frame.width);
  const std::size_t pixels = w * static_cast<std::size_t>(frame.height);
  out.image.width = frame.width;
  out.image.height = frame.height;
  out.image.rgba.assign(pixels, kBackground);
  out.intensity.assign(pixels, kNoPixel);

  const int n = std::max(1, std::min({threads, frame.height, 64}));
  std::vector<Status> status(n, Status::ok);
  auto run_band = [&](int b) {
    const int row0 = frame.height * b / n, row1 = frame.height * (b + 1) / n;
    auto by_row = [](const SpanRecord& s, int y) { return s.y < y; };
    auto it = std::lower_bound(frame.visible.begin(), frame.visible.end(), row0, by_row);
    const auto end = std::lower_bound(it, frame.visible.end(), row1, by_row);
    std::vector<SpanJob> jobs;
    while (it != end) {  // one batch per row
      jobs.clear();
      const int y = it->y;
      for (; it != end && it->y == y; ++it) {
        SpanJob job;
        job.span = to_span(*it);
        const std::size_t at = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(it->x0);
        job.intensity = out.intensity.data() + at;
        job.rgba = out.image.rgba.data() + at;
        jobs.push_back(job);
      }
      const Status s = shade_spans(shader, jobs.data(), static_cast<std::int32_t>(jobs.size()));
      if (s != Status::ok && status[b] == Status::ok) status[b] = s;
    }
  };
  std::vector<std::thread> pool;
  for (int b = 1; b < n; ++b) pool.emplace_back(run_band, b);
  run_band(0);
  for (std::thread& t : pool) t.join();
  for (Status s : status) {
    if (s != Status::ok) fail("shade_spans", status_message(s));
  }
  return out;
}

}  // namespace spanshade::raster
