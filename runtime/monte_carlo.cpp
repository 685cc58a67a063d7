#include "runtime/monte_carlo.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "runtime/noise.hpp"

namespace sliver::runtime {

MeanSquareResult monte_carlo_mean_square(const Plant& plant,
                                         const std::function<std::unique_ptr<Controller>()>& make_controller,
                                         const SimOptions& options, std::size_t paths) {
  const auto samples = static_cast<std::size_t>(std::llround(options.horizon / options.sample_time));
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (paths + kBlock - 1) / kBlock;
  std::vector<std::vector<double>> sum(blocks, std::vector<double>(samples, 0.0));
  std::vector<std::vector<double>> sum_sq(blocks, std::vector<double>(samples, 0.0));
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    auto& s1 = sum[b];
    auto& s2 = sum_sq[b];
    const int n = plant.state_dim();
    for (std::size_t j = b * kBlock; j < std::min(paths, (b + 1) * kBlock); ++j) {
      SimOptions o = options;
      o.keep_rows = false;
      o.progress = nullptr;
      o.seed = stream_seed(options.seed, kFirstPathStream + j);
      std::size_t k = 0;
      o.on_sample = [&](double, const double* x, double) {
        double v = 0;
        for (int i = 0; i < n; ++i) v += x[i] * x[i];
        if (k < samples) {
          s1[k] += v;
          s2[k] += v * v;
        }
        ++k;
      };
      auto controller = make_controller();
      simulate(plant, *controller, {}, o);
    }
  });
  MeanSquareResult r;
  r.paths = paths;
  r.t.resize(samples);
  r.mean_square.assign(samples, 0.0);
  r.std_error.assign(samples, 0.0);
  for (std::size_t k = 0; k < samples; ++k) {
    double a = 0, b = 0;
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      a += sum[blk][k];
      b += sum_sq[blk][k];
    }
    const double n = static_cast<double>(paths);
    r.t[k] = static_cast<double>(k) * options.sample_time;
    r.mean_square[k] = a / n;
    const double var = std::max(0.0, b / n - (a / n) * (a / n));
    r.std_error[k] = std::sqrt(var / n);
  }
  return r;
}

double mean_square_growth_rate(const MeanSquareResult& r, double t_from, double t_to) {
  double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < t_from || r.t[k] > t_to || !(r.mean_square[k] > 0)) continue;
    const double y = std::log(r.mean_square[k]);
    st += r.t[k];
    sy += y;
    stt += r.t[k] * r.t[k];
    sty += r.t[k] * y;
    n += 1;
  }
  const double den = n * stt - st * st;
  return den > 0 ? (n * sty - st * sy) / den : std::nan("");
}

}  // namespace sliver::runtime
