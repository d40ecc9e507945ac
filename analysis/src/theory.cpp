#include "grainstorm/analysis/theory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grainstorm::analysis {

double eq1_collision_rate(double c, double n, double v_rms) {
  return c * n * n * v_rms;
}

double eq2_vrms_squared_as_printed(double layers, double v0, double eps, double nu) {
  const double integral = v0 * v0 * (std::pow(eps, 2 * layers) - eps * eps) / (2 * std::log(eps));
  return (integral - nu * nu) / layers;
}

double eq2_vrms_squared_consistent(double layers, double v0, double eps, double beta) {
  return v0 * v0 * (std::pow(eps, 2 * layers) - beta) / (2 * std::abs(std::log(eps)) * layers);
}

double eq3(const Eq3Params& p, double layers) {
  if (layers <= 0) return 0.0;
  const double u = std::pow(p.eps, 2 * layers) - p.beta;
  return u > 0 ? p.alpha * std::pow(layers, 1.5) * std::sqrt(u) : 0.0;
}

namespace {

// d ln(eq3) / dL; positive below the peak, negative above it.
double log_slope(const Eq3Params& p, double layers) {
  const double e2l = std::pow(p.eps, 2 * layers);
  return 1.5 / layers + e2l * std::log(p.eps) / (e2l - p.beta);
}

}  // namespace

std::optional<double> eq3_peak(const Eq3Params& p) {
  if (p.eps <= 0 || p.eps >= 1) return std::nullopt;
  // Past L_max the curve is 0, so the peak lies below it; a log grid finds the sign change.
  const double l_max = p.beta > 0 ? std::log(p.beta) / (2 * std::log(p.eps)) : 1e4;
  if (l_max <= 0) return std::nullopt;
  double lo = 0.0;
  double hi = 0.0;
  for (double l = 1e-6 * l_max; l < l_max; l *= 1.05) {
    if (log_slope(p, l) < 0) {
      hi = l;
      break;
    }
    lo = l;
  }
  if (hi == 0.0) {
    if (p.beta <= 0) return std::nullopt;  // rising all the way: no cut-off, no peak
    hi = l_max * (1 - 1e-12);
  }
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (log_slope(p, mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

struct Problem {
  const std::vector<double>& layers;
  const std::vector<double>& y;
  std::vector<double> sigma;
  const FitOptions& options;

  int parameters() const { return options.fit_eps ? 3 : 2; }

  Eq3Params unpack(const Eigen::VectorXd& v) const {
    return {v[0], v[1], options.fit_eps ? v[2] : options.start.eps};
  }

  // Weighted residuals (y - f) / sigma and their Jacobian with respect to the parameters.
  void evaluate(const Eigen::VectorXd& v, Eigen::VectorXd& r, Eigen::MatrixXd* jac) const {
    const Eq3Params p = unpack(v);
    const auto n = static_cast<Eigen::Index>(y.size());
    r.resize(n);
    if (jac) jac->setZero(n, parameters());
    for (Eigen::Index i = 0; i < n; ++i) {
      const double l = layers[i] - options.shift;
      const double f = eq3(p, l);
      r[i] = (y[i] - f) / sigma[i];
      if (!jac || f == 0.0) continue;
      const double e2l = std::pow(p.eps, 2 * l);
      const double root = std::sqrt(e2l - p.beta);
      const double l15 = std::pow(l, 1.5);
      (*jac)(i, 0) = -l15 * root / sigma[i];
      (*jac)(i, 1) = p.alpha * l15 / (2 * root) / sigma[i];
      if (options.fit_eps) (*jac)(i, 2) = -p.alpha * l15 * l * e2l / (p.eps * root) / sigma[i];
    }
  }

  double chi2(const Eigen::VectorXd& v) const {
    Eigen::VectorXd r;
    evaluate(v, r, nullptr);
    return r.squaredNorm();
  }

  bool admissible(const Eigen::VectorXd& v) const {
    return !options.fit_eps || (v[2] > 0 && v[2] < 1);
  }
};

// With beta and eps fixed the model is linear in alpha: the best alpha in closed form.
double best_alpha(const Problem& pr, double beta, double eps) {
  double num = 0.0;
  double den = 0.0;
  for (std::size_t i = 0; i < pr.y.size(); ++i) {
    const double g = eq3({1.0, beta, eps}, pr.layers[i] - pr.options.shift);
    const double w = 1.0 / (pr.sigma[i] * pr.sigma[i]);
    num += w * g * pr.y[i];
    den += w * g * g;
  }
  return den > 0 ? num / den : 1.0;
}

// Starting points over eps and over where the cut-off falls (after each data depth, or beyond
// all of them), best first: past the cut-off a point has no gradient, so a start on the wrong
// side of it can stall in a poor local minimum.
std::vector<Eigen::VectorXd> ranked_starts(const Problem& pr) {
  std::vector<double> eps_grid{pr.options.start.eps};
  if (pr.options.fit_eps) eps_grid = {0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.94, 0.97, 0.99};
  std::vector<std::pair<double, Eigen::VectorXd>> starts;
  for (double eps : eps_grid) {
    std::vector<double> betas{0.0};
    for (double l : pr.layers) betas.push_back(std::pow(eps, 2 * (l - pr.options.shift + 0.5)));
    for (double beta : betas) {
      Eigen::VectorXd v(pr.parameters());
      v[0] = best_alpha(pr, beta, eps);
      v[1] = beta;
      if (pr.options.fit_eps) v[2] = eps;
      starts.emplace_back(pr.chi2(v), v);
    }
  }
  std::sort(starts.begin(), starts.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::VectorXd> out;
  for (std::size_t k = 0; k < std::min<std::size_t>(4, starts.size()); ++k)
    out.push_back(starts[k].second);
  return out;
}

struct Descent {
  Eigen::VectorXd v;
  double chi2 = 0.0;
  bool converged = false;
  int iterations = 0;
};

// Levenberg-Marquardt with Marquardt's scaling by diag(J^T J), floored so a parameter whose
// points all lie past the cut-off still moves.
Descent descend(const Problem& pr, Eigen::VectorXd v) {
  Descent d{v, pr.chi2(v), false, 0};
  double lambda = 1e-3;
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;
  for (; d.iterations < pr.options.max_iterations; ++d.iterations) {
    pr.evaluate(d.v, r, &jac);
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd grad = jac.transpose() * r;
    const Eigen::VectorXd scale =
        jtj.diagonal().cwiseMax(1e-12 * jtj.diagonal().maxCoeff() + 1e-300);
    const Eigen::MatrixXd a = jtj + lambda * Eigen::MatrixXd(scale.asDiagonal());
    const Eigen::VectorXd step = a.ldlt().solve(-grad);
    const Eigen::VectorXd trial = d.v + step;
    const double trial_chi2 = pr.admissible(trial) ? pr.chi2(trial) : d.chi2 + 1;
    if (trial_chi2 < d.chi2) {
      const bool small =
          d.chi2 - trial_chi2 < 1e-12 * (1 + d.chi2) && step.norm() < 1e-10 * (1 + d.v.norm());
      d.v = trial;
      d.chi2 = trial_chi2;
      lambda = std::max(lambda / 10, 1e-12);
      if (small) break;
    } else if ((lambda *= 10) > 1e12) {
      break;  // no downhill step left: a minimum to working precision
    }
  }
  d.converged = d.iterations < pr.options.max_iterations;
  return d;
}

void finish(const Problem& pr, const Eigen::VectorXd& v, FitResult& out) {
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;
  pr.evaluate(v, r, &jac);
  out.params = pr.unpack(v);
  out.chi2 = r.squaredNorm();
  out.dof = static_cast<int>(pr.y.size()) - pr.parameters();
  out.covariance = (jac.transpose() * jac).completeOrthogonalDecomposition().pseudoInverse();
  out.sigma = {std::sqrt(out.covariance(0, 0)), std::sqrt(out.covariance(1, 1)),
               pr.options.fit_eps ? std::sqrt(out.covariance(2, 2)) : 0.0};
  const auto peak = eq3_peak(out.params);
  if (!peak) return;
  out.peak = *peak + pr.options.shift;
  Eigen::VectorXd grad(pr.parameters());
  for (int k = 0; k < pr.parameters(); ++k) {
    const double h = 1e-6 * std::max(std::abs(v[k]), 1e-6);
    Eigen::VectorXd up = v;
    Eigen::VectorXd down = v;
    up[k] += h;
    down[k] -= h;
    const auto pu = eq3_peak(pr.unpack(up));
    const auto pd = eq3_peak(pr.unpack(down));
    grad[k] = pu && pd ? (*pu - *pd) / (2 * h) : 0.0;
  }
  out.peak_sigma = std::sqrt(std::max(0.0, grad.dot(out.covariance * grad)));
}

}  // namespace

FitResult fit_eq3(const std::vector<double>& layers, const std::vector<double>& y,
                  const std::vector<double>& sigma, const FitOptions& options) {
  Problem pr{layers, y, sigma, options};
  FitResult out;
  if (layers.size() != y.size() || sigma.size() != y.size() ||
      static_cast<int>(y.size()) <= pr.parameters()) {
    out.message = "need matching arrays with more points than parameters";
    return out;
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (double s : sigma)
    if (s > 0) smallest = std::min(smallest, s);
  if (!std::isfinite(smallest)) smallest = 1.0;
  for (double& s : pr.sigma) s = s > 0 ? s : smallest;

  Descent best;
  best.chi2 = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& start : ranked_starts(pr)) {
    Descent d = descend(pr, start);
    if (d.chi2 < best.chi2) best = std::move(d);
  }
  out.converged = best.converged;
  out.iterations = best.iterations;
  out.message = out.converged ? "converged" : "iteration limit reached";
  finish(pr, best.v, out);
  return out;
}

}  // namespace grainstorm::analysis
