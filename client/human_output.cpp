#include "human_output.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

namespace grainstorm::client {

namespace {

constexpr int kHistogramWidth = 50;

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buffer[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

std::string estimate_text(const Estimate& e) {
  return format("%.4g +- %.2g", e.mean, e.std_error);
}

void print_averages(std::ostream& out, const Summary& s) {
  out << "averages after warm-up (" << s.levitated.samples << " samples):\n";
  if (s.mean_abs_charge) out << "  mean |Q|        " << estimate_text(*s.mean_abs_charge) << '\n';
  if (s.mean_charge) out << "  mean Q          " << estimate_text(*s.mean_charge) << '\n';
  out << "  levitated       " << estimate_text(s.levitated) << '\n';
  out << "  collision rate  " << estimate_text(s.collision_rate) << " per grain per time\n";
}

}  // namespace

std::string frame_line(const Frame& f) {
  std::string line = format("step %10lld  t %10.3f", static_cast<long long>(f.step), f.time);
  if (f.charge) line += format("  |Q| %8.3f", f.charge->mean_abs);
  line += format("  lev %5lld", static_cast<long long>(f.levitated));
  if (f.removed) line += format("  removed %6lld", static_cast<long long>(*f.removed));
  line += format("  KE %9.3e  overlap %8.2e", f.kinetic_energy, f.max_overlap);
  return line;
}

void print_summary(std::ostream& out, const Summary& s) {
  out << (s.stopped ? "interrupted" : "done") << ": "
      << format("%lld steps, t = %.3f, %.2f s wall, %.3e particle-steps/s\n",
                static_cast<long long>(s.steps), s.time, s.wall_seconds,
                s.particle_steps_per_second);
  out << "contact " << s.contact_model << ", effects:";
  for (const std::string& e : s.effects) out << ' ' << e;
  out << '\n';
  if (s.plateau) {
    out << (s.plateau->reached ? "ended on its plateau" : "no plateau before the end")
        << format(": second half - first half %+.4g +- %.2g (%+.2f %% of %.4g)\n",
                  s.plateau->drift.mean, s.plateau->drift.std_error,
                  s.plateau->mean != 0.0 ? 100.0 * s.plateau->drift.mean / s.plateau->mean : 0.0,
                  s.plateau->mean);
  }
  print_averages(out, s);
  if (s.last.charge) {
    out << "charge histogram (last frame):\n";
    print_histogram(out, s.last.charge->histogram);
  }
}

void print_histogram(std::ostream& out, const Histogram& h) {
  const auto& c = h.counts;
  const auto nonzero = [](std::int64_t n) { return n != 0; };
  const auto first = std::find_if(c.begin(), c.end(), nonzero);
  if (first == c.end() || h.edges.size() != c.size() + 1) return;
  const auto last = std::find_if(c.rbegin(), c.rend(), nonzero).base();
  const std::int64_t peak = *std::max_element(first, last);
  for (auto it = first; it != last; ++it) {
    const auto i = static_cast<std::size_t>(it - c.begin());
    const auto width = static_cast<std::size_t>(kHistogramWidth * *it / peak);
    out << format("  [%8.2f, %8.2f) %8lld ", h.edges[i], h.edges[i + 1],
                  static_cast<long long>(*it))
        << std::string(width, '#') << '\n';
  }
}

}  // namespace grainstorm::client
